# octrace_bench: `octrace bench` -- Table 6.2 of the thesis, ray casting beside Embree, the
# scaling series, the octree sweep. Embree (libembree-dev) is an optional outside reference.
# The scripts the bench runs are embedded at build time (cmake/embed_text.cmake):
# plot_bench.py draws the plots, cycles_scene.py builds a scene in Blender for --cycles.
function(octrace_embed_script var script header function)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${function}.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/${script} -DOUTPUT=${out} -DHEADER=${header}
            -DNAMESPACE=ot::bench -DFUNCTION=${function} -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding ${script}")
  set(${var} ${out} PARENT_SCOPE)
endfunction()
octrace_embed_script(plot_cpp plot_bench.py bench/plot.h plot_script)
octrace_embed_script(cycles_script_cpp cycles_scene.py bench/cycles_compare.h cycles_scene_script)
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
