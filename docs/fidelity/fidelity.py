#!/usr/bin/python3
"""Render fidelity of octrace against Blender Cycles on glTF models, by the metric of
Khronos' glTF Render Fidelity and <model-viewer> (fidelity_metric.py says how it is
computed and where it comes from: pixelmatch's YIQ delta, RMS over the model's pixels /
35215, 10 log10, pass at -22 dB or below).

For each case (glTF sample models and a 5x5 grid of spheres over metallic x roughness,
all under the studio HDRI, the camera framing the model from its glTF bounds) it writes
octrace's scene file (docs/fidelity/scenes/CASE.json), renders it with octrace to EXR
(with the depth AOV: the model's pixels) and with Cycles (cycles_gltf.py run by blender -b:
Blender's glTF importer, the same camera, environment and path depth), converts both to
8-bit sRGB (clamp, sRGB OETF, no exposure), and writes docs/fidelity/results.md and, per
case, images/CASE.png (octrace left, Cycles right; each at half size above 256 px) and
images/CASE-diff.png (the delta on one scale for every case: red where they differ, grey outside
the model).

  docs/fidelity/fidelity.py [--cases LIST] [--size N] [--spp N] [--cycles-spp N] [--quick]
      [--max-depth D] [--octrace PATH] [--octrace-label TEXT] [--blender PATH] [--cycles-threads T]
      [--renderers octrace,cycles] [--work DIR] [--docs DIR] [--check-world] [--no-check-world]
      [--distribution MULTI_GGX|GGX] [--cycles-material principled,spec] [--no-cache]
      [--no-noise-floor] [--report-only]

Before rendering it checks the environment's orientation (--check-world does only that):
a test map with one colour per axis direction, seen by each renderer along -z, +x, +y and,
with rotate_deg 90, along -z again, must give the colour octrace's convention puts there.
Each case's Cycles render is also repeated with seed 1 (--no-noise-floor skips it): the
score of Cycles against itself, the part of a score that sampling noise alone explains.
Cycles' renders are kept in --work with a key (the scene file, cycles_gltf.py, the bench's
cycles_scene.py it imports, the settings) and reused while it matches (--no-cache renders
them again); octrace always renders. The Cycles script also checks that Blender's import of each glTF fills the box
its accessors' bounds give in octrace's coordinates (y up), so a wrong axis conversion
fails there. --report-only renders nothing and writes results.md and the images from the
renders --work holds (whatever settings made them). --renderers cycles renders the Cycles half alone (its PNGs under --work) and writes no
results. Errors are one line, "fidelity.py: error: ..."; the exit status is 1 on an error,
2 when a case fails the -22 dB line, 0 when every case passes.

--cycles-material picks the Cycles reference(s), a comma list: "principled" (the default)
renders what Blender's glTF importer made, Principled BSDFs (Blender 3.4's: Disney diffuse,
no Fresnel weighting of the diffuse, Disney's clear coat); "spec" rebuilds each Principled
BSDF as glTF 2.0's BSDF (Appendix B, KHR_materials_clearcoat) from the same inputs
(cycles_gltf.py spec_material says how). Each reference gets its own row, noise floor and
images (CASE.png, CASE-diff.png for principled; CASE-spec.png, CASE-spec-diff.png for spec)."""
import argparse
import datetime
import hashlib
import json
import math
import os
import platform
import re
import shlex
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CYCLES_SCENE = os.path.join(HERE, "..", "..", "src", "bench", "cycles_scene.py")
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import fidelity_metric as fm  # noqa: E402

GLTF_DIR = os.path.join(ROOT, "assets", "models", "gltf")
HDRI = os.path.join(ROOT, "assets", "models", "hdri", "studio.hdr")

