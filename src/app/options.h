// Flags shared by several commands.
#pragma once
#include <CLI/CLI.hpp>

#include <string>

#include "accel/accel.h"
#include "image/image.h"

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

// --tonemap and --exposure (render, merge, view); `applies` says to what, e.g. "PNG".
void add_tone_flags(CLI::App& c, std::string& tonemap, float& exposure, const std::string& applies);
// The tone map --tonemap names; throws ot::Error for an unknown one or a non-finite exposure.
ToneMap check_tone_flags(const std::string& tonemap, float exposure);

}  // namespace ot::app
