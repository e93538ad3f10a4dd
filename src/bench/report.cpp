// The bench's reports (bench/report.h): CSV and JSON from tables of columns, and table.md
// built section by section: bench_markdown calls bench_header, runs_table, scene_shares,
// raycast_section and scaling_section; the tables call a row function per record.
#include "bench/report.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "accel/accel.h"
#include "accel/ray_work.h"
#include "core/error.h"
#include "core/file.h"

namespace ot::bench {
namespace {

using json = nlohmann::ordered_json;

// NaN is null; whole numbers (counts) are written as integers.
json jnum(double v) {
  if (!has(v)) return json(nullptr);
  if (v == std::floor(v) && std::fabs(v) < 9e15) return json(static_cast<std::int64_t>(v));
  return json(v);
}

// A column of a CSV file and the JSON key of the same figure.
template <class R>
struct Column {
  const char* name;
  std::function<json(const R&)> get;
};

#define OT_STR(field)                                \
  Column<R> {                                        \
#field, [](const R& r) { return json(r.field); } \
  }
#define OT_NUM(field)                                \
  Column<R> {                                        \
#field, [](const R& r) { return jnum(r.field); } \
  }
#define OT_INT(field)                                \
  Column<R> {                                        \
#field, [](const R& r) { return json(r.field); } \
  }

const std::vector<Column<RunRecord>>& run_columns() {
  using R = RunRecord;
  static const std::vector<Column<R>> c = {
      OT_STR(scene),
      OT_STR(label),
      OT_STR(accel),
      OT_STR(status),
      OT_NUM(triangles),
      OT_NUM(model_triangles),
      OT_NUM(spheres),
      OT_INT(width),
      OT_INT(height),
      OT_INT(spp),
      OT_INT(max_depth),
      OT_INT(tile),
      OT_NUM(total_seconds),
      OT_NUM(ms_per_frame),
      OT_STR(estimate_basis),
      OT_NUM(estimate_by_work_seconds),
      OT_NUM(estimate_by_rays_seconds),
      OT_NUM(passes_done),
      OT_NUM(measured_seconds),
      OT_NUM(rays),
      OT_NUM(rays_hit),
      OT_NUM(rays_hit_per_pass),
      OT_NUM(rays_per_second),
      OT_INT(rounds),
      OT_NUM(slowest_rays_per_second),
      OT_NUM(speedup),
      OT_NUM(gpu_bytes),
      OT_NUM(gpu_memory_mb),
      OT_NUM(gpu_memory_used_mb),
      Column<R>{"accel_nodes", [](const R& r) { return jnum(r.nodes); }},
      Column<R>{"accel_leaves", [](const R& r) { return jnum(r.leaves); }},
      Column<R>{"accel_height", [](const R& r) { return jnum(r.height_levels); }},
      OT_NUM(accel_bytes),
      OT_NUM(build_seconds),
      OT_NUM(setup_seconds),
      OT_NUM(load_seconds),
      OT_STR(scene_file),
      OT_STR(note),
  };
  return c;
}

const std::vector<Column<ScalingRecord>>& scaling_columns() {
  using R = ScalingRecord;
  static const std::vector<Column<R>> c = {
      OT_STR(mesh),
      OT_STR(accel),
      OT_STR(status),
      OT_NUM(triangles),
      OT_NUM(scene_triangles),
      OT_NUM(load_seconds),
      OT_NUM(build_seconds),
      Column<R>{"accel_nodes", [](const R& r) { return jnum(r.nodes); }},
      Column<R>{"accel_height", [](const R& r) { return jnum(r.height_levels); }},
      OT_NUM(accel_bytes),
      OT_NUM(bytes_per_triangle),
      OT_NUM(gpu_bytes),
      OT_NUM(gpu_bytes_per_triangle),
      OT_NUM(passes_done),
      OT_NUM(render_seconds),
      OT_NUM(rays_per_second),
      OT_NUM(primary_rays_per_second),
      OT_NUM(diffuse_rays_per_second),
      OT_STR(model_file),
      OT_STR(note),
  };
  return c;
}

const std::vector<Column<RaycastRecord>>& raycast_columns() {
  using R = RaycastRecord;
  static const std::vector<Column<R>> c = {
      OT_STR(series),    OT_STR(scene),         OT_STR(rays),          OT_STR(tracer),        OT_STR(status),
      OT_NUM(triangles), OT_NUM(count),         OT_NUM(stride),        OT_NUM(seconds),       OT_NUM(rays_per_second),
      OT_NUM(rays_hit),  OT_NUM(over_embree),   OT_NUM(agreement),     OT_NUM(build_seconds), OT_NUM(bytes),
      OT_NUM(work_rays), OT_NUM(steps_per_ray), OT_NUM(tests_per_ray), OT_NUM(busy_steps),    OT_NUM(busy_tests),
      OT_STR(note),
  };
  return c;
}

const std::vector<Column<SweepRecord>>& sweep_columns() {
  using R = SweepRecord;
  static const std::vector<Column<R>> c = {
      OT_STR(scene),
      OT_INT(leaf_size),
      OT_INT(max_depth),
      OT_STR(status),
      OT_NUM(triangles),
      Column<R>{"accel_nodes", [](const R& r) { return jnum(r.nodes); }},
      Column<R>{"accel_leaves", [](const R& r) { return jnum(r.leaves); }},
      Column<R>{"accel_height", [](const R& r) { return jnum(r.height_levels); }},
      OT_NUM(references),
      OT_NUM(max_leaf),
      OT_NUM(accel_bytes),
      OT_NUM(build_seconds),
      OT_NUM(passes_done),
      OT_NUM(render_seconds),
      OT_NUM(rays_per_second),
      OT_NUM(primary_rays_per_second),
      OT_NUM(diffuse_rays_per_second),
      OT_INT(rounds),
      OT_STR(note),
  };
  return c;
}

#undef OT_STR
#undef OT_NUM
#undef OT_INT

template <class R>
json rows_json(const std::vector<R>& rows, const std::vector<Column<R>>& columns) {
  json a = json::array();
  for (const R& r : rows) {
    json o = json::object();
    for (const Column<R>& c : columns) o[c.name] = c.get(r);
    a.push_back(o);
  }
  return a;
}

std::string csv_value(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get<std::string>());
  if (v.is_number_float()) return fmt::format("{:.10g}", v.get<double>());
  return v.dump();
}

template <class R>
std::string rows_csv(const std::vector<R>& rows, const std::vector<Column<R>>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) out += ',';
    out += columns[i].name;
  }
  out += '\n';
  for (const R& r : rows) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i > 0) out += ',';
      out += csv_value(columns[i].get(r));
    }
    out += '\n';
  }
  return out;
}

