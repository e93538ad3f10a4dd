#!/usr/bin/env bash
# Builds the libFuzzer targets (cmake --preset fuzz) and runs them one after another, like
# a benchmark: each for --time seconds, then its corpus is minimised into fuzz/corpus/<t>/
# and what it found is copied into fuzz/crashers/<t>/. A summary (time, executions,
# coverage, corpus, crashes) goes to build/fuzz/summary.txt. See FUZZING.md.
#
# Usage: scripts/fuzz.sh [--time SECONDS] [--smoke] [--no-build] [TARGET...]
#   --time S     seconds per target (default 600)
#   --smoke      a short run of each target, for CI: 10 s each, corpora and crashers
#                left as they are, and any crash of a target that must never crash fails
#   TARGET       scene_json gunzip obj ply_ascii ply_binary ply_gzip gltf glb load_mesh
#                (default: all, in that order)
#
# Targets of octrace's own code (scene_json, gunzip) and the guarded load path (load_mesh)
# must never crash: their first crash stops the run and the script fails. The in-process
# assimp targets (obj ... glb) run in libFuzzer's fork mode and go on after a crash: assimp
# aborts on some inputs by design of Debian's build, and those inputs are what we want to
# collect (they become regression inputs of the guarded path).
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds=600
smoke=0
build=1
targets=()
while [ $# -gt 0 ]; do
  case $1 in
    --time) seconds=$2; shift 2 ;;
    --smoke) smoke=1; seconds=10; shift ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all=(scene_json gunzip obj ply_ascii ply_binary ply_gzip gltf glb load_mesh)
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

out=$root/build/fuzz
symbolizer=$(command -v llvm-symbolizer-16 || command -v llvm-symbolizer || true)
[ -n "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH=$symbolizer
if [ $build -eq 1 ]; then
  cmake --preset fuzz > /dev/null || exit 1
  cmake --build --preset fuzz --target fuzzers -j "$(nproc)" || exit 1
fi
python3 fuzz/make_seeds.py "$out/seeds" > /dev/null || exit 1
mkdir -p "$out/logs"
summary=$out/summary.txt
[ $smoke -eq 1 ] && summary=$out/smoke-summary.txt
printf '%-11s %7s %11s %8s %7s %8s %s\n' target seconds execs cov corpus crashes "crash inputs" > "$summary"

# max_len, dictionary, and whether the target runs in fork mode (crashes are collected).
settings() {
  case $1 in
    scene_json) echo "4096 scene_json.dict no" ;;
    gunzip) echo "4096 - no" ;;
    obj) echo "4096 obj.dict yes" ;;
    ply_ascii|ply_binary|ply_gzip) echo "4096 ply.dict yes" ;;
    gltf|glb) echo "8192 gltf.dict yes" ;;
    load_mesh) echo "8192 - no" ;;
    *) echo "" ;;
  esac
}

failed=0
for t in "${targets[@]}"; do
  read -r max_len dict fork <<< "$(settings "$t")"
  [ -n "${max_len:-}" ] || { echo "fuzz.sh: unknown target $t" >&2; exit 2; }
  bin=$out/fuzz/fuzz_$t
  work=$out/work/$t
  artifacts=$out/artifacts/$t
  log=$out/logs/$t.log
  [ $smoke -eq 1 ] && log=$out/logs/$t.smoke.log
  rm -rf "$work" "$artifacts"
  mkdir -p "$work" "$artifacts" "fuzz/corpus/$t" "fuzz/crashers/$t"
  cp "$out/seeds/$t"/* "$work"/
  cp fuzz/corpus/"$t"/* "$work"/ 2> /dev/null
  # The guarded target's input may pick any format: its seeds include every other corpus
  # (not in the smoke run, where reading them all takes a minute; the replay tests load
  # each of them through the guarded loader anyway).
  if [ "$t" = load_mesh ] && [ $smoke -eq 0 ]; then
    i=0
    for f in obj ply_ascii ply_binary ply_gzip gltf glb; do
      for c in fuzz/corpus/$f/* fuzz/crashers/$f/*; do
        [ -f "$c" ] || continue
        { printf "\\x$(printf %02x $i)"; cat "$c"; } > "$work/from-$f-$(basename "$c")"
      done
      i=$((i + 1))
    done
  fi
  args=(-max_total_time="$seconds" -max_len="$max_len" -artifact_prefix="$artifacts/" -print_final_stats=1)
  [ "$dict" != - ] && args+=(-dict="fuzz/dict/$dict")
  env=()
  case $t in
    load_mesh)
      # The importer's child may allocate what it likes: it must fail there (bad_alloc ->
      # ot::Error), not trip libFuzzer's malloc limit, which the child inherits.
      args+=(-timeout=30 -rss_limit_mb=2048 -malloc_limit_mb=1000000)
      env=(ASAN_OPTIONS=allocator_may_return_null=1:max_allocation_size_mb=2048)
      ;;
    scene_json) args+=(-timeout=25) ;;
    *) args+=(-timeout=10) ;;
  esac
  # assimp leaks on some malformed files; that is no crash of octrace (whose own code the
  # other targets check for leaks), so the importer targets do not report leaks.
  [ "$fork" = yes ] && args+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -detect_leaks=0)
  echo "== fuzz $t: ${seconds}s (log: $log)"
  start=$(date +%s)
  env "${env[@]}" "$bin" "${args[@]}" "$work" > "$log" 2>&1
  rc=$?
  elapsed=$(( $(date +%s) - start ))
  # Executions and coverage: fork mode prints "#N: cov: C ...", the plain mode "#N ... cov: C".
  last=$(grep -E '^#[0-9]+:? .*cov: [0-9]+' "$log" | tail -1)
  execs=$(sed -E 's/^#([0-9]+).*/\1/' <<< "$last")
  cov=$(sed -E 's/.*cov: ([0-9]+).*/\1/' <<< "$last")
  units=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  [ -n "$units" ] && execs=$units
  crashes=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
  if [ $smoke -eq 0 ]; then
    # Minimise the corpus into fuzz/corpus/<t>: the fewest inputs with the same coverage.
    rm -rf "fuzz/corpus/$t.new"
    mkdir -p "fuzz/corpus/$t.new"
    env "${env[@]}" "$bin" -merge=1 -max_len="$max_len" -timeout=30 -rss_limit_mb=2048 \
      "fuzz/corpus/$t.new" "$work" >> "$log" 2>&1
    rm -rf "fuzz/corpus/$t" && mv "fuzz/corpus/$t.new" "fuzz/corpus/$t"
    find "$artifacts" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) \
      -exec cp {} "fuzz/crashers/$t/" \;
  fi
  corpus=$(find "$work" -type f | wc -l)
  [ $smoke -eq 0 ] && corpus=$(find "fuzz/corpus/$t" -type f | wc -l)
  printf '%-11s %7s %11s %8s %7s %8s %s\n' "$t" "$elapsed" "${execs:-?}" "${cov:-?}" "$corpus" "$crashes" \
    "$(find "$artifacts" -type f -printf '%f ' | head -c 200)" >> "$summary"
  if [ "$fork" = no ] && { [ $rc -ne 0 ] || [ "$crashes" -gt 0 ]; }; then
    echo "FAIL: fuzz_$t found a crash, hang or sanitizer report (exit $rc); see $log and $artifacts"
    failed=1
  fi
done
cat "$summary"
exit $failed
