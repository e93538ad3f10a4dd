find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers shared by the tests: scenes written inline, the SIMD brute-force reference.
add_library(octrace_test_support STATIC
  support/test_scenes.cpp
  support/brute_reference.cpp
)
target_include_directories(octrace_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octrace_test_support PUBLIC octrace_accel GTest::gtest)
target_compile_definitions(octrace_test_support PUBLIC
  OCTRACE_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets/models"
  OCTRACE_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes"
  OCTRACE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# Every test file includes GoogleTest: its header is parsed once, here, and each test
# target reuses it (octrace_test).
target_precompile_headers(octrace_test_support PRIVATE <gtest/gtest.h>)
function(octrace_test target)
  target_precompile_headers(${target} REUSE_FROM octrace_test_support)
endfunction()

# CPU-side tests (also run under AddressSanitizer + UBSan: the asan preset).
add_executable(octrace_cpu_tests
  sampling_test.cpp
  rng_test.cpp
  sampler_test.cpp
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
  ray_work_test.cpp
  image_test.cpp
  checkpoint_test.cpp
  adaptive_test.cpp
  group_order_test.cpp
  pass_plan_test.cpp
  shader_source_test.cpp
  microfacet_test.cpp
  pbr_test.cpp
  environment_test.cpp
  texture_test.cpp
  pbr_material_test.cpp
)
target_link_libraries(octrace_cpu_tests PRIVATE octrace_test_support octrace_render GTest::gtest_main PkgConfig::STB)
octrace_test(octrace_cpu_tests)
gtest_discover_tests(octrace_cpu_tests PROPERTIES LABELS cpu SKIP_REGULAR_EXPRESSION "octrace-test: unavailable asset: " DISCOVERY_TIMEOUT 60)

# The fuzzers' kept corpora and crashers, and the bad files of tests/data/bad, through the
# product's loaders (FUZZING.md); also run under AddressSanitizer + UBSan.
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
add_executable(octrace_fuzz_replay fuzz_replay_test.cpp)
target_link_libraries(octrace_fuzz_replay PRIVATE octrace_fuzz_targets GTest::gtest_main)
target_compile_definitions(octrace_fuzz_replay PRIVATE
  OCTRACE_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz" OCTRACE_BAD_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/bad")
gtest_discover_tests(octrace_fuzz_replay PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)

# GPU tests: they render on whatever EGL gives (llvmpipe on the CI machines).
if(NOT OCTRACE_SANITIZE)
  add_executable(octrace_gpu_tests
    gpu_fixture.cpp
    context_test.cpp
    layout_test.cpp
    renderer_test.cpp
    raycaster_test.cpp
    render_job_test.cpp
    million_triangles_test.cpp
    materials_gpu_test.cpp
    pathtrace_pbr_test.cpp
  )
  target_link_libraries(octrace_gpu_tests PRIVATE octrace_test_support octrace_render GTest::gtest_main PkgConfig::STB)
  target_compile_definitions(octrace_gpu_tests PRIVATE OCTRACE_TEST_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/shaders")
  octrace_test(octrace_gpu_tests)
  gtest_discover_tests(octrace_gpu_tests PROPERTIES LABELS gpu SKIP_REGULAR_EXPRESSION "octrace-test: unavailable asset: " DISCOVERY_TIMEOUT 60)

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

  # merge --status: a farm's progress from its folder of checkpoints.
  add_test(NAME cli.merge_status
           COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace> ROOT=${PROJECT_SOURCE_DIR}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/merge_status_test.sh)
  set_tests_properties(cli.merge_status PROPERTIES LABELS gpu TIMEOUT 300)

  # The README's SLURM and Kubernetes recipes: its lines are the scripts' own, the
  # manifest is valid YAML with the batch scripts' flags.
  add_test(NAME deploy.recipes COMMAND ${CMAKE_COMMAND} -E env ROOT=${PROJECT_SOURCE_DIR}
                                       /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.py)
  set_tests_properties(deploy.recipes PROPERTIES LABELS cpu)
  add_test(NAME fidelity.metric COMMAND ${CMAKE_COMMAND} -E env ROOT=${PROJECT_SOURCE_DIR} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fidelity_metric_test.py)
  # docs/bench/adaptive_bound.py: the most any adaptive sampler could save on a scene.
  add_test(NAME bench.adaptive_bound COMMAND ${CMAKE_COMMAND} -E env ROOT=${PROJECT_SOURCE_DIR}
                                             /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_bound_test.py)
  set_tests_properties(bench.adaptive_bound PROPERTIES LABELS cpu)

  # get-assets.sh's web path against a local HTTP server.
  add_test(NAME assets.web_path COMMAND ${CMAKE_COMMAND} -E env ROOT=${PROJECT_SOURCE_DIR}
                                        bash ${CMAKE_CURRENT_SOURCE_DIR}/assets_web_test.sh)
  set_tests_properties(assets.web_path PROPERTIES LABELS cpu SKIP_RETURN_CODE 77)

  # cmake --install and the .deb (cpack, dpkg-shlibdeps), each rendering the default scene.
  add_test(NAME install.deb COMMAND ${CMAKE_COMMAND} -E env BUILD=${PROJECT_BINARY_DIR} ROOT=${PROJECT_SOURCE_DIR}
                                    bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh)
  set_tests_properties(install.deb PROPERTIES LABELS gpu TIMEOUT 300)

  # The relocatable bundle (scripts/bundle.sh) and, from it, the real-GPU check on llvmpipe.
  add_test(NAME install.bundle COMMAND ${CMAKE_COMMAND} -E env BUILD=${PROJECT_BINARY_DIR} ROOT=${PROJECT_SOURCE_DIR}
                                       bash ${CMAKE_CURRENT_SOURCE_DIR}/bundle_test.sh)
  set_tests_properties(install.bundle PROPERTIES LABELS gpu TIMEOUT 600 SKIP_RETURN_CODE 77)

  # Bad input of every kind (tests/data/bad and more): one-line errors or renders with
  # warnings, never a crash, a hang or a silently black image.
  add_test(NAME cli.reliability
           COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace> ROOT=${PROJECT_SOURCE_DIR}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh)
  set_tests_properties(cli.reliability PROPERTIES LABELS gpu TIMEOUT 900)
endif()

# The interactive viewer (src/viewer): its logic on the CPU, its display pass on the GPU,
# and the whole viewer driven by real input events on a virtual X server.
if(OCTRACE_BUILD_VIEWER)
  add_executable(octrace_viewer_tests
    viewer_orbit_camera_test.cpp
    viewer_view_state_test.cpp
    viewer_picking_test.cpp
    viewer_object_edit_test.cpp
    viewer_frame_budget_test.cpp
    tonemap_test.cpp
    viewer_spp_view_test.cpp
    viewer_timer_ring_test.cpp
    viewer_tile_plan_test.cpp
  )
  target_link_libraries(octrace_viewer_tests PRIVATE octrace_viewer octrace_test_support GTest::gtest_main)
  octrace_test(octrace_viewer_tests)
  gtest_discover_tests(octrace_viewer_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)
  if(NOT OCTRACE_SANITIZE)
    add_executable(octrace_viewer_gpu_tests gpu_fixture.cpp viewer_display_test.cpp)
    target_link_libraries(octrace_viewer_gpu_tests PRIVATE octrace_viewer octrace_test_support GTest::gtest_main)
    octrace_test(octrace_viewer_gpu_tests)
    gtest_discover_tests(octrace_viewer_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)
    find_program(XVFB_RUN xvfb-run)
    find_program(XDOTOOL xdotool)
    find_program(IMAGEMAGICK_IMPORT import)
    if(XVFB_RUN AND XDOTOOL AND IMAGEMAGICK_IMPORT)
      add_test(NAME viewer.end_to_end
               COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace>
                       ${XVFB_RUN} -a -s "-screen 0 1024x768x24" bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_e2e_test.sh)
      set_tests_properties(viewer.end_to_end PROPERTIES LABELS gpu TIMEOUT 300)
      add_test(NAME viewer.panel
               COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace>
                       ${XVFB_RUN} -a -s "-screen 0 1024x768x24" bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_panel_test.sh)
      set_tests_properties(viewer.panel PROPERTIES LABELS gpu TIMEOUT 300)
    else()
      message(WARNING "xvfb-run, xdotool or imagemagick missing (scripts/install-deps.sh): viewer end-to-end test disabled")
    endif()
  endif()
endif()

# octrace bench (src/bench): its arithmetic and reports on the CPU; `bench --quick` and the
# quick octree sweep end to end on the GPU, checked for structure, not speed.
add_executable(octrace_bench_tests bench_unit_test.cpp image_metrics_test.cpp)
target_link_libraries(octrace_bench_tests PRIVATE octrace_bench octrace_test_support GTest::gtest_main)
octrace_test(octrace_bench_tests)
gtest_discover_tests(octrace_bench_tests PROPERTIES LABELS cpu SKIP_REGULAR_EXPRESSION "octrace-test: unavailable asset: " DISCOVERY_TIMEOUT 60)
if(NOT OCTRACE_SANITIZE)
  add_test(NAME bench.quick
           COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace> ROOT=${PROJECT_SOURCE_DIR}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_test.sh)
  set_tests_properties(bench.quick PROPERTIES LABELS gpu TIMEOUT 900 SKIP_RETURN_CODE 77)
  # octrace beside Blender Cycles (scripts/install-deps.sh installs blender).
  find_program(BLENDER blender)
  if(BLENDER)
    add_test(NAME bench.cycles_quick
             COMMAND ${CMAKE_COMMAND} -E env OCTRACE=$<TARGET_FILE:octrace> ROOT=${PROJECT_SOURCE_DIR}
                     bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_cycles_test.sh)
    set_tests_properties(bench.cycles_quick PROPERTIES LABELS gpu TIMEOUT 600)
    # The translation keeps a mesh file's vertex normals (run inside Blender).
    add_test(NAME bench.cycles_normals
             COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1 -P
                     ${CMAKE_CURRENT_SOURCE_DIR}/cycles_scene_normals_test.py -- ${PROJECT_SOURCE_DIR})
    set_tests_properties(bench.cycles_normals PROPERTIES LABELS cpu TIMEOUT 120 PASS_REGULAR_EXPRESSION
                                                         "cycles_scene normals: passed")
  else()
    message(WARNING "blender not found: the test of octrace bench --cycles is disabled")
  endif()
endif()
# smallpt's estimator (docs/bench/smallpt) and octrace render smallpt's scene alike: their
# means agree (a wrong scene, camera or image orientation in either fails this).
if(NOT OCTRACE_SANITIZE)
  add_test(NAME bench.smallpt_estimator
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/docs/bench/smallpt/smallpt_beside.py
                   --octrace $<TARGET_FILE:octrace> --width 48 --height 36 --spp 256
                   --out ${CMAKE_CURRENT_BINARY_DIR}/smallpt-beside --check-agreement 0.05)
  set_tests_properties(bench.smallpt_estimator PROPERTIES LABELS gpu TIMEOUT 300)
endif()
