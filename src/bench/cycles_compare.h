// octrace bench --cycles: octrace beside Blender Cycles on the same scenes, side by side
// in one sitting. Each scene is translated for Cycles by the embedded cycles_scene.py
// (run by `blender -b`), rendered by both at each spp and at a reference spp, and compared:
// the agreement of the two references (8x8 block means), and per renderer and spp the
// seconds, relMSE and MSE against the mean of both references, and the efficiency
// 1 / (relMSE x seconds). Cycles' seconds are its render's less its set-up: (t(N) - t(1))
// x N / (N - 1), t(1) being a 1-spp render of the same scene; octrace's exclude set-up too.
#pragma once
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "bench/image_metrics.h"
#include "render/sampler_kind.h"

namespace ot::bench {

struct CyclesOptions {
  std::vector<std::string> scenes{"bunny", "deer", "dragon"};  // names (bench/scenes.h) or scene files
  int width = 300, height = 300;
  std::vector<int> spps{64, 256};
  int reference_spp = 2048;
  int max_depth = -1;  // -1: the scene's
  int threads = 0;     // Cycles' CPU threads; 0: every core
  SamplerKind sampler = SamplerKind::Sobol;
  AccelKind accel = AccelKind::Octree;
  std::filesystem::path out = "bench-results";
  std::filesystem::path scene_dir;  // empty: found
  std::string blender = "blender";
  std::string command, version;
};

struct CyclesRun {
  std::string renderer;  // "octrace" or "cycles"
  int spp = 0;
  double seconds = 0.0;
  double rel_mse = 0.0, mse = 0.0;
  double efficiency() const { return rel_mse > 0.0 && seconds > 0.0 ? 1.0 / (rel_mse * seconds) : 0.0; }
};

struct CyclesScene {
  std::string name;
  Agreement agreement;  // octrace's reference against Cycles'
  std::vector<CyclesRun> runs;
  std::string error;  // why the scene could not be compared; empty if it was
};

struct CyclesResults {
  CyclesOptions options;
  std::string renderer;  // octrace's GL_RENDERER
  std::vector<CyclesScene> scenes;
};

// Cycles' sampling seconds of an spp-sample render that took render_s, set-up included,
// from one_spp_s, a 1-spp render's: (render_s - one_spp_s) x spp / (spp - 1). Where the
// difference is not positive (a render of a few samples on a loaded machine, shorter than
// the noise of Blender's start), the whole render_s: an upper bound, never 0.
double cycles_sampling_seconds(double render_s, double one_spp_s, int spp);

// Throws ot::Error when Blender cannot be run at all; a scene that fails is recorded.
CyclesResults run_cycles_compare(const CyclesOptions& options, const std::atomic<bool>& stop,
                                 const std::function<void(const std::string&)>& progress);

// The report: cycles.md (Markdown) and cycles.json in options.out.
std::string cycles_markdown(const CyclesResults& r);
void write_cycles_reports(const CyclesResults& r);

// The script that builds a scene for Cycles (src/bench/cycles_scene.py, embedded).
const char* cycles_scene_script();

}  // namespace ot::bench
