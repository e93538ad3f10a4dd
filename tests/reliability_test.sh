#!/usr/bin/env bash
# Bad input never crashes octrace: every file of tests/data/bad, and flags, outputs,
# shaders and checkpoints made bad here, must give either one line "octrace: error: ..." with
# exit status 1, or a render (exit 0) whose stderr holds only "octrace: warning: ..." lines;
# where the case says so, a warning with a count. Never a crash, a hang, a sanitizer report,
# or an image that is entirely black without a warning.
# Run by CTest with OCTRACE (the binary) and ROOT (the source tree) set.
set -u
O=$OCTRACE
B=$ROOT/tests/data/bad
T=$(mktemp -d)
trap 'chmod -R u+w "$T" 2> /dev/null; rm -rf "$T"' EXIT
. "$(dirname "$0")/lib.sh"
checks=0
limit=120  # seconds; a run that takes longer is a hang
small=(--width 32 --height 24 --spp 2 -q)

# run CMD...: runs it with a time limit; sets rc, and leaves stderr in $T/err.
run() {
  checks=$((checks + 1))
  timeout -k 5 $limit "$@" > "$T/out" 2> "$T/err"
  rc=$?
}

# Problems any outcome must not show: a hang, a signal, a sanitizer or runtime report.
sane() {
  local desc=$1
  if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then fail "$desc: hung (no answer within ${limit}s)"; return 1; fi
  if [ $rc -gt 128 ]; then fail "$desc: killed by signal $((rc - 128)): $(head -c 400 "$T/err")"; return 1; fi
  # (octrace's own lines may name a signal: the importer's child crashing is reported so.)
  if grep -v '^octrace: \(error\|warning\): ' "$T/err" |
    grep -qE 'AddressSanitizer|runtime error:|terminate called|Assertion .* failed|Segmentation fault|Aborted'; then
    fail "$desc: crash report: $(head -c 400 "$T/err")"
    return 1
  fi
  return 0
}

# is_black IMAGE.pfm: whether every pixel is exactly 0.
is_black() {
  python3 - "$1" << 'EOF'
import struct, sys
data = open(sys.argv[1], "rb").read()
parts = data.split(b"\n", 3)
w, h = map(int, parts[1].split())
values = struct.unpack("<%df" % (3 * w * h), parts[3][: 12 * w * h])
sys.exit(0 if all(v == 0.0 for v in values) else 1)
EOF
}

# check_error DESC WANT: exit 1 and exactly one line that is not a warning, the error.
check_error() {
  local desc=$1 want=$2
  [ $rc -eq 1 ] || { fail "$desc: exit $rc, expected 1 ($(head -c 300 "$T/err"))"; return; }
  [ "$(grep -vc '^octrace: warning: ' "$T/err")" -eq 1 ] || { fail "$desc: expected one error line, got: $(cat "$T/err")"; return; }
  grep -q '^octrace: error: ' "$T/err" || { fail "$desc: no 'octrace: error:' line: $(cat "$T/err")"; return; }
  [ "$want" = - ] || grep -qF -- "$want" "$T/err" || fail "$desc: '$want' not in: $(cat "$T/err")"
}

# check_render DESC WANT IMAGE: exit 0, only warnings on stderr, an image, and a warning
# containing WANT and a number (WANT "-": no warning asked for). A black image needs a warning.
check_render() {
  local desc=$1 want=$2 image=$3
  [ $rc -eq 0 ] || { fail "$desc: exit $rc, expected a render: $(head -c 300 "$T/err")"; return; }
  if grep -qv '^octrace: warning: ' "$T/err"; then fail "$desc: stderr has more than warnings: $(cat "$T/err")"; return; fi
  [ -s "$image" ] || { fail "$desc: no image written"; return; }
  if [ "$want" != - ]; then
    grep -F -- "$want" "$T/err" | grep -q '[0-9]' || fail "$desc: no warning with '$want' and a count: $(cat "$T/err")"
  fi
  if is_black "$image" && ! grep -q '^octrace: warning: .*[0-9]' "$T/err"; then
    fail "$desc: the image is entirely black and no warning says so"
  fi
}

