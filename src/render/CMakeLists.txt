# octrace_render: the renderer's progressive passes in tiles, the render job behind
# `octrace render`, checkpoints, the ray caster.
octrace_layer(render
  SOURCES scene_buffers.cpp renderer.cpp render_job.cpp sampler_kind.cpp raycaster.cpp checkpoint.cpp adaptive.cpp
          group_order.cpp pass_plan.cpp
  PUBLIC octrace_accel octrace_gpu octrace_image)
