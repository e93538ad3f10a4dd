# The octrace executable: the command line over every layer. It stays at build/*/src/octrace.
set(root ${PROJECT_BINARY_DIR}/layers/app)
file(MAKE_DIRECTORY ${root})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/app SYMBOLIC)
add_executable(octrace
  main.cpp commands.cpp options.cpp progress.cpp stop_signal.cpp
  cmd_render.cpp cmd_stats.cpp cmd_raycast.cpp cmd_merge.cpp cmd_merge_status.cpp cmd_shaders.cpp cmd_bench.cpp)
# Every file here includes CLI11, whose header-only parse and code cost seconds a file: the
# unity build compiles the files in two units instead of thirteen.
set_target_properties(octrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/src UNITY_BUILD ON)
target_include_directories(octrace PRIVATE ${root})
target_link_libraries(octrace PRIVATE octrace_render octrace_bench CLI11::CLI11)
if(OCTRACE_BUILD_VIEWER)
  target_sources(octrace PRIVATE cmd_view.cpp)
  target_compile_definitions(octrace PRIVATE OCTRACE_HAS_VIEWER)
  target_link_libraries(octrace PRIVATE octrace_viewer)
endif()
