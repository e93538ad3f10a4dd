// The CPU mirrors of the GLSL kernels: each struct includes the shared .glsl files in its
// body, and its members carry the names of the GLSL buffers, so the C++ code below *is*
// the GPU code, compiled for the CPU (used by tests, picking and the CPU ray caster).
#pragma once
#include <span>

#include "accel/ray_work.h"
#include "shaders/glsl_cpp.h"
#include "shaders/layout.h"

// The includes below are code, in the order the shaders include them: clang-format keeps out.
// clang-format off
namespace ot::glsl {
using namespace ot::gpu;
using uint = std::uint32_t;

// Pure functions: random numbers, sampling, normal packing, materials.
struct Functions {
#include "rng.glsl"
#include "sampler.glsl"
#include "sampling.glsl"
#include "normals.glsl"
#include "bsdf.glsl"
};

// The kernels, twice: as the GPU runs them, and (Counting...) counting each ray's work
// into a RayWork (accel/ray_work.h) through the OT_WORK_ hooks, which are empty in GLSL.
#define OT_KERNEL(name) name
#define OT_WORK_STEP()
#define OT_WORK_TEST()
#include "shaders/kernel_structs.h"
#undef OT_KERNEL
#undef OT_WORK_STEP
#undef OT_WORK_TEST
#define OT_KERNEL(name) Counting##name
#define OT_WORK_STEP() work->step()
#define OT_WORK_TEST() work->test()
#include "shaders/kernel_structs.h"
#undef OT_KERNEL
#undef OT_WORK_STEP
#undef OT_WORK_TEST

}  // namespace ot::glsl
// clang-format on
