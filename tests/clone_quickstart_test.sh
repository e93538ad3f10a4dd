#!/usr/bin/env bash
# A plain clone renders: the repository cloned into an empty temporary folder (no
# ../shared beside it, an empty download cache) runs scripts/quickstart.sh through to
# cornell-bunny.png, its model fetched from Debian's glmark2-data and decimated here.
# A stage of scripts/test.sh (it builds the clone and downloads a Debian package).
# With ccache installed and CMAKE_CXX_COMPILER_LAUNCHER=ccache, the clone sits as deep in
# the file system as this tree so that compiles are shared (CCACHE_BASEDIR=/).
# Usage: tests/clone_quickstart_test.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
base=$(mktemp -d /tmp/octrace-clone.XXXXXX) work=$(mktemp -d)
trap 'rm -rf "$base" "$work"' EXIT
# The clone at this tree's depth (for ccache): $base itself, or folders below it.
depth=$(tr -cd / <<< "$root" | wc -c)
clone=$base
for ((i = 3; i < depth; i++)); do clone=$clone/d; done
[ "$depth" -le 2 ] || clone=$clone/repo
mkdir -p "$(dirname "$clone")"
git clone -q "$root" "$clone"
# What is committed, plus the working tree's changes (CI runs on a checkout; this keeps
# the test meaningful before a commit too).
git -C "$root" diff HEAD | git -C "$clone" apply --allow-empty
[ ! -e "$clone/../shared" ] || { echo "FAIL: $clone/../shared exists"; exit 1; }
cd "$clone"
export CCACHE_BASEDIR=/ OCTRACE_ASSET_CACHE=$work/cache
start=$(date +%s)
scripts/quickstart.sh --width 64 --height 64 > "$work/log" 2>&1 || { tail -n 20 "$work/log"; echo "FAIL: quickstart"; exit 1; }
grep -q 'get-assets: 0 copied from the mirror, 2 from registries' "$work/log" ||
  { grep get-assets "$work/log"; echo "FAIL: the model did not come from the registry"; exit 1; }
[ -s cornell-bunny.png ] || { echo "FAIL: no cornell-bunny.png"; exit 1; }
[ "$(identify -format '%m %wx%h' cornell-bunny.png)" = 'PNG 64x64' ] || { echo "FAIL: cornell-bunny.png is not a 64x64 PNG"; exit 1; }
echo "plain clone: quickstart rendered cornell-bunny.png from the registries in $(($(date +%s) - start)) s"
