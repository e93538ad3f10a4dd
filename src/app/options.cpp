#include "app/options.h"

#include <cmath>

#include "core/error.h"

namespace ot::app {

void add_accel_flags(CLI::App& c, AccelFlags& f) {
  c.add_option("--octree-leaf", f.octree.leaf_size, "Octree: split nodes holding more primitives than this")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str()
      ->group("Accelerator tuning");
  c.add_option("--octree-depth", f.octree.max_depth, "Octree: deepest level")
      ->check(CLI::Range(0, kOctreeMaxDepth))
      ->capture_default_str()
      ->group("Accelerator tuning");
  c.add_option("--octree-root-list", f.octree.root_list,
               "Octree: most primitives spanning half the scene kept out of the tree and tested first (0: none)")
      ->check(CLI::Range(0, OT_ROOT_LIST_MAX))
      ->capture_default_str()
      ->group("Accelerator tuning");
  c.add_option("--bvh-leaf", f.bvh.leaf_size, "BVH: most primitives in a leaf")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->group("Accelerator tuning");
  c.add_option("--threads", f.octree.threads, "Build threads (0: all cores)")
      ->check(CLI::Range(0, 1024))
      ->group("Accelerator tuning");
}

void add_tone_flags(CLI::App& c, std::string& tonemap, float& exposure, const std::string& applies) {
  const std::string suffix = applies.empty() ? "" : " (" + applies + ")";
  c.add_option("--tonemap", tonemap, "Tone mapping" + suffix + ": " + kToneMapNames.list())->capture_default_str();
  c.add_option("--exposure", exposure, "Exposure in EV stops" + suffix)->check(CLI::Range(-64.0, 64.0));
}

ToneMap check_tone_flags(const std::string& tonemap, float exposure) {
  if (!std::isfinite(exposure)) throw Error("--exposure", "must be a finite number");  // CLI::Range passes NaN
  return parse_tonemap(tonemap);
}

}  // namespace ot::app
