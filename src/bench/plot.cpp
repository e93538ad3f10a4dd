#include "bench/plot.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "bench/run_process.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace ot::bench {
namespace {

namespace fs = std::filesystem;

bool has_matplotlib(const std::string& python) {
  const fs::path log = fs::temp_directory_path() / fmt::format("octrace-python-{}.log", getpid());
  int rc = run_logged({python, "-c", "import matplotlib"}, log);
  std::error_code ec;
  fs::remove(log, ec);
  return rc == 0;
}

}  // namespace

std::string find_plot_python() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("OCTRACE_PYTHON"); env && *env) candidates.push_back(env);
  candidates.push_back("/usr/bin/python3");
  candidates.push_back("python3");
  for (const std::string& p : candidates) {
    if (has_matplotlib(p)) return p;
  }
  throw Error(
      "the plots need Python 3 with matplotlib, and none was found (tried $OCTRACE_PYTHON, /usr/bin/python3, python3): "
      "install Debian's python3-matplotlib (scripts/install-deps.sh), or pass --no-plots");
}

std::vector<fs::path> draw_plots(const fs::path& dir, const std::string& python) {
  const fs::path script = dir / "plot_bench.py";
  write_atomically(script, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << plot_script();
    if (!out) throw Error(script.string(), "cannot write");
  });
  const fs::path log = dir / "plot.log";
  int rc = run_logged({python, fs::absolute(script).string(), fs::absolute(dir).string()}, log);
  if (rc != 0) {
    throw Error(script.string(),
                fmt::format("plotting failed (exit {}): {} (all of it in {})", rc, last_line(log), log.string()));
  }
  std::vector<fs::path> pngs;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("wrote ", 0) == 0) pngs.emplace_back(line.substr(6));
  }
  std::error_code ec;
  fs::remove(log, ec);
  return pngs;
}

