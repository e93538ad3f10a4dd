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
[ "$count" -eq 31 ] || { echo "expected 31 program variants, got $count"; exit 1; }
echo "glslangValidator accepted all $count program variants"
