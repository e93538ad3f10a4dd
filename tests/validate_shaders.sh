#!/usr/bin/env bash
# Every program variant, expanded exactly as the driver receives it, must pass
# glslangValidator (OpenGL GLSL; the stage from the extension: .comp, .vert, .frag). Run by
# CTest with OCTRACE and GLSLANG set.
set -euo pipefail
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$OCTRACE" shaders --dump "$dir" > "$dir/list"
count=0
while read -r file; do
  "$GLSLANG" -S "${file##*.}" "$file" > "$dir/log" 2>&1 || { echo "glslangValidator rejected $(basename "$file"):"; cat "$dir/log"; exit 1; }
  count=$((count + 1))
done < "$dir/list"
[ "$count" -eq 44 ] || { echo "expected 44 program variants, got $count"; exit 1; }
# Shared files that no product program includes yet, through the check shaders of
# tests/shaders (their #include lines resolved by glslangValidator itself, OpenGL rules).
here=$(cd "$(dirname "$0")" && pwd)
for check in "$here"/shaders/*.comp; do
  "$GLSLANG" -G -S comp -I"$here/../src/shaders" -o "$dir/check.spv" "$check" > "$dir/log" 2>&1 || { echo "glslangValidator rejected $(basename "$check"):"; cat "$dir/log"; exit 1; }
done
echo "glslangValidator accepted all $count program variants and the check shaders"