# name: (model file under assets/models/gltf, camera yaw about +y from +z, pitch, fov_y), degrees.
MODELS = {
    "DamagedHelmet": ("DamagedHelmet.glb", 0.0, 0.0, 30.0),
    "ClearCoatTest": ("ClearCoat-glTF/ClearCoatTest.gltf", 0.0, 0.0, 30.0),
    "TextureTransformTest": ("textureTransform/TextureTransformTest.gltf", 0.0, 0.0, 30.0),
    "BoxTextured": ("BoxTextured.glb", 35.0, 25.0, 30.0),
    "Duck": ("Duck.glb", 30.0, 15.0, 30.0),
}
GRID = "SphereGrid"
CASES = list(MODELS) + [GRID]
GRID_COLOR = [0.9, 0.55, 0.35]
# --cycles-material: (what results.md calls the reference, the suffix of its file names).
REFERENCES = {"principled": ("Cycles, Principled BSDF", ""), "spec": ("Cycles, spec graph", "-spec")}


def fail(what):
    print("fidelity.py: error: " + what, file=sys.stderr)
    sys.exit(1)


class RenderFailed(Exception):
    """A renderer that exited non-zero or wrote no usable image: one line saying why."""


def parse_args(argv=None):
    p = argparse.ArgumentParser(prog="fidelity.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", default=",".join(CASES), help="comma list of " + ", ".join(CASES))
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--spp", type=int, default=256, help="octrace's samples per pixel")
    p.add_argument("--cycles-spp", type=int, help="Cycles' samples per pixel (default: --spp)")
    p.add_argument("--quick", action="store_true", help="128 px, 16 spp for both")
    p.add_argument("--max-depth", type=int, default=8, help="octrace's max_depth; Cycles gets max_depth - 1 bounces")
    p.add_argument("--octrace", default=os.path.join(ROOT, "build", "release", "src", "octrace"))
    p.add_argument("--octrace-label", help="what results.md calls the octrace build (default: its --version)")
    p.add_argument("--blender", default=os.environ.get("OCTRACE_BLENDER", "blender"))
    p.add_argument("--cycles-threads", type=int, default=2)
    p.add_argument("--distribution", choices=["MULTI_GGX", "GGX"], default="MULTI_GGX")
    p.add_argument("--renderers", default="octrace,cycles")
    p.add_argument("--cycles-material", default="principled",
                   help="comma list of the Cycles references: principled (Blender's own material), spec (glTF's BSDF)")
    p.add_argument("--work", default=os.path.join(ROOT, "build", "fidelity"))
    p.add_argument("--docs", default=HERE, help="where scenes/, images/ and results.md go")
    p.add_argument("--check-world", action="store_true", help="only check the environment's orientation")
    p.add_argument("--no-check-world", action="store_true")
    p.add_argument("--no-cache", action="store_true", help="render Cycles again even where --work holds its render")
    p.add_argument("--no-noise-floor", action="store_true", help="skip Cycles' second render with another seed")
    p.add_argument("--report-only", action="store_true",
                   help="render nothing: results.md and images from the renders already in --work")
    a = p.parse_args(argv)
    if a.quick:
        a.size, a.spp, a.cycles_spp = 128, 16, 16
    a.cycles_spp = a.cycles_spp or a.spp
    a.cases = [c for c in a.cases.split(",") if c]
    a.renderers = [r for r in a.renderers.split(",") if r]
    a.cycles_materials = [m for m in a.cycles_material.split(",") if m]
    for m in a.cycles_materials:
        if m not in REFERENCES:
            fail(f"--cycles-material: unknown reference {m} (expected {', '.join(REFERENCES)})")
    if not a.cycles_materials:
        fail("--cycles-material: no reference")
    for c in a.cases:
        if c not in CASES:
            fail(f"--cases: unknown case {c} (expected {', '.join(CASES)})")
    for r in a.renderers:
        if r not in ("octrace", "cycles"):
            fail(f"--renderers: unknown renderer {r} (expected octrace, cycles)")
    if a.size < 8 or a.spp < 1 or a.cycles_spp < 1 or a.max_depth < 1:
        fail("--size must be at least 8, --spp, --cycles-spp and --max-depth at least 1")
    return a


# --- glTF bounds and the camera -----------------------------------------------------------