json machine_json(const MachineInfo& m) {
  json j;
  j["gl_renderer"] = m.gl_renderer;
  j["gl_vendor"] = m.gl_vendor;
  j["gl_version"] = m.gl_version;
  j["egl_display"] = m.egl_display;
  j["cpu_model"] = m.cpu_model;
  j["cores"] = m.cores;
  j["memory_bytes"] = m.memory_bytes;
  j["os"] = m.os;
  j["gpu_memory_source"] = m.gpu_memory_source.empty() ? json(nullptr) : json(m.gpu_memory_source);
  j["gpu_total_mb"] = m.gpu_total_mb ? json(*m.gpu_total_mb) : json(nullptr);
  j["started"] = m.started;
  j["finished"] = m.finished;
  j["load_average_start"] = m.load_start;
  j["load_average_end"] = m.load_end;
  return j;
}

json settings_json(const BenchSettings& s) {
  json j;
  j["quick"] = s.quick;
  j["width"] = s.width;
  j["height"] = s.height;
  j["spp"] = s.spp;
  j["max_depth"] = s.max_depth >= 0 ? json(s.max_depth) : json("scene");
  j["budget_seconds"] = s.budget_seconds;
  j["scaling_budget_seconds"] = s.scaling_budget_seconds;
  j["diffuse_rays"] = s.diffuse_rays;
  j["repeats"] = s.repeats;
  j["brute_force_tests"] = s.brute_tests;
  j["rounds"] = s.rounds;
  j["octree_params"] = s.octree_params;
  j["bvh_params"] = s.bvh_params;
  j["command"] = s.command;
  return j;
}

