#!/usr/bin/env bash
# The real-GPU check: run from an unpacked bundle (scripts/bundle.sh --with-models puts it
# in bin/ beside octrace) on a machine with an NVIDIA or AMD GPU and its driver; needs no
# compiler and no -dev packages. In under 8 minutes it writes into one folder (and a
# .tar.gz of it): the machine and driver (system.txt), the EGL device, GL_RENDERER and
# driver version, every shader variant compiled and linked by the real driver
# (shaders.log), `octrace render` of the four thesis scenes at 600x600 for a fixed time
# each (render-*.png/.json), `octrace raycast` with primary and diffuse rays for the three
# accelerators (raycast-*.json), `octrace bench --quick` (bench/), the viewer's frame rate
# on the dragon at 600x600 under a virtual display where Xvfb is installed (viewer.txt),
# and summary.md; steps.tsv has each step's exit status and seconds. A failed step is
# recorded and the check goes on. docs/gpu-check.md says how to use it.
# Usage: gpu-check.sh [OUT]   (default gpu-check-HOST-UTCTIME)
#   OCTRACE_GPU_CHECK_TINY=1  tiny sizes and times (tests it on llvmpipe in about a minute)
#   OCTRACE, OCTRACE_SHARE    the binary and share/octrace (default: beside this script)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
octrace=${OCTRACE:-$here/octrace}
share=${OCTRACE_SHARE:-$here/../share/octrace}
out=${1:-gpu-check-$(hostname -s)-$(date -u +%Y%m%dT%H%M%SZ)}
if [ "${OCTRACE_GPU_CHECK_TINY:-0}" = 1 ]; then
  size=32 render_seconds=4 rays=4096 repeat=1 frames_a=2 frames_b=30
  bench=(--quick --size 32x32 --spp 1 --budget 2 --scenes bunny --no-scaling --no-embree --no-cpu-raycast --diffuse-rays 4096 --repeat 1 --no-plots)
else
  size=600 render_seconds=40 rays=1048576 repeat=3 frames_a=30 frames_b=230
  bench=(--quick --no-plots)
fi
scenes=(bunny deer hubble dragon)
mkdir -p "$out"
out=$(cd "$out" && pwd)
start=$(date +%s)
printf 'step\texit\tseconds\n' > "$out/steps.tsv"

since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}'; }

# step NAME LIMIT COMMAND...: runs COMMAND for at most LIMIT seconds, output in NAME.log.
step() {
  local name=$1 limit=$2 t0 rc
  shift 2
  t0=$(date +%s.%N)
  timeout -k 10 "$limit" bash -c '"$@"' step "$@" > "$out/$name.log" 2>&1
  rc=$?
  printf '%s\t%s\t%s\n' "$name" "$rc" "$(since "$t0")" >> "$out/steps.tsv"
  echo "gpu-check: $name: exit $rc"
  return $rc
}

system_info() {
  uname -a
  grep -m1 'model name' /proc/cpuinfo
  grep -E '^(PRETTY_NAME)=' /etc/os-release
  command -v lspci > /dev/null && lspci | grep -Ei 'vga|3d|display'
  command -v nvidia-smi > /dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  [ -r /proc/driver/nvidia/version ] && cat /proc/driver/nvidia/version
  for d in /sys/class/drm/card[0-9]*/device; do
    [ -r "$d/vendor" ] && echo "$d: vendor $(cat "$d/vendor") device $(cat "$d/device") driver $(basename "$(readlink -f "$d/driver")")"
  done
  command -v eglinfo > /dev/null && eglinfo -B 2>&1 | head -40
  "$octrace" --version
  return 0
}

# render: each thesis scene for a fixed time of rendering, counted from its first progress
# line (after loading, building and compiling); SIGINT then keeps the image and statistics.
render_scene() {
  local log=$out/render-$1.progress pid rc
  "$octrace" render "$share/scenes/cornell-$1.json" --width "$size" --height "$size" --spp 16777216 \
    --out "$out/render-$1.png" --stats "$out/render-$1.json" 2> "$log" &
  pid=$!
  while kill -0 "$pid" 2> /dev/null && ! grep -q '^render: ' "$log"; do sleep 0.2; done
  sleep "$render_seconds"
  kill -INT "$pid" 2> /dev/null
  wait "$pid"
  rc=$?
  tail -n 2 "$log"
  [ "$rc" -eq 130 ] && [ -s "$out/render-$1.json" ] && return 0  # stopped on time, as meant
  return "$rc"
}

