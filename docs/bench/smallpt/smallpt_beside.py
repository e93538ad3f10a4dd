#!/usr/bin/env python3
"""octrace beside smallpt's estimator on smallpt's scene (README.md beside this file).

Builds smallpt_estimator.cpp with smallpt's own flags (g++ -O3 -fopenmp), renders
scenes/smallpt.json with octrace and the same scene with the estimator, each with two
seeds at each sample count, and reports, per renderer and sample count N:
  seconds per sample   t / N (octrace's excludes its set-up, as its reports do);
  variance per sample  N * mean over pixels and channels of (I_seed1 - I_seed2)^2 / 2,
                       the variance of one N-sample estimate times N, unbiased for any
                       estimator and free of the references' own noise;
  efficiency           1 / (variance per sample * seconds per sample), and its ratio.
Also the agreement of the two renderers' means at the largest N (8x8 block medians), so
that a wrong scene or camera shows. Needs numpy (Debian's python3-numpy).
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(HERE.parent))
import adaptive_bound  # noqa: E402  (docs/bench/adaptive_bound.py: its PFM reader)


def read_pfm(path):
    return adaptive_bound.read_pfm(path).astype(np.float64)  # top row first


def block_agreement(a, b, block=8):
    h, w = (a.shape[0] // block) * block, (a.shape[1] // block) * block
    def means(x):
        return x[:h, :w].reshape(h // block, block, w // block, block, 3).mean(axis=(1, 3, 4))
    ma, mb = means(a), means(b)
    rel = np.abs(ma - mb) / np.maximum(0.5 * (ma + mb), 1e-3)
    return float(np.median(rel)), float(np.percentile(rel, 95)), float((ma - mb).sum() / mb.sum())


def run(cmd):
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, cmd))} failed ({done.returncode}): {done.stderr.strip()}")
    return done.stdout


def octrace_render(args, spp, seed, out):
    stats = out.with_suffix(".json")
    run([args.octrace, "render", ROOT / "scenes/smallpt.json", "--width", str(args.width), "--height",
         str(args.height), "--spp", str(spp), "--seed", str(seed), "--max-depth", str(args.max_depth),
         "--out", out, "--stats", stats, "-q"])
    return json.loads(stats.read_text())["seconds"], read_pfm(out)


def smallpt_render(args, exe, spp, seed, depth, out):
    seconds = float(run([exe, str(args.width), str(args.height), str(spp), str(seed), str(depth), out]))
    return seconds, read_pfm(out)


def measure(render, spp):
    (t1, a), (t2, b) = render(spp, 1), render(spp, 2)
    variance = spp * float(np.mean((a - b) ** 2) / 2)
    seconds = 0.5 * (t1 + t2) / spp
    return {"spp": spp, "seconds_per_sample": seconds, "variance_per_sample": variance,
            "efficiency": 1 / (variance * seconds), "mean_image": 0.5 * (a + b)}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--octrace", default=str(ROOT / "build/release/src/octrace"))
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=240)
    p.add_argument("--spp", type=int, nargs="+", default=[64, 256], help="multiples of 4")
    p.add_argument("--max-depth", type=int, default=8, help="octrace's and the estimator's (scenes/smallpt.json: 8)")
    p.add_argument("--unlimited", action="store_true", help="also the estimator without a depth limit, as smallpt")
    p.add_argument("--out", default="/tmp/smallpt-beside")
    p.add_argument("--json", help="write the figures here")
    p.add_argument("--check-agreement", type=float, metavar="MEDIAN",
                   help="exit 1 unless the means' block median differs by less than this (0.05: 5 %%)")
    args = p.parse_args()
    if any(n % 4 for n in args.spp):
        raise SystemExit("--spp: smallpt traces 2x2 subpixels, so each count must be a multiple of 4")
    work = pathlib.Path(args.out)
    work.mkdir(parents=True, exist_ok=True)
    exe = work / "smallpt_estimator"
    run(["g++", "-O3", "-fopenmp", "-o", exe, HERE / "smallpt_estimator.cpp"])

    rows = []
    renderers = [("octrace", lambda n, s: octrace_render(args, n, s, work / f"octrace-{n}-{s}.pfm")),
                 ("smallpt estimator", lambda n, s: smallpt_render(args, exe, n, s, args.max_depth,
                                                                    work / f"smallpt-{n}-{s}.pfm"))]
    if args.unlimited:
        renderers.append(("smallpt estimator, no depth limit",
                          lambda n, s: smallpt_render(args, exe, n, s, 0, work / f"smallpt-inf-{n}-{s}.pfm")))
    for n in args.spp:
        for name, render in renderers:
            rows.append(dict(measure(render, n), renderer=name))
    print(f"smallpt's scene at {args.width}x{args.height}, max depth {args.max_depth}; load "
          f"{os.getloadavg()[0]:.2f}")
    print("| renderer | spp | seconds per sample | variance per sample | efficiency | ratio to the estimator |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        base = next(b for b in rows if b["spp"] == r["spp"] and b["renderer"] == "smallpt estimator")
        print(f"| {r['renderer']} | {r['spp']} | {r['seconds_per_sample']:.4f} | {r['variance_per_sample']:.3f} | "
              f"{r['efficiency']:.3g} | {r['efficiency'] / base['efficiency']:.2f} |")
    n = max(args.spp)
    mine = next(r for r in rows if r["spp"] == n and r["renderer"] == "octrace")["mean_image"]
    theirs = next(r for r in rows if r["spp"] == n and r["renderer"] == "smallpt estimator")["mean_image"]
    median, p95, mean = block_agreement(mine, theirs)
    print(f"means at {n} spp, 8x8 blocks: median {100 * median:.2f} %, 95th percentile {100 * p95:.2f} %, "
          f"mean {100 * mean:+.2f} %")
    if args.json:
        for r in rows:
            del r["mean_image"]
        pathlib.Path(args.json).write_text(json.dumps({"rows": rows, "agreement": {
            "median": median, "p95": p95, "mean": mean}}, indent=1))
    if args.check_agreement is not None and not median < args.check_agreement:
        print(f"the renderers disagree: block median {median:.4f} >= {args.check_agreement}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