void write_text(const std::filesystem::path& file, const std::string& text) { write_text_atomically(file, text); }

// Markdown helpers. Figures are rounded for reading; the CSV and JSON files hold them whole.
std::string fixed(double v, int digits) { return has(v) ? fmt::format("{:.{}f}", v, digits) : "–"; }

// One decimal below 1000, thousands separated above.
std::string readable(double v) { return has(v) && std::fabs(v) >= 1000.0 ? thousands(v) : fixed(v, 1); }

// " (3.2 days)" for spans of over an hour, so that estimates of brute force read easily.
std::string span(double seconds) {
  if (!has(seconds) || seconds < 3600.0) return "";
  if (seconds < 86400.0 * 2) return fmt::format(" ({:.1f} h)", seconds / 3600.0);
  if (seconds < 86400.0 * 365 * 2) return fmt::format(" ({:.0f} days)", seconds / 86400.0);
  return fmt::format(" ({:.0f} years)", seconds / (86400.0 * 365.25));
}

std::string accel_title(const std::string& a) {
  if (a == "none") return "no accelerator";
  if (a == "bvh") return "BVH";
  return a;
}

std::string machine_markdown(const MachineInfo& m, const std::string& version) {
  std::string s;
  s += fmt::format("- GPU (GL_RENDERER): {}; vendor {}; OpenGL {}; EGL: {}\n", m.gl_renderer, m.gl_vendor, m.gl_version,
                   m.egl_display);
  s += fmt::format("- CPU: {}, {} hardware threads; memory {:.1f} GB; {}\n", m.cpu_model, m.cores,
                   static_cast<double>(m.memory_bytes) / 1e9, m.os);
  s += fmt::format("- GPU memory from the driver: {}\n",
                   m.gpu_memory_source.empty() ? "not available (neither GL_NVX_gpu_memory_info nor GL_ATI_meminfo)"
                                               : m.gpu_memory_source);
  s += fmt::format("- Run: {} to {}; load average (1, 5, 15 min) {} at the start, {} at the end; octrace {}\n",
                   m.started, m.finished, m.load_start, m.load_end, version);
  return s;
}

// Numbered notes under a table.
class Notes {
public:
  std::string mark(const std::string& note) {
    for (std::size_t i = 0; i < notes_.size(); ++i) {
      if (notes_[i] == note) return fmt::format(" [{}]", i + 1);
    }
    notes_.push_back(note);
    return fmt::format(" [{}]", notes_.size());
  }
  std::string list() const {
    std::string s;
    for (std::size_t i = 0; i < notes_.size(); ++i) s += fmt::format("{}. {}\n", i + 1, notes_[i]);
    return s.empty() ? s : "\n" + s;
  }

private:
  std::vector<std::string> notes_;
};

