#!/usr/bin/env bash
# octrace's command line end to end: bad input gets one line "octrace: error: ..." and
# exit 1; renders write what was asked, the same picture with every accelerator; stats
# says what the tree is; Ctrl-C and SIGTERM keep the image and a checkpoint, exit 130, and
# the checkpoint resumes; merge combines seeds; adaptive sampling's flags, statistics,
# resume and merge.
# Run by CTest with OCTRACE (the binary) and ROOT (the source tree) set.
set -u
O=$OCTRACE
S=$ROOT/scenes/cornell-bunny.json
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$(dirname "$0")/lib.sh"

small=(--width 32 --height 24 --spp 2 -q)

# Flags and files.
expect_error "no command" "subcommand is required" "$O"
expect_error "unknown flag" "--bogus" "$O" render "$S" --bogus
expect_error "unknown command" 'unknown command "frobnicate" (expected one of: render' "$O" frobnicate
expect_error "bench budget NaN" "--budget: must be a number" "$O" bench --budget nan
expect_error "bench scaling budget NaN" "--scaling-budget: must be a number" "$O" bench --scaling-budget nan
expect_error "unknown command with a newline: one line" 'frob\nnicate' "$O" $'frob\nnicate'
expect_error "flag value with a newline: one line" "--accel" "$O" render "$S" --accel $'oct\nree'
expect_error "missing scene" "nonexistent.json: cannot open scene file" "$O" render "$T/nonexistent.json"
printf '{\n  "camera": {"position": [0, 0, 1],\n    "look_at": [0, 0 0]}\n}\n' > "$T/bad.json"
expect_error "malformed JSON names the line" "bad.json:3: invalid JSON" "$O" render "$T/bad.json"
printf '{"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]},\n "render": {"widht": 5}}\n' > "$T/field.json"
expect_error "unknown field names line and field" "field.json:2: render.widht: unknown field" "$O" render "$T/field.json"
expect_error "unknown accelerator" "unknown accelerator \"kdtree\"" "$O" render "$S" --accel kdtree "${small[@]}"
expect_error "zero spp" "--spp" "$O" render "$S" --spp 0
expect_error "negative width" "--width" "$O" render "$S" --width -3
expect_error "unknown output format" "unknown image format" "$O" render "$S" --out "$T/x.bmp" "${small[@]}"
expect_error "output folder missing" "folder does not exist" "$O" render "$S" --out "$T/no/such/dir/x.png" "${small[@]}"
expect_error "unknown tone mapping" "unknown tone mapping" "$O" render "$S" --tonemap filmic "${small[@]}"
expect_error "resume from a non-checkpoint" "not an octrace checkpoint" "$O" render "$S" --resume "$S" "${small[@]}"
expect_error "stats of a missing scene" "cannot open scene file" "$O" stats "$T/none.json"
# Textures and environment maps: missing, corrupt, oversized (one line, exit 1, naming the file).
cam='"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]}'
printf '{%s, "materials": {"m": {"type": "pbr", "base_color_texture": "gone.png"}}}\n' "$cam" > "$T/tex_missing.json"
expect_error "missing texture" "gone.png: cannot read texture" "$O" render "$T/tex_missing.json" "${small[@]}"
printf 'not an image' > "$T/corrupt.png"
printf '{%s, "materials": {"m": {"type": "pbr", "emission_texture": "corrupt.png"}}}\n' "$cam" > "$T/tex_corrupt.json"
expect_error "corrupt texture" "corrupt.png: cannot read texture" "$O" render "$T/tex_corrupt.json" "${small[@]}"
printf '{%s, "materials": {"m": {"type": "pbr", "emission_texture": "gone.exr"}}}\n' "$cam" > "$T/exr_missing.json"
expect_error "missing EXR texture" "gone.exr: cannot read EXR" "$O" render "$T/exr_missing.json" "${small[@]}"
printf 'not an image' > "$T/corrupt.exr"
printf '{%s, "materials": {"m": {"type": "pbr", "base_color_texture": "corrupt.exr"}}}\n' "$cam" > "$T/exr_corrupt.json"
expect_error "corrupt EXR texture" "corrupt.exr: cannot read EXR" "$O" render "$T/exr_corrupt.json" "${small[@]}"
printf 'P5\n20000 2\n255\n' > "$T/huge.pgm"
head -c 40000 /dev/zero >> "$T/huge.pgm"
printf '{%s, "materials": {"m": {"type": "pbr", "normal_texture": "huge.pgm"}}, "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "m"}]}\n' "$cam" > "$T/tex_huge.json"
expect_error "oversized texture" "huge.pgm: texture is 20000x2, larger than 16384" "$O" render "$T/tex_huge.json" "${small[@]}"
printf '{%s, "environment": {"file": "sky.exr"}}\n' "$cam" > "$T/env_missing.json"
expect_error "missing environment map" "sky.exr: no such environment map file" "$O" render "$T/env_missing.json" "${small[@]}"
printf '{%s, "environment": {"file": "corrupt.png"}}\n' "$cam" > "$T/env_corrupt.json"
expect_error "corrupt environment map" "corrupt.png: cannot read image" "$O" render "$T/env_corrupt.json" "${small[@]}"
printf '{%s, "environment": {"file": "corrupt.png", "intensity": "bright"}}\n' "$cam" > "$T/env_type.json"
expect_error "environment field of the wrong type" "env_type.json:1: environment.intensity: expected a number" "$O" render "$T/env_type.json" "${small[@]}"
expect_error "no OpenGL 4.3" "needs OpenGL 4.3" env MESA_GL_VERSION_OVERRIDE=3.3 "$O" render "$S" "${small[@]}"

