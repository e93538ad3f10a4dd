#!/usr/bin/env bash
# The README's SLURM recipe on a real one-node SLURM cluster (scripts/slurm-local.sh, as
# root): every array task succeeds according to sacct; the tasks' disjoint sample ranges
# (--first-sample) merge into the image of a single render of all the samples here outside
# SLURM, to float rounding (relative 1e-5), and merge --status calls the farm complete;
# a task given a scene
# that does not exist fails, the merge job never runs and the script says so; no daemon
# is left running after either run. A stage of scripts/test.sh (it needs root and the
# slurm-wlm and munge packages, which the script installs).
# Usage: tests/slurm_local_test.sh [OCTRACE]   (default build/release/src/octrace)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
O=$(realpath "${1:-$root/build/release/src/octrace}")
T=$(mktemp -d /tmp/octrace-slurm-test.XXXXXX)
trap 'rm -rf "$T"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
tasks=4 spp=4

# The default scene at 40x40 (its meshes found from the copy's folder).
/usr/bin/python3 - "$root/scenes/cornell-bunny.json" "$T/scene.json" << 'PY'
import json, os, sys
src, dst = sys.argv[1], sys.argv[2]
scene = json.load(open(src))
scene["render"].update(width=40, height=40)
for o in scene["objects"]:
    if "file" in o:
        o["file"] = os.path.normpath(os.path.join(os.path.dirname(src), o["file"]))
json.dump(scene, open(dst, "w"), indent=1)
PY

# The daemons of a run (from its "cluster up" line) must all be gone.
check_stopped() {
  local pids
  pids=$(sed -n 's/.*PIDs \([0-9 ]*\);.*/\1/p' "$1")
  [ -n "$pids" ] || { fail "$1: no PIDs reported"; return; }
  for pid in $pids; do ! kill -0 "$pid" 2> /dev/null || fail "daemon $pid still running after $1"; done
}

echo "-- the recipe: $tasks tasks of $spp spp, then the merge"
if "$root/scripts/slurm-local.sh" --octrace "$O" --scene "$T/scene.json" --tasks $tasks --spp $spp \
  --work "$T/good" > "$T/good.log" 2>&1; then
  cat "$T/good.log"
else
  cat "$T/good.log"; fail "slurm-local.sh failed"
fi
check_stopped "$T/good.log"
completed=$(grep -c '|octrace-render|COMPLETED|0:0$' "$T/good/sacct.txt" || true)
[ "$completed" -eq $tasks ] || fail "sacct: $completed of $tasks tasks COMPLETED: $(cat "$T/good/sacct.txt")"
grep -q '|octrace-merge|COMPLETED|0:0$' "$T/good/sacct.txt" || fail "sacct: merge not COMPLETED"

# The reference: one render of all the samples here, outside SLURM.
"$O" render "$T/scene.json" --spp $((tasks * spp)) --out "$T/ref.pfm" -q || fail "reference render"
"$O" merge "$T/good/final.ckpt" --out "$T/final.pfm" 2> /dev/null || fail "final.ckpt does not read back"
/usr/bin/python3 - "$T" << 'PY' || fail "the merged image differs from the single render"
import sys
import numpy as np
def pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return data.reshape(h, w, 3).astype(np.float64)
final, ref = pfm(sys.argv[1] + "/final.pfm"), pfm(sys.argv[1] + "/ref.pfm")
err = (np.abs(final - ref) / np.maximum(np.abs(ref), 1e-3 * ref.max())).max()
print(f"merged shards vs a single render: max relative difference {err:.2e}")
sys.exit(0 if err <= 1e-5 and ref.max() > 0 else 1)
PY
"$O" merge --status "$T/good" --tasks $tasks --expect-spp $((tasks * spp)) > "$T/status" || fail "merge --status"
grep -qx complete "$T/status" || fail "merge --status does not call the farm complete: $(cat "$T/status")"

echo "-- task 2 fails: the merge must never run"
if "$root/scripts/slurm-local.sh" --octrace "$O" --scene "$T/scene.json" --tasks $tasks --spp $spp \
  --work "$T/bad" --fail-task 2 > "$T/bad.log" 2>&1; then
  fail "slurm-local.sh --fail-task 2 exited 0"
fi
cat "$T/bad.log"
check_stopped "$T/bad.log"
grep -q 'failed: task 2 (job [0-9]*) FAILED exit 1:0; the merge job [0-9]* never ran' "$T/bad.log" ||
  fail "no report of the failed task and the merge held back"
grep -q 'no-such-scene.json' "$T/bad.log" || fail "the task's octrace error is not reported"
[ ! -e "$T/bad/final.exr" ] && [ ! -e "$T/bad/final.ckpt" ] || fail "the merge ran after a failed task"
merge_id=$(sed -n 's/.*merge job \([0-9]*\)$/\1/p' "$T/bad.log" | head -1)
[ ! -e "$T/bad/slurm-$merge_id.out" ] || fail "the merge job $merge_id started (its output exists)"
[ "$(grep -c '|octrace-render|COMPLETED|' "$T/bad/sacct.txt")" -eq $((tasks - 1)) ] ||
  fail "sacct: expected $((tasks - 1)) completed tasks: $(cat "$T/bad/sacct.txt")"

[ "$failures" -eq 0 ] && echo "slurm: all checks passed"
exit $((failures > 0))
