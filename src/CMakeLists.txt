# octrace_core: the CPU side (scene, loaders, accelerators, images) — no OpenGL.
add_library(octrace_core STATIC
  core/error.cpp
  core/atomic_file.cpp
  scene/scene.cpp
  scene/scene_json.cpp
  scene/load_mesh.cpp
  scene/mesh_order.cpp
  scene/gpu_scene.cpp
  accel/accel.cpp
  accel/overlap.cpp
  accel/octree.cpp
  accel/bvh.cpp
  accel/cpu_trace.cpp
  accel/ray_work.cpp
  accel/ray_sets.cpp
  image/image.cpp
  scene/environment.cpp
  scene/ggx_energy.cpp
  image/texture.cpp
  render/checkpoint.cpp
)
target_include_directories(octrace_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
target_link_libraries(octrace_core
  PUBLIC octrace_options glm::glm fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE assimp::assimp ZLIB::ZLIB OpenEXR::OpenEXR PkgConfig::STB)

# Shaders are files in src/shaders, embedded into the binary at build time.
set(OCTRACE_SHADERS
  prelude.glsl layout.h buffers.glsl rng.glsl sampling.glsl normals.glsl intersect.glsl accel.glsl
  leaf.glsl shift_stack.glsl trace_brute.glsl trace_octree.glsl trace_bvh.glsl camera.glsl bsdf.glsl surface.glsl lights.glsl
  pathtrace.comp raycast.comp tonemap.glsl display_resolve.comp display.vert display.frag
  microfacet.glsl pbr.glsl environment.glsl environment_buffer.glsl
  texture.glsl texture_buffers.glsl pbr_buffers.glsl pbr_material.glsl)
set(OCTRACE_SHADERS ${OCTRACE_SHADERS} PARENT_SCOPE)
list(TRANSFORM OCTRACE_SHADERS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/shaders/ OUTPUT_VARIABLE shader_paths)
list(JOIN OCTRACE_SHADERS "," shader_list)
set(shader_cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_custom_command(
  OUTPUT ${shader_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/shaders -DSOURCES=${shader_list} -DOUTPUT=${shader_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${shader_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders")

# octrace_gpu: OpenGL context, buffers, programs, and the renderer.
add_library(octrace_gpu STATIC
  gpu/context.cpp
  gpu/shader_source.cpp
  gpu/program.cpp
  gpu/buffer.cpp
  render/scene_buffers.cpp
  render/renderer.cpp
  render/render_job.cpp
  render/raycaster.cpp
  ${shader_cpp}
)
target_link_libraries(octrace_gpu PUBLIC octrace_core PkgConfig::EPOXY)

# octrace_bench: `octrace bench` -- Table 6.2 of the thesis, ray casting beside Embree, the
# scaling series, the octree sweep. Embree (libembree-dev) is an optional outside reference.
add_library(octrace_bench STATIC
  bench/machine.cpp
  bench/extrapolate.cpp
  bench/scenes.cpp
  bench/runner.cpp
  bench/report.cpp
  bench/plot.cpp
  bench/bench.cpp
  bench/sweep.cpp
)
target_link_libraries(octrace_bench PUBLIC octrace_gpu)
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_sources(octrace_bench PRIVATE bench/embree_ref.cpp)
  target_link_libraries(octrace_bench PRIVATE embree)
  target_compile_definitions(octrace_bench PUBLIC OCTRACE_HAVE_EMBREE=1)
else()
  message(STATUS "Embree 3 not found (libembree-dev): octrace bench runs without its CPU reference")
endif()

add_executable(octrace
  app/main.cpp
  app/commands.cpp
  app/options.cpp
  app/progress.cpp
  app/cmd_render.cpp
  app/stop_signal.cpp
  app/cmd_stats.cpp
  app/cmd_raycast.cpp
  app/cmd_merge.cpp
  app/cmd_shaders.cpp
  app/cmd_bench.cpp
)
target_compile_definitions(octrace PRIVATE OCTRACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(octrace PRIVATE octrace_gpu octrace_bench CLI11::CLI11)

# octrace_viewer: the interactive viewer (`octrace view`): GLFW window, Dear ImGui panel.
if(OCTRACE_BUILD_VIEWER)
  add_library(octrace_viewer STATIC
    viewer/orbit_camera.cpp
    viewer/view_state.cpp
    viewer/object_edit.cpp
    viewer/picking.cpp
    viewer/gestures.cpp
    viewer/frame_budget.cpp
    viewer/screenshot.cpp
    viewer/display.cpp
    viewer/panel.cpp
    viewer/window.cpp
    viewer/app.cpp
    viewer/app_input.cpp
  )
  target_link_libraries(octrace_viewer PUBLIC octrace_gpu PRIVATE glfw PkgConfig::IMGUI ${CMAKE_DL_LIBS})
  target_sources(octrace PRIVATE app/cmd_view.cpp)
  target_compile_definitions(octrace PRIVATE OCTRACE_HAS_VIEWER)
  target_link_libraries(octrace PRIVATE octrace_viewer)
endif()
