// The CPU mirrors of the GLSL kernels once more (Counting...), counting each ray's work
// into a RayWork through the OT_WORK_ hooks, which are empty in GLSL and in
// shaders/kernels.h. They live in the accel layer because RayWork does.
#pragma once
#include "accel/ray_work.h"
#include "shaders/kernels.h"

// The include below is code: clang-format keeps out.
// clang-format off
namespace ot::glsl {
using namespace ot::gpu;
using uint = std::uint32_t;

#define OT_KERNEL(name) Counting##name
#define OT_WORK_STEP() work->step()
#define OT_WORK_TEST() work->test()
#include "shaders/kernel_structs.h"
#undef OT_KERNEL
#undef OT_WORK_STEP
#undef OT_WORK_TEST

}  // namespace ot::glsl
// clang-format on