# Help and version.
"$O" --help > "$T/help" 2>&1 || fail "--help exited non-zero"
grep -q "render" "$T/help" || fail "--help does not list render"
"$O" --version | grep -q "^octrace [0-9]" || fail "--version"

# Renders to each format, with statistics.
for ext in png exr pfm; do
  "$O" render "$S" --out "$T/img.$ext" --stats "$T/stats.json" "${small[@]}" || fail "render to .$ext"
  [ -s "$T/img.$ext" ] || fail "no .$ext written"
  [ -s "$T/img.$ext.ckpt" ] || fail "no checkpoint beside .$ext"
done
for key in seconds setup_seconds spp width height rays rays_hit rays_per_second accel triangles spheres build_seconds gpu_bytes renderer; do
  grep -q "\"$key\"" "$T/stats.json" || fail "stats.json lacks $key"
done
# The same scene and seed give the same picture whichever accelerator traces it, bit for bit.
for accel in none octree bvh; do
  "$O" render "$S" --accel $accel --seed 7 --out "$T/accel-$accel.pfm" "${small[@]}" || fail "render --accel $accel"
done
cmp -s "$T/accel-none.pfm" "$T/accel-octree.pfm" || fail "render --accel none and --accel octree differ"
cmp -s "$T/accel-none.pfm" "$T/accel-bvh.pfm" || fail "render --accel none and --accel bvh differ"
"$O" stats "$S" --json > "$T/octree.json" || fail "stats --json"
for key in triangles spheres nodes leaves empty_leaves height references root_list max_leaf bytes build_seconds skipped_degenerate; do
  grep -q "\"$key\"" "$T/octree.json" || fail "stats --json lacks $key"
done
"$O" stats "$S" > "$T/octree.txt" || fail "stats"
printf '{"camera": {"position": [0.3, 0.3, 4], "look_at": [0.3, 0.3, 0]},\n "objects": [{"type": "mesh", "file": "%s"}]}\n' \
  "$ROOT/tests/data/nan_inf.obj" > "$T/nan_inf.json"
