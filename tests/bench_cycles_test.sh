#!/usr/bin/env bash
# octrace bench --cycles --quick beside Blender Cycles: the scene translates, both render,
# and the report holds the references' agreement and, per spp, each renderer's seconds,
# relMSE and MSE. The two converged images must agree (block median under 5 %, signed mean
# under 2 % at these few samples). Run by CTest with OCTRACE and ROOT set, where blender is installed.
set -uo pipefail
. "$(dirname "$0")/lib.sh"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$ROOT"
"$OCTRACE" bench --cycles --quick --out "$T" -q 2> "$T/err" || fail "bench --cycles --quick: $(tail -3 "$T/err")"
python3 - "$T/cycles.json" <<'PY' || fail "cycles.json"
import json, sys
j = json.load(open(sys.argv[1]))
s = j["scenes"][0]
assert s["scene"] == "bunny" and "error" not in s, s
assert s["agreement"]["median"] < 0.05 and abs(s["agreement"]["mean"]) < 0.02, s["agreement"]
runs = {(r["renderer"], r["spp"]) for r in s["runs"]}
assert runs == {("octrace", 4), ("octrace", 16), ("cycles", 4), ("cycles", 16)}, runs
for r in s["runs"]:
    assert r["seconds"] > 0 and r["rel_mse"] > 0 and r["mse"] > 0 and r["efficiency"] > 0, r
# More samples, less error, for both renderers.
err = {(r["renderer"], r["spp"]): r["rel_mse"] for r in s["runs"]}
assert err[("octrace", 16)] < err[("octrace", 4)] and err[("cycles", 16)] < err[("cycles", 4)], err
PY
grep -q "| bunny |" "$T/cycles.md" || fail "cycles.md has no bunny row"
# smallpt's scene: a light sphere of radius 600 poking 0.27 through the ceiling, which only
# an exact sphere translates (a 256x128 UV sphere's facets made Cycles' image 16 % darker).
"$OCTRACE" bench --cycles --scenes scenes/smallpt.json --size 64x48 --reference-spp 1024 --cycles-spp 4 \
  --out "$T/smallpt" -q 2> "$T/err" || fail "bench --cycles on smallpt.json: $(tail -3 "$T/err")"
python3 - "$T/smallpt/cycles.json" <<'PY' || fail "smallpt: the references disagree"
import json, sys
a = json.load(open(sys.argv[1]))["scenes"][0]["agreement"]
assert a["median"] < 0.05 and abs(a["mean"]) < 0.02, a
PY
expect_error "--cycles-spp without --cycles" "--cycles-spp needs --cycles" "$OCTRACE" bench --cycles-spp 4,8 --out "$T/x"
OCTRACE_BLENDER=/nonexistent/blender expect_error "no Blender" "cannot run Blender" "$OCTRACE" bench --cycles --quick --out "$T/y" -q
if [ $failures -gt 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "bench --cycles checks passed"