// The thesis's scenes' ray casting as speed-ups over brute force: on the GPU, and by the
// traversal's C++ mirror on one CPU thread. Empty without both brute-force rows of a pair.
std::string raycast_speedups(const std::vector<RaycastRecord>& rows) {
  auto rate = [&](const std::string& scene, const std::string& rays, const std::string& tracer) {
    for (const RaycastRecord& c : rows) {
      if (c.series == "table" && c.scene == scene && c.rays == rays && c.tracer == tracer && c.status == "measured")
        return c.rays_per_second;
    }
    return kNone;
  };
  auto ratio = [&](const std::string& scene, const std::string& rays, const std::string& tracer,
                   const std::string& base) {
    double a = rate(scene, rays, tracer), b = rate(scene, rays, base);
    return has(a) && has(b) && b > 0.0 ? fmt::format("{:.1f}×", a / b) : std::string("–");
  };
  std::string table;
  for (const RaycastRecord& c : rows) {
    if (c.series != "table" || c.tracer != "none-cpu" || !has(rate(c.scene, c.rays, "none"))) continue;
    table += fmt::format("| {} | {} | {} | {} | {} | {} |\n", c.scene, c.rays, ratio(c.scene, c.rays, "octree", "none"),
                         ratio(c.scene, c.rays, "octree-cpu", "none-cpu"), ratio(c.scene, c.rays, "bvh", "none"),
                         ratio(c.scene, c.rays, "bvh-cpu", "none-cpu"));
  }
  if (table.empty()) return "";
  return "\nThe same as speed-ups, rays per second over brute force's on the same tracer: on the GPU, and on one "
         "CPU thread (-cpu) by the same traversal code.\n\n"
         "| scene | rays | octree, GPU | octree, 1 CPU thread | BVH, GPU | BVH, 1 CPU thread |\n"
         "|---|---|---|---|---|---|\n" +
         table;
}

// The thesis's path-tracing rays per second with its octree (Table 6.2 of
// ../shared/THESIS.md: GTX 950, 600x600), for its shares beside octrace's.
double thesis_octree_rays_per_second(const std::string& scene) {
  if (scene == "bunny") return 13098125.0;
  if (scene == "deer") return 13393461.0;
  if (scene == "hubble") return 11993942.0;
  if (scene == "dragon") return 9979000.0;
  return kNone;
}

// Each scene's path-tracing rays per second as a share of the first scene's, with the same
// accelerator: how the rate holds up as the triangles grow (the target: the dragon keeps
// half the bunny's with the octree; the thesis kept 76 %). Empty with fewer than two scenes.
std::string scene_shares(const std::vector<RunRecord>& runs) {
  const std::vector<std::string> accels = {"octree", "bvh", "none"};
  auto rate = [&](const std::string& scene, const std::string& accel) {
    for (const RunRecord& run : runs) {
      if (run.scene == scene && run.accel == accel && run.status != "failed") return run.rays_per_second;
    }
    return kNone;
  };
  auto share = [](double v, double base) {
    if (!has(v) || !has(base) || base <= 0.0) return std::string("–");
    double pct = 100.0 * v / base;
    return pct < 10.0 ? fmt::format("{:.2g} %", pct) : fmt::format("{:.0f} %", pct);
  };
  std::vector<const RunRecord*> scenes;  // the first run of each scene, in the table's order
  for (const RunRecord& run : runs) {
    if (scenes.empty() || scenes.back()->scene != run.scene) scenes.push_back(&run);
  }
  if (scenes.size() < 2) return "";
  const std::string& first = scenes.front()->scene;
  const bool thesis = has(thesis_octree_rays_per_second(first));
  std::string s = fmt::format(
      "\n## Rays per second as the scenes grow\n\nEach scene's path-tracing rays per second as a share of the {}'s, "
      "with the same accelerator{}.\n\n",
      first, thesis ? "; the thesis's are its octree's on its GPU (Table 6.2)" : "");
  s += thesis ? "| scene | triangles | octree | BVH | no accelerator | thesis, octree |\n|---|---|---|---|---|---|\n"
              : "| scene | triangles | octree | BVH | no accelerator |\n|---|---|---|---|---|\n";
  for (const RunRecord* run : scenes) {
    s += fmt::format("| {} | {} |", run->label, thousands(run->model_triangles));
    for (const std::string& a : accels) s += fmt::format(" {} |", share(rate(run->scene, a), rate(first, a)));
    if (thesis)
      s += fmt::format(" {} |", share(thesis_octree_rays_per_second(run->scene), thesis_octree_rays_per_second(first)));
    s += "\n";
  }
  return s;
}

