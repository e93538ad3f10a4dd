// octrace bench: the thesis's Table 6.2 reproduced, with the BVH, ray casting beside
// Embree, and the scaling series (see bench/bench.h); --sweep-octree measures the octree's
// parameters instead.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <string_view>

#include "app/commands.h"
#include "app/options.h"
#include "app/progress.h"
#include "app/stop_signal.h"
#include "bench/bench.h"
#include "bench/cycles_compare.h"
#include "bench/plot.h"
#include "bench/report.h"
#include "core/error.h"
#include "octrace_version.h"

namespace ot::app {
namespace {

struct BenchFlags {
  bool quick = false, sweep = false, cycles = false;
  std::vector<int> cycles_spp;
  int reference_spp = 0, threads = 0;
  std::string sampler = "sobol";
  int spp = 0;
  std::string size;
  std::vector<std::string> scenes, accels;
  std::string out = "bench-results";
  std::string scene_dir;
  double budget = -1.0, scaling_budget = -1.0;
  int max_depth = -1;
  bool no_scaling = false, no_raycast = false, no_embree = false, no_cpu_raycast = false, no_plots = false,
       quiet = false;
  std::size_t diffuse_rays = 0;
  int repeat = 0;
  std::vector<int> leaf_sizes, depths;
  int rounds = 0;
  AccelFlags accel_flags;
};

// Draws one line: a bar over all steps when stderr is a terminal, else a line per step
// and every ten seconds.
class BenchBar {
public:
  explicit BenchBar(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}
  void update(const bench::BenchProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double t = std::chrono::duration<double>(now - start_).count();
    const bool new_step = p.step != last_step_ || p.what != last_what_;
    if (!new_step && t - last_ < (tty_ ? 0.1 : 10.0)) return;
    last_ = t;
    last_step_ = p.step;
    last_what_ = p.what;
    const double overall = p.steps > 0 ? (p.step + std::clamp(p.fraction, 0.0, 1.0)) / p.steps : 0.0;
    std::string text = fmt::format("{}/{} {}", std::min(p.step + 1, p.steps), p.steps, p.what);
    if (!p.detail.empty()) text += "  " + p.detail;
    if (p.rays_per_second > 0.0) text += fmt::format("  {}rays/s", format_rate(p.rays_per_second));
    text += "  " + format_duration(t) + " elapsed";
    if (tty_) {
      const int width = 24;
      const int filled = static_cast<int>(overall * width);
      std::fprintf(stderr, "\rbench [%s%s] %s\033[K", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), text.c_str());
      drawn_ = true;
    } else {
      std::fprintf(stderr, "bench: %3.0f%% %s\n", overall * 100.0, text.c_str());
    }
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_ && tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

private:
  bool enabled_, tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_ = -1e9;
  int last_step_ = -1;
  std::string last_what_;
};

// A side of --size: one to five digits.
bool parse_side(std::string_view digits, int& out) {
  if (digits.empty() || digits.size() > 5) return false;
  out = 0;
  for (char ch : digits) {
    if (ch < '0' || ch > '9') return false;
    out = out * 10 + (ch - '0');
  }
  return true;
}

void parse_size(const std::string& s, int& w, int& h) {
  const std::size_t x = s.find('x');
  if (x == std::string::npos || !parse_side(std::string_view(s).substr(0, x), w) ||
      !parse_side(std::string_view(s).substr(x + 1), h)) {
    throw Error("--size", fmt::format("expected WIDTHxHEIGHT such as 600x600, not \"{}\"", s));
  }
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    throw Error("--size", fmt::format("{}x{}: each side must be 1 to 16384 pixels", w, h));
}

// The command line as given (from /proc/self/cmdline), for the reports.
std::string command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string s = "octrace";
  std::size_t start = all.find('\0');  // skip argv[0]
  while (start != std::string::npos && start + 1 < all.size()) {
    std::size_t end = all.find('\0', start + 1);
    std::string arg = all.substr(start + 1, end == std::string::npos ? std::string::npos : end - start - 1);
    if (arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_=.,/:+") !=
            std::string::npos ||
        arg.empty()) {
      std::string quoted = "'";
      for (char ch : arg) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      arg = quoted + "'";
    }
    s += " " + arg;
    start = end;
  }
  return s;
}

// The flags the bench and the sweep both take, over the defaults (and --quick's).
void apply_run_flags(const BenchFlags& f, bench::RunOptions& o) {
  if (!f.size.empty()) parse_size(f.size, o.width, o.height);
  if (f.spp > 0) o.spp = f.spp;
  if (f.budget >= 0.0) o.budget_seconds = f.budget;
  if (f.diffuse_rays > 0) o.diffuse_rays = f.diffuse_rays;
  if (f.repeat > 0) o.repeats = f.repeat;
  if (f.rounds > 0) o.rounds = f.rounds;
  o.out = f.out;
  o.scene_dir = f.scene_dir;
  o.plots = !f.no_plots;
  o.command = command_line();
  o.version = OCTRACE_VERSION;
}

std::vector<AccelKind> parse_accels(const std::vector<std::string>& names) {
  std::vector<AccelKind> accels;
  std::set<std::string> seen;
  for (const std::string& a : names) {
    if (!seen.insert(a).second) throw Error("--accels", fmt::format("\"{}\" given twice", a));
    try {
      accels.push_back(parse_accel(a));
    } catch (const Error&) {
      throw Error("--accels", fmt::format("unknown accelerator \"{}\" (expected {})", a, kAccelNames.list()));
    }
  }
  return accels;
}

bench::BenchOptions bench_options(const BenchFlags& f) {
  bench::BenchOptions o;
  if (f.quick) bench::apply_quick(o);
  apply_run_flags(f, o);
  o.scenes = f.scenes;
  if (!f.accels.empty()) o.accels = parse_accels(f.accels);
  if (f.scaling_budget >= 0.0) o.scaling_budget_seconds = f.scaling_budget;
  if (f.scaling_budget == 0.0) throw Error("--scaling-budget", "the scaling series needs a budget above 0 s");
  o.max_depth = f.max_depth;
  o.scaling = !f.no_scaling;
  o.raycast = !f.no_raycast;
  o.embree = !f.no_embree;
  o.cpu_raycast = !f.no_cpu_raycast;
  o.params = f.accel_flags.params();
  return o;
}

void reject_with_sweep(const CLI::App& c, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (c.count(n) > 0) throw Error(fmt::format("{} does not apply to --sweep-octree", n));
  }
}

