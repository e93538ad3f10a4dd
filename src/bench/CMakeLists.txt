# octrace_bench: `octrace bench` -- Table 6.2 of the thesis, ray casting beside Embree, the
# scaling series, the octree sweep. Embree (libembree-dev) is an optional outside reference.
# plot_bench.py, the plotting script the bench runs, is embedded at build time.
set(plot_cpp ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp)
add_custom_command(
  OUTPUT ${plot_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/plot_bench.py -DOUTPUT=${plot_cpp}
          -DHEADER=bench/plot.h -DNAMESPACE=ot::bench -DFUNCTION=plot_script
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot_bench.py ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding plot_bench.py")
# cycles_scene.py, the Blender script of `octrace bench --cycles`, too.
set(cycles_script_cpp ${CMAKE_CURRENT_BINARY_DIR}/cycles_scene_script.cpp)
add_custom_command(
  OUTPUT ${cycles_script_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/cycles_scene.py -DOUTPUT=${cycles_script_cpp}
          -DHEADER=bench/cycles_compare.h -DNAMESPACE=ot::bench -DFUNCTION=cycles_scene_script
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cycles_scene.py ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding cycles_scene.py")
octrace_layer(bench
  SOURCES machine.cpp extrapolate.cpp scenes.cpp runner.cpp report.cpp plot.cpp bench.cpp sweep.cpp run_process.cpp
          image_metrics.cpp cycles_compare.cpp ${plot_cpp} ${cycles_script_cpp}
  PUBLIC octrace_render)
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_sources(octrace_bench PRIVATE embree_ref.cpp)
  target_link_libraries(octrace_bench PRIVATE embree)
  target_compile_definitions(octrace_bench PUBLIC OCTRACE_HAVE_EMBREE=1)
else()
  message(STATUS "Embree 3 not found (libembree-dev): octrace bench runs without its CPU reference")
endif()