"$O" stats "$T/nan_inf.json" --json > "$T/nan_inf_stats.json" || fail "stats of a mesh with NaN and inf vertices"
# The values: the bunny's 336 triangles and the box's 12 (its 10 walls kept in the root
# list), a tree of whole groups of 8, bytes that are its nodes and indices, the text form
# saying the same, and nan_inf.obj's three unusable triangles of four skipped.
python3 - "$T/octree.json" "$T/octree.txt" "$T/nan_inf_stats.json" <<'PY' || fail "stats: values"
import json, sys
s = json.load(open(sys.argv[1]))
assert (s["accel"], s["triangles"], s["spheres"], s["root_list"]) == ("octree", 348, 0, 10), s
interior = s["nodes"] - s["leaves"]
assert interior >= 1 and s["nodes"] == 1 + 8 * interior, s
assert 0 <= s["empty_leaves"] < s["leaves"] and s["height"] >= 1, s
assert s["references"] >= s["triangles"] - s["root_list"] and 1 <= s["max_leaf"] <= 16, s
assert s["bytes"] == 16 * s["nodes"] + 4 * (s["references"] + s["root_list"]), s
assert s["build_seconds"] > 0 and s["skipped_degenerate"] == 0, s
text = dict(line.split(None, 1) for line in open(sys.argv[2]) if line.strip())
for key in ("triangles", "spheres", "nodes", "leaves", "empty_leaves", "height", "references", "max_leaf", "bytes",
            "skipped_degenerate"):
    assert int(text[key]) == s[key], (key, text[key], s[key])
bad = json.load(open(sys.argv[3]))
assert (bad["triangles"], bad["skipped_degenerate"]) == (4, 3), bad
PY
"$O" stats "$S" --accel bvh > /dev/null || fail "stats --accel bvh"

# Ray casting with the CPU mirror: rays per second, and the work per ray it counts (brute
# force tests all 348 primitives of the bunny's scene, the octree far fewer).
"$O" raycast "$S" --rays diffuse --count 4096 --accel none --accel octree --cpu --repeat 1 --json > "$T/rc.json" ||
  fail "raycast --cpu --json"
python3 - "$T/rc.json" <<'PY' || fail "raycast --cpu: work per ray"
import json, sys
r = {a["accel"]: a for a in json.load(open(sys.argv[1]))["results"]}
assert r["none"]["tests_per_ray"] == 348 and r["none"]["steps_per_ray"] == 0, r["none"]
o = r["octree"]
assert o["work_rays"] == 4096 and o["lanes"] == 8, o
assert 0 < o["tests_per_ray"] < 348 / 4 and o["steps_per_ray"] > 0, o
assert 0 < o["busy_steps"] <= 1 and 0 < o["busy_tests"] <= 1, o
PY
"$O" raycast "$S" --rays diffuse --count 4096 --cpu --repeat 1 | grep -q "steps and .* tests per ray; 8-lane groups keep" ||
  fail "raycast --cpu does not print the work per ray"

# Warnings, where rendering can go on.
"$O" render "$ROOT/scenes/cornell-empty.json" --out "$T/e.png" "${small[@]}" 2> "$T/err" || fail "empty box"
printf '{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}}\n' > "$T/empty.json"
"$O" render "$T/empty.json" --out "$T/e2.png" "${small[@]}" 2> "$T/err" || fail "empty scene must render"
grep -q "no objects" "$T/err" || fail "empty scene: no warning ($(cat "$T/err"))"
expect_error "diffuse rays of a scene without surfaces" "has no surface" "$O" raycast "$T/empty.json" --rays diffuse
expect_error "raycast --count with camera rays" "--count: applies to diffuse rays" "$O" raycast "$S" --count 5
expect_error "raycast --width with diffuse rays" "--width: applies to primary rays" "$O" raycast "$S" --rays diffuse --width 5
expect_error "more camera rays than a ray set holds" "32768x32768 primary rays are more than" \
  "$O" raycast "$S" --width 32768 --height 32768
