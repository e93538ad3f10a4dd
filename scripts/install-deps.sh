#!/usr/bin/env bash
# Installs every Debian package octrace needs to build, test, render and benchmark.
# --slurm adds a one-node SLURM cluster's packages (scripts/slurm-local.sh).
# Usage: scripts/install-deps.sh [--slurm]   (as root, or with sudo available)
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates ccache
  clang clang-format libclang-rt-dev clang-16 libclang-rt-16-dev
  libglfw3-dev libepoxy-dev libegl-dev libgl-dev libglm-dev libimgui-dev
  libassimp-dev zlib1g-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libstb-dev libopenexr-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  glslang-tools
  libegl-mesa0 libgl1-mesa-dri mesa-utils
  xvfb xauth xdotool x11-utils imagemagick
  python3 python3-matplotlib python3-numpy python3-yaml
  libembree-dev
  libopenmesh-apps pfstools curl patchelf
  blender
)
case "${1:-}" in
  "") ;;
  --slurm) packages+=(slurm-wlm munge iproute2) ;;
  *) echo "install-deps: unknown argument $1" >&2; exit 2 ;;
esac
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
