# Run inside Blender (CTest bench.cycles_normals):
#   blender -b --factory-startup --python-exit-code 1 -P tests/cycles_scene_normals_test.py -- ROOT
# The Cycles translation (src/bench/cycles_scene.py) shades an OBJ file's meshes as octrace
# does: with the file's vertex normals where it has them (every corner's normal is the
# file's, normalised), flat where it has none. The mesh is a bumpy grid whose normals lean
# far from its facets, as the deer's do, in a file without smoothing groups.
import math
import os
import random
import sys
import tempfile

import bpy

root = sys.argv[sys.argv.index("--") + 1]
sys.path.insert(0, os.path.join(root, "src", "bench"))
import cycles_scene  # noqa: E402

N = 6
rng = random.Random(7)
heights = [[rng.uniform(-0.3, 0.3) for _ in range(N)] for _ in range(N)]
normals = []
for _ in range(N * N):
    n = [rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.3, 1.5)]
    normals.append(n)  # left unnormalised, as Meshlab writes them
faces = []
for i in range(N - 1):
    for j in range(N - 1):
        a, b, c, d = i * N + j + 1, i * N + j + 2, (i + 1) * N + j + 2, (i + 1) * N + j + 1
        faces += [(a, b, c), (a, c, d)]


def write_obj(path, with_normals):
    with open(path, "w") as f:
        for i in range(N):
            for j in range(N):
                f.write(f"v {j} {i} {heights[i][j]}\n")
        if with_normals:
            for n in normals:
                f.write("vn {} {} {}\n".format(*n))
        for face in faces:
            f.write("f " + " ".join(f"{k}//{k}" if with_normals else str(k) for k in face) + "\n")


def imported_mesh(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    (obj,) = cycles_scene.import_file(path)
    cycles_scene.shade_as_octrace(obj.data)
    return obj.data


failures = []
tmp = tempfile.mkdtemp()
smooth_path, flat_path = os.path.join(tmp, "smooth.obj"), os.path.join(tmp, "flat.obj")
write_obj(smooth_path, True)
write_obj(flat_path, False)

mesh = imported_mesh(smooth_path)
mesh.calc_normals_split()
worst = 1.0
for p, face in zip(mesh.polygons, faces):
    if not p.use_smooth:
        failures.append(f"face {p.index} is flat")
    for loop_index in p.loop_indices:
        loop = mesh.loops[loop_index]
        want = normals[loop.vertex_index]
        length = math.sqrt(sum(x * x for x in want))
        worst = min(worst, sum(a * b / length for a, b in zip(loop.normal, want)))
if worst < 0.9999:
    failures.append(f"a corner's normal is {math.degrees(math.acos(max(-1.0, worst))):.1f} degrees from the file's")

mesh = imported_mesh(flat_path)
if any(p.use_smooth for p in mesh.polygons):
    failures.append("a mesh without normals shades smoothly")

for f in failures:
    print("FAIL:", f)
print("cycles_scene normals:", "failed" if failures else "passed", f"(closest corner: dot {worst:.6f})")
sys.exit(1 if failures else 0)