def load_gltf_json(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] == b"glTF":
        size = int.from_bytes(data[12:16], "little")
        return json.loads(data[20:20 + size])
    return json.loads(data)


def node_matrix(node):
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * np.array(node.get("scale", [1, 1, 1]))
    m[:3, 3] = node.get("translation", [0, 0, 0])
    return m


def gltf_bounds(path):
    """The box of every mesh's POSITION min/max corners through the node transforms."""
    g = load_gltf_json(path)
    scene = g["scenes"][g.get("scene", 0)]
    points = []

    def visit(index, parent):
        node = g["nodes"][index]
        m = parent @ node_matrix(node)
        if "mesh" in node:
            for prim in g["meshes"][node["mesh"]]["primitives"]:
                acc = g["accessors"][prim["attributes"]["POSITION"]]
                lo, hi = acc["min"], acc["max"]
                for c in range(8):
                    corner = [hi[k] if c >> k & 1 else lo[k] for k in range(3)] + [1.0]
                    points.append((m @ np.array(corner))[:3])
        for child in node.get("children", []):
            visit(child, m)

    for index in scene["nodes"]:
        visit(index, np.eye(4))
    if not points:
        fail(f"{path}: no mesh in the default scene")
    points = np.array(points)
    return points.min(axis=0), points.max(axis=0)


