#!/usr/bin/env bash
# Makes a relocatable octrace: octrace-VERSION-linux-x86_64.tar.gz holding bin/octrace (the
# shaders are embedded), lib/ with every shared library it needs that is not part of the
# system (assimp, fmt, OpenEXR, GLFW, epoxy, X11's client libraries...), share/octrace
# (scenes, the default scene's model, documents) and bin/gpu-check.sh. The binary and the
# libraries find lib/ through RPATH $ORIGIN/../lib and $ORIGIN (patchelf). Left out, to
# come from the machine it runs on: glibc (libc, libm, libdl, libpthread, librt, the
# loader), libstdc++ and libgcc_s (which the GPU drivers share), and OpenGL/EGL with the
# GPU driver's libraries (libGL, libEGL, libGLX, libGLdispatch, libOpenGL, libdrm, libgbm,
# libnvidia-*). It needs glibc 2.34 or newer (Debian 12, Ubuntu 22.04). At most 64 MiB.
# --with-models adds the models of the four thesis scenes (bunny, deer, Hubble, dragon) for
# scripts/gpu-check.sh; such a bundle is for one's own use: their licences are in
# assets/README.md and ../shared/models/README.md, not all of them allow redistribution.
# Usage: scripts/bundle.sh [--build DIR] [--out DIR] [--with-models]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build/release out=$root/build with_models=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --with-models) with_models=1; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "bundle: unknown argument $1" >&2; exit 2 ;;
  esac
done
command -v patchelf > /dev/null || { echo "bundle: patchelf is missing (apt-get install patchelf)" >&2; exit 1; }
[ -x "$build/src/octrace" ] || { echo "bundle: $build/src/octrace is missing (build it first)" >&2; exit 1; }
version=$("$build/src/octrace" --version | awk '{print $2}')
name=octrace-$version-linux-x86_64
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
dir=$stage/$name
cmake --install "$build" --prefix "$dir" > /dev/null
cp "$root/scripts/gpu-check.sh" "$dir/bin/"
if [ "$with_models" -eq 1 ]; then
  for m in bunny/bunny_336.obj deer/deer_1508.obj space/hubble_nasa_7672.obj dragon/dragon_100k.obj; do
    [ -f "$root/assets/models/$m" ] || { echo "bundle: assets/models/$m is missing (scripts/get-assets.sh)" >&2; exit 1; }
    install -D -m 644 "$root/assets/models/$m" "$dir/share/octrace/assets/models/$m"
  done
fi

# The libraries the system provides (see the head comment), by soname.
system_lib='^(linux-vdso|ld-linux.*|libc|libm|libdl|libpthread|librt|libresolv|libutil|libstdc\+\+|libgcc_s|libGL.*|libEGL.*|libOpenGL|libGLESv.*|libdrm.*|libgbm|libnvidia-.*)\.so'
mkdir -p "$dir/lib"
ldd "$dir/bin/octrace" | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}' | while read -r soname path; do
  if [[ $soname =~ $system_lib ]]; then continue; fi
  cp -L "$path" "$dir/lib/$soname"
  chmod 644 "$dir/lib/$soname"
  patchelf --set-rpath '$ORIGIN' "$dir/lib/$soname"
done
if ldd "$dir/bin/octrace" | grep -q 'not found'; then
  echo "bundle: octrace needs libraries that ldd cannot find:" >&2
  ldd "$dir/bin/octrace" | grep 'not found' >&2
  exit 1
fi
patchelf --set-rpath '$ORIGIN/../lib' "$dir/bin/octrace"
mkdir -p "$out"
tar -C "$stage" -czf "$out/$name.tar.gz" "$name"
size=$(stat -c %s "$out/$name.tar.gz")
if [ "$size" -gt $((64 * 1024 * 1024)) ]; then
  echo "bundle: $out/$name.tar.gz is $((size / 1024 / 1024)) MiB, more than 64 MiB" >&2
  exit 1
fi
echo "bundle: $out/$name.tar.gz ($((size / 1024)) KiB, $(ls "$dir/lib" | wc -l) libraries in lib/)"
