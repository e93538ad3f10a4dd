#include "bench/bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include "accel/cpu_trace.h"
#include "accel/ray_sets.h"
#include "bench/report.h"
#include "bench/runner.h"
#include "bench/scenes.h"
#include "core/clock.h"
#include "core/error.h"
#include "gpu/context.h"
#include "scene/gpu_scene.h"
#if OCTRACE_HAVE_EMBREE
#include "bench/embree_ref.h"
#endif

namespace ot::bench {
namespace {

constexpr std::uint32_t kRaySeed = 1;  // the seed `octrace raycast` uses by default

double num(std::uint64_t v) { return static_cast<double>(v); }

// Progress over all steps of a benchmark.
class Steps {
public:
  Steps(int total, const BenchProgressFn& fn) : total_(total), fn_(fn) {}
  void begin(std::string what) {
    now_.what = std::move(what);
    now_.fraction = 0.0;
    now_.rays_per_second = 0.0;
    now_.detail.clear();
    report();
  }
  void update(double fraction, double rate, std::string detail) {
    now_.fraction = std::clamp(fraction, 0.0, 1.0);
    now_.rays_per_second = rate;
    now_.detail = std::move(detail);
    report();
  }
  void end() {
    now_.fraction = 1.0;
    report();
    ++now_.step;
  }

private:
  void report() {
    now_.steps = total_;
    if (fn_) fn_(now_);
  }
  int total_;
  const BenchProgressFn& fn_;
  BenchProgress now_;
};

SampleFn sample_progress(Steps& steps, const RenderBudget& budget) {
  return [&steps, budget](const RenderSample& s) {
    double f = passes_done(s) / std::max(1, s.spp_target);
    if (budget.seconds > 0.0) f = std::max(f, s.seconds / budget.seconds);
    steps.update(f, rays_per_second(s), fmt::format("{:.4g}/{} spp", passes_done(s), s.spp_target));
  };
}

std::string accel_str(AccelKind k) { return std::string(accel_name(k)); }

void fill_accel(RunRecord& r, const AccelStats& a) {
  if (a.kind == AccelKind::None) return;
  r.nodes = num(a.nodes);
  r.leaves = num(a.leaves);
  r.height_levels = a.height;
  r.accel_bytes = num(a.bytes);
  r.build_seconds = a.build_seconds;
}

struct Outcome {
  std::optional<RenderMeasurement> m;
  std::string error;
  bool interrupted = false;
  std::vector<double> rates;  // rays per second of every round that measured
};

// Keeps the faster of two rounds of one run: other work on a shared machine only ever
// slows a measurement down.
void keep_faster(Outcome& best, Outcome next) {
  if (!next.m) {
    if (!best.m) best.error = std::move(next.error);
    return;
  }
  const double rate = rays_per_second(next.m->sample);
  best.rates.push_back(rate);
  if (best.m && rays_per_second(best.m->sample) >= rate) return;
  best.m = std::move(next.m);
  best.interrupted = next.interrupted;
  best.error.clear();
}

// Extrapolates each run of one scene and fills its record; `reference` is the run that
// completed the most passes.
void finish_scene_records(std::vector<RunRecord>& records, const std::vector<Outcome>& outcomes) {
  std::optional<double> ref_rays;
  std::string ref_accel;
  int best_passes = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i].m && outcomes[i].m->sample.passes > best_passes) {
      best_passes = outcomes[i].m->sample.passes;
      ref_rays = rays_hit_per_pass(outcomes[i].m->sample);
      ref_accel = records[i].accel;
    }
  }
  double none_rate = kNone;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    RunRecord& r = records[i];
    if (!outcomes[i].m) {
      r.status = "failed";
      r.note = outcomes[i].error;
      continue;
    }
    const RenderMeasurement& m = *outcomes[i].m;
    const RenderSample& s = m.sample;
    r.triangles = num(m.triangles);
    r.spheres = num(m.spheres);
    r.tile = m.tile;
    r.passes_done = passes_done(s);
    r.measured_seconds = s.seconds;
    r.rays = num(m.counters.rays);
    r.rays_hit = num(m.counters.rays_hit);
    r.rays_per_second = rays_per_second(s);
    if (auto p = rays_hit_per_pass(s)) r.rays_hit_per_pass = *p;
    r.gpu_bytes = num(m.gpu_bytes);
    if (m.gpu_memory_mb) r.gpu_memory_mb = *m.gpu_memory_mb;
    if (m.gpu_memory_used_mb) r.gpu_memory_used_mb = *m.gpu_memory_used_mb;
    r.setup_seconds = m.setup_seconds;
    fill_accel(r, m.accel);
    try {
      Extrapolation e = extrapolate(s, ref_rays);
      r.status = e.basis == EstimateBasis::Measured ? "measured" : "estimated";
      r.estimate_basis = basis_name(e.basis);
      r.total_seconds = e.total_seconds;
      r.ms_per_frame = e.ms_per_frame;
      r.estimate_by_work_seconds = e.by_work_seconds;
      if (e.by_rays_seconds) r.estimate_by_rays_seconds = *e.by_rays_seconds;
      r.note = describe(s, e, ref_accel);
      // The estimates rest on every accelerator tracing the same paths: say so where the
      // rays per pass disagree with the reference's.
      if (auto own = rays_hit_per_pass(s);
          own && ref_rays && *ref_rays > 0.0 && std::fabs(*own / *ref_rays - 1.0) > 0.02) {
        r.note +=
            fmt::format("; note: {:.4g} rays hit per pass here, {:.4g} in the {} run", *own, *ref_rays, ref_accel);
      }
      if (outcomes[i].interrupted) r.note += " (the benchmark was interrupted)";
      const std::vector<double>& rates = outcomes[i].rates;
      r.rounds = static_cast<int>(rates.size());
      if (rates.size() > 1) {
        r.slowest_rays_per_second = *std::min_element(rates.begin(), rates.end());
        r.note += fmt::format("; the fastest of {} rounds (the slowest: {:.0f} rays/s)", rates.size(),
                              r.slowest_rays_per_second);
      }
    } catch (const Error& e) {
      r.status = "failed";
      r.note = e.what();
    }
    if (r.accel == "none" && r.status != "failed") none_rate = r.rays_per_second;
  }
  for (RunRecord& r : records) {
    if (r.status != "failed" && has(none_rate) && none_rate > 0.0) r.speedup = r.rays_per_second / none_rate;
  }
}

