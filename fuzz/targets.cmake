# octrace_fuzz_targets: what each fuzz target does with one input (fuzz_targets.cpp). The
# libFuzzer binaries (fuzz/CMakeLists.txt) and the replay test (tests/CMakeLists.txt) both
# link it, so the fuzzers and CTest hold octrace to the same promise.
if(NOT TARGET octrace_fuzz_targets)
  add_library(octrace_fuzz_targets STATIC ${PROJECT_SOURCE_DIR}/fuzz/fuzz_targets.cpp)
  target_include_directories(octrace_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR}/fuzz)
  target_link_libraries(octrace_fuzz_targets PUBLIC octrace_accel PRIVATE ZLIB::ZLIB)
endif()
