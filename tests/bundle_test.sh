#!/usr/bin/env bash
# The relocatable bundle and the real-GPU check, here on llvmpipe: scripts/bundle.sh
# --with-models makes octrace-VERSION-linux-x86_64.tar.gz of at most 64 MiB; unpacked and
# run from an unrelated folder with an empty LD_LIBRARY_PATH, ldd resolves every library
# inside the bundle's lib/ or to the system's glibc, libstdc++/libgcc_s and OpenGL/EGL; the
# bundle renders the default scene; its bin/gpu-check.sh, with tiny settings, finishes
# every step with exit status 0 and writes the summary, renders, ray casts and bench.
# Run by CTest with BUILD (the build tree) and ROOT (the source tree) set.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
for m in deer/deer_1508.obj space/hubble_nasa_7672.obj dragon/dragon_100k.obj; do
  [ -f "$ROOT/assets/models/$m" ] || { echo "SKIP: assets/models/$m is missing (scripts/get-assets.sh)"; exit 77; }
done
"$ROOT/scripts/bundle.sh" --build "$BUILD" --out "$T" --with-models || { echo "FAIL: bundle.sh"; exit 1; }
tarball=$(ls "$T"/octrace-*-linux-x86_64.tar.gz)
[ "$(stat -c %s "$tarball")" -le $((64 * 1024 * 1024)) ] || fail "$tarball is over 64 MiB"
mkdir -p "$T/unpacked" "$T/elsewhere"
tar -xzf "$tarball" -C "$T/unpacked"
bundle=$(ls -d "$T"/unpacked/octrace-*)
cd "$T/elsewhere"
export LD_LIBRARY_PATH=

# Every library: inside the bundle, or one the system must provide.
system_lib='^(linux-vdso|ld-linux.*|libc|libm|libdl|libpthread|librt|libstdc\+\+|libgcc_s|libGL.*|libEGL.*|libOpenGL|libdrm.*|libgbm)\.so'
ldd "$bundle/bin/octrace" > "$T/ldd" 2>&1 || fail "ldd failed: $(cat "$T/ldd")"
! grep -q 'not found' "$T/ldd" || fail "unresolved: $(grep 'not found' "$T/ldd")"
inside=0
while read -r soname arrow path _; do
  [ "$arrow" = "=>" ] || continue
  if [[ $(realpath "$path") == "$bundle/lib/"* ]]; then inside=$((inside + 1))
  elif ! [[ $soname =~ $system_lib ]]; then fail "$soname resolves outside the bundle: $path"; fi
done < "$T/ldd"
[ "$inside" -ge 5 ] || fail "only $inside libraries resolve inside the bundle"
for lib in libassimp libfmt libOpenEXR libglfw libepoxy; do
  grep -q "^\s*$lib.* => $bundle/bin/../lib/" "$T/ldd" || fail "$lib is not taken from the bundle"
done
[ "$(patchelf --print-rpath "$bundle/bin/octrace")" = '$ORIGIN/../lib' ] || fail "octrace's RPATH is not \$ORIGIN/../lib"
! ls "$bundle/lib" | grep -Eq '^lib(GL|EGL|c|m|stdc\+\+)\.so' || fail "the bundle holds a system library: $(ls "$bundle/lib")"

"$bundle/bin/octrace" render "$bundle/share/octrace/scenes/cornell-bunny.json" --width 32 --height 32 --spp 2 -q \
  --out bunny.png || fail "the bundle's octrace did not render"
[ -s bunny.png ] || fail "no image from the bundle"

OCTRACE_GPU_CHECK_TINY=1 "$bundle/bin/gpu-check.sh" check > "$T/check.log" 2>&1 || fail "gpu-check.sh: $(tail -3 "$T/check.log")"
awk 'NR > 1 && $2 != 0 {print "FAIL: gpu-check step " $1 " exited " $2; bad = 1} END {exit bad}' check/steps.tsv ||
  failures=$((failures + 1))
[ "$(awk 'NR > 1' check/steps.tsv | wc -l)" -eq 16 ] || fail "gpu-check ran $(awk 'NR > 1' check/steps.tsv | wc -l) steps, not 16"
# Every variant `shaders --dump` writes, built by the driver (the display's two stages as one program).
programs=$(($("$bundle/bin/octrace" shaders --dump "$T/dump" | wc -l) - 1))
grep -q "^- OpenGL: $programs programs built by .* on EGL" check/summary.md || fail "no driver line for $programs programs"
for s in bunny deer hubble dragon; do
  grep -Eq "^\| $s \| 32x32 \| [0-9]+ \| [0-9.]+ \| octree \|$" check/summary.md || fail "no render row for $s"
  grep -q '"accel": "bvh"' "check/raycast-$s-diffuse.json" || fail "no BVH ray cast of $s"
done
[ -s check/bench/table.md ] || fail "no bench table"
grep -Eq '^- viewer: (frame rate: [0-9.]+ frames/s|no DISPLAY)' check/summary.md || fail "no viewer line"
[ -s check.tar.gz ] || fail "no check.tar.gz"
[ "$failures" -eq 0 ] && echo "bundle and gpu-check: all checks passed"
exit $((failures > 0))
