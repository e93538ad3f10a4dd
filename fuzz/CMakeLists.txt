# libFuzzer targets, one binary per target of fuzz_targets.h (see FUZZING.md):
#   cmake --preset fuzz && cmake --build --preset fuzz --target fuzzers
#   scripts/fuzz.sh        (runs them one after another and keeps the corpora)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "OCTRACE_BUILD_FUZZERS needs clang with libFuzzer (cmake --preset fuzz; Debian: clang, libclang-rt-dev)")
endif()

# All of octrace is built with coverage feedback for libFuzzer and with ASan + UBSan, so a
# memory error or undefined behaviour anywhere in octrace's code is a crash the fuzzer keeps.
target_compile_options(octrace_options INTERFACE
  -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
target_link_options(octrace_options INTERFACE -fsanitize=address,undefined)

include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)

set(octrace_fuzzers
  scene_json=SceneJson gunzip=Gunzip obj=Obj ply_ascii=PlyAscii ply_binary=PlyBinary ply_gzip=PlyGzip
  gltf=Gltf glb=Glb load_mesh=LoadMesh)
set(octrace_fuzzer_targets)
foreach(pair IN LISTS octrace_fuzzers)
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 name)
  list(GET pair 1 enumerator)
  add_executable(fuzz_${name} fuzzer.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE OCTRACE_FUZZ_TARGET=${enumerator})
  if(name STREQUAL "ply_gzip")
    target_compile_definitions(fuzz_${name} PRIVATE OCTRACE_FUZZ_GZIP_MUTATOR)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE octrace_fuzz_targets ZLIB::ZLIB)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND octrace_fuzzer_targets fuzz_${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${octrace_fuzzer_targets})
