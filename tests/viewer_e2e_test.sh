#!/usr/bin/env bash
# octrace view end to end on a virtual X server (CTest runs this under xvfb-run): real
# input events from xdotool -- F1, a click, a drag, P, a resize, F, R, Esc -- against a scene
# of known geometry (a red sphere before a grey wall, seen head-on); checks the viewer's
# log of actions (--verbose), the screenshot file and the window's pixels (ImageMagick's
# import). Also: without a display, or with bad input, one error line and exit 1; a
# scene's noise threshold makes the viewer stop where every pixel has converged.
# Run with OCTRACE (the binary) set.
set -u
O=$OCTRACE
NAME="viewer end-to-end"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/viewer_lib.sh"

# 640 x 400 window, fov 40: the sphere (radius 0.8 at the origin, camera at z = 5) covers
# a disc of about 88 pixels' radius about the centre (320, 200).
cat > scene.json << 'JSON'
{
  "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 40},
  "render": {"width": 640, "height": 400, "spp": 4, "max_depth": 1},
  "background": [0.6, 0.6, 0.6],
  "materials": {
    "wall": {"albedo": [0.5, 0.5, 0.5]},
    "red": {"albedo": [0.8, 0.1, 0.1]},
    "lamp": {"albedo": [0.5, 0.5, 0.5], "emission": [4, 4, 4]}
  },
  "objects": [
    {"type": "quad", "origin": [-6, -5, -1], "edge_u": [12, 0, 0], "edge_v": [0, 10, 0], "material": "wall"},
    {"type": "sphere", "center": [0, 0, 0], "radius": 0.8, "material": "red"},
    {"type": "sphere", "center": [0, 3, 3], "radius": 0.5, "material": "lamp"}
  ]
}
JSON

expect_error "no display" "use \`octrace render" env -u DISPLAY -u WAYLAND_DISPLAY "$O" view scene.json
expect_error "no OpenGL 4.3" "needs OpenGL 4.3" env MESA_GL_VERSION_OVERRIDE=3.3 "$O" view scene.json
expect_error "missing scene" "nothing.json: cannot open scene file" "$O" view nothing.json
expect_error "unknown accelerator" "unknown accelerator \"kdtree\"" "$O" view scene.json --accel kdtree
expect_error "unknown tone mapping" "unknown tone mapping" "$O" view scene.json --tonemap filmic
expect_error "tiny window" "--width" "$O" view scene.json --width 3
expect_error "exposure not a number" "--exposure: must be a finite number" "$O" view scene.json --exposure nan

# Whether a region is red (red well above green and blue): is_red FILE X Y W H
is_red() { rgb "$@" | awk '{ exit !($1 > $2 + 40 && $1 > $3 + 40) }'; }
# Whether a region is grey and lit (channels within 12, brighter than 40).
is_grey() { rgb "$@" | awk '{ d = $1 - $3; if (d < 0) d = -d; e = $2 - $3; if (e < 0) e = -e; exit !(d < 12 && e < 12 && $2 > 40) }'; }
# Pixels of the selection outline colour (255, 140, 26) in the whole image.
outline_pixels() {
  convert "$1" -fuzz 6% -fill white -opaque "rgb(255,140,26)" -fill black +opaque white \
    -format "%[fx:round(mean*w*h)]" info:
}
start_viewer scene.json
grep -q "^view: ready: 640 x 400" log.txt || fail "not ready at 640 x 400: $(head -1 log.txt)"

# F1 hides the panel; the converged image shows the red sphere in the middle, grey about it.
xdotool key --window "$wid" F1
wait_log "^view: panel hidden" || finish
wait_log "^view: converged at 4 spp" 1 || finish
import -window "$wid" before.png
[ "$(identify -format %wx%h before.png)" = "640x400" ] || fail "window capture is $(identify -format %wx%h before.png)"
is_red before.png 300 180 40 40 || fail "no red sphere in the middle: $(rgb before.png 300 180 40 40)"
is_grey before.png 40 40 60 60 || fail "no grey wall at the top left: $(rgb before.png 40 40 60 60)"
is_grey before.png 440 180 40 40 || fail "no grey wall right of the sphere: $(rgb before.png 440 180 40 40)"
[ "$(outline_pixels before.png)" -lt 20 ] || fail "an outline before anything was selected"

# A click on the sphere selects it, and the window outlines it.
xdotool mousemove --window "$wid" 320 200 click 1
wait_log "^view: selected 1: sphere at (320, 200)" || finish
sleep 0.5
import -window "$wid" selected.png
n=$(outline_pixels selected.png)
[ "$n" -gt 150 ] || fail "the selected sphere is not outlined ($n outline pixels)"

# Dragging the selected sphere 80 pixels right moves it about 0.61 along x (the grabbed
# point, 4.2 from the eye, follows the cursor); the window then shows it there.
xdotool mousemove --window "$wid" 320 200 mousedown 1
for x in 330 340 350 360 370 380 390 400; do
  xdotool mousemove --window "$wid" "$x" 200
  sleep 0.05
