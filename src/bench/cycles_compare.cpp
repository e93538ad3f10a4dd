#include "bench/cycles_compare.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "bench/run_process.h"
#include "bench/scenes.h"
#include "core/error.h"
#include "core/file.h"
#include "render/render_job.h"

namespace ot::bench {
namespace {

namespace fs = std::filesystem;

// Seeds: the references and each spp get their own, so that their errors are independent.
constexpr std::uint32_t kReferenceSeed = 1000;

struct Session {
  const CyclesOptions& o;
  const std::atomic<bool>& stop;
  const std::function<void(const std::string&)>& progress;
  fs::path work;    // o.out / "cycles-work": the images and logs
  fs::path script;  // cycles_scene.py written there
  std::string renderer;
};

struct Rendered {
  Image image;
  double seconds = 0.0;
};

Rendered render_octrace(Session& s, const BenchScene& scene, int spp, std::uint32_t seed) {
  RenderJob job;
  job.scene = scene.file;
  job.out = s.work / fmt::format("{}-octrace-{}.exr", scene.name, spp);
  job.width = s.o.width;
  job.height = s.o.height;
  job.spp = spp;
  job.seed = seed;
  job.sampler = s.o.sampler;
  job.accel = s.o.accel;
  if (s.o.max_depth >= 0) job.max_depth = s.o.max_depth;
  RenderReport report = run_render_job(job, s.stop, nullptr);
  s.renderer = report.renderer;
  if (report.interrupted) throw Error("interrupted");
  return {read_exr(job.out), report.seconds};
}

// One Cycles render; returns its image and the seconds it printed (set-up included).
Rendered run_cycles(Session& s, const BenchScene& scene, int spp, std::uint32_t seed) {
  const fs::path out = s.work / fmt::format("{}-cycles-{}.exr", scene.name, spp);
  const fs::path log = s.work / fmt::format("{}-cycles-{}.log", scene.name, spp);
  std::vector<std::string> argv = {s.o.blender,
                                   "-b",
                                   "--factory-startup",
                                   "-noaudio",
                                   "-P",
                                   s.script.string(),
                                   "--",
                                   scene.file.string(),
                                   out.string(),
                                   "--spp",
                                   std::to_string(spp),
                                   "--width",
                                   std::to_string(s.o.width),
                                   "--height",
                                   std::to_string(s.o.height),
                                   "--seed",
                                   std::to_string(seed)};
  const int threads = s.o.threads > 0 ? s.o.threads : static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  argv.insert(argv.end(), {"--threads", std::to_string(threads)});
  if (s.o.max_depth >= 0) argv.insert(argv.end(), {"--max-depth", std::to_string(s.o.max_depth)});
  const int rc = run_logged(argv, log);
  std::ifstream in(log);
  std::string line;
  std::optional<double> seconds;
  while (std::getline(in, line)) {
    if (line.rfind("cycles_seconds: ", 0) == 0) seconds = std::stod(line.substr(16));
  }
  if (rc != 0 || !seconds) throw Error(log.string(), fmt::format("Cycles failed (exit {}): {}", rc, last_line(log)));
  return {read_exr(out), *seconds};
}

CyclesRun measure(const std::string& renderer, int spp, const Rendered& r, double seconds, const Image& ref) {
  return {renderer, spp, seconds, rel_mse(r.image, ref), mse(r.image, ref)};
}

CyclesScene compare_scene(Session& s, const std::string& name) {
  CyclesScene out;
  out.name = name;
  const BenchScene scene = resolve_scene(name, find_scene_dir(s.o.scene_dir));
  s.progress(fmt::format("{}: references at {} spp", name, s.o.reference_spp));
  const Rendered ref_o = render_octrace(s, scene, s.o.reference_spp, kReferenceSeed);
  const Rendered ref_c = run_cycles(s, scene, s.o.reference_spp, kReferenceSeed);
  out.agreement = block_agreement(ref_o.image, ref_c.image);
  const Image ref = mean_image(ref_o.image, ref_c.image);
  const double cycles_one = run_cycles(s, scene, 1, kReferenceSeed + 1).seconds;
  for (std::size_t i = 0; i < s.o.spps.size() && !s.stop.load(); ++i) {
    const int spp = s.o.spps[i];
    const auto seed = static_cast<std::uint32_t>(i + 1);
    s.progress(fmt::format("{}: {} spp", name, spp));
    const Rendered o = render_octrace(s, scene, spp, seed);
    out.runs.push_back(measure("octrace", spp, o, o.seconds, ref));
    const Rendered c = run_cycles(s, scene, spp, seed);
    out.runs.push_back(measure("cycles", spp, c, cycles_sampling_seconds(c.seconds, cycles_one, spp), ref));
  }
  return out;
}

void check_blender(const CyclesOptions& o, const fs::path& work) {
  const fs::path log = work / "blender-version.log";
  if (run_logged({o.blender, "-b", "--factory-startup", "--version"}, log) != 0) {
    throw Error(o.blender,
                "cannot run Blender, which --cycles needs (Debian: apt-get install blender; "
                "scripts/install-deps.sh installs it)");
  }
}

const CyclesRun* find_run(const CyclesScene& s, const std::string& renderer, int spp) {
  for (const CyclesRun& r : s.runs)
    if (r.renderer == renderer && r.spp == spp) return &r;
  return nullptr;
}

}  // namespace

double cycles_sampling_seconds(double render_s, double one_spp_s, int spp) {
  if (spp <= 1) return render_s;
  const double net = (render_s - one_spp_s) * spp / (spp - 1.0);
  return net > 0.0 ? net : render_s;
}

CyclesResults run_cycles_compare(const CyclesOptions& o, const std::atomic<bool>& stop,
                                 const std::function<void(const std::string&)>& progress) {
  Session s{o, stop, progress, o.out / "cycles-work", {}, {}};
  fs::create_directories(s.work);
  check_blender(o, s.work);
  s.script = s.work / "cycles_scene.py";
  write_text_atomically(s.script, cycles_scene_script());
  CyclesResults r;
  r.options = o;
  for (const std::string& name : o.scenes) {
    if (stop.load()) break;
    try {
      r.scenes.push_back(compare_scene(s, name));
    } catch (const Error& e) {
      r.scenes.push_back({name, {}, {}, e.what()});
    }
    r.renderer = s.renderer;
    write_cycles_reports(r);
  }
  return r;
}

std::string cycles_markdown(const CyclesResults& r) {
  std::string md = fmt::format(
      "# octrace beside Blender Cycles\n\n{}x{} pixels, reference {} spp (the mean of both renderers' images), "
      "octrace sampler {} on {}, Cycles on {} CPU threads.\n\n`{}`\n\n",
      r.options.width, r.options.height, r.options.reference_spp, sampler_name(r.options.sampler), r.renderer,
      r.options.threads > 0 ? r.options.threads : static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)), r.options.command);
  md +=
      "| scene | references agree: median, 95th pct, mean | spp | octrace s | relMSE | MSE | Cycles s | relMSE | MSE | "
      "efficiency octrace / Cycles (relMSE) | (MSE) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CyclesScene& s : r.scenes) {
    if (!s.error.empty()) {
      md += fmt::format("| {} | not compared: {} |\n", s.name, s.error);
      continue;
    }
    const Agreement& g = s.agreement;
    const std::string agree = fmt::format("{:.2f} %, {:.2f} %, {:+.2f} %", 100 * g.median, 100 * g.p95, 100 * g.mean);
    for (int spp : r.options.spps) {
      const CyclesRun *o = find_run(s, "octrace", spp), *c = find_run(s, "cycles", spp);
      if (!o || !c) continue;
      const double mse_ratio = (c->mse * c->seconds) / (o->mse * o->seconds);
      md += fmt::format("| {} | {} | {} | {:.2f} | {:.3g} | {:.3g} | {:.2f} | {:.3g} | {:.3g} | {:.2f} | {:.2f} |\n",
                        s.name, agree, spp, o->seconds, o->rel_mse, o->mse, c->seconds, c->rel_mse, c->mse,
                        o->efficiency() / c->efficiency(), mse_ratio);
    }
  }
  return md;
}

