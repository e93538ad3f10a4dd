#include "render/render_job.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/file.h"
#include "gpu/context.h"
#include "render/checkpoint.h"
#include "render/pass_plan.h"
#include "scene/scene.h"

namespace ot {
namespace {

// Writes every output even when one fails (the checkpoint first: it loses nothing), then
// throws the first failure.
void write_outputs(const std::vector<std::function<void()>>& writes) {
  std::exception_ptr first;
  for (const auto& write : writes) {
    try {
      write();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

void apply_overrides(const RenderJob& job, Scene& scene) {
  RenderSettings& r = scene.render;
  if (job.width) r.width = *job.width;
  if (job.height) r.height = *job.height;
  if (job.spp) r.spp = *job.spp;
  if (job.max_depth) r.max_depth = *job.max_depth;
  if (job.seed) r.seed = *job.seed;
  if (std::uint64_t(job.first_sample) + std::uint64_t(r.spp) > (1ull << 32)) {
    throw Error("--first-sample",
                fmt::format("{} + {} spp passes the last sample index of a sequence (2^32)", job.first_sample, r.spp));
  }
  if (job.noise_threshold) r.noise_threshold = *job.noise_threshold;
  if (job.min_spp) r.min_spp = *job.min_spp;
  if (static_cast<std::uint64_t>(r.width) * static_cast<std::uint64_t>(r.height) > (1ull << 28)) {
    throw Error(job.scene.string(), fmt::format("render.width x render.height (or --width x --height): an image of "
                                                "{}x{} pixels is too large (at most 268 million pixels)",
                                                r.width, r.height));
  }
}

// The adaptive sampling the job asks for; errors name the flag or the scene's field.
AdaptiveSampling job_adaptive(const RenderJob& job, const RenderSettings& r) {
  const std::string field = job.scene.string() + ": render.";
  const std::string t_where = job.noise_threshold ? "--noise-threshold" : field + "noise_threshold";
  const std::string m_where = job.min_spp ? "--min-spp" : field + "min_spp";
  AdaptiveSampling a = adaptive_settings(r.noise_threshold, r.min_spp, r.spp, t_where, m_where);
  if (job.min_spp && !a.on())
    throw Error("--min-spp", "applies to adaptive sampling only: give --noise-threshold above 0 too");
  a.dispatch = job.adaptive_dispatch;
  return a;
}

// The resumed render must have tested its pixels as this one does.
void check_resume_adaptive(const std::string& name, const Checkpoint& c, const AdaptiveSampling& a) {
  if (c.noise_threshold != a.threshold)
    throw Error(name, fmt::format("was rendered with noise threshold {}, not {}", c.noise_threshold, a.threshold));
  if (a.on() && c.min_spp != static_cast<std::uint32_t>(a.min_spp))
    throw Error(name, fmt::format("was rendered with a minimum of {} spp, not {}", c.min_spp, a.min_spp));
}

Checkpoint load_resume(const RenderJob& job, const Scene& scene, std::uint64_t scene_hash,
                       const AdaptiveSampling& adaptive) {
  Checkpoint c = read_checkpoint(job.resume);
  const std::string name = job.resume.string();
  const RenderSettings& r = scene.render;
  if (c.scene_hash != scene_hash)
    throw Error(
        name, fmt::format("was rendered from a different scene (its file or its meshes) than {}", job.scene.string()));
  if (c.width != static_cast<std::uint32_t>(r.width) || c.height != static_cast<std::uint32_t>(r.height)) {
    throw Error(name, fmt::format("is {}x{}, the render is {}x{}", c.width, c.height, r.width, r.height));
  }
  if (c.ranges.size() != 1 || c.ranges[0].count == SampleRange::kOpenCount) {
    throw Error(
        name, fmt::format("holds {} sample ranges (a merge): merge more checkpoints into it instead", c.ranges.size()));
  }
  const SampleRange& range = c.ranges[0];
  if (range.seed != r.seed) throw Error(name, fmt::format("was rendered with seed {}, not {}", range.seed, r.seed));
  if (range.sampler != static_cast<std::uint32_t>(job.sampler)) {
    throw Error(name, fmt::format("was rendered with --sampler {}, not {}",
                                  sampler_name(static_cast<SamplerKind>(range.sampler)), sampler_name(job.sampler)));
  }
  if (range.first != job.first_sample) {
    throw Error(name, fmt::format("starts at sample {}, not at --first-sample {}", range.first, job.first_sample));
  }
  if (c.max_depth != static_cast<std::uint32_t>(r.max_depth)) {
    throw Error(name, fmt::format("was rendered with max_depth {}, not {}", c.max_depth, r.max_depth));
  }
  if (c.spp > static_cast<std::uint32_t>(r.spp))
    throw Error(name, fmt::format("already holds {} spp, more than the {} asked for", c.spp, r.spp));
  check_resume_adaptive(name, c, adaptive);
  return c;
}

bool is_exr(const std::filesystem::path& file) { return image_extension(file) == ".exr"; }

// The outputs: --out, --checkpoint, --stats, and an AOV file for each --aov beside a PNG or PFM.
std::vector<FileRole> output_roles(const RenderJob& job, const std::filesystem::path& ckpt) {
  std::vector<FileRole> outputs = {{"--out", job.out}, {"--checkpoint", ckpt}, {"--stats", job.stats}};
  if (!is_exr(job.out))
    for (Aov a : job.aovs) outputs.push_back({"--aov", aov_file(job.out, a)});
  return outputs;
}

// Writes the image with its AOVs: as layers of an EXR, else as PFM files beside it.
void write_image_and_aovs(const RenderJob& job, Renderer& renderer) {
  const Image image = renderer.image();
  if (job.aovs.empty()) return write_image(job.out, image, job.tonemap, job.exposure);
  const Renderer::Aovs aovs = renderer.render_aovs(kAovSamples);
  std::vector<ImageLayer> layers;
  for (Aov a : job.aovs) {
    const std::string name(kAovNames[static_cast<std::size_t>(a)]);
    if (a == Aov::Albedo) layers.push_back({name, "RGB", &aovs.albedo});
    if (a == Aov::Normal) layers.push_back({name, "XYZ", &aovs.normal});
    if (a == Aov::Depth) layers.push_back({name, "Z", &aovs.depth});
  }
  if (is_exr(job.out)) return write_image(job.out, image, job.tonemap, job.exposure, layers);
  write_image(job.out, image, job.tonemap, job.exposure);
  for (std::size_t i = 0; i < layers.size(); ++i) write_image(aov_file(job.out, job.aovs[i]), *layers[i].image);
}

Checkpoint snapshot(Renderer& renderer, const Scene& scene, std::uint64_t scene_hash, double seconds) {
  Checkpoint c;
  c.width = static_cast<std::uint32_t>(renderer.width());
  c.height = static_cast<std::uint32_t>(renderer.height());
  c.spp = static_cast<std::uint32_t>(renderer.samples());
  c.max_depth = static_cast<std::uint32_t>(scene.render.max_depth);
  c.ranges = {
      {scene.render.seed, static_cast<std::uint32_t>(renderer.options().sampler), renderer.first_sample(), c.spp}};
  c.scene_hash = scene_hash;
  RenderCounters k = renderer.counters();
  c.rays = k.rays;
  c.rays_hit = k.rays_hit;
  c.bad_samples = k.bad_samples;
  c.seconds = seconds;
  c.accum = renderer.accumulation();
  if (renderer.adaptive().on()) {
    c.noise_threshold = renderer.adaptive().threshold;
    c.min_spp = static_cast<std::uint32_t>(renderer.adaptive().min_spp);
    c.half = renderer.half_accumulation();
    c.converged = renderer.converged_flags();
  }
  return c;
}

// Samples traced (kept ones are counted per pixel, dropped ones by the GPU) and pixels stopped.
void fill_adaptive_report(Renderer& renderer, RenderReport& report) {
  report.noise_threshold = renderer.adaptive().threshold;
  report.min_spp = renderer.adaptive().min_spp;
  std::uint64_t kept = 0;
  for (const vec4& a : renderer.accumulation()) kept += static_cast<std::uint64_t>(a.w);
  report.samples_total = kept + renderer.counters().bad_samples;
  const std::uint64_t pixels = std::uint64_t(report.width) * std::uint64_t(report.height);
  report.pixels_converged = renderer.adaptive_tested() ? pixels - std::uint64_t(renderer.active_pixels()) : 0;
}

}  // namespace

Aov parse_aov(std::string_view name) {
  for (std::size_t i = 0; i < kAovNames.size(); ++i)
    if (name == kAovNames[i]) return static_cast<Aov>(i);
  throw Error("--aov", fmt::format("unknown AOV \"{}\" (expected albedo, normal or depth)", name));
}

std::filesystem::path aov_file(const std::filesystem::path& out, Aov aov) {
  std::filesystem::path f = out;
  f.replace_extension(fmt::format(".{}.pfm", kAovNames[static_cast<std::size_t>(aov)]));
  return f;
}

namespace {

std::filesystem::path checkpoint_path(const RenderJob& job) {
  return job.checkpoint.empty() ? std::filesystem::path(job.out.string() + ".ckpt") : job.checkpoint;
}

// Refused now, not after hours of rendering. The checkpoint may be the one resumed from
// (continued in place); then the resumed file is left out of the inputs, the checkpoint
// output standing for it.
void check_job_files(const RenderJob& job, const std::filesystem::path& ckpt) {
  if (!is_image_extension(job.out)) {
    throw Error(job.out.string(), "unknown image format (expected .png, .exr or .pfm)");
  }
  std::vector<FileRole> inputs = {{"the scene file", job.scene}};
  std::error_code ec;
  if (!job.resume.empty() && !std::filesystem::equivalent(job.resume, ckpt, ec))
    inputs.push_back({"the checkpoint resumed from", job.resume});
  check_outputs(output_roles(job, ckpt), inputs);
}

RendererOptions renderer_options(const RenderJob& job) {
  RendererOptions options;
  options.accel = job.accel;
  options.accel_params = job.accel_params;
  options.tile = job.tile;
  options.sampler = job.sampler;
  return options;
}

// The renderer's sample range, adaptive state and the resumed samples; the seconds the
// resumed checkpoint had rendered.
double start_renderer(Renderer& renderer, const RenderJob& job, const AdaptiveSampling& adaptive,
                      const std::optional<Checkpoint>& resumed) {
  renderer.set_first_sample(job.first_sample);
  if (adaptive.on()) renderer.set_adaptive(adaptive);
  if (renderer.gpu_scene().degenerate > 0) {
    warn(fmt::format("{}: skipped {} degenerate triangles (zero area, NaN or infinite)", job.scene.string(),
                     renderer.gpu_scene().degenerate));
  }
  double resumed_seconds = 0.0;
  if (resumed) {
    renderer.set_accumulation(resumed->accum, static_cast<int>(resumed->spp),
                              {resumed->rays, resumed->rays_hit, resumed->bad_samples});
    renderer.set_adaptive_state(resumed->half, resumed->converged);
    resumed_seconds = resumed->seconds;
  }
  renderer.prepare();
  glFinish();
  return resumed_seconds;
}

RenderReport setup_report(const Renderer& renderer, const Scene& scene, const gpu::GlInfo& gl, double setup_seconds) {
  RenderReport report;
  report.setup_seconds = setup_seconds;
  report.width = scene.render.width;
  report.height = scene.render.height;
  report.renderer = gl.renderer;
  report.triangles = renderer.gpu_scene().triangles.size();
  report.spheres = renderer.gpu_scene().spheres.size();
  report.accel = renderer.accel_stats();
  return report;
}

// One pass, a batch of tiles at a time (render/pass_plan.h); false when `stop` took it
// back (Renderer::keep_pass_start), so a stop loses at most one pass. `tick` gets the share
// of the pass done after each batch; the pixels traced are added to `pixels`.
bool render_one_pass(Renderer& renderer, int batch, const std::atomic<bool>& stop,
                     const std::function<void(double)>& tick, double& pixels) {
  const int tiles = renderer.tiles_per_pass();
  for (;;) {
    const int first = renderer.next_tile(), end = std::min(first + batch, tiles);
    for (int i = first; i < end; ++i) pixels += static_cast<double>(renderer.tile_pixel_count(i));
    if (renderer.render_tiles(batch)) return true;
    glFinish();
    tick(static_cast<double>(renderer.next_tile()) / tiles);
    if (stop.load() && renderer.abandon_pass()) return false;
  }
}

// Passes until the samples are done, every pixel has stopped, or `stop`.
void render_passes(Renderer& renderer, const Scene& scene, const RenderJob& job, const std::atomic<bool>& stop,
                   const ProgressFn& progress, double resumed_seconds, RenderReport& report) {
  const auto start = Clock::now();
  const int spp = scene.render.spp;
  const auto report_progress = [&](double share) {
    if (progress)
      progress(renderer.samples() + share * renderer.pass_samples(), spp, resumed_seconds + seconds_since(start),
               renderer.counters().rays_hit);
  };
  renderer.keep_pass_start(true);
  PassPlan plan{1, std::max(8, job.tile), 1};
  while (renderer.samples() < spp && !renderer.all_converged() && !stop.load()) {
    renderer.set_tile(plan.tile);
    renderer.set_pass_samples(std::min(plan.samples, spp - renderer.samples()));
    const PassPlan pass{renderer.pass_samples(), plan.tile, plan.batch};
    const auto pass_start = Clock::now();
    double pixels = 0.0;
    if (!render_one_pass(renderer, plan.batch, stop, report_progress, pixels)) break;
    glFinish();
    plan = next_pass(pass, pixels, seconds_since(pass_start), std::max(8, job.tile));
    report_progress(0.0);
  }
  renderer.keep_pass_start(false);
  glFinish();
  report.seconds = resumed_seconds + seconds_since(start);
  report.interrupted = renderer.samples() < spp && !renderer.all_converged();
  report.spp = renderer.samples();
  fill_adaptive_report(renderer, report);
  report.first_sample = job.first_sample;
  report.sampler = job.sampler;
  report.counters = renderer.counters();
  report.gpu_bytes = renderer.gpu_bytes();
}

void warn_about_result(const RenderJob& job, const Scene& scene, const RenderReport& report) {
  if (report.counters.bad_samples > 0) {
    warn(fmt::format("dropped {} NaN or infinite samples", report.counters.bad_samples));
  }
  if (report.counters.rays_hit == 0 && !scene.objects.empty() && report.spp > 0) {
    warn(fmt::format("{}: no ray hit anything ({} rays traced); is the camera looking at the scene?",
                     job.scene.string(), report.counters.rays));
  }
}

}  // namespace

RenderReport run_render_job(const RenderJob& job, const std::atomic<bool>& stop, const ProgressFn& progress) {
  const auto setup_start = Clock::now();
  const std::filesystem::path ckpt = checkpoint_path(job);
  check_job_files(job, ckpt);
  const std::string text = read_scene_text(job.scene);
  Scene scene = parse_scene(text, job.scene);
  const std::uint64_t scene_hash = hash_scene(text, scene);
  apply_overrides(job, scene);
  if (scene.objects.empty())
    warn(fmt::format("{}: the scene has no objects; the image shows only the background", job.scene.string()));
  const AdaptiveSampling adaptive = job_adaptive(job, scene.render);
  std::optional<Checkpoint> resumed;
  if (!job.resume.empty()) resumed = load_resume(job, scene, scene_hash, adaptive);

  gpu::HeadlessContext context(job.debug_gl);
  Renderer renderer(context.info(), scene, renderer_options(job));
  const double resumed_seconds = start_renderer(renderer, job, adaptive, resumed);
  RenderReport report = setup_report(renderer, scene, context.info(), seconds_since(setup_start));
  render_passes(renderer, scene, job, stop, progress, resumed_seconds, report);
  // Stopped before the first sample of a fresh render: nothing to keep, and earlier
  // outputs at these paths are left as they were.
  report.wrote_outputs = report.spp > 0 || resumed.has_value();
  if (!report.wrote_outputs) return report;
  write_outputs({[&] { write_checkpoint(ckpt, snapshot(renderer, scene, scene_hash, report.seconds)); },
                 [&] { write_image_and_aovs(job, renderer); },
                 [&] {
                   if (!job.stats.empty()) write_stats_json(job.stats, report);
                 }});
  warn_about_result(job, scene, report);
  return report;
}

void write_stats_json(const std::filesystem::path& file, const RenderReport& r) {
  nlohmann::ordered_json j;
  j["seconds"] = r.seconds;
  j["setup_seconds"] = r.setup_seconds;
  j["spp"] = r.spp;
  j["first_sample"] = r.first_sample;
  j["noise_threshold"] = r.noise_threshold;
  j["min_spp"] = r.min_spp;
  j["samples_total"] = r.samples_total;
  j["pixels_converged"] = r.pixels_converged;
  j["sampler"] = std::string(sampler_name(r.sampler));
  j["width"] = r.width;
  j["height"] = r.height;
  j["rays"] = r.counters.rays;
  j["rays_hit"] = r.counters.rays_hit;
  j["rays_per_second"] = r.rays_per_second();
  j["accel"] = std::string(accel_name(r.accel.kind));
  j["triangles"] = r.triangles;
  j["spheres"] = r.spheres;
  j["build_seconds"] = r.accel.build_seconds;
  j["gpu_bytes"] = r.gpu_bytes;
  j["renderer"] = r.renderer;
  j["bad_samples"] = r.counters.bad_samples;
  j["interrupted"] = r.interrupted;
  j["accel_nodes"] = r.accel.nodes;
  j["accel_height"] = r.accel.height;
  j["accel_root_list"] = r.accel.root_list;
  j["skipped_degenerate"] = r.accel.skipped_degenerate;
  write_text_atomically(file, j.dump(2) + "\n", "cannot write statistics");
}

}  // namespace ot