// The -cpu rows' work per ray: what a structure saves in tests, what it costs in steps,
// and how much of it SIMD lanes in lock step keep. Empty without counted rows.
std::string raycast_work(const std::vector<RaycastRecord>& rows) {
  std::string table;
  for (const RaycastRecord& c : rows) {
    if (c.status != "measured" || !has(c.tests_per_ray)) continue;
    const bool steps = c.steps_per_ray > 0.0;  // brute force takes none
    table += fmt::format("| {} | {} | {} | {} | {} | {:.2f} | {} | {:.0f} % |\n", c.series, c.scene, c.rays,
                         c.tracer.substr(0, c.tracer.size() - (c.tracer.ends_with("-cpu") ? 4 : 0)),
                         steps ? fmt::format("{:.2f}", c.steps_per_ray) : "–", c.tests_per_ray,
                         steps ? fmt::format("{:.0f} %", 100.0 * c.busy_steps) : "–", 100.0 * c.busy_tests);
  }
  if (table.empty()) return "";
  return fmt::format(
             "\nWork per ray, counted by the C++ mirror on groups of {0} consecutive rays spread over each "
             "set (at most {1} rays): node steps (an octree child or a BVH node visited) and primitive tests, "
             "and the share of lane slots that do work when {0} consecutive rays run in lock step, as "
             "llvmpipe's SIMD lanes run them (the octree's while-while loop round by round, the BVH's loop "
             "node by node): the rest are lanes waiting for the slowest ray of their group.\n\n",
             kWorkLanes, thousands(static_cast<double>(kWorkRays))) +
         "| series | scene | rays | tracer | steps/ray | tests/ray | busy step slots | busy test slots |\n"
         "|---|---|---|---|---|---|---|---|\n" +
         table;
}

// table.md's title, command line, machine and settings.
std::string bench_header(const BenchResults& r) {
  const BenchSettings& st = r.settings;
  std::string s;
  s += "# octrace bench\n\n";
  s += fmt::format("`{}`\n\n", st.command);
  s += machine_markdown(r.machine, r.octrace_version);
  s += fmt::format(
      "- Settings: {}×{} pixels, {} samples per pixel (frames), max depth {}; a budget of {} per run{}{}; octree {}, "
      "BVH {}\n\n",
      st.width, st.height, st.spp, st.max_depth >= 0 ? std::to_string(st.max_depth) : "as in the scene",
      st.budget_seconds > 0.0 ? fmt::format("{:.0f} s", st.budget_seconds) : "none", st.quick ? " (--quick)" : "",
      st.rounds > 1 ? fmt::format("; the table measured in {} rounds, each run keeping its fastest", st.rounds) : "",
      st.octree_params, st.bvh_params);
  return s;
}

// One row of Table 6.2; `first` for a scene's first run, which names the scene.
std::string run_row(const RunRecord& run, bool first, Notes& notes) {
  std::string tris = first ? thousands(run.model_triangles) : "";
  if (first && has(run.triangles)) tris += fmt::format(" ({} in all)", thousands(run.triangles));
  if (run.status == "failed") {
    return fmt::format("| {} | {} | {} | failed{} | – | – | – | – | – | – | – |\n", first ? run.label : "", tris,
                       accel_title(run.accel), notes.mark(run.note));
  }
  const bool est = run.status == "estimated";
  std::string mark = est ? notes.mark(run.note) : "";
  double gpu_mb = has(run.gpu_memory_used_mb) ? run.gpu_memory_used_mb : run.gpu_memory_mb;
  return fmt::format("| {} | {} | {} | {}{}{}{} | {}{} | {} | {} | {} | {} | {}{} | {} |\n", first ? run.label : "",
                     tris, accel_title(run.accel), est ? "≈ " : "", readable(run.total_seconds),
                     span(run.total_seconds), mark, est ? "≈ " : "", readable(run.ms_per_frame), fixed(gpu_mb, 0),
                     fixed(run.gpu_bytes / 1e6, 2), has(run.nodes) ? thousands(run.nodes) : "–",
                     has(run.height_levels) ? thousands(run.height_levels) : "–", thousands(run.rays_per_second),
                     est ? " (measured)" : "", has(run.speedup) ? fmt::format("{:.1f}×", run.speedup) : "–");
}

