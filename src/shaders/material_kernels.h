// The CPU mirror of the material, environment and texture shader files: they compile as
// C++ inside these structs (as kernels.h does for the path tracer's files), so the tests
// run the very code the GPU runs.
#pragma once
#include "shaders/kernels.h"

// The includes below are code, in the order the shaders include them: clang-format keeps out.
// clang-format off
namespace ot::glsl {

// GGX and the glTF metallic-roughness BSDF (pure functions).
struct MaterialFunctions : Functions {
#include "microfacet.glsl"
#include "pbr.glsl"
};

}  // namespace ot::glsl
// clang-format on