# expect DESC KIND WANT CMD...   KIND: error (check_error), render (check_render of $T/img.pfm),
# either (an error or a render, both checked as above).
expect() {
  local desc=$1 kind=$2 want=$3
  shift 3
  rm -f "$T/img.pfm"
  run "$@"
  sane "$desc" || return
  case $kind in
    error) check_error "$desc" "$want" ;;
    render) check_render "$desc" "$want" "$T/img.pfm" ;;
    either) if [ $rc -eq 0 ]; then check_render "$desc" - "$T/img.pfm"; else check_error "$desc" -; fi ;;
  esac
}

# render_scene SCENE [FLAGS...]: a small render to $T/img.pfm (a script, so that timeout can run it).
cat > "$T/render_scene" << EOF
#!/usr/bin/env bash
exec "$O" render "\$1" --out "$T/img.pfm" ${small[*]} "\${@:2}"
EOF
chmod +x "$T/render_scene"
render_scene=$T/render_scene

# A scene showing one mesh file in front of a grey background, lit by it.
mesh_scene() {
  printf '{"camera": {"position": [0.3, 0.3, 4], "look_at": [0.3, 0.3, 0]}, "background": [0.5, 0.5, 0.5],\n "objects": [{"type": "mesh", "file": "%s"}]}\n' "$1" > "$T/mesh.json"
  echo "$T/mesh.json"
}

# ---- Mesh files: each in a scene of its own.
while read -r file kind want; do
  [ -z "$file" ] || [ "${file:0:1}" = "#" ] && continue
  [ -f "$B/$file" ] || { fail "$file: missing from tests/data/bad"; continue; }
  expect "mesh $file" "$kind" "$want" "$render_scene" "$(mesh_scene "$B/$file")"
done << 'EOF'
# file                         outcome  the error or warning says
truncated_ascii.ply            either   -
truncated_binary.ply           error    truncated_binary.ply
truncated.ply.gz               error    gzip
bad_crc.ply.gz                 error    gzip
empty.ply.gz                   error    empty
index_out_of_range_binary.ply  error    out of range
negative_index_binary.ply      error    out of range
huge_face_count.ply            error    huge_face_count.ply
huge_vertex_count.ply          error    huge_vertex_count.ply
header_only.ply                error    header_only.ply
negative_index.obj             error    out of range
zero_index.obj                 error    index
truncated.obj                  either   -
binary_garbage.obj             error    no triangles
points_and_lines_only.obj      error    points_and_lines_only.obj
comments_only.obj              error    no triangles
missing_mtl.obj                render   importer reported
unknown_format.xyz             error    unknown_format.xyz
malformed.gltf                 error    malformed.gltf
missing_buffer.gltf            error    no_such_buffer.bin
buffer_too_short.gltf          error    buffer_too_short.gltf
index_out_of_range.gltf        error    index_out_of_range.gltf
accessor_past_buffer.gltf      error    out of range
deep_nesting.gltf              error    deep_nesting.gltf
truncated.glb                  error    truncated.glb
bad_magic.glb                  error    bad_magic.glb
chunk_past_end.glb             error    chunk_past_end.glb
empty.glb                      error    empty
chunk_claims_gigabytes.glb     error    chunk_claims_gigabytes.glb
nan_inf.ply                    render   degenerate
huge_coordinates.obj           render   degenerate
zero_area.obj                  render   degenerate
mixed_degenerate.obj           render   degenerate
duplicate_triangles.obj        render   repeat an earlier triangle
EOF
# The older bad files of tests/data, and a few made here.
for f in index_out_of_range.obj bad_index.ply garbage.obj empty.obj not_gzip.ply.gz; do
  expect "mesh $f" error "$f" "$render_scene" "$(mesh_scene "$ROOT/tests/data/$f")"