// Table 6.2 of the thesis, reproduced: a row per run, the notes under it.
std::string runs_table(const std::vector<RunRecord>& runs) {
  std::string s;
  s += "## Table 6.2, reproduced\n\n";
  s += "Rays per second count every ray that found a hit (camera, bounce and shadow rays), as the thesis counts them; "
       "one frame is one sample per pixel. Figures marked ≈ are estimates: the run was stopped at its time budget and "
       "extrapolated (the notes say from what). GPU memory is the driver's account (device-wide with "
       "GL_NVX_gpu_memory_info, the run's own allocation with GL_ATI_meminfo; – where the driver has neither); octrace "
       "buffers are the exact bytes of octrace's own buffers (geometry, accelerator, accumulation, counters).\n\n";
  s += "| scene | triangles | variant | total time [s] | ms per frame | GPU memory [MB] | octrace buffers [MB] | nodes "
       "| "
       "height | rays/s | speed-up |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  Notes notes;
  std::string last_scene;
  for (const RunRecord& run : runs) {
    const bool first = run.scene != last_scene;
    last_scene = run.scene;
    s += run_row(run, first, notes);
  }
  s += notes.list();
  return s;
}

// One row of the ray-casting table.
std::string raycast_row(const RaycastRecord& c, Notes& notes) {
  if (c.status == "failed") {
    return fmt::format("| {} | {} | {} | {} | {} | failed{} | – | – | – | – | – |\n", c.series, c.scene,
                       thousands(c.triangles), c.rays, c.tracer, notes.mark(c.note));
  }
  return fmt::format("| {} | {} | {} | {} | {} | {}{} | {} | {} | {} | {} | {} |\n", c.series, c.scene,
                     thousands(c.triangles), c.rays, c.tracer, thousands(c.count),
                     has(c.stride) && c.stride > 1 ? fmt::format(" (1 in {})", thousands(c.stride)) : "",
                     thousands(c.rays_per_second), has(c.over_embree) ? fmt::format("{:.3g}", c.over_embree) : "–",
                     has(c.agreement) ? fmt::format("{:.3f} %", c.agreement * 100.0) : "–",
                     fixed(c.build_seconds * 1e3, 1), thousands(c.bytes));
}

// Ray casting alone: the table of ray sets and tracers, then its speed-ups and work per ray.
std::string raycast_section(const BenchResults& r) {
  const BenchSettings& st = r.settings;
  std::string s;
  s += "\n## Ray casting alone\n\n";
  s += fmt::format(
      "Fixed, seeded ray sets traced without shading, as `octrace raycast` does: camera rays through every pixel "
      "({}×{}) and {} rays leaving random surface points in cosine-distributed directions. Rays per second count "
      "every ray cast. Embree ({}) traces the same rays on the CPU with all cores; \"vs Embree\" is the GPU's rays "
      "per second over Embree's; \"same hit\" is the share of rays whose hit primitive equals the reference's "
      "(Embree where present, else the octree). Tracers ending in -cpu run the traversal's C++ mirror (the very "
      "GLSL source, compiled for the CPU) on one CPU thread, one ray after the other: what the structure buys "
      "without SIMD lanes that wait for each other.\n\n",
      st.width, st.height, st.diffuse_rays, r.embree);
  s += "| series | scene | triangles | rays | tracer | rays cast | rays/s | vs Embree | same hit | build [ms] | "
       "bytes |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  Notes notes;
  for (const RaycastRecord& c : r.raycast) s += raycast_row(c, notes);
  s += notes.list();
  s += raycast_speedups(r.raycast);
  s += raycast_work(r.raycast);
  return s;
}

