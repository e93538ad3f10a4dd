# octrace_shaders: the shader files. The GLSL/C++ subset headers (layout.h, glsl_cpp.h,
# kernels.h and the .glsl files they include) are a header-only layer for the CPU mirrors;
# the gpu layer embeds every file listed here into the binary at build time.
octrace_layer(shaders PUBLIC octrace_core)
set(OCTRACE_SHADERS
  prelude.glsl layout.h buffers.glsl rng.glsl sampler.glsl sampling.glsl normals.glsl intersect.glsl accel.glsl
  leaf.glsl shift_stack.glsl trace_brute.glsl trace_octree.glsl trace_bvh.glsl camera.glsl bsdf.glsl surface.glsl lights.glsl
  pathtrace.comp raycast.comp aov.comp adaptive.comp tonemap.glsl spp_view.glsl display_resolve.comp display.vert display.frag
  microfacet.glsl pbr.glsl environment.glsl environment_buffer.glsl
  texture.glsl texture_buffers.glsl pbr_buffers.glsl pbr_material.glsl attributes.glsl)
set(OCTRACE_SHADERS ${OCTRACE_SHADERS} PARENT_SCOPE)
set(OCTRACE_SHADER_DIR ${CMAKE_CURRENT_SOURCE_DIR} PARENT_SCOPE)