int run_sweep_command(const CLI::App& c, const BenchFlags& f) {
  reject_with_sweep(c, {"--accels", "--no-scaling", "--no-raycast", "--no-embree", "--no-cpu-raycast",
                        "--scaling-budget", "--max-depth"});
  bench::SweepOptions o;
  if (f.quick) bench::apply_quick(o);
  apply_run_flags(f, o);
  if (!f.scenes.empty()) o.scenes = f.scenes;
  if (!f.leaf_sizes.empty()) o.leaf_sizes = f.leaf_sizes;
  if (!f.depths.empty()) o.max_depths = f.depths;
  if (o.budget_seconds <= 0.0) throw Error("--budget", "the sweep needs a time budget per point above 0 s");
  const std::string python = o.plots ? bench::find_plot_python() : "";
  const std::atomic<bool>& stop = install_stop_handlers();
  BenchBar bar(!f.quiet);
  bench::SweepResults r = bench::run_sweep(o, stop, [&](const bench::BenchProgress& p) { bar.update(p); });
  bar.finish();
  if (o.plots) {
    for (const auto& png : bench::draw_plots(o.out, python)) std::fprintf(stderr, "bench: wrote %s\n", png.c_str());
  }
  if (!f.quiet) std::printf("%s", bench::sweep_markdown(r).c_str());
  std::fprintf(stderr, "bench: wrote %s/sweep.{json,md,csv}\n", o.out.c_str());
  return stop.load() ? 130 : 0;
}