done
xdotool mouseup 1
wait_log "^view: moved 1: sphere: translate" || finish
tx=$(sed -n 's/^view: moved 1: sphere: translate \[\([^,]*\),.*/\1/p' log.txt | tail -1)
awk -v x="$tx" 'BEGIN { exit !(x > 0.5 && x < 0.75) }' || fail "drag moved the sphere to x = $tx, expected about 0.61"
wait_log "^view: converged at 4 spp" 2 || finish
import -window "$wid" moved.png
is_red moved.png 440 180 30 40 || fail "no sphere right of the centre after the drag: $(rgb moved.png 440 180 30 40)"
is_grey moved.png 250 180 20 40 || fail "the sphere's old left side is not wall now: $(rgb moved.png 250 180 20 40)"

# P saves the converged image as a timestamped PNG in the current folder: the image, at
# the window's size, without the highlight and (shown again below) without the panel.
xdotool key --window "$wid" p
wait_log "^view: saved octrace-" || finish
shot=$(sed -n 's/^view: saved \(octrace-[0-9]\{8\}-[0-9]\{6\}\(-[0-9]*\)\{0,1\}\.png\) (640 x 400, 4 spp)$/\1/p' log.txt)
[ -n "$shot" ] || fail "unexpected screenshot line: $(grep saved log.txt)"
if [ -n "$shot" ] && [ -f "$shot" ]; then
  [ "$(identify -format %m:%wx%h "$shot")" = "PNG:640x400" ] || fail "screenshot is $(identify -format %m:%wx%h "$shot")"
  is_red "$shot" 440 180 30 40 || fail "screenshot lacks the moved sphere: $(rgb "$shot" 440 180 30 40)"
  is_grey "$shot" 40 40 60 60 || fail "screenshot lacks the wall: $(rgb "$shot" 40 40 60 60)"
  [ "$(outline_pixels "$shot")" -lt 20 ] || fail "the screenshot holds the selection outline"
  xdotool key --window "$wid" F1
  wait_log "^view: panel shown" || finish
  sleep 0.5
  import -window "$wid" panel.png
  # Where the panel is (top left), window and screenshot differ; away from it and the
  # sphere (right edge, wall only) they agree.
  # differing PIXELS-IN GEOMETRY: how many pixels of that region of the two images differ.
  differing() {
    convert panel.png -crop "$1" +repage a.png && convert "$shot" -crop "$1" +repage b.png &&
      compare -metric AE -fuzz 6% a.png b.png null: 2>&1
  }
  differ=$(differing 200x40+16+40)
  [ "${differ%%.*}" -gt 4000 ] || fail "the panel is missing from the window, or present in the screenshot ($differ of 8000 differ)"
  same=$(differing 40x100+590+250)
  [ "${same%%.*}" -lt 200 ] || fail "window and screenshot differ away from the panel ($same of 4000 pixels)"
else
  fail "screenshot '$shot' not in the current folder: $(ls)"
fi

# Resizing the window traces at the new size.
xdotool windowsize "$wid" 560 360
wait_log "^view: window 560 x 360" || finish
wait_log "^view: converged at 4 spp" 3 || finish
import -window "$wid" resized.png
[ "$(identify -format %wx%h resized.png)" = "560x360" ] || fail "resized capture is $(identify -format %wx%h resized.png)"
is_grey resized.png 500 300 40 40 || fail "the resized window is not filled: $(rgb resized.png 500 300 40 40)"

# F puts the lens's focal plane through what is under the cursor: the wall (z = -1) lies
# 6 before the eye (z = 5) along the view; the moved sphere's front at the centre 4.4-4.8.
xdotool mousemove --window "$wid" 20 20 key --window "$wid" f
wait_log "^view: focus at 6 on 0: quad$" || finish
xdotool mousemove --window "$wid" 280 180 key --window "$wid" f
wait_log "^view: focus at .* on 1: sphere$" || finish
fz=$(sed -n 's/^view: focus at \([0-9.]*\) on 1: sphere$/\1/p' log.txt | tail -1)
awk -v z="$fz" 'BEGIN { exit !(z > 4.4 && z < 4.8) }' || fail "focus on the sphere at $fz, expected 4.4-4.8"

# R resets the samples; Esc quits with status 0.
xdotool key --window "$wid" r
wait_log "^view: samples reset" || finish
quit_viewer
# Input is never blocked behind long tracing (the issue asks for ~100 ms on llvmpipe;
# the bound allows for a machine shared with other work).
longest=$(sed -n 's/.*longest tracing block \([0-9]*\) ms.*/\1/p' log.txt)
[ -n "$longest" ] && [ "$longest" -le 200 ] || fail "a tracing block took ${longest:-?} ms"
[ -s err.txt ] && fail "stderr is not empty"

# Adaptive sampling: a flat background converges everywhere at the scene's minimum, and
# refinement stops there, far below the target.
cat > flat.json << 'JSON'
{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
 "render": {"width": 64, "height": 48, "spp": 500, "noise_threshold": 0.01, "min_spp": 8},
 "background": [0.6, 0.6, 0.6], "objects": []}
JSON
timeout 120 "$O" view flat.json --verbose --max-frames 60 --no-preview > flat.txt 2> flat-err.txt || fail "the adaptive view failed: $(cat flat-err.txt)"
grep -q "^view: converged at 8 spp" flat.txt || fail "the adaptive view did not stop at its minimum: $(cat flat.txt)"
finish