// One point of the scaling series.
std::string scaling_row(const ScalingRecord& p, Notes& notes) {
  if (p.status == "failed") {
    return fmt::format("| {} | {} | {} | failed{} | – | – | – | – | – | – | – | – |\n", p.mesh, thousands(p.triangles),
                       accel_title(p.accel), notes.mark(p.note));
  }
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", p.mesh, thousands(p.triangles),
                     accel_title(p.accel), fixed(p.load_seconds, 2), fixed(p.build_seconds * 1e3, 1),
                     thousands(p.nodes), thousands(p.height_levels), fixed(p.bytes_per_triangle, 1),
                     fixed(p.gpu_bytes_per_triangle, 1), thousands(p.rays_per_second),
                     thousands(p.primary_rays_per_second), thousands(p.diffuse_rays_per_second));
}

// The scaling series: a row per model size and accelerator, the notes under it.
std::string scaling_section(const BenchResults& r) {
  const BenchSettings& st = r.settings;
  std::string s;
  s += "\n## Scaling series\n\n";
  s += fmt::format(
      "The dragon's Cornell box with the dragon at five resolutions, and the bunny's with the closed bunny "
      "subdivided twice (Loop) to 1.1 million triangles; path tracing for a budget of {:.0f} s per point at {}×{}. "
      "Bytes per triangle: the accelerator's nodes and indices (\"accel\"), and the scene's GPU buffers "
      "(\"GPU\": triangles, normals, materials, lights and the accelerator; the image's accumulation buffer "
      "left out). Build time: the faster of two builds.\n\n",
      st.scaling_budget_seconds, st.width, st.height);
  s += "| model | triangles | accelerator | load [s] | build [ms] | nodes | height | accel B/tri | GPU B/tri | "
       "path tracing rays/s | primary rays/s | diffuse rays/s |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  Notes notes;
  for (const ScalingRecord& p : r.scaling) s += scaling_row(p, notes);
  s += notes.list();
  return s;
}

}  // namespace

void prepare_out_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) throw Error(dir.string(), "cannot create the output folder");
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string thousands(double v) {
  if (!has(v)) return "–";
  const bool negative = v < 0.0;
  std::string digits = fmt::format("{:.0f}", negative ? -v : v);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return negative ? "-" + out : out;
}

std::string runs_csv(const std::vector<RunRecord>& runs) { return rows_csv(runs, run_columns()); }
std::string scaling_csv(const std::vector<ScalingRecord>& p) { return rows_csv(p, scaling_columns()); }
std::string raycast_csv(const std::vector<RaycastRecord>& rows) { return rows_csv(rows, raycast_columns()); }
std::string sweep_csv(const std::vector<SweepRecord>& p) { return rows_csv(p, sweep_columns()); }

std::string bench_json(const BenchResults& r) {
  json j;
  j["octrace"] = r.octrace_version;
  j["machine"] = machine_json(r.machine);
  j["settings"] = settings_json(r.settings);
  j["embree"] = r.embree;
  j["embree_threads"] = r.embree_threads;
  j["wall_seconds"] = r.wall_seconds;
  j["runs"] = rows_json(r.runs, run_columns());
  j["raycast"] = rows_json(r.raycast, raycast_columns());
  j["scaling"] = rows_json(r.scaling, scaling_columns());
  return j.dump(2) + "\n";
}

std::string sweep_json(const SweepResults& r) {
  json j;
  j["octrace"] = r.octrace_version;
  j["machine"] = machine_json(r.machine);
  j["settings"] = settings_json(r.settings);
  j["leaf_sizes"] = r.leaf_sizes;
  j["max_depths"] = r.max_depths;
  j["wall_seconds"] = r.wall_seconds;
  j["points"] = rows_json(r.points, sweep_columns());
  return j.dump(2) + "\n";
}

