// Flags shared by several commands.
#pragma once
#include <CLI/CLI.hpp>

#include "accel/accel.h"

namespace ot::app {

// Accelerator build parameters (defaults from accel/accel.h, chosen by the sweep in BENCHMARKS.md).
struct AccelFlags {
  OctreeParams octree;
  BvhParams bvh;
  AccelParams params() const { return {octree, bvh}; }
};

void add_accel_flags(CLI::App& c, AccelFlags& f);

}  // namespace ot::app
