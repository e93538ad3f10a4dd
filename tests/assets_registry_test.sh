#!/usr/bin/env bash
# Every model assets/SOURCES takes from a registry or makes with a recipe arrives without a
# mirror folder: scripts/get-assets.sh in a tree holding only its own files fetches the
# Debian packages (apt-get download) and the npm package (npm pack), runs the OpenMesh and
# pfstools recipes, and each file passes its SHA-256; what is left unavailable is exactly
# the files assets/SOURCES marks as web or mirror only. A stage of scripts/test.sh (it
# downloads about 80 MB once into ~/.cache/octrace, or $OCTRACE_ASSET_CACHE).
# Usage: tests/assets_registry_test.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
mkdir -p "$T/repo/scripts" "$T/repo/assets"
cp "$root/scripts/get-assets.sh" "$T/repo/scripts/"
cp "$root/assets/SHA256SUMS" "$root/assets/SOURCES" "$T/repo/assets/"
export OCTRACE_WEB_MIRROR=http://127.0.0.1:9  # the discard port: no web, as on a machine without it
(cd "$T/repo" && scripts/get-assets.sh --mirror "$T/no-mirror") > "$T/log" 2>&1 ||
  { cat "$T/log"; echo "FAIL: get-assets.sh without a mirror"; exit 1; }
grep -v 'unavailable: ' "$T/log"
expected=$(awk '!/^#/ && NF && ($2 == "url" || $2 == "mirror") {print $1}' "$root/assets/SOURCES" | sort)
got=$(cut -f1 "$T/repo/assets/models/UNAVAILABLE" | sort)
[ "$expected" = "$got" ] || { echo "FAIL: unavailable: $got"; echo "expected: $expected"; exit 1; }
from_registries=$(awk '!/^#/ && NF && ($2 == "deb" || $2 == "npm" || $2 == "make") {print $1}' "$root/assets/SOURCES")
for f in $from_registries; do
  [ -f "$T/repo/assets/models/$f" ] || { echo "FAIL: $f did not arrive"; exit 1; }
done
echo "registries: all $(wc -w <<< "$from_registries") files from Debian, npm and recipes passed their SHA-256"
