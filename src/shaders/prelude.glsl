// GLSL side of glsl_cpp.h: the parameter qualifiers the shared files spell as macros.
#ifndef OT_PRELUDE_GLSL
#define OT_PRELUDE_GLSL
#define OT_OUT(T) out T
#define OT_INOUT(T) inout T
#define OT_PRECISE precise
#endif