// The Embree reference of one scene, or why there is none.
struct EmbreeSide {
#if OCTRACE_HAVE_EMBREE
  std::unique_ptr<EmbreeReference> ref;
#endif
  std::string error;
};

EmbreeSide make_embree(const GpuScene& gpu, bool wanted) {
  EmbreeSide side;
  if (!wanted) {
    side.error = "Embree disabled (--no-embree)";
    return side;
  }
#if OCTRACE_HAVE_EMBREE
  try {
    side.ref =
        std::make_unique<EmbreeReference>(gpu, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  } catch (const Error& e) {
    side.error = e.what();
  }
#else
  (void)gpu;
  side.error = "octrace was built without Embree (libembree-dev not found by CMake)";
#endif
  return side;
}

struct RaySet {
  std::string name;
  std::vector<gpu::RayQuery> rays;
  std::vector<std::uint32_t> reference;  // hits of the agreement reference
  std::string reference_name;
  double embree_rate = kNone;
};

// The CPU mirror traces one ray at a time on one thread; its brute force runs about an
// eighth as fast as llvmpipe's on the development machine, so it gets that share of the
// GPU's test budget, and an accelerator casts at most kCpuRays rays of a set.
constexpr double kCpuBruteShare = 1.0 / 8.0;
constexpr std::size_t kCpuRays = std::size_t(1) << 18;

// How many of the hits `prims` (of every stride-th ray of the set) are the reference's, into r.
void compare_with_reference(const RaySet& set, const std::vector<std::uint32_t>& prims, std::size_t stride,
                            RaycastRecord& r) {
  std::vector<std::uint32_t> ref;
  for (std::size_t i = 0; i < set.reference.size(); i += stride) ref.push_back(set.reference[i]);
  r.agreement = agreement(prims, ref);
  if (!r.note.empty()) r.note += "; ";
  r.note += fmt::format("{:.4f} % of rays hit the same primitive as {}", r.agreement * 100.0, set.reference_name);
}

// The same rays (every stride-th) traced by the traversal's C++ mirror on one CPU thread:
// the accelerator's gain without SIMD lanes that wait for each other.
RaycastRecord cpu_raycast(const RaySet& set, const GpuScene& gpu, const Accel& accel, double brute_tests,
                          RaycastRecord r) {
  r.tracer += "-cpu";
  const std::size_t stride = accel.kind == AccelKind::None
                                 ? subset_stride(set.rays.size(), gpu.prim_count(), brute_tests * kCpuBruteShare)
                                 : (set.rays.size() + kCpuRays - 1) / kCpuRays;
  const std::vector<gpu::RayQuery> rays = stride > 1 ? take_every(set.rays, stride) : set.rays;
  const CpuTracer tracer(gpu, accel);
  CpuCast c = cast_on_cpu(tracer, rays);
  // Work is counted on the set's own groups of consecutive rays, as the GPU's lanes take
  // them (every stride-th ray would group rays that are no neighbours); brute force, whose
  // tests do not depend on the grouping, on the rays it cast here.
  WorkSummary w =
      count_work(tracer, accel.kind == AccelKind::None ? std::span(rays) : std::span(set.rays), kWorkLanes, kWorkRays);
  r.work_rays = num(w.rays);
  r.steps_per_ray = w.steps_per_ray;
  r.tests_per_ray = w.tests_per_ray;
  r.busy_steps = w.busy_steps;
  r.busy_tests = w.busy_tests;
  r.status = "measured";
  r.count = num(c.prims.size());
  r.stride = num(stride);
  r.seconds = c.seconds;
  r.rays_per_second = c.seconds > 0.0 ? r.count / c.seconds : kNone;
  r.rays_hit = num(c.rays_hit);
  r.build_seconds = accel.stats.build_seconds;
  r.bytes = num(accel.stats.bytes);
  r.note = "the traversal's C++ mirror (the same GLSL source), one CPU thread";
  if (stride > 1) r.note += fmt::format(", 1 ray in {} of the set", stride);
  if (!set.reference.empty()) compare_with_reference(set, c.prims, stride, r);
  if (has(set.embree_rate) && set.embree_rate > 0.0) r.over_embree = r.rays_per_second / set.embree_rate;
  return r;
}

// Ray casting on one scene: Embree first (the reference where present), then each
// accelerator on the GPU and, with o.cpu_raycast, on one CPU thread.
void raycast_scene(const std::string& series, const std::string& name, const Scene& scene, const GpuScene& gpu,
                   const std::vector<AccelKind>& accels, const BenchOptions& o, const gpu::GlInfo& gl,
                   std::vector<RaycastRecord>& out,
                   const std::function<void(double fraction, double rate, const std::string& what)>& tick) {
  std::vector<RaySet> sets(2);
  sets[0].name = "primary";
  sets[0].rays = make_primary_rays(scene, gpu, o.width, o.height, kRaySeed);
  sets[1].name = "diffuse";
  sets[1].rays = make_diffuse_rays(gpu, o.diffuse_rays, kRaySeed);
  const double tris = num(gpu.triangles.size());
  auto base = [&](const RaySet& set, const std::string& tracer) {
    RaycastRecord r;
    r.series = series;
    r.scene = name;
    r.rays = set.name;
    r.tracer = tracer;
    r.triangles = tris;
    return r;
  };
  const double total_work = static_cast<double>(accels.size() + 1) * sets.size();
  double done = 0.0;
  EmbreeSide embree = make_embree(gpu, o.embree);
  for (RaySet& set : sets) {
    RaycastRecord r = base(set, "embree");
#if OCTRACE_HAVE_EMBREE
    if (embree.ref) {
      EmbreeCast c = embree.ref->cast(set.rays, o.repeats);
      r.status = "measured";
      r.count = num(set.rays.size());
      r.stride = 1;
      r.seconds = c.seconds;
      r.rays_per_second = c.seconds > 0.0 ? static_cast<double>(set.rays.size()) / c.seconds : kNone;
      r.rays_hit = num(c.rays_hit);
      r.build_seconds = embree.ref->build_seconds();
      r.bytes = static_cast<double>(embree.ref->bytes());
      r.note = fmt::format("Embree {} on the CPU, {} threads, rtcIntersect1", EmbreeReference::version(),
                           embree.ref->threads());
      set.embree_rate = r.rays_per_second;
      set.reference = std::move(c.prims);
      set.reference_name = "embree";
    }
#endif
    if (r.status.empty()) {
      r.status = "failed";
      r.note = embree.error;
    }
    out.push_back(r);
    tick(++done / total_work, r.rays_per_second, "embree " + set.name);
  }
  // The octree first: without Embree it is the reference for the others' agreement.
  std::vector<AccelKind> order = accels;
  std::stable_partition(order.begin(), order.end(), [](AccelKind k) { return k == AccelKind::Octree; });
  for (AccelKind kind : order) {
    std::optional<Accel> accel;
    std::string error;
    try {
      accel = build_accel(kind, gpu, o.params);
    } catch (const Error& e) {
      error = e.what();
    }
    for (RaySet& set : sets) {
      RaycastRecord r = base(set, accel_str(kind));
      std::size_t stride =
          kind == AccelKind::None ? subset_stride(set.rays.size(), gpu.prim_count(), o.brute_tests) : 1;
      try {
        if (!accel) throw Error(error);
        std::vector<gpu::RayQuery> rays = stride > 1 ? take_every(set.rays, stride) : set.rays;
        RaycastMeasurement m = measure_raycast(gl, gpu, *accel, rays, kind == AccelKind::None ? 1 : o.repeats);
        r.status = "measured";
        r.count = num(m.count);
        r.stride = num(stride);
        r.seconds = m.seconds;
        r.rays_per_second = m.rays_per_second();
        r.rays_hit = num(m.rays_hit);
        r.build_seconds = accel->stats.build_seconds;
        r.bytes = num(accel->stats.bytes);
        if (stride > 1) r.note = fmt::format("1 ray in {} of the set (brute force)", stride);
        if (set.reference.empty() && kind == AccelKind::Octree) {
          set.reference = m.prims;
          set.reference_name = "octree";
        } else if (!set.reference.empty()) {
          compare_with_reference(set, m.prims, stride, r);
        }
        if (has(set.embree_rate) && set.embree_rate > 0.0) r.over_embree = r.rays_per_second / set.embree_rate;
      } catch (const Error& e) {
        r.status = "failed";
        r.note = e.what();
      }
      out.push_back(r);
      if (o.cpu_raycast && accel)
        out.push_back(cpu_raycast(set, gpu, *accel, o.brute_tests, base(set, accel_str(kind))));
      tick(++done / total_work, r.rays_per_second, accel_str(kind) + " " + set.name);
    }
  }
}

// One scene of the table, loaded once for all rounds, with its records (what is known
// before measuring) and each accelerator's fastest outcome so far.
struct TableScene {
  BenchScene bench;
  std::optional<Scene> scene;
  std::string load_error;
  std::vector<RunRecord> records;
  std::vector<Outcome> outcomes;
  std::vector<RunRecord> finished;  // the records with the fastest outcomes, once measured
};

TableScene load_table_scene(const BenchScene& bs, const BenchOptions& o) {
  TableScene ts;
  ts.bench = bs;
  ts.records.resize(o.accels.size());
  ts.outcomes.resize(o.accels.size());
  double load_seconds = kNone;
  try {
    const auto t = Clock::now();
    Scene scene = load_scene(bs.file);
    load_seconds = seconds_since(t);
    scene.render.width = o.width;
    scene.render.height = o.height;
    scene.render.spp = o.spp;
    if (o.max_depth >= 0) scene.render.max_depth = o.max_depth;
    if (scene.triangles().empty() && scene.spheres().empty())
      throw Error(bs.file.string(), "has no triangles or spheres to measure");
    ts.scene = std::move(scene);
  } catch (const Error& e) {
    ts.load_error = e.what();
  }
  for (std::size_t i = 0; i < o.accels.size(); ++i) {
    RunRecord& r = ts.records[i];
    r.scene = bs.name;
    r.label = bs.label;
    r.scene_file = bs.file.string();
    r.accel = accel_str(o.accels[i]);
    r.width = o.width;
    r.height = o.height;
    r.spp = o.spp;
    r.load_seconds = load_seconds;
    if (ts.scene) {
      r.max_depth = ts.scene->render.max_depth;
      r.model_triangles = num(model_triangles(*ts.scene));
    }
  }
  return ts;
}

std::vector<AccelKind> accelerated_first(std::vector<AccelKind> accels) {
  std::stable_partition(accels.begin(), accels.end(), [](AccelKind k) { return k != AccelKind::None; });
  return accels;
}

BenchSettings bench_settings(const BenchOptions& o) {
  BenchSettings st = settings_of(o);
  st.max_depth = o.max_depth;
  st.scaling_budget_seconds = o.scaling_budget_seconds;
  st.brute_tests = o.brute_tests;
  st.octree_params = fmt::format("leaf {}, depth {}, root list {}", o.params.octree.leaf_size,
                                 o.params.octree.max_depth, o.params.octree.root_list);
  st.bvh_params = fmt::format("leaf {}, bins {}", o.params.bvh.leaf_size, o.params.bvh.bins);
  return st;
}

std::vector<AccelKind> scaling_accels_of(const BenchOptions& o) {
  std::vector<AccelKind> accels;
  for (AccelKind k : o.accels) {
    if (k != AccelKind::None) accels.push_back(k);
  }
  return accels;
}

// One benchmark: its options, scenes, OpenGL context, progress and results; the phases
// below (the table, its ray casting, the scaling series) fill it one after another.
struct BenchSession {
  const BenchOptions& o;
  const std::atomic<bool>& stop;
  Clock::time_point start = Clock::now();
  std::filesystem::path scene_dir;
  std::vector<BenchScene> scenes;
  std::vector<AccelKind> scaling_accels;
  bool scaling = false;
  gpu::HeadlessContext context;
  BenchResults results;
  Steps steps;
  std::vector<TableScene> table;

  BenchSession(const BenchOptions& options, const std::atomic<bool>& stop_flag, const BenchProgressFn& progress)
      : o(options),
        stop(stop_flag),
        scene_dir(find_scene_dir(o.scene_dir)),
        scenes(resolve_scenes(o, scene_dir)),
        scaling_accels(scaling_accels_of(o)),
        scaling(o.scaling && !scaling_accels.empty()),
        steps(step_count(o, scenes.size(), scaling), progress) {
    results.machine = query_machine(context);
    results.octrace_version = o.version;
    results.settings = bench_settings(o);
#if OCTRACE_HAVE_EMBREE
    results.embree = o.embree ? "Embree " + EmbreeReference::version() : "disabled (--no-embree)";
    results.embree_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#else
    results.embree = "absent: octrace was built without Embree (libembree-dev not found by CMake)";
#endif
  }
  const gpu::GlInfo& gl() const { return context.info(); }

  // The reports as they stand: rewritten after every step.
  void save() {
    results.machine.finished = local_time_iso();
    results.machine.load_end = load_average();
    results.wall_seconds = seconds_since(start);
    write_bench_reports(o.out, results);
  }

private:
  static std::vector<BenchScene> resolve_scenes(const BenchOptions& o, const std::filesystem::path& dir) {
    prepare_out_dir(o.out);
    std::vector<BenchScene> out;
    for (const std::string& s : o.scenes.empty() ? thesis_scene_names() : o.scenes)
      out.push_back(resolve_scene(s, dir));
    return out;
  }
  static int step_count(const BenchOptions& o, std::size_t scenes, bool scaling) {
    return static_cast<int>(scenes * (o.accels.size() * static_cast<std::size_t>(o.rounds) + (o.raycast ? 1 : 0)) +
                            (scaling ? scaling_meshes().size() : 0));
  }
};

// One run of the table: a scene with an accelerator, in one round.
Outcome measure_table_run(BenchSession& s, TableScene& ts, AccelKind kind) {
  Outcome outcome;
  if (!ts.scene) {
    outcome.error = ts.load_error;
  } else if (s.stop.load()) {
    outcome.error = "not run: the benchmark was interrupted";
  } else {
    RenderBudget budget{s.o.spp, s.o.budget_seconds, 256, &s.stop};
    try {
      outcome.m = measure_render(s.gl(), *ts.scene, kind, s.o.params, budget, sample_progress(s.steps, budget));
      outcome.interrupted = s.stop.load();
    } catch (const Error& e) {
      outcome.error = e.what();
    }
  }
  return outcome;
}

// The table: every scene with every accelerator, `rounds` times over (all scenes in each
// round, so that a spell of other work on the machine falls on one round of each rather
// than on all rounds of one scene); each run keeps its fastest round.
void run_table(BenchSession& s) {
  const BenchOptions& o = s.o;
  for (const BenchScene& bs : s.scenes) {
    if (s.stop.load()) break;
    s.table.push_back(load_table_scene(bs, o));
  }
  for (int round = 0; round < o.rounds && !s.stop.load(); ++round) {
    const std::string of_rounds = o.rounds > 1 ? fmt::format(" (round {} of {})", round + 1, o.rounds) : "";
    for (TableScene& ts : s.table) {
      for (AccelKind kind : accelerated_first(o.accels)) {
        const std::size_t i =
            static_cast<std::size_t>(std::find(o.accels.begin(), o.accels.end(), kind) - o.accels.begin());
        s.steps.begin(fmt::format("{} {}{}", ts.bench.name, accel_str(kind), of_rounds));
        keep_faster(ts.outcomes[i], measure_table_run(s, ts, kind));
        s.steps.end();
      }
      // The reports always hold every scene measured so far, each with its best rounds.
      ts.finished = ts.records;
      finish_scene_records(ts.finished, ts.outcomes);
      s.results.runs.clear();
      for (const TableScene& t : s.table)
        s.results.runs.insert(s.results.runs.end(), t.finished.begin(), t.finished.end());
      s.save();
    }
  }
}

// Ray casting alone, on the table's scenes.
void raycast_table(BenchSession& s) {
  if (!s.o.raycast) return;
  for (TableScene& ts : s.table) {
    s.steps.begin("raycast " + ts.bench.name);
    if (ts.scene && !s.stop.load()) {
      GpuScene gpu = build_gpu_scene(*ts.scene);
      raycast_scene("table", ts.bench.name, *ts.scene, gpu, s.o.accels, s.o, s.gl(), s.results.raycast,
                    [&](double f, double rate, const std::string& what) { s.steps.update(f, rate, what); });
    }
    s.steps.end();
    s.save();
  }
}

// One scaling point: path tracing the scene with one accelerator, its build and GPU bytes.
void measure_scaling_point(BenchSession& s, Scene& scene, const GpuScene& gpu, AccelKind kind,
                           const std::function<void(double, double)>& update, ScalingRecord& r) {
  const BenchOptions& o = s.o;
  RenderBudget budget{o.spp, o.scaling_budget_seconds, 256, &s.stop};
  try {
    RenderMeasurement m = measure_render(s.gl(), scene, kind, o.params, budget, [&](const RenderSample& sample) {
      update(std::min(1.0, sample.seconds / std::max(1e-9, budget.seconds)), rays_per_second(sample));
    });
    const double tris = num(m.triangles);
    r.scene_triangles = tris;
    // A second build, for the build time (the faster of the two) and for the GPU bytes of
    // the scene alone: geometry, normals, materials, lights and the accelerator, without
    // the image's accumulation buffer.
    const Accel accel = build_accel(kind, gpu, o.params);
    const RayCaster scene_buffers(s.gl(), gpu, accel);
    r.status = "measured";
    r.build_seconds = std::min(m.accel.build_seconds, accel.stats.build_seconds);
    r.nodes = num(m.accel.nodes);
    r.height_levels = m.accel.height;
    r.accel_bytes = num(m.accel.bytes);
    r.bytes_per_triangle = r.accel_bytes / tris;
    r.gpu_bytes = num(scene_buffers.gpu_bytes());
    r.gpu_bytes_per_triangle = r.gpu_bytes / tris;
    r.passes_done = passes_done(m.sample);
    r.render_seconds = m.sample.seconds;
    r.rays_per_second = rays_per_second(m.sample);
    r.note = fmt::format("{:.4g} spp at {}x{} in {:.1f} s", r.passes_done, o.width, o.height, r.render_seconds);
  } catch (const Error& e) {
    r.status = "failed";
    r.note = e.what();
  }
}

// Ray casting the scaling scene; its rates go into the scaling points of its accelerators.
void raycast_scaling(BenchSession& s, const ScalingMesh& mesh, const Scene& scene, const GpuScene& gpu,
                     std::vector<ScalingRecord>& rows) {
  const std::size_t before = s.results.raycast.size();
  raycast_scene(
      "scaling", mesh.name, scene, gpu, s.scaling_accels, s.o, s.gl(), s.results.raycast,
      [&](double f, double rate, const std::string& what) { s.steps.update(0.6 + 0.4 * f, rate, "raycast " + what); });
  for (std::size_t k = before; k < s.results.raycast.size(); ++k) {
    const RaycastRecord& c = s.results.raycast[k];
    for (ScalingRecord& r : rows) {
      if (r.accel != c.tracer || c.status != "measured") continue;
      (c.rays == "primary" ? r.primary_rays_per_second : r.diffuse_rays_per_second) = c.rays_per_second;
    }
  }
}

// One mesh of the scaling series, with every accelerator.
void run_scaling_mesh(BenchSession& s, const ScalingMesh& mesh) {
  const BenchOptions& o = s.o;
  s.steps.begin("scaling " + mesh.name);
  const std::filesystem::path model = asset_dir(s.scene_dir) / mesh.model;
  std::vector<ScalingRecord> rows(s.scaling_accels.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].mesh = mesh.name;
    rows[i].model_file = model.string();
    rows[i].accel = accel_str(s.scaling_accels[i]);
    rows[i].triangles = num(mesh.nominal_triangles);
  }
  try {
    const auto t = Clock::now();
    Scene scene = load_scene_with_model(s.scene_dir / ("cornell-" + mesh.base_scene + ".json"), model);
    const double load_seconds = seconds_since(t);
    scene.render.width = o.width;
    scene.render.height = o.height;
    scene.render.spp = o.spp;
    if (o.max_depth >= 0) scene.render.max_depth = o.max_depth;
    const double model_tris = num(model_triangles(scene));
    const GpuScene gpu = build_gpu_scene(scene);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      rows[i].triangles = model_tris;
      rows[i].load_seconds = load_seconds;
      auto update = [&](double f, double rate) {
        s.steps.update(0.6 * (static_cast<double>(i) + f) / rows.size(), rate, rows[i].accel);
      };
      measure_scaling_point(s, scene, gpu, s.scaling_accels[i], update, rows[i]);
    }
    if (o.raycast && !s.stop.load()) raycast_scaling(s, mesh, scene, gpu, rows);
  } catch (const Error& e) {
    for (ScalingRecord& r : rows) {
      r.status = "failed";
      r.note = e.what();
    }
  }
  s.results.scaling.insert(s.results.scaling.end(), rows.begin(), rows.end());
  s.steps.end();
  s.save();
}

}  // namespace