def framing_camera(lo, hi, yaw_deg, pitch_deg, fov_deg, margin=0.9):
    """A camera looking at the box's centre from (yaw, pitch), as close as keeps every
    corner of the box within `margin` of the half field of view (a square image)."""
    centre = (lo + hi) / 2.0
    yaw, pitch = math.radians(yaw_deg), math.radians(pitch_deg)
    back = np.array([math.sin(yaw) * math.cos(pitch), math.sin(pitch), math.cos(yaw) * math.cos(pitch)])
    right = np.cross(np.array([0.0, 1.0, 0.0]), back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    t = math.tan(math.radians(fov_deg) / 2.0) * margin
    distance = 0.0
    for c in range(8):
        p = np.array([hi[k] if c >> k & 1 else lo[k] for k in range(3)]) - centre
        distance = max(distance, float(p @ back) + max(abs(float(p @ right)), abs(float(p @ up))) / t)
    position = centre + distance * back
    return {"position": [round(float(v), 6) for v in position], "look_at": [round(float(v), 6) for v in centre],
            "up": [0, 1, 0], "fov_y": fov_deg, "aperture_radius": 0.0}


# --- scene files --------------------------------------------------------------------------


def relative(path, scenes_dir):
    return os.path.relpath(path, scenes_dir)


def base_scene(camera, scenes_dir, size, spp, max_depth, rotate_deg=0.0, hdri=HDRI):
    return {"camera": camera,
            "render": {"width": size, "height": size, "spp": spp, "max_depth": max_depth, "seed": 0},
            "environment": {"file": relative(hdri, scenes_dir), "intensity": 1.0, "rotate_deg": rotate_deg,
                            "visible": True}}


def model_scene(case, scenes_dir):
    file, yaw, pitch, fov = MODELS[case]
    path = os.path.join(GLTF_DIR, file)
    if not os.path.exists(path):
        fail(f"{path}: missing (run scripts/get-assets.sh)")
    s = base_scene(framing_camera(*gltf_bounds(path), yaw, pitch, fov), scenes_dir, 512, 256, 8)
    s["objects"] = [{"type": "mesh", "file": relative(path, scenes_dir),
                     "transform": {"scale": [1, 1, 1], "rotate_deg": [0, 0, 0], "translate": [0, 0, 0]}}]
    return s


def grid_scene(scenes_dir):
    """5x5 spheres of radius 0.4 a unit apart: metallic 0..1 left to right, roughness 0..1
    bottom to top."""
    lo, hi = np.array([-2.4, -2.4, -0.4]), np.array([2.4, 2.4, 0.4])
    s = base_scene(framing_camera(lo, hi, 0.0, 0.0, 30.0), scenes_dir, 512, 256, 8)
    s["materials"], s["objects"] = {}, []
    for i in range(5):
        for j in range(5):
            name = f"metallic{i}_roughness{j}"
            s["materials"][name] = {"type": "pbr", "base_color": GRID_COLOR, "metallic": i / 4.0,
                                    "roughness": j / 4.0, "ior": 1.5, "transmission": 0.0, "clearcoat": 0.0,
                                    "clearcoat_roughness": 0.0, "emission": [0, 0, 0], "emission_strength": 1.0}
            s["objects"].append({"type": "sphere", "center": [i - 2.0, j - 2.0, 0.0], "radius": 0.4,
                                 "material": name})
    return s


def write_scene(case, scenes_dir):
    s = grid_scene(scenes_dir) if case == GRID else model_scene(case, scenes_dir)
    path = os.path.join(scenes_dir, case + ".json")
    with open(path, "w") as f:
        json.dump(s, f, indent=2)
        f.write("\n")
    return path


# --- the renderers ------------------------------------------------------------------------


def run(cmd, what, log):
    start = time.time()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(log, "w") as f:
        f.write(" ".join(cmd) + "\n" + proc.stdout)
    if proc.returncode != 0:
        lines = [ln for ln in proc.stdout.splitlines() if "error" in ln.lower()] or proc.stdout.splitlines()[-1:]
        raise RenderFailed(f"{what} failed (exit {proc.returncode}, log {log}): {lines[-1] if lines else ''}")
    return proc.stdout, time.time() - start


def render_octrace(a, scene, out, size, spp, max_depth, seed=0):
    stats = out + ".stats.json"
    cmd = [a.octrace, "render", scene, "--out", out, "--spp", str(spp), "--width", str(size), "--height",
           str(size), "--max-depth", str(max_depth), "--seed", str(seed), "--aov", "depth", "--stats", stats, "--quiet",
           "--checkpoint", out + ".ckpt"]
    wall = 0.0 if a.report_only else run(cmd, f"octrace on {scene}", out + ".log")[1]
    try:
        with open(stats) as f:
            seconds = json.load(f).get("seconds", wall)
    except (OSError, ValueError) as e:
        raise RenderFailed(f"{stats}: {e}") from e
    planes = read_exr(out)
    rgb = fm.exr_layer(planes, out, [""])
    depth = planes.get("depth.Z")
    if depth is None:
        raise RenderFailed(f"{out}: no depth.Z layer (octrace --aov depth)")
    return rgb, depth > 0.0, seconds


def transform_matrix(t):
    """octrace's object transform: scale, then rotate about X, Y, Z, then translate."""
    sc = t.get("scale", 1.0)
    m = np.diag(([sc] * 3 if isinstance(sc, (int, float)) else list(sc)) + [1.0])
    for axis, deg in zip("xyz", t.get("rotate_deg", [0, 0, 0])):
        c, s_ = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
        r = np.eye(4)
        r[i, i], r[i, j], r[j, i], r[j, j] = c, -s_, s_, c
        m = r @ m
    m[:3, 3] += np.array(t.get("translate", [0, 0, 0]), dtype=np.float64)
    return m


def expected_bounds(scene):
    """The box the scene's glTF meshes must fill in octrace's coordinates once imported."""
    with open(scene) as f:
        s = json.load(f)
    points = []
    for o in s.get("objects", []):
        if o.get("type") == "mesh":
            lo, hi = gltf_bounds(os.path.join(os.path.dirname(scene), o["file"]))
            m = transform_matrix(o.get("transform", {}))
            for c in range(8):
                corner = [hi[k] if c >> k & 1 else lo[k] for k in range(3)] + [1.0]
                points.append((m @ np.array(corner))[:3])
    return None if not points else (np.min(points, axis=0), np.max(points, axis=0))


def cycles_cache_key(a, scene, size, spp, max_depth, seed, material="principled"):
    """What a Cycles render depends on: the scene file, the two scripts, the settings."""
    h = hashlib.sha256()
    for path in (scene, os.path.join(HERE, "cycles_gltf.py"), CYCLES_SCENE):
        with open(path, "rb") as f:
            h.update(f.read())
    # The principled reference's key is what it was before there was a choice.
    h.update(repr((a.blender, size, spp, max_depth, seed, a.distribution)).encode())
    if material != "principled":
        h.update(material.encode())
    return h.hexdigest()


def render_cycles(a, scene, out, size, spp, max_depth, seed=0, material="principled"):
    key, sidecar = cycles_cache_key(a, scene, size, spp, max_depth, seed, material), out + ".key.json"
    cached = None
    if not a.no_cache and os.path.exists(sidecar) and os.path.exists(out):
        with open(sidecar) as f:
            cached = json.load(f)
    if cached and (cached.get("key") == key or a.report_only):
        print(f"fidelity: reusing {out} (same scene, script and settings)", flush=True)
        seconds = cached["seconds"]
    elif a.report_only:
        raise RenderFailed(f"{out}: no Cycles render to report (run without --report-only)")
    else:
        cmd = [a.blender, "-b", "--factory-startup", "-P", os.path.join(HERE, "cycles_gltf.py"), "--", scene, out,
               "--spp", str(spp), "--width", str(size), "--height", str(size), "--max-depth", str(max_depth),
               "--seed", str(seed), "--threads", str(a.cycles_threads), "--distribution", a.distribution,
               "--material", material]
        bounds = expected_bounds(scene)
        if bounds is not None:
            cmd.append("--expect-bounds=" + ",".join(f"{v:.6g}" for v in np.concatenate(bounds)))
        log, wall = run(cmd, f"Cycles on {scene}", out + ".log")
        m = re.search(r"cycles_seconds: ([0-9.]+)", log)
        seconds = float(m.group(1)) if m else wall
        with open(sidecar, "w") as f:
            json.dump({"key": key, "seconds": seconds}, f)
    planes = read_exr(out)
    combined = fm.exr_layer(planes, out, ["ViewLayer.Combined."], "RGBA")
    env = fm.exr_layer(planes, out, ["ViewLayer.Env."])
    return combined[..., :3] + env, combined[..., 3] > 0.0, seconds


def read_exr(path):
    try:
        return fm.read_exr(path)
    except (OSError, fm.FidelityError) as e:
        raise RenderFailed(str(e)) from e


RENDER = {"octrace": render_octrace, "cycles": render_cycles}


# --- the environment's orientation --------------------------------------------------------

# The colour the test map has around each axis direction (octrace's coordinates, y up).
AXIS_COLORS = {"+x": (1, 0, 0), "-x": (0, 1, 1), "+y": (0, 1, 0), "-y": (1, 0, 1), "+z": (0, 0, 1), "-z": (1, 1, 0)}
AXES = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0), "+z": (0, 0, 1), "-z": (0, 0, -1)}
# (view direction, rotate_deg, the axis whose colour must be seen): rotate_deg 90 turns the
# map counter-clockwise seen from above, taking what was at +x to -z.
WORLD_VIEWS = [("-z", 0.0, "-z"), ("+x", 0.0, "+x"), ("+y", 0.0, "+y"), ("-z", 90.0, "+x")]