done
expect "mesh nan_inf.obj" render degenerate "$render_scene" "$(mesh_scene "$ROOT/tests/data/nan_inf.obj")"
mkfifo "$T/fifo.obj"
expect "mesh file is a FIFO (must not block)" error "not a regular file" "$render_scene" "$(mesh_scene "$T/fifo.obj")"
expect "mesh file is a folder" error "not a regular file" "$render_scene" "$(mesh_scene "$B")"
python3 -c "import sys; sys.stdout.write('{\"asset\": {\"version\": \"2.0\"}, \"extras\": ' + '[' * 200000 + ']' * 200000 + '}')" > "$T/deep.gltf"
expect "glTF nested 200000 deep" error deep.gltf "$render_scene" "$(mesh_scene "$T/deep.gltf")"
head -c 3000000 /dev/urandom > "$T/noise.ply"
expect "3 MB of noise as PLY" error noise.ply "$render_scene" "$(mesh_scene "$T/noise.ply")"

# ---- Scene files.
while read -r file kind want; do
  [ -z "$file" ] || [ "${file:0:1}" = "#" ] && continue
  [ -f "$B/$file" ] || { fail "$file: missing from tests/data/bad"; continue; }
  expect "scene $file" "$kind" "$want" "$render_scene" "$B/$file"
done << 'EOF'
# file                            outcome  the error or warning says
empty_file.json                   error    empty_file.json:1: invalid JSON
malformed.json                    error    malformed.json:3: invalid JSON
truncated.json                    error    truncated.json:3: invalid JSON
binary_garbage.json               error    invalid JSON
nan_literal.json                  error    invalid JSON
number_overflow.json              error    number overflow
deep_nesting.json                 error    nested more than
not_an_object.json                error    expected an object
unknown_field.json                error    lights: unknown field
field_with_newline.json           error    field_with_newline.json:2: r\nder: unknown field
repeated_field.json               error    camera: field given twice
wrong_type.json                   error    render.width: expected an integer
unknown_material.json             error    unknown material "gold"
unknown_object_type.json          error    unknown object type "cone"
no_camera.json                    error    missing field "camera"
camera_at_target.json             error    camera.look_at
camera_up_parallel.json           error    camera.up
camera_up_zero.json               error    camera.up
camera_far_away.json              error    camera.look_at
fov_zero.json                     error    camera.fov_y
fov_180.json                      error    camera.fov_y
width_zero.json                   error    render.width
width_huge.json                   error    render.width
spp_zero.json                     error    render.spp
spp_negative.json                 error    render.spp
spp_huge.json                     error    render.spp
spp_fraction.json                 error    render.spp: expected an integer
max_depth_huge.json               error    render.max_depth
seed_negative.json                error    render.seed
sphere_radius_zero.json           error    objects[0].radius
quad_degenerate.json              error    objects[0].edge_v
albedo_out_of_range.json          error    albedo[0]
emission_negative.json            error    emission[0]
ior_on_diffuse.json               error    only glass
scale_zero.json                   error    scale
mesh_missing.json                 error    no_such_mesh.obj: mesh file not found
mesh_is_folder.json               error    not a regular file
mesh_empty_name.json              error    objects[0].file: is empty
objects_not_array.json            error    objects: expected an array
empty_scene.json                  render   -
camera_looking_away.json          render   no ray hit anything
near_clip_past_everything.json    render   no ray hit anything
no_light.json                     render   entirely black
scale_overflow.json               render   degenerate
huge_sphere.json                  error    objects[0].radius
far_apart.json                    render   -
EOF
# Made here: a scene nested 200000 levels deep must be refused at once, not eat memory
# quadratic in its depth (it once took 20 GB); and a scene file that is a folder.
python3 -c "import sys; sys.stdout.write('{\"camera\": ' + '[' * 200000 + ']' * 200000 + '}')" > "$T/deep.json"
expect "scene nested 200000 deep, in 1 GB" error "nested more than" bash -c "ulimit -v 1000000; exec \"\$0\" \"\$@\"" \
  "$O" render "$T/deep.json" --out "$T/img.pfm" -q
