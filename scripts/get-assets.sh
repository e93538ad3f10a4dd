#!/usr/bin/env bash
# Brings the models and environment maps octrace's scenes, tests and benchmarks use into
# assets/models/, and verifies each file against assets/SHA256SUMS. Nothing here is
# committed: the files come from a mirror folder (default ../shared/models beside the
# repository, or $OCTRACE_ASSET_MIRROR, or --mirror DIR); the few the mirror lacks that
# are made from other models with Debian tools (see `recipes` below) are made here.
# Files already present and correct are kept.
# Usage: scripts/get-assets.sh [--mirror DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mirror=${OCTRACE_ASSET_MIRROR:-$root/../shared/models}
while [ $# -gt 0 ]; do
  case "$1" in
    --mirror) mirror=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "get-assets: unknown argument $1" >&2; exit 2 ;;
  esac
done
dest=$root/assets/models
sums=$root/assets/SHA256SUMS
mkdir -p "$dest"
# Models made from others, deterministically: target -> "source|program and arguments"
# (the program gets the source and the target appended).
declare -A recipes=(
  # The closed bunny subdivided twice by Loop's scheme: 1,114,656 triangles, for the
  # benchmark's scaling series (Debian package libopenmesh-apps).
  [bunny/bunny_1114656_loop2.ply]="bunny/bunny_69666_closed.obj|OpenMesh-commandlineSubdivider -l 2"
)
fetched=0 kept=0 made=0 missing=() pending=()
while read -r sum path; do
  [ -n "$sum" ] || continue
  rel=${path#./}
  target=$dest/$rel
  if [ -f "$target" ] && echo "$sum  $target" | sha256sum --check --status; then
    kept=$((kept + 1)); continue
  fi
  if [ -f "$mirror/$rel" ]; then
    mkdir -p "$(dirname "$target")"
    cp "$mirror/$rel" "$target.part"
    if ! echo "$sum  $target.part" | sha256sum --check --status; then
      rm -f "$target.part"
      echo "get-assets: $mirror/$rel does not match its SHA-256 in assets/SHA256SUMS" >&2
      exit 1
    fi
    mv "$target.part" "$target"
    fetched=$((fetched + 1))
  elif [ -n "${recipes[$rel]:-}" ]; then
    pending+=("$sum $rel")
  else
    missing+=("$rel")
  fi
done < "$sums"
for entry in ${pending[@]+"${pending[@]}"}; do
  sum=${entry%% *} rel=${entry#* }
  source=${recipes[$rel]%%|*} program=${recipes[$rel]#*|}
  tool=${program%% *}
  if ! command -v "$tool" > /dev/null; then
    echo "get-assets: $rel is made with $tool, which is missing (scripts/install-deps.sh installs it)" >&2
    missing+=("$rel"); continue
  fi
  if [ ! -f "$dest/$source" ]; then
    missing+=("$rel"); continue
  fi
  work=$(mktemp -d)
  echo "get-assets: making $rel from $source ($program)"
  # shellcheck disable=SC2086 # the program's arguments are words
  if $program "$dest/$source" "$work/$(basename "$rel")" > "$work/log" 2>&1 &&
     echo "$sum  $work/$(basename "$rel")" | sha256sum --check --status; then
    mkdir -p "$(dirname "$dest/$rel")"
    chmod 444 "$work/$(basename "$rel")"
    mv "$work/$(basename "$rel")" "$dest/$rel"
    made=$((made + 1))
  else
    echo "get-assets: making $rel failed or gave a file whose SHA-256 is not the one in assets/SHA256SUMS" >&2
    tail -n 3 "$work/log" >&2
    missing+=("$rel")
  fi
  rm -rf "$work"
done
echo "get-assets: $fetched copied, $made made, $kept already present, ${#missing[@]} missing (in $dest)"
if [ ${#missing[@]} -gt 0 ]; then
  printf 'get-assets: not found in %s: %s\n' "$mirror" "${missing[*]}" >&2
  echo "get-assets: pass --mirror DIR (a copy of the model folder described in assets/README.md)" >&2
  exit 1
fi