def axis_map(width=256):
    """An equirectangular map in octrace's convention, each texel the colour of the axis
    nearest its direction: u = 0.5 + atan2(d.x, -d.z) / 2pi, v = acos(d.y) / pi."""
    height = width // 2
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    phi, theta = np.meshgrid((u - 0.5) * 2.0 * np.pi, v * np.pi)
    d = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], axis=-1)
    names = list(AXES)
    axes = np.array([AXES[n] for n in names], dtype=np.float64)
    nearest = np.argmax(d @ axes.T, axis=-1)
    return np.array([AXIS_COLORS[n] for n in names], dtype=np.float64)[nearest]


def world_scene(view, rotate_deg, hdri, scenes_dir):
    forward = np.array(AXES[view], dtype=np.float64)
    up = [0, 0, -1] if view in ("+y", "-y") else [0, 1, 0]
    camera = {"position": [0, 0, 0], "look_at": [float(v) for v in forward], "up": up, "fov_y": 10.0,
              "aperture_radius": 0.0}
    s = base_scene(camera, scenes_dir, 8, 16, 1, rotate_deg, hdri)
    s["materials"] = {"grey": {"type": "pbr", "base_color": [0.5, 0.5, 0.5], "metallic": 0.0, "roughness": 1.0}}
    # Out of sight behind the camera: a scene with nothing in it is refused or warned about.
    s["objects"] = [{"type": "sphere", "center": [float(v) for v in -10.0 * forward], "radius": 0.1,
                     "material": "grey"}]
    return s


