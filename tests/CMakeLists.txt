find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers shared by the tests: scenes written inline, the SIMD brute-force reference.
add_library(octrace_test_support STATIC
  support/test_scenes.cpp
  support/brute_reference.cpp
)
target_include_directories(octrace_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octrace_test_support PUBLIC octrace_core GTest::gtest)
target_compile_definitions(octrace_test_support PUBLIC
  OCTRACE_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets/models"
  OCTRACE_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes"
  OCTRACE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# CPU-side tests (also run under AddressSanitizer + UBSan: the asan preset).
add_executable(octrace_cpu_tests
  sampling_test.cpp
  rng_test.cpp
  bsdf_test.cpp
  intersect_test.cpp
  camera_test.cpp
  scene_json_test.cpp
  scene_test.cpp
  load_mesh_test.cpp
  gpu_scene_test.cpp
  overlap_test.cpp
  octree_test.cpp
  bvh_test.cpp
  accel_equivalence_test.cpp
  image_test.cpp
  checkpoint_test.cpp
  shader_source_test.cpp
)
target_link_libraries(octrace_cpu_tests PRIVATE octrace_test_support octrace_gpu GTest::gtest_main PkgConfig::STB)
gtest_discover_tests(octrace_cpu_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)

# GPU tests: they render on whatever EGL gives (llvmpipe on the CI machines).
if(NOT OCTRACE_SANITIZE)
  add_executable(octrace_gpu_tests
    gpu_fixture.cpp
    layout_test.cpp
    render_test.cpp
    raycast_test.cpp
    render_job_test.cpp
  )
  target_link_libraries(octrace_gpu_tests PRIVATE octrace_test_support octrace_gpu GTest::gtest_main)
  gtest_discover_tests(octrace_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)

  # Every shader program variant, expanded as the driver sees it, through glslangValidator.
  if(GLSLANG_VALIDATOR)
    add_test(NAME shaders.glslang_validator
             COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace> GLSLANG=${GLSLANG_VALIDATOR}
                     bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_shaders.sh)
    set_tests_properties(shaders.glslang_validator PROPERTIES LABELS cpu)
  else()
    message(WARNING "glslangValidator not found (package glslang-tools): shader validation test disabled")
  endif()

  # The command line end to end: exit codes, one-line errors, outputs.
  add_test(NAME cli.end_to_end
           COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace> ROOT=${PROJECT_SOURCE_DIR}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
  set_tests_properties(cli.end_to_end PROPERTIES LABELS gpu TIMEOUT 600)
endif()
