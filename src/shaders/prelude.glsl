// GLSL side of glsl_cpp.h: the parameter qualifiers the shared files spell as macros.
#ifndef OT_PRELUDE_GLSL
#define OT_PRELUDE_GLSL
#define OT_OUT(T) out T
#define OT_INOUT(T) inout T
#define OT_PRECISE precise
// Work counters: only the C++ mirrors count (kernels.h, accel/ray_work.h).
#define OT_WORK_STEP()
#define OT_WORK_TEST()
#endif