def check_world(a):
    folder = os.path.join(a.work, "world")
    os.makedirs(folder, exist_ok=True)
    hdri = os.path.join(folder, "axes.hdr")
    fm.write_hdr(hdri, axis_map())
    problems = []
    for view, rotate_deg, expect in WORLD_VIEWS:
        scene = os.path.join(folder, f"view{view}_rot{int(rotate_deg)}.json")
        with open(scene, "w") as f:
            json.dump(world_scene(view, rotate_deg, hdri, folder), f, indent=2)
        for r in a.renderers:
            try:
                rgb, _, _ = RENDER[r](a, scene, scene[:-5] + f".{r}.exr", 8, 16, 1)
            except RenderFailed as e:
                fail(f"environment orientation: {e}")
            seen = rgb.reshape(-1, 3).mean(axis=0)
            if np.abs(seen - np.array(AXIS_COLORS[expect])).max() > 0.05:
                problems.append(f"{r} looking along {view} with rotate_deg {rotate_deg:g} sees "
                                f"{np.round(seen, 3).tolist()}, not {expect}'s {list(AXIS_COLORS[expect])}")
    if problems:
        fail("environment orientation: " + "; ".join(problems))
    print(f"fidelity: environment orientation agrees ({', '.join(a.renderers)}; "
          f"{len(WORLD_VIEWS)} views of the axis map)")


# --- comparison and report ----------------------------------------------------------------


def half(img):
    h, w = img.shape[0] // 2 * 2, img.shape[1] // 2 * 2
    x = img[:h, :w].astype(np.float64)
    return np.round((x[0::2, 0::2] + x[1::2, 0::2] + x[0::2, 1::2] + x[1::2, 1::2]) / 4.0).astype(np.uint8)


def noise_floor(a, case, scene, cycles, material="principled"):
    """Cycles against itself with another seed, same settings: the score noise alone gives."""
    out = os.path.join(a.work, f"{case}.cycles{REFERENCES[material][1]}-seed1.exr")
    print(f"fidelity: {case}: cycles ({material}) with seed 1 (the noise floor)", flush=True)
    rgb, mask, _ = render_cycles(a, scene, out, a.size, a.cycles_spp, a.max_depth, seed=1, material=material)
    first = fm.opaque_rgba(fm.srgb8(cycles[0]))
    return fm.fidelity_db(first, fm.opaque_rgba(fm.srgb8(rgb)), mask | cycles[1])


def compare(case, renders, images_dir, material="principled"):
    name, suffix = REFERENCES[material]
    (o_rgb, o_mask, o_s), (c_rgb, c_mask, c_s) = renders["octrace"], renders["cycles" + suffix]
    o8, c8 = fm.opaque_rgba(fm.srgb8(o_rgb)), fm.opaque_rgba(fm.srgb8(c_rgb))
    mask = o_mask | c_mask
    db = fm.fidelity_db(o8, c8, mask)
    side = (lambda img: img) if o8.shape[1] <= 256 else half  # the pair at most 512 px wide
    fm.write_png(os.path.join(images_dir, case + suffix + ".png"),
                 np.concatenate([side(o8[..., :3]), side(c8[..., :3])], axis=1))
    fm.write_png(os.path.join(images_dir, case + suffix + "-diff.png"), fm.difference_image(o8, c8, mask))
    return {"case": case, "reference": name, "suffix": suffix, "db": db, "pass": fm.passes(db), "octrace_s": o_s, "cycles_s": c_s,
            "model_share": float(mask.mean()), "mask_iou": float((o_mask & c_mask).sum() / max(1, mask.sum()))}


