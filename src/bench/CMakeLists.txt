# octrace_bench: `octrace bench` -- Table 6.2 of the thesis, ray casting beside Embree, the
# scaling series, the octree sweep. Embree (libembree-dev) is an optional outside reference.
octrace_layer(bench
  SOURCES machine.cpp extrapolate.cpp scenes.cpp runner.cpp report.cpp plot.cpp bench.cpp sweep.cpp
  PUBLIC octrace_render)
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_sources(octrace_bench PRIVATE embree_ref.cpp)
  target_link_libraries(octrace_bench PRIVATE embree)
  target_compile_definitions(octrace_bench PUBLIC OCTRACE_HAVE_EMBREE=1)
else()
  message(STATUS "Embree 3 not found (libembree-dev): octrace bench runs without its CPU reference")
endif()
