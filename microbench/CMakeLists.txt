# Google Benchmark micro-benchmarks of the CPU side (not run by the tests; the `octrace bench` command is src/bench).
find_package(benchmark REQUIRED)
add_executable(octrace_micro_bench accel_bench.cpp)
target_link_libraries(octrace_micro_bench PRIVATE octrace_accel benchmark::benchmark)
target_compile_definitions(octrace_micro_bench PRIVATE OCTRACE_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes")
