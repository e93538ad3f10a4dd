// Repetition for traversal stacks kept in registers. A traversal's stack is a shift
// register: its top is word 0, a push moves every word down one place and a pop up one,
// each word by a select. Indexed only by constants, it stays in registers; a stack indexed
// by a per-ray counter is local memory, which SIMD drivers (Mesa's llvmpipe) store and load
// one lane at a time (in registers the octree path-traced 8-23 % faster). Drivers unroll
// loops only up to a limit (llvmpipe: about 8 words), so the steps are written out here:
// F(i) for i = 0 .. 31 (up) or 31 .. 0 (down); the _64 forms go to 63. A traversal
// guards each F by the stack size the host compiled it with (its tree's height + 1).

#ifndef OT_SHIFT_STACK_GLSL
#define OT_SHIFT_STACK_GLSL
#define OT_UP_8(F, b) F(b) F(b + 1) F(b + 2) F(b + 3) F(b + 4) F(b + 5) F(b + 6) F(b + 7)
#define OT_DOWN_8(F, b) F(b + 7) F(b + 6) F(b + 5) F(b + 4) F(b + 3) F(b + 2) F(b + 1) F(b)
#define OT_UP_32(F) OT_UP_8(F, 0) OT_UP_8(F, 8) OT_UP_8(F, 16) OT_UP_8(F, 24)
#define OT_DOWN_32(F) OT_DOWN_8(F, 24) OT_DOWN_8(F, 16) OT_DOWN_8(F, 8) OT_DOWN_8(F, 0)
#define OT_UP_64(F) OT_UP_32(F) OT_UP_8(F, 32) OT_UP_8(F, 40) OT_UP_8(F, 48) OT_UP_8(F, 56)
#define OT_DOWN_64(F) OT_DOWN_8(F, 56) OT_DOWN_8(F, 48) OT_DOWN_8(F, 40) OT_DOWN_8(F, 32) OT_DOWN_32(F)
#if OT_OCTREE_STACK_WORDS != 32 || OT_BVH_STACK_WORDS != 64
#error "the stacks' sizes (layout.h) are the repetitions above"
#endif
#endif