void apply_quick(BenchOptions& o) {
  o.quick = true;
  o.width = o.height = 64;
  o.spp = 8;
  o.budget_seconds = 4.0;
  o.scaling_budget_seconds = 2.0;
  o.diffuse_rays = 1 << 14;
  o.repeats = 1;
  o.brute_tests = 2e7;
}

BenchSettings settings_of(const RunOptions& o) {
  BenchSettings st;
  st.quick = o.quick;
  st.width = o.width;
  st.height = o.height;
  st.spp = o.spp;
  st.max_depth = -1;
  st.budget_seconds = o.budget_seconds;
  st.diffuse_rays = o.diffuse_rays;
  st.repeats = o.repeats;
  st.rounds = o.rounds;
  st.command = o.command;
  return st;
}

std::string nothing_measured(const BenchResults& r) {
  std::string first;
  auto look = [&](const auto& records) {
    for (const auto& rec : records) {
      if (rec.status != "failed") return true;
      if (first.empty()) first = rec.note;
    }
    return false;
  };
  if (look(r.runs) || look(r.raycast) || look(r.scaling)) return "";
  return first.empty() ? "no run was made" : first;
}

BenchResults run_bench(const BenchOptions& o, const std::atomic<bool>& stop, const BenchProgressFn& progress) {
  BenchSession session(o, stop, progress);
  run_table(session);
  raycast_table(session);
  if (session.scaling) {
    for (const ScalingMesh& mesh : scaling_meshes()) {
      if (stop.load()) break;
      run_scaling_mesh(session, mesh);
    }
  }
  session.save();
  return std::move(session.results);
}

}  // namespace ot::bench
