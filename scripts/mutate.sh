#!/usr/bin/env bash
# Mutation run, on demand (not CI): puts one small bug at a time into a scratch copy of
# the working tree, builds it, runs the tests and reports whether they caught it.
# Usage: scripts/mutate.sh [--tests REGEX] [--only NAME]
#   --tests REGEX  run only the CTest tests matching REGEX (default: the whole suite,
#                  about ten minutes a mutation on a 2-core machine)
#   --only NAME    apply only the mutation of that name
# The scratch copy lives in build/mutate (reused between runs; the models are linked in).
# Exit status: 0 when every mutation was caught, 1 when one was missed or did not apply.
set -uo pipefail
cd "$(dirname "$0")/.."
tests="" only=""
while [ $# -gt 0 ]; do
  case $1 in
    --tests) tests=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    *) echo "usage: scripts/mutate.sh [--tests REGEX] [--only NAME]" >&2; exit 2 ;;
  esac
done

# NAME|FILE|SED-PROGRAM: one mutation a line; the program must change FILE.
mutations=(
  "material-unknown-field|src/scene/scene_json.cpp|/r.only(j, p, {\"type\", \"albedo\", \"emission\", \"ior\"});/d"
  "top-level-unknown-field|src/scene/scene_json.cpp|/r.only(root, \"\", {/d"
  "bvh-far-child-first|src/shaders/trace_bvh.glsl|s/el <= er ?/el > er ?/g; s/near_t = min(el, er)/near_t = max(el, er)/; s/far_t = max(el, er)/far_t = min(el, er)/"
  "bvh-no-entry-culling|src/shaders/trace_bvh.glsl|s/if (enter != OT_INF \&\& enter <= best.t \* OT_T_SLACK) {/if (enter != OT_INF) {/"
  "fresnel-one-polarisation|src/shaders/bsdf.glsl|s/return 0.5f \* (r_parl \* r_parl + r_perp \* r_perp);/return r_parl * r_parl;/"
  "cosine-pdf-without-pi|src/shaders/sampling.glsl|s/return max(cos_theta, 0.0f) \* OT_INV_PI;/return max(cos_theta, 0.0f);/"
  "camera-full-angle|src/scene/gpu_scene.cpp|s/std::tan(glm::radians(cam.fov_y) \* 0.5f)/std::tan(glm::radians(cam.fov_y))/"
)

scratch=build/mutate
mkdir -p "$scratch"
# The working tree as it is (tracked and untracked files git does not ignore).
git ls-files -co --exclude-standard -z | tar --null -T - -cf - | tar -xf - -C "$scratch"
mkdir -p "$scratch/assets"
ln -sfn "$PWD/assets/models" "$scratch/assets/models"
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache} CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD/..}
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros}  # caches the precompiled header's users
(cd "$scratch" && cmake --preset release > /dev/null) || { echo "mutate: configure failed" >&2; exit 1; }

caught=0 missed=0 broken=0
for m in "${mutations[@]}"; do
  IFS='|' read -r name file program <<< "$m"
  [ -n "$only" ] && [ "$name" != "$only" ] && continue
  cp "$file" "$scratch/$file"
  sed -i "$program" "$scratch/$file"
  if cmp -s "$file" "$scratch/$file"; then
    echo "NOT APPLIED  $name: the program changes nothing in $file"; broken=$((broken + 1)); continue
  fi
  if ! (cd "$scratch" && cmake --build --preset release -j "$(nproc)" > mutate-build.log 2>&1); then
    echo "CAUGHT       $name (by the build: $scratch/mutate-build.log)"; caught=$((caught + 1))
  elif (cd "$scratch" && ctest --preset release -j "$(nproc)" ${tests:+-R "$tests"} > mutate-test.log 2>&1); then
    echo "MISSED       $name: every test passed"; missed=$((missed + 1))
  else
    echo "CAUGHT       $name: $(grep -cE '\(Failed\)|\(Subprocess' "$scratch/mutate-test.log") test(s) failed"
    caught=$((caught + 1))
  fi
  cp "$file" "$scratch/$file"
done
echo "mutate: $caught caught, $missed missed, $broken not applied"
[ $missed -eq 0 ] && [ $broken -eq 0 ]
