#!/usr/bin/python3
"""How much any adaptive sampler could save on a scene, measured on renders of it.

Usage: docs/bench/adaptive_bound.py RENDER.pfm ... (at least 4 renders of the same scene,
size and spp, with different --seed values; octrace writes PFM with --out X.pfm)

relMSE is the mean over pixels of e_i / n_i, where e_i is pixel i's relative variance per
sample (its variance over (value^2 + 0.01), the bench's relMSE) and n_i its samples. With
N samples per pixel on average, uniform sampling gives mean(e) / N. The best any
allocation of the same samples can do (n_i proportional to sqrt(e_i), by Cauchy-Schwarz)
is mean(sqrt(e))^2 / N. Their ratio, mean(e) / mean(sqrt(e))^2 >= 1, is the most that
adaptive sampling can cut relMSE at equal samples, or the samples at equal relMSE, if each
pixel's error falls as 1 / n. A noise threshold that stops every pixel at the same error
makes n_i = N e_i / mean(e) instead, whose relMSE mean(e_i / n_i) = mean(e) / N is uniform
sampling's: at best no gain, before the minimum of samples and the estimates' noise.

The variances come from the spread of the renders at each pixel, so the oracle bound is
itself a little optimistic (noise in e_i looks like variation between pixels). The script
also reports a realisable figure: the allocation chosen from the first half of the renders
and scored on the second half, which a sampler that knew only that much would get, with
every pixel given at least 1/16 of the mean first (as Cycles' minimum of samples does).
"""
import sys

import numpy as np


def read_pfm(path):
    with open(path, "rb") as f:
        if f.readline().strip() != b"PF":
            raise ValueError(f"{path}: not a colour PFM file")
        width, height = (int(x) for x in f.readline().split())
        scale = float(f.readline())
        data = np.fromfile(f, dtype="<f4" if scale < 0 else ">f4", count=width * height * 3)
    if data.size != width * height * 3:
        raise ValueError(f"{path}: truncated PFM file")
    return data.reshape(height, width, 3)[::-1]


def relative_variance(renders, mean):
    """Per pixel: each channel's variance across the renders over (mean^2 + 0.01), averaged
    over the channels (the bench's relMSE weights)."""
    return (renders.var(axis=0, ddof=1) / (mean**2 + 0.01)).mean(axis=-1)


def oracle_gain(e):
    """mean(e) / mean(sqrt(e))^2: relMSE of uniform sampling over that of the best allocation."""
    return float(e.mean() / np.sqrt(e).mean() ** 2)


def allocation_gain(e_choose, e_score, power, floor=1.0 / 16.0):
    """Uniform sampling's relMSE over that of an allocation scored on e_score (the same mean
    number of samples): every pixel first takes `floor` of the mean (as a minimum of samples
    does), the rest goes in proportion to e_choose^power."""
    share = e_choose**power
    n = floor + (1.0 - floor) * share / max(float(share.mean()), 1e-300)
    return float(e_score.mean() / (e_score / n).mean())


def report(renders):
    mean = renders.mean(axis=0)
    e = relative_variance(renders, mean)
    half = len(renders) // 2
    e_a = relative_variance(renders[:half], mean)
    e_b = relative_variance(renders[half:], mean)
    return {
        "renders": len(renders),
        "oracle_gain": oracle_gain(e),
        "realised_gain_sqrt": allocation_gain(e_a, e_b, 0.5),
        "realised_gain_equal_error": allocation_gain(e_a, e_b, 1.0),
        "share_of_relmse_in_worst_1pct": float(np.sort(e.ravel())[::-1][: max(1, e.size // 100)].sum() / e.sum()),
    }


def main(paths):
    if len(paths) < 4:
        sys.exit("adaptive_bound.py: error: give at least 4 renders (different seeds) of one scene")
    try:
        images = [read_pfm(p) for p in paths]
    except (OSError, ValueError) as err:
        sys.exit(f"adaptive_bound.py: error: {err}")
    if any(im.shape != images[0].shape for im in images):
        sys.exit("adaptive_bound.py: error: the renders differ in size")
    r = report(np.stack(images).astype(np.float64))
    print(f"renders: {r['renders']}")
    print(f"oracle gain (samples in proportion to sqrt of each pixel's error): {r['oracle_gain']:.3f}")
    print(f"realised from half the renders, scored on the other half: {r['realised_gain_sqrt']:.3f}")
    print(f"the same pixel error everywhere (what a noise threshold aims at): {r['realised_gain_equal_error']:.3f}")
    print(f"share of relMSE in the worst 1 % of pixels: {r['share_of_relmse_in_worst_1pct']:.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