const char* plot_script() {
  return R"PY(#!/usr/bin/env python3
"""Plots of octrace bench results (written by `octrace bench`, which runs it).

Usage: python3 plot_bench.py DIR   -- reads DIR/bench.json and DIR/sweep.json where present
and writes rays_vs_triangles.png, raycast_vs_triangles.png, speedup.png and sweep.png.
Needs matplotlib (Debian: python3-matplotlib).
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOR = {"none": "#7f7f7f", "octree": "#1f77b4", "bvh": "#d62728", "embree": "#2ca02c"}
NAME = {"none": "no accelerator", "octree": "octree", "bvh": "BVH", "embree": "Embree (CPU)"}


def ok(v):
    return isinstance(v, (int, float)) and not (isinstance(v, float) and math.isnan(v)) and v > 0


def machine(b):
    m, s = b["machine"], b["settings"]
    quick = " (--quick)" if s.get("quick") else ""
    return f'{m["gl_renderer"]}; {m["cpu_model"]}, {m["cores"]} threads; {s["width"]}x{s["height"]}{quick}'


def save(fig, d, name):
    path = os.path.join(d, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("wrote " + path)


def rays_vs_triangles(d, b):
    fig, ax = plt.subplots(figsize=(8, 5))
    drawn = False
    for acc in ("none", "octree", "bvh"):
        pts = sorted((r["scene_triangles"], r["rays_per_second"]) for r in b["scaling"]
                     if r["accel"] == acc and r["status"] == "measured" and ok(r["rays_per_second"]))
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "-o", color=COLOR[acc],
                    label=f"{NAME[acc]}: scaling series")
            drawn = True
        tab = [r for r in b["runs"] if r["accel"] == acc and r["status"] != "failed" and ok(r["rays_per_second"])]
        if tab:
            ax.scatter([r["triangles"] for r in tab], [r["rays_per_second"] for r in tab], marker="s", s=60,
                       facecolors="none", edgecolors=COLOR[acc], linewidths=1.5,
                       label=f"{NAME[acc]}: the thesis's scenes")
            drawn = True
    if not drawn:
        plt.close(fig)
        return
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("triangles in the scene")
    ax.set_ylabel("path tracing: rays that hit per second")
    ax.set_title("Rays per second against scene size\n" + machine(b), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, d, "rays_vs_triangles.png")


def raycast_vs_triangles(d, b):
    rows = [r for r in b["raycast"] if r["status"] == "measured" and ok(r["rays_per_second"])]
    if not rows:
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, rays in zip(axes, ("primary", "diffuse")):
        for tracer in ("none", "octree", "bvh", "embree"):
            line = sorted((r["triangles"], r["rays_per_second"]) for r in rows
                          if r["tracer"] == tracer and r["rays"] == rays and r["series"] == "scaling")
            if line:
                ax.plot([p[0] for p in line], [p[1] for p in line], "-o", color=COLOR[tracer],
                        label=f"{NAME[tracer]}: scaling series")
            table = [(r["triangles"], r["rays_per_second"]) for r in rows
                     if r["tracer"] == tracer and r["rays"] == rays and r["series"] == "table"]
            if table:
                ax.scatter([p[0] for p in table], [p[1] for p in table], marker="s", s=50, facecolors="none",
                           edgecolors=COLOR[tracer], linewidths=1.5, label=f"{NAME[tracer]}: the thesis's scenes")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("triangles in the scene")
        ax.set_title(f"{rays} rays, cast without shading", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("rays cast per second")
    fig.suptitle(machine(b), fontsize=9)
    save(fig, d, "raycast_vs_triangles.png")


def speedup(d, b):
    scenes = []
    for r in b["runs"]:
        if r["scene"] not in scenes:
            scenes.append(r["scene"])
    accels = [a for a in ("octree", "bvh") if any(r["accel"] == a and ok(r["speedup"]) for r in b["runs"])]
    if not scenes or not accels:
        return
    fig, ax = plt.subplots(figsize=(8, 4.5))
    width = 0.8 / len(accels)
    for k, acc in enumerate(accels):
        for i, s in enumerate(scenes):
            run = next((r for r in b["runs"] if r["scene"] == s and r["accel"] == acc), None)
            none = next((r for r in b["runs"] if r["scene"] == s and r["accel"] == "none"), None)
            if not run or not ok(run["speedup"]):
                continue
            budgeted = run["status"] == "estimated" or (none and none["status"] == "estimated")
            x = i + (k - (len(accels) - 1) / 2) * width
            ax.bar(x, run["speedup"], width, color=COLOR[acc], hatch="//" if budgeted else None,
                   edgecolor="white" if budgeted else COLOR[acc], label=NAME[acc] if i == 0 else None)
            ax.text(x, run["speedup"], f'{run["speedup"]:.0f}x' if run["speedup"] >= 10 else f'{run["speedup"]:.1f}x',
                    ha="center", va="bottom", fontsize=8)
    ax.set_xticks(range(len(scenes)))
    labels = []
    for s in scenes:
        r = next(r for r in b["runs"] if r["scene"] == s)
        t = r["model_triangles"]
        labels.append(f"{s}\n{int(t):,} triangles" if ok(t) else s)
    ax.set_xticklabels(labels)
    ax.set_yscale("log")
    ax.set_ylabel("speed-up over no accelerator (rays/s)")
    ax.set_title("Speed-up per scene (hatched: from runs stopped at their time budget)\n" + machine(b), fontsize=10)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, d, "speedup.png")


def sweep(d, s):
    pts = [p for p in s["points"] if p["status"] == "measured" and ok(p["rays_per_second"])]
    scenes = []
    for p in pts:
        if p["scene"] not in scenes:
            scenes.append(p["scene"])
    if not scenes:
        return
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 4), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        for depth in sorted({p["max_depth"] for p in pts if p["scene"] == scene}):
            line = sorted((p["leaf_size"], p["rays_per_second"]) for p in pts
                          if p["scene"] == scene and p["max_depth"] == depth)
            ax.plot([q[0] for q in line], [q[1] for q in line], "-o", label=f"depth limit {depth}")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("leaf limit (primitives)")
        ax.set_title(scene, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("path tracing: rays that hit per second")
    fig.suptitle("Octree parameter sweep; " + machine(s), fontsize=9)
    save(fig, d, "sweep.png")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_bench.py DIR")
    d = sys.argv[1]
    found = False
    if os.path.exists(os.path.join(d, "bench.json")):
        with open(os.path.join(d, "bench.json")) as f:
            b = json.load(f)
        rays_vs_triangles(d, b)
        raycast_vs_triangles(d, b)
        speedup(d, b)
        found = True
    if os.path.exists(os.path.join(d, "sweep.json")):
        with open(os.path.join(d, "sweep.json")) as f:
            sweep(d, json.load(f))
        found = True
    if not found:
        sys.exit(f"plot_bench.py: neither bench.json nor sweep.json in {d}")


main()
)PY";
}

}  // namespace ot::bench