int run_cycles_command(const CLI::App& c, const BenchFlags& f) {
  for (const char* n : {"--accels", "--no-scaling", "--no-raycast", "--no-embree", "--no-cpu-raycast", "--budget",
                        "--scaling-budget", "--spp", "--rounds", "--repeat", "--diffuse-rays"}) {
    if (c.count(n) > 0) throw Error(fmt::format("{} does not apply to --cycles", n));
  }
  bench::CyclesOptions o;
  if (f.quick) {
    o.scenes = {"bunny"};
    o.width = o.height = 64;
    o.spps = {4, 16};
    o.reference_spp = 64;
  }
  if (!f.scenes.empty()) o.scenes = f.scenes;
  if (!f.size.empty()) parse_size(f.size, o.width, o.height);
  if (!f.cycles_spp.empty()) o.spps = f.cycles_spp;
  if (f.reference_spp > 0) o.reference_spp = f.reference_spp;
  o.max_depth = f.max_depth;
  o.threads = f.threads;
  o.sampler = parse_sampler(f.sampler);
  o.out = f.out;
  o.scene_dir = f.scene_dir;
  if (const char* b = std::getenv("OCTRACE_BLENDER"); b && *b) o.blender = b;
  o.command = command_line();
  o.version = OCTRACE_VERSION;
  const std::atomic<bool>& stop = install_stop_handlers();
  bench::CyclesResults r = bench::run_cycles_compare(o, stop, [&](const std::string& what) {
    if (!f.quiet) std::fprintf(stderr, "bench --cycles: %s\n", what.c_str());
  });
  if (!f.quiet) std::printf("%s", bench::cycles_markdown(r).c_str());
  std::fprintf(stderr, "bench: wrote %s/cycles.{md,json}\n", o.out.string().c_str());
  const bool none = std::none_of(r.scenes.begin(), r.scenes.end(), [](const auto& s) { return s.error.empty(); });
  if (none && !stop.load()) throw Error("bench --cycles", "no scene could be compared (see cycles.md)");
  return stop.load() ? 130 : 0;
}

// The table's flags: what is measured and how long.
void add_table_flags(CLI::App& c, BenchFlags* f) {
  c.add_flag("--quick", f->quick, "Small image, few samples, short budgets: the whole benchmark in minutes");
  c.add_option("--spp", f->spp, "Samples per pixel of each run (default 1000, the thesis's)")
      ->check(CLI::Range(1, 1 << 24));
  c.add_option("--size", f->size, "Image size WIDTHxHEIGHT (default 600x600)");
  c.add_option("--scenes", f->scenes, "Scenes: bunny, deer, hubble, dragon or scene files (default: all four)")
      ->delimiter(',');
  c.add_option("--accels", f->accels, "Accelerators: none, octree, bvh (default: all three)")->delimiter(',');
  c.add_option("--out", f->out, "Folder for the reports and plots")->capture_default_str();
  c.add_option("--budget", f->budget,
               "Seconds per run before it is stopped and extrapolated (default 120; sweep 10; --quick 4; 0: none)")
      ->check(CLI::Range(0.0, 1e7));
  c.add_option("--scaling-budget", f->scaling_budget, "Seconds of path tracing per scaling-series point (default 30)")
      ->check(CLI::Range(0.0, 1e7));
  c.add_option("--max-depth", f->max_depth, "Most bounces after the camera ray (default: the scene's)")
      ->check(CLI::Range(0, 1024));
  c.add_option("--diffuse-rays", f->diffuse_rays, "Diffuse rays cast per scene (default 1048576)")
      ->check(CLI::Range(1, 1 << 26));
  c.add_option("--repeat", f->repeat, "Timed repetitions of each ray cast (default 3)")->check(CLI::Range(1, 1000));
  c.add_flag("--no-scaling", f->no_scaling, "Leave out the scaling series");
  c.add_flag("--no-raycast", f->no_raycast, "Leave out ray casting (and Embree)");
  c.add_flag("--no-embree", f->no_embree, "Leave out the Embree reference");
  c.add_flag("--no-cpu-raycast", f->no_cpu_raycast,
             "Leave out ray casting on one CPU thread (the traversal's C++ mirror)");
  c.add_flag("--no-plots", f->no_plots, "Write no PNG plots (they need python3-matplotlib)");
}