expect "scene file is a folder" error "is a directory" "$render_scene" "$B"
expect "scene asking for 32768 x 32768 pixels" error "too large" "$O" render "$B/pixels_too_many.json" --spp 1 -q --out "$T/img.pfm"
expect "stats of a scene nested 200000 deep" error "nested more than" "$O" stats "$T/deep.json"

# ---- Flags.
S=$ROOT/scenes/cornell-empty.json
expect "unknown flag" error "--bogus" "$render_scene" "$S" --bogus
expect "unknown command" error "frobnicate" "$O" frobnicate
expect "flag without its value" error "--spp" "$O" render "$S" --spp
expect "no scene" error "scene" "$O" render
expect "two scenes" error "not expected" "$O" render "$S" "$S"
expect "spp 0" error "--spp" "$render_scene" "$S" --spp 0
expect "spp negative" error "--spp" "$render_scene" "$S" --spp -1
expect "spp past 2^24" error "--spp" "$render_scene" "$S" --spp 99999999999
expect "spp not a number" error "--spp" "$render_scene" "$S" --spp many
expect "width 0" error "--width" "$render_scene" "$S" --width 0
expect "width 100000" error "--width" "$render_scene" "$S" --width 100000
expect "height negative" error "--height" "$render_scene" "$S" --height -5
expect "max-depth 5000" error "--max-depth" "$render_scene" "$S" --max-depth 5000
expect "seed negative" error "--seed" "$render_scene" "$S" --seed -1
expect "seed past 32 bits" error "--seed" "$render_scene" "$S" --seed 99999999999
expect "tile 1" error "--tile" "$render_scene" "$S" --tile 1
expect "exposure NaN" error "--exposure" "$render_scene" "$S" --exposure nan
expect "exposure infinite" error "--exposure" "$render_scene" "$S" --exposure inf
expect "octree depth 99" error "--octree-depth" "$render_scene" "$S" --octree-depth 99
expect "octree leaf 0" error "--octree-leaf" "$render_scene" "$S" --octree-leaf 0
expect "bvh leaf 1000" error "--bvh-leaf" "$render_scene" "$S" --bvh-leaf 1000
expect "threads negative" error "--threads" "$render_scene" "$S" --threads -1
expect "unknown accelerator" error "kdtree" "$render_scene" "$S" --accel kdtree
expect "unknown tone mapping" error "filmic" "$render_scene" "$S" --tonemap filmic
expect "raycast count 0" error "--count" "$O" raycast "$S" --count 0
expect "stats of a bad scene" error "malformed.json:3" "$O" stats "$B/malformed.json"
expect "raycast of a bad mesh" error "truncated_binary.ply" "$O" raycast "$(mesh_scene "$B/truncated_binary.ply")" --cpu

# ---- Image sizes: absurd, and beyond the GPU's buffer limit (refused before any big
# allocation: the run gets 8 GB of address space for a 16384 x 16384 image).
expect "32768 x 32768 pixels" error "too large" "$O" render "$S" --width 32768 --height 32768 --spp 1 -q --out "$T/img.pfm"
expect "16384 x 16384 beyond the storage buffer limit" error "it takes a smaller image" \
  bash -c "ulimit -v 8000000; exec \"\$0\" \"\$@\"" "$O" render "$S" --width 16384 --height 16384 --spp 1 -q --out "$T/img.pfm"


