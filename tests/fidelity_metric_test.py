#!/usr/bin/python3
"""Tests of docs/fidelity/fidelity_metric.py, the render-fidelity metric of <model-viewer>
and Khronos' glTF Render Fidelity (pixelmatch's YIQ delta, RMS over the model's pixels /
35215, 10 log10), and of the image files it reads and writes. Expected values are worked
out by hand from pixelmatch's formula. Run by CTest with ROOT (the source tree) set."""
import math
import os
import struct
import sys
import tempfile
import unittest
import zlib

import numpy as np

sys.path.insert(0, os.path.join(os.environ.get("ROOT", os.path.join(os.path.dirname(__file__), "..")), "docs",
                                "fidelity"))
import fidelity_metric as fm  # noqa: E402


def solid(h, w, rgba):
    return np.tile(np.array(rgba, dtype=np.uint8), (h, w, 1))


class ColorDelta(unittest.TestCase):
    def test_black_against_white_is_the_luma_weight(self):
        # Y of white is 255 (the Y weights sum to 1), I and Q are 0 to 1e-6: 0.5053 * 255^2.
        d = fm.color_delta(solid(1, 1, [255, 255, 255, 255]), solid(1, 1, [0, 0, 0, 255]))
        self.assertAlmostEqual(float(d[0, 0]), 0.5053 * 255.0 ** 2, delta=1e-3)

    def test_pure_red_difference_by_hand(self):
        # dR = 100: dY = 29.889531, dI = 59.597799, dQ = 21.147017;
        # 0.5053 dY^2 + 0.299 dI^2 + 0.1957 dQ^2 = 451.4270 + 1062.0174 + 87.5163 = 1600.9607.
        d = fm.color_delta(solid(1, 1, [150, 20, 20, 255]), solid(1, 1, [50, 20, 20, 255]))
        self.assertAlmostEqual(float(d[0, 0]), 1600.9607, delta=1e-3)

    def test_the_largest_delta_is_35215(self):
        # pixelmatch's bound: red against cyan, 35214.749, is the largest YIQ delta of any
        # pair (the delta is a quadratic form, so its largest is between corners of the cube).
        d = fm.color_delta(solid(1, 1, [255, 0, 0, 255]), solid(1, 1, [0, 255, 255, 255]))
        self.assertAlmostEqual(float(d[0, 0]), fm.MAX_COLOR_DISTANCE, delta=0.5)
        corners = np.array([[r, g, b, 255] for r in (0, 255) for g in (0, 255) for b in (0, 255)])
        self.assertLessEqual(float(fm.color_delta(np.repeat(corners, 8, axis=0), np.tile(corners, (8, 1))).max()), 35215.0)

    def test_alpha_blends_on_white(self):
        # Black at alpha 0 is white: no delta against opaque white; at alpha 51 (0.2) it is
        # 255 - 255 * 0.2 = 204 grey: delta 0.5053 * 51^2 = 1314.2853.
        white = solid(1, 1, [255, 255, 255, 255])
        self.assertEqual(float(fm.color_delta(solid(1, 1, [0, 0, 0, 0]), white)[0, 0]), 0.0)
        d = fm.color_delta(solid(1, 1, [0, 0, 0, 51]), white)
        self.assertAlmostEqual(float(d[0, 0]), 0.5053 * 51.0 ** 2, delta=1e-3)

    def test_symmetric(self):
        rng = np.random.default_rng(1)
        a, b = rng.integers(0, 256, (4, 5, 4)), rng.integers(0, 256, (4, 5, 4))
        np.testing.assert_allclose(fm.color_delta(a, b), fm.color_delta(b, a))

    def test_rejects_rgb_or_mismatched_images(self):
        with self.assertRaises(ValueError):
            fm.color_delta(np.zeros((2, 2, 3)), np.zeros((2, 2, 3)))
        with self.assertRaises(ValueError):
            fm.color_delta(np.zeros((2, 2, 4)), np.zeros((2, 3, 4)))