std::string bench_markdown(const BenchResults& r) {
  std::string s = bench_header(r);
  s += runs_table(r.runs);
  s += scene_shares(r.runs);
  if (!r.raycast.empty()) s += raycast_section(r);
  if (!r.scaling.empty()) s += scaling_section(r);
  s += fmt::format("\nThe benchmark took {}s in all. Every figure, unrounded, is in bench.json and the CSV files.\n",
                   fixed(r.wall_seconds, 0));
  return s;
}

std::string sweep_markdown(const SweepResults& r) {
  const BenchSettings& st = r.settings;
  std::string s;
  s += "# octrace bench --sweep-octree\n\n";
  s += fmt::format("`{}`\n\n", st.command);
  s += machine_markdown(r.machine, r.octrace_version);
  s += fmt::format(
      "- Path tracing at {}×{} for {:.0f} s per point (rays that hit per second); ray casting of the camera rays and "
      "{} diffuse rays (rays cast per second); the grid measured in {} round(s), each point keeping its "
      "best figures (the fastest rays per second, the fastest of the builds)\n\n",
      st.width, st.height, st.budget_seconds, st.diffuse_rays, st.rounds);
  std::map<std::string, const SweepRecord*> best;
  for (const SweepRecord& p : r.points) {
    if (p.status != "measured") continue;
    const SweepRecord*& b = best[p.scene];
    if (!b || p.rays_per_second > b->rays_per_second) b = &p;
  }
  const OctreeParams defaults;
  s +=
      "| scene | leaf limit | depth limit | nodes | height | max leaf | bytes/tri | build [ms] | path tracing rays/s | "
      "primary rays/s | diffuse rays/s |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  Notes notes;
  for (const SweepRecord& p : r.points) {
    if (p.status != "measured") {
      s += fmt::format("| {} | {} | {} | failed{} | – | – | – | – | – | – | – |\n", p.scene, p.leaf_size, p.max_depth,
                       notes.mark(p.note));
      continue;
    }
    const bool top = best[p.scene] == &p;
    const bool is_default = p.leaf_size == defaults.leaf_size && p.max_depth == defaults.max_depth;
    s += fmt::format("| {} | {}{} | {} | {} | {} | {} | {} | {} | {}{}{} | {} | {} |\n", p.scene, p.leaf_size,
                     is_default ? " (default)" : "", p.max_depth, thousands(p.nodes), thousands(p.height_levels),
                     thousands(p.max_leaf), fixed(p.accel_bytes / p.triangles, 1), fixed(p.build_seconds * 1e3, 1),
                     top ? "**" : "", thousands(p.rays_per_second), top ? "**" : "",
                     thousands(p.primary_rays_per_second), thousands(p.diffuse_rays_per_second));
  }
  s += notes.list();
  s += fmt::format(
      "\nBold: the fastest path tracing per scene. \"(default)\": octrace's defaults (leaf limit {}, depth "
      "limit {}; accel/accel.h).\n",
      defaults.leaf_size, defaults.max_depth);
  s += fmt::format("\nThe sweep took {}s in all.\n", fixed(r.wall_seconds, 0));
  return s;
}

void write_bench_reports(const std::filesystem::path& dir, const BenchResults& r) {
  prepare_out_dir(dir);
  write_text(dir / "bench.json", bench_json(r));
  write_text(dir / "table.md", bench_markdown(r));
  write_text(dir / "runs.csv", runs_csv(r.runs));
  write_text(dir / "raycast.csv", raycast_csv(r.raycast));
  write_text(dir / "scaling.csv", scaling_csv(r.scaling));
}

void write_sweep_reports(const std::filesystem::path& dir, const SweepResults& r) {
  prepare_out_dir(dir);
  write_text(dir / "sweep.json", sweep_json(r));
  write_text(dir / "sweep.md", sweep_markdown(r));
  write_text(dir / "sweep.csv", sweep_csv(r.points));
}

}  // namespace ot::bench
