// octrace render SCENE.json: headless rendering (see render/render_job.h).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>

#include "app/commands.h"
#include "app/options.h"
#include "app/progress.h"
#include "app/stop_signal.h"
#include "core/error.h"
#include "render/render_job.h"

namespace ot::app {
namespace {

struct RenderFlags {
  RenderJob job;
  std::string accel = "octree", tonemap = "clamp", sampler = "sobol", dispatch = "list";
  float noise_threshold = 0.0f;
  int min_spp = 0;
  CLI::Option *noise_flag = nullptr, *min_spp_flag = nullptr;
  std::vector<std::string> aovs;
  int spp = 0, width = 0, height = 0, max_depth = -1;
  long long seed = -1;
  bool quiet = false;
  AccelFlags accel_flags;
};

// " at most, 41.3 on average, 93% of pixels converged" after "N spp", or "" without adaptive sampling.
std::string adaptive_summary(const RenderReport& r) {
  const double pixels = static_cast<double>(r.width) * static_cast<double>(r.height);
  if (r.noise_threshold <= 0.0f || pixels <= 0.0) return {};
  return fmt::format(" at most, {:.1f} on average, {:.0f}% of pixels converged",
                     static_cast<double>(r.samples_total) / pixels,
                     100.0 * static_cast<double>(r.pixels_converged) / pixels);
}

}  // namespace

std::function<int()> add_render_command(CLI::App& c) {
  auto f = std::make_shared<RenderFlags>();
  c.add_option("scene", f->job.scene, "Scene file (JSON)")->required();
  c.add_option("--out,-o", f->job.out, "Output image: .png (tone mapped), .exr or .pfm (linear)")
      ->capture_default_str();
  c.add_option("--spp", f->spp, "Samples per pixel (overrides the scene)")->check(CLI::Range(1, 1 << 24));
  c.add_option("--width", f->width, "Image width")->check(CLI::Range(1, 32768));
  c.add_option("--height", f->height, "Image height")->check(CLI::Range(1, 32768));
  c.add_option("--max-depth", f->max_depth, "Most bounces after the camera ray")->check(CLI::Range(0, 1024));
  c.add_option("--seed", f->seed, "Random seed")->check(CLI::Range(0ll, 4294967295ll));
  c.add_option("--sampler", f->sampler, "Sampler: sobol (Owen-scrambled, stratified) or independent")
      ->capture_default_str();
  c.add_option("--first-sample", f->job.first_sample,
               "First sample index of each pixel (shards of one render: disjoint ranges merge exactly)")
      ->check(CLI::Range(0ll, 4294967295ll));
  f->noise_flag = c.add_option("--noise-threshold", f->noise_threshold,
                               "Adaptive sampling: pixels whose noise estimate falls below this stop (0: off)");
  f->min_spp_flag = c.add_option("--min-spp", f->min_spp,
                                 "Adaptive sampling: samples before the first test (default from the threshold)");
  c.add_option("--adaptive-dispatch", f->dispatch,
               "Adaptive sampling's passes: list (the active pixels, compacted) or mask (tiles, idle lanes)")
      ->capture_default_str();
  c.add_option("--accel", f->accel, "Accelerator: none, octree or bvh")->capture_default_str();
  c.add_option("--tile", f->job.tile,
               "Largest tile edge in pixels (one dispatch per tile; renders shrink tiles to about half a second)")
      ->check(CLI::Range(8, 16384))
      ->capture_default_str();
  add_tone_flags(c, f->tonemap, f->job.exposure, "PNG");
  c.add_option("--aov", f->aovs,
               "First-hit layers: albedo, normal, depth (EXR layers, or NAME.albedo.pfm ... beside a PNG/PFM)")
      ->delimiter(',');
  c.add_option("--stats", f->job.stats, "Write statistics as JSON to this file");
  c.add_option("--checkpoint", f->job.checkpoint, "Checkpoint file (default: the output path + .ckpt)");
  c.add_option("--resume", f->job.resume, "Continue the render saved in this checkpoint");
  c.add_flag("--debug-gl", f->job.debug_gl, "Report OpenGL errors through KHR_debug");
  c.add_flag("--quiet,-q", f->quiet, "No progress output");
  add_accel_flags(c, f->accel_flags);
  return [f] {
    RenderJob job = f->job;
    job.tonemap = check_tone_flags(f->tonemap, job.exposure);
    job.accel = parse_accel(f->accel);
    job.sampler = parse_sampler(f->sampler);
    for (const std::string& a : f->aovs) {
      const Aov aov = parse_aov(a);
      if (std::find(job.aovs.begin(), job.aovs.end(), aov) != job.aovs.end())
        throw Error("--aov", fmt::format("\"{}\" given twice", a));
      job.aovs.push_back(aov);
    }
    job.accel_params = f->accel_flags.params();
    if (f->noise_flag->count() > 0) job.noise_threshold = f->noise_threshold;
    if (f->min_spp_flag->count() > 0) job.min_spp = f->min_spp;
    job.adaptive_dispatch = parse_adaptive_dispatch(f->dispatch);
    if (f->spp > 0) job.spp = f->spp;
    if (f->width > 0) job.width = f->width;
    if (f->height > 0) job.height = f->height;
    if (f->max_depth >= 0) job.max_depth = f->max_depth;
    if (f->seed >= 0) job.seed = static_cast<std::uint32_t>(f->seed);
    const std::atomic<bool>& stop = install_stop_handlers();
    Progress progress("render", !f->quiet);
    RenderReport report = run_render_job(job, stop, [&](double done, int total, double s, std::uint64_t hits) {
      progress.update(done, total, s, hits);
    });
    progress.finish();
    if (!report.wrote_outputs) {
      std::fprintf(stderr, "%s: interrupted before the first sample; nothing written\n", job.out.c_str());
      return 130;
    }
    if (!f->quiet) {
      std::fprintf(stderr, "%s: %d spp%s in %s, %srays/s (%s, %s)%s\n", job.out.c_str(), report.spp,
                   adaptive_summary(report).c_str(), format_duration(report.seconds).c_str(),
                   format_rate(report.rays_per_second()).c_str(), std::string(accel_name(report.accel.kind)).c_str(),
                   report.renderer.c_str(), report.interrupted ? "; interrupted, checkpoint written" : "");
    }
    return report.interrupted ? 130 : 0;
  };
}

}  // namespace ot::app
