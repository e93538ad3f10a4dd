#!/usr/bin/env bash
# Installs what octrace needs, builds it, and runs every test: formatting, the release
# suite (CPU tests, GPU tests on whatever EGL gives -- Mesa's llvmpipe on machines
# without a GPU --, shader validation, the command line end to end and on bad input), then
# the README's SLURM recipe on a one-node SLURM cluster on localhost (as root), a plain
# clone (no mirror folder) running scripts/quickstart.sh through to its picture, every
# model that Debian, npm and the recipes give fetched without a mirror, then the
# CPU-side suite again under AddressSanitizer + UndefinedBehaviorSanitizer, then a short
# smoke run of every libFuzzer target.
# Usage: scripts/test.sh            (CI runs exactly this: .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/get-assets.sh
jobs=$(nproc)
# ccache shares compiles between the builds here and the plain clone's (same depth, paths
# made relative to / ); the sloppiness lets it cache the tests' precompiled GoogleTest header
# and the files compiled with it.
export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR=/ CCACHE_SLOPPINESS=pch_defines,time_macros

echo "== clang-format"
files=$(git ls-files 'src/*.cpp' 'src/*.h' 'tests/*.cpp' 'tests/*.h' 'microbench/*.cpp' 'microbench/*.h' 'fuzz/*.cpp' 'fuzz/*.h' 2>/dev/null || true)
[ -z "$files" ] || clang-format --dry-run --Werror $files

echo "== release build and tests"
cmake --preset release > /dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

echo "== SLURM: the README's recipe on a one-node cluster on localhost"
tests/slurm_local_test.sh build/release/src/octrace

echo "== a plain clone: scripts/quickstart.sh with the model from Debian's registry"
tests/clone_quickstart_test.sh

echo "== every model from the registries and recipes, without a mirror"
tests/assets_registry_test.sh

echo "== AddressSanitizer + UBSan build and CPU-side tests"
cmake --preset asan > /dev/null
cmake --build --preset asan -j "$jobs"
# The equivalence proof runs a million rays per mesh in the release suite; under the
# sanitizers a tenth of that exercises the same code paths.
OCTRACE_EQUIVALENCE_RAYS=100000 ctest --preset asan -j "$jobs"

echo "== libFuzzer targets (clang 16): build, and a short smoke run of each (FUZZING.md)"
# The full runs (10 minutes a target) are scripts/fuzz.sh without --smoke, not CI.
scripts/fuzz.sh --smoke
echo "== all tests passed"