# A bench of nothing it can measure records why in its reports and exits 1 saying so.
expect_error "bench of an empty scene" "the first failure: $T/empty.json: has no triangles or spheres to measure" \
  "$O" bench --quick --scenes "$T/empty.json" --accels octree --no-scaling --no-raycast --no-plots -q --out "$T/bench-empty"
grep -q "empty.json: has no triangles or spheres to measure" "$T/bench-empty/table.md" || fail "bench of an empty scene: table.md"
printf '{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 10]}, "materials": {"m": {}},\n "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]}\n' > "$T/away.json"
"$O" render "$T/away.json" --out "$T/a.png" --max-depth 0 "${small[@]}" 2> "$T/err" || fail "camera looking away must render"
grep -q "no ray hit anything" "$T/err" || fail "camera looking away: no warning ($(cat "$T/err"))"

# Interruption: the image so far and a checkpoint, exit 130, then resume to completion.
for sig in INT TERM; do
  "$O" render "$S" --width 48 --height 48 --spp 1000000 --out "$T/int.png" --stats "$T/int.json" > /dev/null 2>&1 &
  pid=$!
  sleep 4
  kill -s $sig $pid
  wait $pid
  rc=$?
  [ $rc -eq 130 ] || fail "SIG$sig: exit $rc, expected 130"
  [ -s "$T/int.png" ] || fail "SIG$sig: no image written"
  [ -s "$T/int.png.ckpt" ] || fail "SIG$sig: no checkpoint written"
  grep -q '"interrupted": true' "$T/int.json" || fail "SIG$sig: stats do not say interrupted"
done
done_spp=$(sed -n 's/.*"spp": \([0-9]*\).*/\1/p' "$T/int.json")
[ "${done_spp:-0}" -ge 1 ] || fail "interrupted render did no pass"
"$O" render "$S" --width 48 --height 48 --spp $((done_spp + 2)) --resume "$T/int.png.ckpt" --out "$T/res.png" --stats "$T/res.json" -q \
  || fail "resume"
grep -q "\"spp\": $((done_spp + 2))" "$T/res.json" || fail "resumed render did not reach its spp"

# Merge: two seeds combine; a mismatch is refused.
"$O" render "$S" --seed 1 --out "$T/m1.pfm" "${small[@]}" && "$O" render "$S" --seed 2 --out "$T/m2.pfm" "${small[@]}" || fail "seed renders"
"$O" merge "$T/m1.pfm.ckpt" "$T/m2.pfm.ckpt" --out "$T/merged.png" 2> /dev/null || fail "merge"
[ -s "$T/merged.png" ] || fail "merge wrote nothing"
expect_error "merge of the same seed" "repeats samples 0..1 of seed 1 (sobol) of" "$O" merge "$T/m1.pfm.ckpt" "$T/m1.pfm.ckpt" --out "$T/x.png"
"$O" merge "$T/m1.pfm.ckpt" "$T/m2.pfm.ckpt" --out "$T/m12.png" --checkpoint "$T/m12.ckpt" 2> /dev/null || fail "merge to a checkpoint"
expect_error "merge of a merged seed again" "repeats samples 0..1 of seed 2 (sobol) of" "$O" merge "$T/m12.ckpt" "$T/m2.pfm.ckpt" --out "$T/x.png"
expect_error "merge over one of its inputs" "(--checkpoint) is also an input checkpoint" \
  "$O" merge "$T/m1.pfm.ckpt" "$T/m2.pfm.ckpt" --out "$T/x.png" --checkpoint "$T/m1.pfm.ckpt"
expect_error "merge into a missing folder" "its folder does not exist" \
  "$O" merge "$T/m1.pfm.ckpt" "$T/m2.pfm.ckpt" --out "$T/x.png" --checkpoint "$T/nowhere/x.ckpt"
[ ! -e "$T/x.png" ] || fail "a refused merge wrote its image"