// The octree sweep's flags, and the table's and sweep's rounds.
void add_sweep_flags(CLI::App& c, BenchFlags* f) {
  c.add_option("--scene-dir", f->scene_dir, "Folder of the thesis's scene files (default: found)");
  c.add_flag("--sweep-octree", f->sweep, "Measure the octree's leaf and depth limits instead");
  c.add_option("--leaf-sizes", f->leaf_sizes, "Sweep: leaf limits (default 4,8,16,32,64)")
      ->delimiter(',')
      ->check(CLI::Range(1, 1 << 20));
  c.add_option("--depths", f->depths, "Sweep: depth limits (default 8,10,12,14,16)")
      ->delimiter(',')
      ->check(CLI::Range(0, kOctreeMaxDepth));
  c.add_option(
       "--rounds", f->rounds,
       "Times the table (or the sweep's grid) is measured; each run keeps its fastest (default: 1, the sweep 2)")
      ->check(CLI::Range(1, 100));
}

// --cycles and its flags.
void add_cycles_flags(CLI::App& c, BenchFlags* f) {
  c.add_flag("--cycles", f->cycles,
             "Compare octrace with Blender Cycles instead (needs blender; --scenes, --size, --quick apply)");
  c.add_option("--cycles-spp", f->cycles_spp, "--cycles: samples per pixel compared (default 64,256)")
      ->delimiter(',')
      ->check(CLI::Range(2, 1 << 20));
  c.add_option("--reference-spp", f->reference_spp, "--cycles: samples of each reference image (default 2048)")
      ->check(CLI::Range(1, 1 << 20));
  c.add_option("--cycles-threads", f->threads, "--cycles: Cycles' CPU threads (default: every core)")
      ->check(CLI::Range(1, 1024));
  c.add_option("--sampler", f->sampler, "--cycles: octrace's sampler, sobol or independent")->capture_default_str();
}

// The table's run (the default): measured, plotted, written, and refused if it measured nothing.
int run_table_command(const BenchFlags& flags) {
  const bench::BenchOptions o = bench_options(flags);
  const std::string python = o.plots ? bench::find_plot_python() : "";
  const std::atomic<bool>& stop = install_stop_handlers();
  BenchBar bar(!flags.quiet);
  bench::BenchResults r = bench::run_bench(o, stop, [&](const bench::BenchProgress& p) { bar.update(p); });
  bar.finish();
  if (o.plots) {
    for (const auto& png : bench::draw_plots(o.out, python)) std::fprintf(stderr, "bench: wrote %s\n", png.c_str());
  }
  if (!flags.quiet) std::printf("%s", bench::bench_markdown(r).c_str());
  // Its reports are written, but a bench that measured nothing failed.
  if (const std::string why = bench::nothing_measured(r); !why.empty() && !stop.load())
    throw Error(
        fmt::format("bench measured no scene (its reports are in {}); the first failure: {}", o.out.string(), why));
  std::fprintf(stderr, "bench: wrote %s/{bench.json,table.md,runs.csv,raycast.csv,scaling.csv} in %s\n",
               o.out.string().c_str(), format_duration(r.wall_seconds).c_str());
  return stop.load() ? 130 : 0;
}

}  // namespace

std::function<int()> add_bench_command(CLI::App& c) {
  auto f = std::make_shared<BenchFlags>();
  add_table_flags(c, f.get());
  add_sweep_flags(c, f.get());
  add_cycles_flags(c, f.get());
  c.add_flag("--quiet,-q", f->quiet, "No progress and no table on the terminal");
  add_accel_flags(c, f->accel_flags);
  return [f, &c] {
    // CLI::Range lets NaN through.
    if (std::isnan(f->budget)) throw Error("--budget", "must be a number of seconds");
    if (std::isnan(f->scaling_budget)) throw Error("--scaling-budget", "must be a number of seconds");
    if (f->cycles) return run_cycles_command(c, *f);
    for (const char* n : {"--cycles-spp", "--reference-spp", "--cycles-threads", "--sampler"}) {
      if (c.count(n) > 0) throw Error(fmt::format("{} needs --cycles", n));
    }
    if (f->sweep) {
      reject_with_sweep(c, {"--octree-leaf", "--octree-depth", "--bvh-leaf"});
      return run_sweep_command(c, *f);
    }
    for (const char* n : {"--leaf-sizes", "--depths"}) {
      if (c.count(n) > 0) throw Error(fmt::format("{} needs --sweep-octree", n));
    }
    return run_table_command(*f);
  };
}

}  // namespace ot::app