raycast_scene() {
  local rays_flags=(--width "$size" --height "$size")  # primary: one ray per pixel
  [ "$2" = primary ] || rays_flags=(--count "$rays")
  "$octrace" raycast "$share/scenes/cornell-$1.json" --rays "$2" --accel none --accel octree --accel bvh \
    "${rays_flags[@]}" --repeat "$repeat" --json > "$out/raycast-$1-$2.json"
}

# The viewer's frame rate: two runs of different lengths, so that start-up cancels out.
viewer_rate() {
  local run=() t n times=()
  if [ -n "${DISPLAY:-}" ]; then run=()
  elif command -v xvfb-run > /dev/null; then run=(xvfb-run -a -s "-screen 0 ${size}x${size}x24")
  else echo "no DISPLAY and no xvfb-run (package xvfb): the viewer was not measured"; return 0; fi
  for n in "$frames_a" "$frames_b"; do
    t=$(date +%s.%N)
    "${run[@]}" "$octrace" view "$share/scenes/cornell-dragon.json" --width "$size" --height "$size" --max-frames "$n" ||
      return 1
    times+=("$(since "$t")")
  done
  echo "display: ${DISPLAY:-Xvfb (a virtual X server: its OpenGL is Mesa's unless the X server runs the GPU's driver)}"
  echo "frames $frames_a in ${times[0]} s, $frames_b in ${times[1]} s"
  echo "frame rate: $(awk -v a="$frames_a" -v b="$frames_b" -v s="${times[0]}" -v t="${times[1]}" \
    'BEGIN {printf "%.1f", (b - a) / (t - s)}') frames/s"
}

json_field() { sed -n "s/^ *\"$2\": \"*\([^\",]*\)\"*,*$/\1/p" "$1" | head -1; }

summary() {
  echo "# octrace GPU check, $(date -u +%Y-%m-%d) on $(hostname -s)"
  echo
  echo "- octrace: $("$octrace" --version 2>&1)"
  echo "- OpenGL: $(tail -n 1 "$out/shaders.log")"
  command -v nvidia-smi > /dev/null && echo "- nvidia-smi: $(nvidia-smi --query-gpu=name,driver_version --format=csv,noheader)"
  echo "- viewer: $(grep 'frame rate' "$out/viewer.log" 2> /dev/null || tail -n 1 "$out/viewer.log")"
  echo
  echo "| scene | size | spp in ${render_seconds} s | Mrays/s | accelerator |"
  echo "|---|---|---|---|---|"
  for s in "${scenes[@]}"; do
    local j=$out/render-$s.json
    [ -s "$j" ] || { echo "| $s | – | failed (render-$s.log) | | |"; continue; }
    echo "| $s | ${size}x${size} | $(json_field "$j" spp) | $(awk -v r="$(json_field "$j" rays_per_second)" 'BEGIN {printf "%.2f", r / 1e6}') | $(json_field "$j" accel) |"
  done
  echo
  echo "Ray casting: raycast-SCENE-primary.json and raycast-SCENE-diffuse.json; the benchmark: bench/."
  echo "Steps (exit status, seconds): see steps.tsv; the whole check took $(($(date +%s) - start)) s."
}

export octrace share out size render_seconds rays repeat frames_a frames_b
export -f since system_info render_scene raycast_scene viewer_rate
step system 30 system_info
step shaders 120 "$octrace" shaders --compile
for s in "${scenes[@]}"; do step "render-$s" $((render_seconds + 120)) render_scene "$s"; done
for s in "${scenes[@]}"; do
  for r in primary diffuse; do step "raycast-$s-$r" 60 raycast_scene "$s" "$r"; done
done
step bench 200 "$octrace" bench "${bench[@]}" --scene-dir "$share/scenes" --out "$out/bench"
step viewer 60 viewer_rate
summary > "$out/summary.md"
tar -C "$(dirname "$out")" -czf "$out.tar.gz" "$(basename "$out")"
echo "gpu-check: $out (and $out.tar.gz) in $(($(date +%s) - start)) s"
