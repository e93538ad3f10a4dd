#!/usr/bin/env bash
# scripts/get-assets.sh's web path against a local HTTP server on 127.0.0.1 serving copies
# of the web-only models (python3 -m http.server, laid out as SITE/PATH and reached through
# OCTRACE_WEB_MIRROR): the deer and the Hubble arrive and pass their SHA-256; a damaged copy
# is refused (exit 1, nothing installed); with the server gone they are listed in
# assets/models/UNAVAILABLE with their URL and what needs them, and the exit status stays 0.
# Run by CTest with ROOT (the source tree) set; the models come from ROOT/assets/models.
set -u
T=$(mktemp -d)
server=
trap '[ -z "$server" ] || kill "$server" 2> /dev/null; rm -rf "$T"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
models=$ROOT/assets/models
for f in deer/deer_1508.obj space/hubble_nasa_7672.obj; do
  [ -f "$models/$f" ] || { echo "SKIP: $models/$f is missing (scripts/get-assets.sh with a mirror brings it)"; exit 77; }
done

# A tree holding only what get-assets.sh reads, with no mirror beside it.
tree() {
  mkdir -p "$1/repo/scripts" "$1/repo/assets" "$1/repo/scenes"
  cp "$ROOT/scripts/get-assets.sh" "$1/repo/scripts/"
  cp "$ROOT/assets/SHA256SUMS" "$ROOT/assets/SOURCES" "$1/repo/assets/"
  cp "$ROOT/scenes/cornell-deer.json" "$ROOT/scenes/cornell-hubble.json" "$1/repo/scenes/"
}
get() {
  local dir=$1
  shift
  (cd "$dir/repo" && OCTRACE_ASSET_CACHE=$dir/cache scripts/get-assets.sh --mirror "$dir/no-mirror" \
    --scene scenes/cornell-deer.json --scene scenes/cornell-hubble.json "$@")
}
# The web copy: each file at the host and path of its URL in assets/SOURCES.
mkdir -p "$T/web"
for f in deer/deer_1508.obj space/hubble_nasa_7672.obj; do
  url=$(awk -v f="$f" '$1 == f && $2 == "url" {print $3}' "$ROOT/assets/SOURCES")
  [ -n "$url" ] || fail "$f has no URL in assets/SOURCES"
  mkdir -p "$(dirname "$T/web/${url#*://}")"
  cp "$models/$f" "$T/web/${url#*://}"
done
/usr/bin/python3 -m http.server 0 --bind 127.0.0.1 --directory "$T/web" > "$T/server.log" 2>&1 &
server=$!
for _ in $(seq 50); do grep -q 'port [0-9]' "$T/server.log" && break; sleep 0.1; done
port=$(sed -n 's/.* port \([0-9]*\).*/\1/p' "$T/server.log" | head -1)
[ -n "$port" ] || { echo "FAIL: the HTTP server did not start: $(cat "$T/server.log")"; exit 1; }
export OCTRACE_WEB_MIRROR=http://127.0.0.1:$port

tree "$T/a"
get "$T/a" > "$T/a.log" 2>&1 || fail "get-assets over HTTP: exit $? ($(tail -3 "$T/a.log"))"
for f in deer/deer_1508.obj space/hubble_nasa_7672.obj; do
  cmp -s "$models/$f" "$T/a/repo/assets/models/$f" || fail "$f did not arrive over HTTP"
done
[ ! -e "$T/a/repo/assets/models/UNAVAILABLE" ] || fail "UNAVAILABLE written though all arrived"
grep -q 'GET /raw.githubusercontent.com/F-Kirchgessner/ARAPDeformation/.*/models/deer.obj' "$T/server.log" ||
  fail "the server saw no request for the deer"

# A damaged copy is refused.
deer_url=$(awk '$1 == "deer/deer_1508.obj" {print $3}' "$ROOT/assets/SOURCES")
printf 'v 0 0 0\n' >> "$T/web/${deer_url#*://}"
tree "$T/b"
get "$T/b" > "$T/b.log" 2>&1 && fail "a damaged download was accepted"
grep -q 'deer/deer_1508.obj from http.* does not match its SHA-256' "$T/b.log" || fail "no checksum message: $(cat "$T/b.log")"
[ ! -e "$T/b/repo/assets/models/deer/deer_1508.obj" ] || fail "the damaged deer was installed"

# No server: unavailable, said so, and not an error.
kill "$server"; wait "$server" 2> /dev/null; server=
tree "$T/c"
get "$T/c" > "$T/c.log" 2>&1 || fail "get-assets without the web: exit $? ($(tail -3 "$T/c.log"))"
grep -q "^deer/deer_1508.obj	not downloadable here: $deer_url" "$T/c/repo/assets/models/UNAVAILABLE" ||
  fail "the deer is not listed as unavailable: $(cat "$T/c/repo/assets/models/UNAVAILABLE" 2> /dev/null)"
grep -q 'unavailable: space/hubble_nasa_7672.obj: .*needed by scenes/cornell-hubble.json' "$T/c.log" ||
  fail "no message on the Hubble: $(cat "$T/c.log")"

[ "$failures" -eq 0 ] && echo "get-assets web path: all checks passed"
exit $((failures > 0))
