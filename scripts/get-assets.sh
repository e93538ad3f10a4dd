#!/usr/bin/env bash
# Brings the models and environment maps octrace's scenes, tests and benchmarks use into
# assets/models/, and verifies each file against assets/SHA256SUMS. Nothing here is
# committed: the files come from a mirror folder (default ../shared/models beside the
# repository, or $OCTRACE_ASSET_MIRROR, or --mirror DIR). Files already present and
# correct are kept.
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
fetched=0 kept=0 missing=()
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
  else
    missing+=("$rel")
  fi
done < "$sums"
echo "get-assets: $fetched copied, $kept already present, ${#missing[@]} missing (in $dest)"
if [ ${#missing[@]} -gt 0 ]; then
  printf 'get-assets: not found in %s: %s\n' "$mirror" "${missing[*]}" >&2
  echo "get-assets: pass --mirror DIR (a copy of the model folder described in assets/README.md)" >&2
  exit 1
fi
