// Lets the shared GLSL files of this folder compile as C++ as well. A CPU mirror
// includes them inside a struct body whose members have the names of the GLSL buffers
// (triangles, spheres, octree_nodes, ...), so the mirror runs the very same code.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/packing.hpp>

namespace ot::glsl {
using namespace glm;
using uint = std::uint32_t;
}  // namespace ot::glsl

#define OT_OUT(T) T&
#define OT_INOUT(T) T&
#define OT_PRECISE  // C++ never contracts here: octrace builds with -ffp-contract=off
