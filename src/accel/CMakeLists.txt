# octrace_accel: the accelerators built on the CPU (octree, BVH, none), their traversal's
# C++ mirror and the work it counts, and the seeded ray sets.
octrace_layer(accel
  SOURCES accel.cpp overlap.cpp octree.cpp bvh.cpp cpu_trace.cpp ray_work.cpp ray_sets.cpp
  PUBLIC octrace_scene)