def seconds(r, key):
    return f"{r[key]:.1f}" if key in r else "-"


def result_line(a, r):
    spp = f"{a.spp} / {a.cycles_spp}"
    if "error" in r:
        return (f"| {r['case']} | {r['reference']} | - | error: {r['error']} | - | {seconds(r, 'octrace_s')} | "
                f"{seconds(r, 'cycles_s')} | {spp} | - | - |")
    floor = f"{r['floor_db']:.1f}" if "floor_db" in r else "-"
    return (f"| {r['case']} | {r['reference']} | {r['db']:.1f} | {'pass' if r['pass'] else 'FAIL'} | {floor} | {seconds(r, 'octrace_s')} | "
            f"{seconds(r, 'cycles_s')} | {spp} | {100 * r['model_share']:.1f} % | {r['mask_iou']:.3f} |")


def versions(a):
    """octrace's --version (its git describe) and Blender's first line, for the report."""
    out = []
    for cmd in ([a.octrace, "--version"], [a.blender, "--version"]):
        try:
            proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
            out.append(proc.stdout.strip().splitlines()[0] if proc.stdout.strip() else "?")
        except (OSError, subprocess.TimeoutExpired):
            out.append("?")
    return out


def write_results(a, rows, path):
    octrace_version, blender_version = versions(a)
    octrace_version = a.octrace_label or octrace_version
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = ["# Render fidelity: octrace beside Blender Cycles", "",
             "Written by `docs/fidelity/fidelity.py` (how it renders and measures: its head comment and",
             "`fidelity_metric.py`'s). The metric is Khronos' glTF Render Fidelity's and <model-viewer>'s:",
             "pixelmatch's YIQ colour delta per pixel of the 8-bit sRGB images, its RMS over the model's",
             "pixels (where either renderer's camera rays hit the model) divided by 35215, in dB",
             "(10 log10); a case passes at -22 dB or below.", "",
             f"Run on {when}, {platform.node()} ({os.cpu_count()} cores): {a.size}x{a.size} px, octrace "
             f"{a.spp} spp, Cycles {a.cycles_spp} spp ({a.cycles_threads} threads, {a.distribution}), "
             f"octrace max_depth {a.max_depth} = Cycles {a.max_depth - 1} bounces, studio HDRI; "
             f"{octrace_version}, {blender_version}.", "",
             "    docs/fidelity/fidelity.py " + shlex.join(sys.argv[1:]), "",
             "| case | reference | dB | result | noise floor dB | octrace s | Cycles s | spp (octrace / Cycles) "
             "| model pixels | masks' IoU |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(result_line(a, r))
    lines += ["", "Reference: \"Cycles, Principled BSDF\" is Blender's own material as its glTF importer makes it",
              "(Blender 3.4: Disney diffuse, the diffuse not weighted by the specular's Fresnel, Disney's clear coat);",
              "\"Cycles, spec graph\" is each of those Principled BSDFs rebuilt by `cycles_gltf.py --material spec`",
              "as glTF 2.0's BSDF (Appendix B with KHR_materials_clearcoat) from the same inputs: not Blender's material.",
              "", "Noise floor: Cycles against Cycles with another seed (same spp and settings), the score",
              "that sampling noise alone gives: a case's dB near it says the renderers differ by little more",
              "than noise (the metric squares a delta that is already squared, so rare bright samples weigh much).",
              "", "Model pixels: the share of the image where either renderer's camera rays hit the model;",
              "masks' IoU: where both do over where either does (1 when the silhouettes agree exactly).",
              "octrace's seconds exclude its set-up, Cycles' its scene import (each renderer's own count).", "",
              "Per case, `images/CASE.png` is octrace (left) beside Cycles (right), each at half size",
              "above 256 px (`images/CASE-spec.png` beside the spec graph), and",
              "`images/CASE-diff.png` the delta: white where equal, red by 4 sqrt(delta / 35215) (full red from",
              "a quarter of the largest colour distance, the same scale in every case), grey outside the model.", ""]
    for r in [r for r in rows if "error" not in r]:
        name = r["case"] + r["suffix"]
        lines += [f"### {r['case']} against {r['reference']}", "",
                  f"![{r['case']}: octrace, {r['reference']}](images/{name}.png) "
                  f"![{r['case']}: difference](images/{name}-diff.png)", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def render_case(a, case, scene):
    """{renderer: (rgb, mask, seconds)} and {renderer: the line saying why it failed}."""
    renders, errors = {}, {}
    jobs = [(r, None) for r in a.renderers if r == "octrace"]
    jobs += [("cycles", m) for m in a.cycles_materials if "cycles" in a.renderers]
    for kind, material in jobs:
        r = kind if material is None else kind + REFERENCES[material][1]
        spp = a.spp if kind == "octrace" else a.cycles_spp
        out = os.path.join(a.work, f"{case}.{r}.exr")
        print(f"fidelity: {case}: {r}, {a.size} px, {spp} spp", flush=True)
        try:
            if material is None:
                renders[r] = RENDER[kind](a, scene, out, a.size, spp, a.max_depth)
            else:
                renders[r] = render_cycles(a, scene, out, a.size, spp, a.max_depth, material=material)
        except RenderFailed as e:
            errors[r] = str(e)
            print(f"fidelity: {case}: {e}", file=sys.stderr, flush=True)
            continue
        rgb, mask, seconds = renders[r]
        fm.write_png(os.path.join(a.work, f"{case}.{r}.png"), fm.srgb8(rgb))
        print(f"fidelity: {case}: {r} took {seconds:.1f} s, model in {100 * mask.mean():.1f} % of the pixels",
              flush=True)
    return renders, errors


def main(argv=None):
    a = parse_args(argv)
    scenes_dir, images_dir = os.path.join(a.docs, "scenes"), os.path.join(a.docs, "images")
    for d in (a.work, scenes_dir, images_dir):
        os.makedirs(d, exist_ok=True)
    if (not a.no_check_world and not a.report_only) or a.check_world:
        check_world(a)
    if a.check_world:
        return 0
    rows = []
    for case in a.cases:
        scene = write_scene(case, scenes_dir)
        renders, errors = render_case(a, case, scene)
        for material in a.cycles_materials:
            name, suffix = REFERENCES[material]
            floor = {}
            if "cycles" + suffix in renders and not a.no_noise_floor:
                try:
                    floor["floor_db"] = noise_floor(a, case, scene, renders["cycles" + suffix], material)
                    print(f"fidelity: {case}: {name}: noise floor {floor['floor_db']:.2f} dB", flush=True)
                except RenderFailed as e:
                    print(f"fidelity: {case}: noise floor: {e}", file=sys.stderr, flush=True)
            if errors:
                rows.append({"case": case, "reference": name, "error": "; ".join(errors.values()),
                             **({"octrace_s": renders["octrace"][2]} if "octrace" in renders else {}),
                             **({"cycles_s": renders["cycles" + suffix][2]} if "cycles" + suffix in renders else {})})
            elif "octrace" in renders and "cycles" + suffix in renders:
                rows.append({**compare(case, renders, images_dir, material), **floor})
                print(f"fidelity: {case}: {name}: {rows[-1]['db']:.2f} dB "
                      f"({'pass' if rows[-1]['pass'] else 'FAIL'})", flush=True)
    if len(a.renderers) == 2 and rows:
        write_results(a, rows, os.path.join(a.docs, "results.md"))
        print(f"fidelity: wrote {os.path.join(a.docs, 'results.md')}")
    if any("error" in r for r in rows):
        return 1
    return 0 if all(r["pass"] for r in rows) else 2


if __name__ == "__main__":
    sys.exit(main())