class Decibels(unittest.TestCase):
    def test_identical_images_give_minus_infinity(self):
        img = np.random.default_rng(2).integers(0, 256, (8, 8, 4)).astype(np.uint8)
        self.assertEqual(fm.fidelity_db(img, img, np.ones((8, 8), bool)), float("-inf"))

    def test_known_difference_in_decibels(self):
        # Every model pixel differs by dR = 100: rms = 1600.9607 / 35215, 10 log10 of it.
        a, b = solid(4, 4, [150, 20, 20, 255]), solid(4, 4, [50, 20, 20, 255])
        expect = 10.0 * math.log10(1600.9607 / 35215.0)
        self.assertAlmostEqual(fm.fidelity_db(a, b, np.ones((4, 4), bool)), expect, places=4)
        self.assertAlmostEqual(expect, -13.4233, places=3)
        self.assertFalse(fm.passes(expect))

    def test_rms_squares_the_delta(self):
        # Two model pixels, one delta 1600.9607 and one 0: sqrt((1600.9607^2 + 0) / 2) / 35215.
        a = np.stack([solid(1, 1, [150, 20, 20, 255])[0, 0], solid(1, 1, [50, 20, 20, 255])[0, 0]])[None]
        b = solid(1, 2, [50, 20, 20, 255])
        ratio = fm.rms_distance_ratio(a, b, np.ones((1, 2), bool))
        self.assertAlmostEqual(ratio, 1600.9607 / math.sqrt(2.0) / 35215.0, places=8)

    def test_pass_line_is_minus_22(self):
        self.assertTrue(fm.passes(-22.0))
        self.assertTrue(fm.passes(-30.0))
        self.assertFalse(fm.passes(-21.99))


class Mask(unittest.TestCase):
    def test_background_outside_the_mask_is_not_counted(self):
        # The model (left half) matches; the background (right half) differs completely.
        a, b = solid(4, 8, [90, 120, 200, 255]), solid(4, 8, [90, 120, 200, 255])
        b[:, 4:] = [255, 255, 0, 255]
        mask = np.zeros((4, 8), bool)
        mask[:, :4] = True
        self.assertEqual(fm.fidelity_db(a, b, mask), float("-inf"))
        self.assertGreater(fm.fidelity_db(a, b, np.ones((4, 8), bool)), -22.0)

    def test_mean_is_over_the_model_pixels_only(self):
        # One differing model pixel among 4 model pixels of 32: rms = delta / sqrt(4).
        a, b = solid(4, 8, [0, 0, 0, 255]), solid(4, 8, [0, 0, 0, 255])
        a[0, 0] = [150, 20, 20, 255]
        b[0, 0] = [50, 20, 20, 255]
        mask = np.zeros((4, 8), bool)
        mask[0:2, 0:2] = True
        self.assertAlmostEqual(fm.rms_distance_ratio(a, b, mask), 1600.9607 / 2.0 / 35215.0, places=8)

    def test_empty_mask_is_an_error(self):
        with self.assertRaises(ValueError):
            fm.fidelity_db(solid(2, 2, [0, 0, 0, 255]), solid(2, 2, [0, 0, 0, 255]), np.zeros((2, 2), bool))


class Srgb(unittest.TestCase):
    def test_oetf_clamp_and_rounding(self):
        # 0.5 linear is 0.735357 sRGB = 187.52 -> 188; 0.002 is 12.92 * 0.002 * 255 = 6.59 -> 7.
        out = fm.srgb8(np.array([[[-1.0, 0.0, 0.002], [0.5, 1.0, 7.0]]]))
        self.assertEqual(out.tolist(), [[[0, 0, 7], [188, 255, 255]]])

    def test_nan_is_black(self):
        self.assertEqual(fm.srgb8(np.array([[[np.nan, 0.0, 0.0]]])).tolist(), [[[0, 0, 0]]])


