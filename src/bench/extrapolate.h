// Runs that would take too long are rendered for a time budget and extrapolated to the
// samples asked for. The accelerators trace exactly the same paths (same seed, same hits:
// the GPU tests render identical images with none, octree and BVH), so the rays a whole
// render holds are known from whichever run of the scene got furthest; the estimate is
// those rays over the rays per second this run measured. Without such a reference the
// estimate scales the time of the work done (passes, and tiles of the pass in flight).
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace ot::bench {

// What a render measured, complete or cut short by its budget.
struct RenderSample {
  int spp_target = 0;
  int passes = 0;                          // complete passes (1 pass = 1 sample per pixel = 1 frame)
  int tiles = 0;                           // tiles done of the pass in flight when the budget ran out
  int tiles_per_pass = 1;                  //
  double seconds = 0.0;                    // wall time of all of the above
  std::uint64_t rays_hit = 0;              // all of the above
  std::uint64_t rays_hit_full_passes = 0;  // the complete passes only
};

double passes_done(const RenderSample& s);  // passes + tiles / tiles_per_pass
bool is_complete(const RenderSample& s);
double rays_per_second(const RenderSample& s);
// Rays that hit per complete pass, or nothing before the first complete pass.
std::optional<double> rays_hit_per_pass(const RenderSample& s);

enum class EstimateBasis { Measured, Rays, Work };
const char* basis_name(EstimateBasis b);  // "measured", "rays", "work"

struct Extrapolation {
  EstimateBasis basis = EstimateBasis::Measured;
  double total_seconds = 0.0;  // for spp_target passes
  double ms_per_frame = 0.0;
  double by_work_seconds = 0.0;           // seconds / passes_done * spp_target
  std::optional<double> by_rays_seconds;  // reference rays * spp_target / rays per second
};

// `reference_rays_per_pass`: rays that hit per pass in the scene, from the run of it that
// completed the most passes. Throws ot::Error if nothing at all was rendered.
Extrapolation extrapolate(const RenderSample& s, std::optional<double> reference_rays_per_pass);

// A description of how a figure was obtained, for notes and footnotes.
std::string describe(const RenderSample& s, const Extrapolation& e, const std::string& reference_accel);

}  // namespace ot::bench
