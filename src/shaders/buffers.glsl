// Buffers of the scene, common to every kernel (GLSL only; the C++ mirrors hold members of
// the same names). The parameters are a uniform block: every invocation reads the same
// values, which drivers keep in constant memory (std140 gives FrameParams its std430 offsets).
layout(std140, binding = OT_BINDING_PARAMS) uniform ParamBlock { FrameParams params; };
layout(std430, binding = OT_BINDING_TRIANGLES) readonly buffer TriangleBuffer { Triangle triangles[]; };
layout(std430, binding = OT_BINDING_NORMALS) readonly buffer NormalBuffer { TriangleNormals normals[]; };
layout(std430, binding = OT_BINDING_SPHERES) readonly buffer SphereBuffer { Sphere spheres[]; };
layout(std430, binding = OT_BINDING_MATERIALS) readonly buffer MaterialBuffer { Material materials[]; };
layout(std430, binding = OT_BINDING_LIGHTS) readonly buffer LightBuffer { Light lights[]; };
layout(std430, binding = OT_BINDING_COUNTERS) buffer CounterBuffer { uint counters[]; };

// Work-group totals of the counters: summed in shared memory, then one atomic per group.
shared uint group_counters[OT_COUNTER_COUNT];

void counters_begin() {
  if (gl_LocalInvocationIndex < uint(OT_COUNTER_COUNT)) group_counters[gl_LocalInvocationIndex] = 0u;
  barrier();
}

void counters_end() {
  barrier();
  if (gl_LocalInvocationIndex < uint(OT_COUNTER_COUNT)) {
    uint value = group_counters[gl_LocalInvocationIndex];
    if (value != 0u) atomicAdd(counters[gl_LocalInvocationIndex], value);
  }
}
