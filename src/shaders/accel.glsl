// Selects the traversal the kernel is compiled with (OT_ACCEL_NONE / _OCTREE / _BVH).
#if defined(OT_ACCEL_OCTREE) || defined(OT_ACCEL_BVH)
#include "leaf.glsl"
#include "shift_stack.glsl"
#endif
#if defined(OT_ACCEL_OCTREE)
#include "trace_octree.glsl"
#elif defined(OT_ACCEL_BVH)
#include "trace_bvh.glsl"
#else
#include "trace_brute.glsl"
#endif
