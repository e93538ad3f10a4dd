#!/usr/bin/env bash
# Installs what octrace needs, builds it, and renders the default scene (the thesis's
# Cornell box with the 336-triangle bunny, 600x600) to cornell-bunny.png. Its one model
# comes from the mirror folder if there is one, else from Debian's glmark2-data.
# Usage: scripts/quickstart.sh [more render flags]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/get-assets.sh --scene scenes/cornell-bunny.json
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target octrace
build/release/src/octrace render scenes/cornell-bunny.json --spp 128 --out cornell-bunny.png "$@"