def exr_bytes(width, height, channels, planes, compression):
    """A minimal scanline EXR with FLOAT channels, written by hand (the spec's layout)."""
    def attr(name, kind, payload):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(payload)) + payload
    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1) for c in channels) + b"\0"
    head = b"\x76\x2f\x31\x01" + struct.pack("<i", 2)
    head += attr("channels", "chlist", chlist) + attr("compression", "compression", bytes([compression]))
    head += attr("dataWindow", "box2i", struct.pack("<4i", 0, 0, width - 1, height - 1))
    head += attr("displayWindow", "box2i", struct.pack("<4i", 0, 0, width - 1, height - 1))
    head += attr("lineOrder", "lineOrder", b"\0") + attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    head += b"\0"
    lines = 16 if compression == 3 else 1
    chunks = []
    for y in range(0, height, lines):
        raw = b"".join(planes[c][row].astype("<f4").tobytes() for row in range(y, min(y + lines, height))
                       for c in sorted(channels))
        if compression:
            t = np.frombuffer(raw, dtype=np.uint8)
            split = np.concatenate([t[0::2], t[1::2]]).astype(np.int64)
            pred = split.copy()
            pred[1:] = (split[1:] - split[:-1] + 128) & 0xFF
            raw = zlib.compress(pred.astype(np.uint8).tobytes())
        chunks.append(struct.pack("<ii", y, len(raw)) + raw)
    offsets, pos = [], len(head) + 8 * len(chunks)
    for c in chunks:
        offsets.append(pos)
        pos += len(c)
    return head + struct.pack(f"<{len(chunks)}Q", *offsets) + b"".join(chunks)


class Files(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def test_exr_round_trip_every_compression(self):
        rng = np.random.default_rng(3)
        planes = {c: rng.random((37, 5)).astype(np.float32) for c in ("R", "G", "B", "depth.Z")}
        for compression in (0, 2, 3):
            path = os.path.join(self.dir.name, f"c{compression}.exr")
            with open(path, "wb") as f:
                f.write(exr_bytes(5, 37, list(planes), planes, compression))
            got = fm.read_exr(path)
            self.assertEqual(sorted(got), sorted(planes))
            for c in planes:
                np.testing.assert_array_equal(got[c], planes[c])
            rgb = fm.exr_layer(got, path, ["x.", ""])
            np.testing.assert_array_equal(rgb[..., 1], planes["G"])

    def test_exr_errors_name_the_file(self):
        path = os.path.join(self.dir.name, "bad.exr")
        with open(path, "wb") as f:
            f.write(b"not an exr")
        with self.assertRaisesRegex(fm.FidelityError, "bad.exr: not an OpenEXR file"):
            fm.read_exr(path)
        with self.assertRaisesRegex(fm.FidelityError, "bad.exr: no channels RGB"):
            fm.exr_layer({"A": np.zeros((1, 1))}, path, [""])

    def test_png_round_trip(self):
        img = np.random.default_rng(4).integers(0, 256, (3, 7, 4)).astype(np.uint8)
        path = os.path.join(self.dir.name, "a.png")
        fm.write_png(path, img)
        np.testing.assert_array_equal(fm.read_png(path), img)

    def test_hdr_holds_primaries_exactly(self):
        path = os.path.join(self.dir.name, "a.hdr")
        fm.write_hdr(path, np.array([[[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]]]))
        with open(path, "rb") as f:
            data = f.read()
        self.assertTrue(data.startswith(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n"))
        self.assertEqual(list(data[-8:]), [128, 0, 0, 129, 0, 128, 128, 129])

    def test_difference_image(self):
        a, b = solid(2, 2, [0, 0, 0, 255]), solid(2, 2, [0, 0, 0, 255])
        a[0, 0] = [255, 255, 255, 255]
        mask = np.array([[True, True], [True, False]])
        d = fm.difference_image(a, b, mask)
        self.assertEqual(d[0, 0].tolist(), [255, 0, 0])
        self.assertEqual(d[0, 1].tolist(), [255, 255, 255])
        self.assertEqual(d[1, 1].tolist(), [200, 200, 200])
        # dR = 100 (delta 1600.9607): 4 sqrt(1600.9607 / 35215) = 0.85286, 255 x that = 217.48.
        a[0, 1], b[0, 1] = [150, 20, 20, 255], [50, 20, 20, 255]
        self.assertEqual(fm.difference_image(a, b, mask)[0, 1].tolist(), [255, 255 - 217, 255 - 217])


if __name__ == "__main__":
    unittest.main()