void write_cycles_reports(const CyclesResults& r) {
  nlohmann::ordered_json j;
  j["command"] = r.options.command;
  j["octrace"] = r.options.version;
  j["renderer"] = r.renderer;
  j["width"] = r.options.width;
  j["height"] = r.options.height;
  j["reference_spp"] = r.options.reference_spp;
  j["sampler"] = std::string(sampler_name(r.options.sampler));
  for (const CyclesScene& s : r.scenes) {
    nlohmann::ordered_json js;
    js["scene"] = s.name;
    if (!s.error.empty()) js["error"] = s.error;
    js["agreement"] = {{"median", s.agreement.median}, {"p95", s.agreement.p95}, {"mean", s.agreement.mean}};
    for (const CyclesRun& run : s.runs) {
      js["runs"].push_back({{"renderer", run.renderer},
                            {"spp", run.spp},
                            {"seconds", run.seconds},
                            {"rel_mse", run.rel_mse},
                            {"mse", run.mse},
                            {"efficiency", run.efficiency()}});
    }
    j["scenes"].push_back(js);
  }
  for (const auto& [name, text] :
       {std::pair{"cycles.json", j.dump(2) + "\n"}, std::pair{"cycles.md", cycles_markdown(r)}}) {
    write_text_atomically(r.options.out / name, text);
  }
}

}  // namespace ot::bench
