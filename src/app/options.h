// Flags shared by several commands.
#pragma once
#include <CLI/CLI.hpp>

#include "accel/accel.h"

namespace ot::app {

// Accelerator build parameters (defaults from accel/accel.h, chosen by the sweep in BENCHMARKS.md).
struct AccelFlags {
  OctreeParams octree;
  BvhParams bvh;
  // --threads (parsed into octree.threads, in any form CLI11 reads, 0x10 too) for both builds.
  AccelParams params() const {
    AccelParams p{octree, bvh};
    p.bvh.threads = octree.threads;
    return p;
  }
};

void add_accel_flags(CLI::App& c, AccelFlags& f);

}  // namespace ot::app