# ---- Outputs that cannot be written.
expect "output folder missing" error "folder does not exist" "$O" render "$S" "${small[@]}" --out "$T/no/such/x.png"
expect "output under a file" error "folder does not exist" "$O" render "$S" "${small[@]}" --out "$S/x.png"
expect "unknown output format" error "unknown image format" "$O" render "$S" "${small[@]}" --out "$T/x.bmp"
expect "output in /proc" error "/proc/octrace-test.png" "$O" render "$S" "${small[@]}" --out /proc/octrace-test.png
mkdir -p "$T/taken.png"
expect "output is a folder" error "taken.png" "$O" render "$S" "${small[@]}" --out "$T/taken.png"
expect "stats in /proc" error "/proc/octrace-test.json" "$render_scene" "$S" --stats /proc/octrace-test.json
expect "checkpoint in /proc" error "/proc/octrace-test.ckpt" "$render_scene" "$S" --checkpoint /proc/octrace-test.ckpt

# ---- Checkpoints: --resume and merge of bad ones (the huge header in 1 GB of address space:
# refused before allocating the 16 GiB it claims).
for c in garbage.ckpt truncated.ckpt huge_size_header.ckpt zero_size.ckpt; do
  expect "resume from $c" error "$c" bash -c "ulimit -v 1000000; exec \"\$0\" \"\$@\"" "$O" render "$S" \
    --resume "$B/$c" --out "$T/img.pfm" "${small[@]}"
  expect "merge of $c" error "$c" bash -c "ulimit -v 1000000; exec \"\$0\" \"\$@\"" "$O" merge "$B/$c" --out "$T/m.png"
done
"$O" render "$S" --out "$T/good.pfm" "${small[@]}" 2> /dev/null || fail "a good render for the checkpoint tests"
expect "merge output in /proc" error "/proc/octrace-test.png" "$O" merge "$T/good.pfm.ckpt" --out /proc/octrace-test.png
cp "$T/good.pfm.ckpt" "$T/flipped.ckpt"
printf '\x55' | dd of="$T/flipped.ckpt" bs=1 seek=200 conv=notrunc 2> /dev/null
expect "resume from a damaged checkpoint" error "checksum" "$render_scene" "$S" --resume "$T/flipped.ckpt"
expect "merge of a damaged checkpoint" error "checksum" "$O" merge "$T/good.pfm.ckpt" "$T/flipped.ckpt" --out "$T/m.png"
head -c 100 "$T/good.pfm.ckpt" > "$T/cut.ckpt"
expect "resume from a cut checkpoint" error "truncated" "$render_scene" "$S" --resume "$T/cut.ckpt"
expect "merge of a missing checkpoint" error "none.ckpt" "$O" merge "$T/none.ckpt" --out "$T/m.png"
expect "resume of another scene's checkpoint" error "different scene" "$render_scene" "$ROOT/scenes/cornell-bunny.json" \
  --resume "$T/good.pfm.ckpt"

# ---- Shaders: a broken file through OCTRACE_SHADER_DIR names its file and line.
cp -r "$ROOT/src/shaders" "$T/shaders"
sed -i '20i this is not GLSL;' "$T/shaders/intersect.glsl"
expect "broken shader" error "intersect.glsl:20" env OCTRACE_SHADER_DIR="$T/shaders" "$O" render "$S" --out "$T/img.pfm" "${small[@]}"
cp "$ROOT/src/shaders/intersect.glsl" "$T/shaders/intersect.glsl"
rm "$T/shaders/bsdf.glsl"
expect "missing shader file" error "bsdf.glsl" env OCTRACE_SHADER_DIR="$T/shaders" "$O" render "$S" --out "$T/img.pfm" "${small[@]}"
expect "shader folder missing" error "cannot read shader file" env OCTRACE_SHADER_DIR="$T/none" "$O" render "$S" --out "$T/img.pfm" "${small[@]}"

# ---- --debug-gl renders as usual (KHR_debug on; any GL error would be an error line).
expect "render with --debug-gl" render - "$render_scene" "$ROOT/scenes/cornell-bunny.json" --debug-gl
expect "render with --debug-gl, BVH" render - "$render_scene" "$ROOT/scenes/cornell-bunny.json" --debug-gl --accel bvh

echo "$checks runs checked"
if [ $failures -gt 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all reliability checks passed"
