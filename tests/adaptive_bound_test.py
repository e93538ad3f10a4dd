#!/usr/bin/python3
"""Tests of docs/bench/adaptive_bound.py, the bound on what adaptive sampling can save,
against allocations worked out by hand and against noise drawn with known variances. Run by
CTest with ROOT (the source tree) set."""
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

SCRIPT = os.path.join(os.environ.get("ROOT", os.path.join(os.path.dirname(__file__), "..")), "docs", "bench",
                      "adaptive_bound.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import adaptive_bound as ab  # noqa: E402


def write_pfm(path, rgb):
    h, w, _ = rgb.shape
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        rgb[::-1].astype("<f4").tofile(f)


class Gains(unittest.TestCase):
    def test_equal_errors_leave_nothing_to_gain(self):
        e = np.full((8, 8), 3e-4)
        self.assertAlmostEqual(ab.oracle_gain(e), 1.0, places=12)
        self.assertAlmostEqual(ab.allocation_gain(e, e, 0.5), 1.0, places=12)

    def test_two_classes_by_hand(self):
        # Half the pixels have error 1, half 9 per sample: uniform gives mean 5; the best
        # allocation (n proportional to sqrt e: 1 and 3, mean 2) gives mean(sqrt e)^2 = 4.
        e = np.array([1.0, 9.0] * 8)
        self.assertAlmostEqual(ab.oracle_gain(e), 5.0 / 4.0, places=12)
        self.assertAlmostEqual(ab.allocation_gain(e, e, 0.5, floor=0.0), 5.0 / 4.0, places=12)

    def test_the_same_error_everywhere_is_uniform_sampling(self):
        # n proportional to e: relMSE mean(e / n) = mean(e), whatever the spread of e.
        e = np.array([1.0, 9.0, 0.25, 4.0])
        self.assertAlmostEqual(ab.allocation_gain(e, e, 1.0, floor=0.0), 1.0, places=12)

    def test_the_floor_goes_to_every_pixel_first(self):
        # With a floor of 1/2: n = 1/2 + 1/2 * share / mean(share); pixels of error 0 and 8
        # get 1/2 and 3/2, so relMSE = (0 / 0.5 + 8 / 1.5) / 2 against uniform's 4.
        e = np.array([0.0, 8.0])
        self.assertAlmostEqual(ab.allocation_gain(e, e, 1.0, floor=0.5), 4.0 / (8.0 / 3.0), places=12)


class Renders(unittest.TestCase):
    def test_variance_estimate_from_seeded_renders(self):
        # 64 renders of a grey image with per-pixel noise of known sigma: the relative variance
        # is sigma^2 / (mean^2 + 0.01) to within its sampling error (about 18 % at 64 renders).
        rng = np.random.default_rng(7)
        mean, sigma = 0.5, np.array([[0.01, 0.04]])
        renders = mean + sigma[None, :, :, None] * rng.standard_normal((64, 1, 2, 3))
        e = ab.relative_variance(renders, renders.mean(axis=0))
        expected = sigma**2 / (mean**2 + 0.01)
        np.testing.assert_allclose(e, expected, rtol=0.3)

    def test_command_line_reads_pfm_and_refuses_bad_input(self):
        rng = np.random.default_rng(3)
        with tempfile.TemporaryDirectory() as d:
            paths = []
            for k in range(4):
                p = os.path.join(d, f"r{k}.pfm")
                write_pfm(p, 0.5 + 0.01 * rng.standard_normal((4, 6, 3)))
                paths.append(p)
            out = subprocess.run([sys.executable, SCRIPT] + paths, capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertIn("oracle gain", out.stdout)
            few = subprocess.run([sys.executable, SCRIPT] + paths[:3], capture_output=True, text=True)
            self.assertNotEqual(few.returncode, 0)
            self.assertIn("at least 4 renders", few.stderr)
            bad = os.path.join(d, "bad.pfm")
            with open(bad, "wb") as f:
                f.write(b"P6\n1 1\n255\n\0\0\0")
            wrong = subprocess.run([sys.executable, SCRIPT] + paths[:3] + [bad], capture_output=True, text=True)
            self.assertNotEqual(wrong.returncode, 0)
            self.assertIn("bad.pfm: not a colour PFM file", wrong.stderr)


if __name__ == "__main__":
    unittest.main()