# Shards of one sequence (--first-sample) merge into the single render, up to float rounding;
# overlapping shards are refused; the independent sampler is there for comparison.
"$O" render "$S" --first-sample 0 --out "$T/sh0.pfm" "${small[@]}" && "$O" render "$S" --first-sample 2 --out "$T/sh1.pfm" "${small[@]}" \
  && "$O" render "$S" --spp 4 --out "$T/sh.pfm" --width 32 --height 24 -q || fail "shard renders"
"$O" merge "$T/sh1.pfm.ckpt" "$T/sh0.pfm.ckpt" --out "$T/shm.pfm" 2> /dev/null || fail "merge of shards"
python3 - "$T/sh.pfm" "$T/shm.pfm" <<'PY' || fail "merged shards differ from the single render"
import struct, sys
def pfm(p):
    d = open(p, "rb").read().split(b"\n", 3)
    return struct.unpack("<%df" % (len(d[3]) // 4), d[3])
a, b = pfm(sys.argv[1]), pfm(sys.argv[2])
bad = sum(1 for x, y in zip(a, b) if abs(x - y) > 1e-5 * max(1e-3, abs(x)))
sys.exit(1 if bad or len(a) != len(b) else 0)
PY
"$O" render "$S" --first-sample 1 --out "$T/sh2.pfm" "${small[@]}" || fail "shard render"
expect_error "merge of overlapping shards" "repeats samples 1..2 of seed 0 (sobol) of" "$O" merge "$T/sh0.pfm.ckpt" "$T/sh2.pfm.ckpt" --out "$T/x.png"
"$O" render "$S" --sampler independent --out "$T/ind.pfm" "${small[@]}" || fail "independent sampler"
"$O" merge "$T/sh0.pfm.ckpt" "$T/ind.pfm.ckpt" --out "$T/mixed.pfm" 2> /dev/null || fail "merge of two samplers' samples"
expect_error "an unknown sampler" "--sampler: unknown sampler \"halton\"" "$O" render "$S" --sampler halton --out "$T/x.png" "${small[@]}"
expect_error "a shard past the last sample index" "--first-sample: 4294967295 + 2 spp" "$O" render "$S" --first-sample 4294967295 --out "$T/x.png" "${small[@]}"
expect_error "resuming a shard at another start" "starts at sample 2, not at --first-sample 0" \
  "$O" render "$S" --resume "$T/sh1.pfm.ckpt" --out "$T/x.png" --width 32 --height 24 --spp 4 -q

# Outputs that are no regular files, and shader dumps that cannot be written.
mkfifo "$T/fifo"
expect_error "stats into a pipe" "is not a regular file" "$O" render "$S" --out "$T/p.png" --stats "$T/fifo" "${small[@]}"
mkdir -p "$T/dump/pathtrace_none_storage.comp"
expect_error "a shader dump onto a folder" "pathtrace_none_storage.comp: is not a regular file" "$O" shaders --dump "$T/dump"
expect_error "a shader dump into a file" "cannot make this folder" "$O" shaders --dump "$T/fifo"
printf '{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}, "render": {"width": 32768, "height": 32768}}\n' > "$T/wide.json"
expect_error "a window wider than a window can be" "render.width x render.height: a window of 32768x32768" "$O" view "$T/wide.json"
"$O" render "$S" --seed 3 --width 16 --height 16 --spp 1 -q --out "$T/m3.pfm" || fail "small render"
expect_error "merge of different sizes" "is 16x16" "$O" merge "$T/m1.pfm.ckpt" "$T/m3.pfm.ckpt" --out "$T/x.png"

# Adaptive sampling: bad flags and fields get one line; a render reports its samples, resumes
# bit for bit, and merge refuses it, saying why.
expect_error "a negative noise threshold" "--noise-threshold: noise threshold -0.1 is not a number of 0 (off) or more" "$O" render "$S" --noise-threshold -0.1 --out "$T/x.png" "${small[@]}"
expect_error "a NaN noise threshold" "--noise-threshold: noise threshold nan" "$O" render "$S" --noise-threshold nan --out "$T/x.png" "${small[@]}"
expect_error "a minimum above spp" "--min-spp: minimum of 3 spp is more than the render's 2 spp" "$O" render "$S" --noise-threshold 0.1 --min-spp 3 --out "$T/x.png" "${small[@]}"
expect_error "a negative minimum" "--min-spp: minimum spp -4 is negative" "$O" render "$S" --noise-threshold 0.1 --min-spp -4 --out "$T/x.png" "${small[@]}"
expect_error "a minimum without a threshold" "--min-spp: applies to adaptive sampling only" "$O" render "$S" --min-spp 2 --out "$T/x.png" "${small[@]}"
expect_error "an unknown dispatch" "--adaptive-dispatch: unknown dispatch \"rows\"" "$O" render "$S" --adaptive-dispatch rows --out "$T/x.png" "${small[@]}"
printf '{"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]},\n "render": {"spp": 8, "noise_threshold": 0.1, "min_spp": 9}}\n' > "$T/ad.json"
expect_error "a scene's minimum above its spp" "ad.json: render.min_spp: minimum of 9 spp is more than the render's 8 spp" "$O" render "$T/ad.json" --out "$T/x.png" -q
printf '{"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]},\n "render": {"noise_threshold": -1}}\n' > "$T/ad2.json"
expect_error "a scene's negative threshold" "ad2.json:2: render.noise_threshold: -1 is out of range" "$O" render "$T/ad2.json" --out "$T/x.png" -q
ad=(--width 32 --height 24 --noise-threshold 0.05 --min-spp 8)
"$O" render "$S" "${ad[@]}" --spp 40 --out "$T/ad.pfm" --stats "$T/ad.stats" 2> "$T/ad.log" || fail "adaptive render"
grep -q "40 spp at most, .* on average, .*% of pixels converged" "$T/ad.log" || fail "adaptive summary line: $(cat "$T/ad.log")"
python3 - "$T/ad.stats" <<'PY' || fail "adaptive statistics"
import json, sys
j = json.load(open(sys.argv[1]))
assert 8 * 32 * 24 <= j["samples_total"] < 40 * 32 * 24, j["samples_total"]
assert 0 < j["pixels_converged"] <= 32 * 24, j["pixels_converged"]
assert j["min_spp"] == 8 and abs(j["noise_threshold"] - 0.05) < 1e-9
PY
"$O" render "$S" "${ad[@]}" --spp 20 --out "$T/ad20.pfm" -q || fail "adaptive part render"
"$O" render "$S" "${ad[@]}" --spp 40 --resume "$T/ad20.pfm.ckpt" --out "$T/adr.pfm" -q || fail "adaptive resume"
cmp -s "$T/ad.pfm" "$T/adr.pfm" || fail "a resumed adaptive render differs from the uninterrupted one"
expect_error "resuming with another threshold" "was rendered with noise threshold 0.05, not 0.1" \
  "$O" render "$S" --width 32 --height 24 --spp 40 --noise-threshold 0.1 --min-spp 8 --resume "$T/ad20.pfm.ckpt" --out "$T/x.pfm" -q
expect_error "merging an adaptive render" "ad.pfm.ckpt: was rendered with adaptive sampling (noise threshold 0.05)" \
  "$O" merge "$T/ad.pfm.ckpt" --out "$T/x.png"
"$O" render "$S" --noise-threshold 0 --out "$T/off.pfm" "${small[@]}" && "$O" render "$S" --out "$T/plain.pfm" "${small[@]}" \
  && cmp -s "$T/off.pfm" "$T/plain.pfm" || fail "--noise-threshold 0 is not the plain render"

if [ $failures -gt 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all command-line checks passed"
