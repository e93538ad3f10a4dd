#!/usr/bin/env bash
# octrace bench --quick end to end: it finishes, and writes every report with the
# structure they promise (files, CSV columns, JSON keys, a none/octree/BVH row per
# scene, the scaling series, ray casting, plots). Speed is not checked: only that each
# figure is there, or that a missing one says why. Also the octree sweep (one scene) and
# bad flags.
# Run by CTest with OCTRACE (the binary) and ROOT (the source tree) set.
set -u
O=$OCTRACE
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$(dirname "$0")/lib.sh"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# The four thesis scenes' models; one that scripts/get-assets.sh could not bring skips this.
for m in deer/deer_1508.obj space/hubble_nasa_7672.obj dragon/dragon_100k.obj; do
  why=$(awk -F'\t' -v m="$m" '$1 == m {print $2}' "$ROOT/assets/models/UNAVAILABLE" 2> /dev/null)
  [ -z "$why" ] || { echo "octrace-test: unavailable asset: $m: $why"; exit 77; }
done

expect_error "bad size" "--size" "$O" bench --size 600 --no-plots
expect_error "unknown accelerator" "unknown accelerator \"kdtree\"" "$O" bench --accels kdtree --no-plots
expect_error "repeated accelerator" "given twice" "$O" bench --accels bvh,bvh --no-plots
expect_error "unknown scene" "unknown scene \"moon\"" "$O" bench --scenes moon --no-plots
expect_error "sweep flag without sweep" "needs --sweep-octree" "$O" bench --depths 8 --no-plots
expect_error "rounds out of range" "--rounds: Value 0 not in range" "$O" bench --rounds 0 --no-plots
expect_error "flag the sweep does not take" "does not apply" "$O" bench --sweep-octree --accels bvh --no-plots
expect_error "unwritable output" "cannot create the output folder" "$O" bench --out /proc/no/such --no-plots
# A bench that could measure no scene (here: its one scene's model is missing) says why
# and exits 1, after writing the reports of what it tried.
cat > "$T/no-model.json" << 'JSON'
{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}, "materials": {"m": {}},
 "objects": [{"type": "mesh", "file": "no-such-model.obj", "material": "m"}]}
JSON
expect_error "nothing measured" "bench measured no scene (its reports are in $T/nothing); the first failure: " \
  "$O" bench --quick --quiet --scenes "$T/no-model.json" --no-scaling --no-plots --out "$T/nothing"
grep -q "no-such-model.obj" "$T/err" || fail "nothing measured: the error does not name the missing model: $(cat "$T/err")"
[ -f "$T/nothing/table.md" ] || fail "nothing measured: no table.md written"

start=$(date +%s)
"$O" bench --quick --out "$T/q" > "$T/q.md" 2> "$T/q.err" || fail "bench --quick exited $?: $(tail -3 "$T/q.err")"
echo "bench --quick took $(( $(date +%s) - start )) s"
for f in bench.json table.md runs.csv raycast.csv scaling.csv plot_bench.py rays_vs_triangles.png speedup.png \
         raycast_vs_triangles.png; do
  [ -s "$T/q/$f" ] || fail "bench --quick wrote no $f"
