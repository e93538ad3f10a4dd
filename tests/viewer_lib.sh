# Helpers the viewer's end-to-end tests share, sourced after lib.sh. It makes a scratch
# folder, $T, and enters it; on exit it kills the viewer if still running and removes $T.
# start_viewer runs `octrace view` ($O) with --verbose as $pid, its log in log.txt and its
# stderr in err.txt, and finds its window, $wid. NAME names the test in finish.

T=$(mktemp -d)
cd "$T" || exit 1
pid=""
cleanup() {
  [ -n "$pid" ] && kill "$pid" 2> /dev/null
  rm -rf "$T"
}
trap cleanup EXIT

# Mean colour of a region, "R G B" in 0..255: rgb FILE X Y W H
rgb() {
  convert "$1" -crop "${4}x${5}+${2}+${3}" +repage -scale 1x1\! \
    -format "%[fx:round(255*r)] %[fx:round(255*g)] %[fx:round(255*b)]" info:
}
# wait_log PATTERN [COUNT] [SECONDS]: until PATTERN is in the log COUNT times.
wait_log() {
  local pattern=$1 count=${2:-1} limit=${3:-90} i
  for ((i = 0; i < limit * 10; ++i)); do
    [ "$(grep -c -- "$pattern" log.txt)" -ge "$count" ] && return 0
    kill -0 "$pid" 2> /dev/null || { fail "the viewer exited while waiting for '$pattern'"; return 1; }
    sleep 0.1
  done
  fail "timed out waiting for '$pattern' ($count) in: $(cat log.txt)"
  return 1
}
finish() {
  echo "--- viewer log"; cat log.txt; echo "--- stderr"; cat err.txt
  [ $failures -eq 0 ] && { echo "$NAME: all checks passed"; exit 0; }
  echo "$NAME: $failures failures"
  exit 1
}
# start_viewer SCENE [OPTION...]: the viewer on SCENE, once it is ready and its window found.
start_viewer() {
  "$O" view "$@" --verbose > log.txt 2> err.txt &
  pid=$!
  wait_log "^view: ready: " || finish
  wid=""
  local i
  for ((i = 0; i < 100 && ${#wid} == 0; ++i)); do
    wid=$(xdotool search --name "octrace view: $(basename "$1")" 2> /dev/null | head -1)
    [ -n "$wid" ] || sleep 0.1
  done
  [ -n "$wid" ] || { fail "no window titled 'octrace view: $(basename "$1")'"; finish; }
}
# quit_viewer: Esc quits with status 0, with a quit line in the log and nothing on stderr.
quit_viewer() {
  local i rc
  xdotool key --window "$wid" Escape
  for ((i = 0; i < 100; ++i)); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2> /dev/null; then
    fail "Esc did not quit"
  else
    wait "$pid"
    rc=$?
    pid=""
    [ $rc -eq 0 ] || fail "the viewer exited with $rc"
  fi
  grep -q "^view: quit after" log.txt || fail "no quit line"
}