done
for f in rays_vs_triangles.png speedup.png raycast_vs_triangles.png; do
  [ "$(head -c 8 "$T/q/$f" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$f is not a PNG"
done
grep -q "| scene | triangles | variant | total time \[s\] | ms per frame | GPU memory \[MB\] | octrace buffers \[MB\] | nodes | height | rays/s | speed-up |" "$T/q/table.md" ||
  fail "table.md lacks the Table 6.2 header"
grep -q "| 1 bunny (simplified) |" "$T/q.md" ||
  fail "bench printed no table"
grep -q "| scene | rays | octree, GPU | octree, 1 CPU thread | BVH, GPU | BVH, 1 CPU thread |" "$T/q/table.md" ||
  fail "table.md lacks the ray-casting speed-ups on the GPU and one CPU thread"
grep -q "| series | scene | rays | tracer | steps/ray | tests/ray | busy step slots | busy test slots |" "$T/q/table.md" ||
  fail "table.md lacks the work per ray"

"$PY" - "$T/q" <<'PYEOF' || fail "bench --quick output structure (above)"
import csv, json, math, os, sys
d = sys.argv[1]
bad = []
def need(cond, what):
    if not cond:
        bad.append(what)
def pos(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0
b = json.load(open(os.path.join(d, "bench.json")))
for k in ("octrace", "machine", "settings", "embree", "runs", "raycast", "scaling", "wall_seconds"):
    need(k in b, f"bench.json lacks {k}")
for k in ("gl_renderer", "gl_vendor", "gl_version", "cpu_model", "cores", "memory_bytes", "os",
          "gpu_memory_source", "started", "finished", "load_average_start", "load_average_end"):
    need(k in b["machine"], f"machine lacks {k}")
need(b["machine"]["cores"] >= 1 and b["machine"]["gl_renderer"], "machine: no cores or GL_RENDERER")
need(b["settings"]["quick"] is True, "settings.quick is not true")
run_keys = ("scene", "label", "accel", "status", "triangles", "model_triangles", "total_seconds", "ms_per_frame",
            "estimate_basis", "passes_done", "measured_seconds", "rays", "rays_hit", "rays_per_second", "speedup",
            "gpu_bytes", "gpu_memory_mb", "accel_nodes", "accel_height", "accel_bytes", "build_seconds", "note")
runs = b["runs"]
need(len(runs) == 12, f"{len(runs)} runs, expected 12 (4 scenes x 3 accelerators)")
for scene in ("bunny", "deer", "hubble", "dragon"):
    accels = sorted(r["accel"] for r in runs if r["scene"] == scene)
    need(accels == ["bvh", "none", "octree"], f"{scene}: runs {accels}")
for r in runs:
    tag = f'{r.get("scene")}/{r.get("accel")}'
    for k in run_keys:
        need(k in r, f"run {tag} lacks {k}")
    need(r["status"] in ("measured", "estimated", "failed"), f"run {tag}: status {r['status']}")
    need(r.get("rounds") == (0 if r["status"] == "failed" else 1) and r.get("slowest_rays_per_second") is None,
         f"run {tag}: rounds {r.get('rounds')}, slowest {r.get('slowest_rays_per_second')} in a one-round table")
    need(bool(r["note"]), f"run {tag}: no note")
    if r["status"] == "failed":
        continue
    for k in ("total_seconds", "ms_per_frame", "rays_per_second", "gpu_bytes", "passes_done"):
        need(pos(r[k]), f"run {tag}: {k} = {r[k]}")
    if not all(pos(r[k]) for k in ("total_seconds", "ms_per_frame", "spp")):
        continue
    need(r["estimate_basis"] == ("measured" if r["status"] == "measured" else r["estimate_basis"]) and
         r["estimate_basis"] in ("measured", "rays", "work"), f"run {tag}: basis {r['estimate_basis']}")
    need(abs(r["ms_per_frame"] - r["total_seconds"] * 1000 / r["spp"]) <= 1e-6 * r["ms_per_frame"],
         f"run {tag}: ms per frame is not total / spp")
    if r["accel"] != "none":
        need(pos(r["accel_nodes"]) and pos(r["accel_height"]), f"run {tag}: no nodes/height")
    if r["status"] == "estimated":
        need(r["note"].startswith("estimate"), f"run {tag}: an estimate whose note does not say so")
for scene in ("bunny", "deer", "hubble", "dragon"):
    none = [r for r in runs if r["scene"] == scene and r["accel"] == "none"][0]
    if none["status"] != "failed" and pos(none["rays_per_second"]):
        need(none["speedup"] == 1, f"{scene}: none's speed-up is {none['speedup']}")
        for r in runs:
            if r["scene"] == scene and r["status"] != "failed" and pos(r["rays_per_second"]) and pos(r["speedup"]):
                want = r["rays_per_second"] / none["rays_per_second"]
                need(abs(r["speedup"] - want) <= 1e-9 * want, f"{scene}/{r['accel']}: speed-up is not the rays/s ratio")
scaling = b["scaling"]
need(len(scaling) == 12, f"{len(scaling)} scaling points, expected 12 (6 meshes x octree, BVH)")
need(max([p["triangles"] or 0 for p in scaling] + [0]) >= 1100000, "no scaling point of 1.1M triangles or more")
for p in scaling:
    for k in ("mesh", "accel", "status", "triangles", "build_seconds", "bytes_per_triangle", "gpu_bytes_per_triangle",
              "rays_per_second", "accel_nodes", "accel_height", "note"):
        need(k in p, f"scaling {p.get('mesh')} lacks {k}")
    if p["status"] == "measured":
        need(all(pos(p[k]) for k in ("rays_per_second", "bytes_per_triangle", "build_seconds", "gpu_bytes_per_triangle")),
             f"scaling {p['mesh']}/{p['accel']}: a figure is missing")
    else:
        need(bool(p["note"]), f"scaling {p['mesh']}/{p['accel']}: failed without a note")
rc = b["raycast"]
for scene in ("bunny", "deer", "hubble", "dragon"):
    for rays in ("primary", "diffuse"):
        tracers = sorted(r["tracer"] for r in rc if r["scene"] == scene and r["rays"] == rays and r["series"] == "table")
        need(tracers == ["bvh", "bvh-cpu", "embree", "none", "none-cpu", "octree", "octree-cpu"], f"raycast {scene} {rays}: {tracers}")
for r in rc:
    # The CPU mirror runs the GPU's traversal code: on the same rays it agrees with the
    # reference as the GPU does.
    if r["tracer"].endswith("-cpu") and r["status"] == "measured" and r["agreement"] is not None:
        g = [q for q in rc if (q["series"], q["scene"], q["rays"], q["tracer"] + "-cpu") ==
             (r["series"], r["scene"], r["rays"], r["tracer"]) and q["agreement"] is not None]
        need(len(g) == 1, f"raycast {r['scene']} {r['rays']} {r['tracer']}: no GPU row to compare with")
        if len(g) == 1 and g[0]["stride"] == r["stride"]:
            need(abs(r["agreement"] - g[0]["agreement"]) <= 1e-3,
                 f"raycast {r['scene']} {r['rays']} {r['tracer']}: agreement {r['agreement']}, the GPU's {g[0]['agreement']}")
    # Work counts: brute force tests every primitive of the scene on each closest-hit ray
    # and steps nowhere; an accelerator tests fewer, and its lanes are busy a share of the time.
    if r["tracer"].endswith("-cpu") and r["status"] == "measured":
        need(pos(r["work_rays"]) and r["work_rays"] <= 65536, f"raycast {r['scene']} {r['tracer']}: work_rays {r['work_rays']}")
        if r["tracer"] == "none-cpu":
            need(r["steps_per_ray"] == 0 and r["busy_tests"] == 1 and r["tests_per_ray"] == r["triangles"],
                 f"raycast {r['scene']} none-cpu: {r['steps_per_ray']} steps, {r['tests_per_ray']} tests per ray, busy {r['busy_tests']}")
        else:
            need(pos(r["steps_per_ray"]) and 0 < r["tests_per_ray"] < r["triangles"] / 4,
                 f"raycast {r['scene']} {r['tracer']}: {r['steps_per_ray']} steps, {r['tests_per_ray']} tests per ray")
            need(0 < r["busy_steps"] <= 1 and 0 < r["busy_tests"] <= 1,
                 f"raycast {r['scene']} {r['tracer']}: busy {r['busy_steps']} {r['busy_tests']}")
    need(r["status"] in ("measured", "failed"), f"raycast status {r['status']}")
    if r["status"] == "measured":
        need(pos(r["rays_per_second"]) and pos(r["count"]), "raycast: no rays/s")
    else:
        need(bool(r["note"]), "raycast: failed without a note")
if b["embree"].startswith("Embree"):
    gpu = [r for r in rc if r["tracer"] != "embree" and r["status"] == "measured"]
    need(all(pos(r["over_embree"]) for r in gpu), "no ratio to Embree")
def header(name):
    with open(os.path.join(d, name)) as f:
        rows = list(csv.reader(f))
    widths = {len(row) for row in rows}
    need(len(widths) == 1, f"{name}: rows of different widths {widths}")
    return rows[0], rows[1:]
h, rows = header("runs.csv")
need(len(rows) == 12, f"runs.csv: {len(rows)} rows")
for k in run_keys:
    need(k in h, f"runs.csv lacks column {k}")
h, rows = header("scaling.csv")
need(len(rows) == 12 and "bytes_per_triangle" in h and "build_seconds" in h, "scaling.csv columns/rows")
h, rows = header("raycast.csv")
need(len(rows) == len(rc) and "over_embree" in h, "raycast.csv columns/rows")
for line in bad:
    print("  " + line)
sys.exit(1 if bad else 0)
PYEOF

"$O" bench --sweep-octree --quick --scenes bunny --out "$T/s" > "$T/s.md" 2> "$T/s.err" ||
  fail "bench --sweep-octree --quick exited $?: $(tail -3 "$T/s.err")"
for f in sweep.json sweep.md sweep.csv sweep.png; do [ -s "$T/s/$f" ] || fail "the sweep wrote no $f"; done
"$PY" - "$T/s" <<'PYEOF' || fail "sweep output structure (above)"
import json, os, sys
s = json.load(open(os.path.join(sys.argv[1], "sweep.json")))
pts = s["points"]
grid = sorted((p["leaf_size"], p["max_depth"]) for p in pts)
bad = []
if grid != sorted((l, d) for l in s["leaf_sizes"] for d in s["max_depths"]):
    bad.append(f"sweep grid {grid}")
for p in pts:
    for k in ("scene", "leaf_size", "max_depth", "status", "accel_nodes", "accel_height", "accel_bytes",
              "build_seconds", "rays_per_second", "primary_rays_per_second", "diffuse_rays_per_second"):
        if k not in p:
            bad.append(f"sweep point lacks {k}")
    pos = lambda v: isinstance(v, (int, float)) and v > 0
    if p["status"] == "measured" and not (pos(p["rays_per_second"]) and pos(p["primary_rays_per_second"])):
        bad.append("sweep point without rays/s")
for line in bad:
    print("  " + line)
sys.exit(1 if bad else 0)
PYEOF

# The table in two rounds: every run is measured twice and keeps its faster round.
"$O" bench --quick --scenes bunny,deer --accels none,octree --rounds 2 --no-scaling --no-raycast --no-plots \
  --out "$T/r" > "$T/r.md" 2> "$T/r.err" || fail "bench --rounds 2 exited $?: $(tail -3 "$T/r.err")"
grep -q "the table measured in 2 rounds, each run keeping its fastest" "$T/r/table.md" ||
  fail "table.md does not say the table was measured in 2 rounds"
"$PY" - "$T/r" <<'PYEOF' || fail "bench --rounds 2 output (above)"
import json, os, sys
b = json.load(open(os.path.join(sys.argv[1], "bench.json")))
bad = []
runs = b["runs"]
if b["settings"]["rounds"] != 2:
    bad.append(f'settings.rounds is {b["settings"]["rounds"]}')
if sorted((r["scene"], r["accel"]) for r in runs) != [("bunny", "none"), ("bunny", "octree"), ("deer", "none"),
                                                       ("deer", "octree")]:
    bad.append(f"runs: {[(r['scene'], r['accel']) for r in runs]} (each run once, with its best round)")
for r in runs:
    tag = f'{r["scene"]}/{r["accel"]}'
    if r["status"] == "failed":
        bad.append(f"run {tag} failed: {r['note']}")
        continue
    if r["rounds"] != 2:
        bad.append(f"run {tag}: {r['rounds']} rounds")
    if not (0 < r["slowest_rays_per_second"] <= r["rays_per_second"]):
        bad.append(f"run {tag}: slowest round {r['slowest_rays_per_second']}, kept {r['rays_per_second']}")
    if "the fastest of 2 rounds" not in r["note"]:
        bad.append(f"run {tag}: the note does not name the rounds: {r['note']}")
    if r["accel"] == "octree":
        none = [n for n in runs if n["scene"] == r["scene"] and n["accel"] == "none"][0]
        if abs(r["speedup"] - r["rays_per_second"] / none["rays_per_second"]) > 1e-9 * r["speedup"]:
            bad.append(f"run {tag}: the speed-up is not the kept rounds' ratio")
for line in bad:
    print("  " + line)
sys.exit(1 if bad else 0)
PYEOF

if [ $failures -gt 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all bench checks passed"
