#!/usr/bin/env bash
# octrace view's panel end to end on a virtual X server (CTest runs this under xvfb-run):
# real input events from xdotool edit a pbr material's factors, the environment's intensity
# and rotation, and the lens's aperture and focus -- each a Ctrl+click on its slider or
# drag, which makes it a text field, a value typed and Enter -- and the window's pixels
# (ImageMagick's import, the panel hidden with F1) change as they should. The scene: a
# sphere (radius 0.8 at the origin, camera at z = 5) under an environment map of four
# stripes, each a quarter turn wide: grey straight ahead (-z), red at +x, green behind
# the camera (+z), blue at -x.
# Run with OCTRACE (the binary) set.
set -u
O=$OCTRACE
NAME="viewer panel"
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/viewer_lib.sh"

python3 - << 'PY'
import struct
w, h = 64, 32  # u = 0.5 + atan2(x, -z) / 2pi: -z at the middle, +x three quarters across
grey, red, green, blue = (0.25, 0.25, 0.25), (0.3, 0.02, 0.02), (0.02, 0.5, 0.02), (0.02, 0.02, 0.3)
def stripe(u):
    return grey if 0.375 <= u < 0.625 else red if 0.625 <= u < 0.875 else blue if 0.125 <= u < 0.375 else green
with open("stripes.pfm", "wb") as f:
    f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
    for _ in range(h):
        for x in range(w):
            f.write(struct.pack("<3f", *stripe((x + 0.5) / w)))
PY
# 480 x 400, fov 40: the sphere covers a disc of 89 pixels' radius about (240, 200), its
# silhouette 4.87 before the eye along the view.
cat > scene.json << 'JSON'
{
  "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 40},
  "render": {"width": 480, "height": 400, "spp": 4, "max_depth": 1},
  "environment": {"file": "stripes.pfm"},
  "materials": {"ball": {"type": "pbr", "base_color": [0.9, 0.9, 0.9], "metallic": 0, "roughness": 1}},
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.8, "material": "ball"}]
}
JSON

# Regions: the background (top left), the sphere's middle, its left and right parts, and
# a strip across its left edge (background for its first 25 columns, sphere after).
BG="20 20 60 60" MID="230 190 20 20" LEFT="180 190 15 20" RIGHT="285 190 15 20" EDGE="126 185 50 30"
# srgb V: 0..255 of the display's sRGB encoding of linear V.
srgb() { awk -v v="$1" 'BEGIN { printf "%d", 255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * v ^ (1 / 2.4) - 0.055) + 0.5 }'; }
# about C V: an awk condition, channel C (r, g or b) within 4 of V.
about() { echo "$1 >= $2 - 4 && $1 <= $2 + 4"; }
# check FILE "X Y W H" CONDITION WHAT: CONDITION (awk, on r g b) holds for the region's mean.
check() {
  local c
  c=$(rgb "$1" $2)
  awk -v c="$c" "BEGIN { split(c, v, \" \"); r = v[1]; g = v[2]; b = v[3]; exit !($3) }" ||
    fail "$4 ($1 at $2: $c)"
}
# channel FILE "X Y W H" N: the region's mean of channel N (1 red, 2 green, 3 blue).
channel() { rgb "$1" $2 | cut -d' ' -f"$3"; }
# edge_width FILE "X Y W H": how many columns of the region (its rows averaged) lie a
# quarter to three quarters of the way from its left end's colour to its right end's.
edge_width() {
  local g
  read -r -a g <<< "$2"
  convert "$1" -crop "${g[2]}x${g[3]}+${g[0]}+${g[1]}" +repage -scale "${g[2]}x1!" -depth 8 rgb:- |
    od -An -tu1 -v -w3 | awk '
    function abs(x) { return x < 0 ? -x : x }
    { r[NR] = $1; g[NR] = $2; b[NR] = $3 }
    END {
      for (i = 1; i <= 5; ++i) { lr += r[i] / 5; lg += g[i] / 5; lb += b[i] / 5 }
      for (i = NR - 4; i <= NR; ++i) { rr += r[i] / 5; rg += g[i] / 5; rb += b[i] / 5 }
      full = abs(rr - lr) + abs(rg - lg) + abs(rb - lb)
      for (i = 1; i <= NR; ++i) {
        t = (abs(r[i] - lr) + abs(g[i] - lg) + abs(b[i] - lb)) / full
        if (t > 0.25 && t < 0.75) ++n
      }
      print n + 0
    }'
}

# Where the panel's widgets are, read from its pixels: ImGui's dark style draws collapsing
# headers and framed items (sliders, drags, combos, buttons) blue on a near-black window.
# A header reaches left of the items (x = 14); items start at x = 16, or 37 in a tree
# node (a material), their text 4 further in.
blue() { awk '{ print ($3 > $1 + 20 && $3 > 40) }'; }
column() { convert "$1" -crop "1x$(identify -format %h "$1")+$2+0" +repage -depth 8 rgb:- | od -An -tu1 -v -w3; }
# panel_rows FILE: the panel's rows, top to bottom, below its title bar: "header Y" or
# "frame Y", Y the row's middle.
panel_rows() {
  paste <(column "$1" 14 | blue) <(column "$1" 17 | blue) <(column "$1" 39 | blue) | awk '
    function row_end(y) {
      if (start > 28 && y - start >= 15 && y - start <= 23) print (header[int((start + y) / 2)] ? "header" : "frame"), int((start + y - 1) / 2)
      start = -1
    }
    BEGIN { start = -1 }
    { y = NR - 1; header[y] = $1; if ($2 || $3) { if (start < 0) start = y } else row_end(y) }
    END { row_end(NR) }'
}
# panel_fields FILE Y: the middles (x) of the framed fields along row Y (a colour's R G B A;
# Y above their text).
panel_fields() {
  convert "$1" -crop "$(identify -format %w "$1")x1+0+$2" +repage -depth 8 rgb:- | od -An -tu1 -v -w3 | blue | awk '
    { if ($1) { if (start < 0) start = NR - 1 } else { if (start >= 0 && NR - 1 - start >= 20) print int((start + NR - 2) / 2); start = -1 } }
    BEGIN { start = -1 }'
}
away() { xdotool mousemove --window "$wid" 477 397; }  # off the panel: no hover highlight
# layout: the panel as it is now, in panel.png and its rows in rows.txt (the same in two
# captures a moment apart: a frame drawn since the last click).
layout() {
  local i
  away
  : > rows.txt
  for ((i = 0; i < 20; ++i)); do
    sleep 0.2
    import -window "$wid" panel.png
    panel_rows panel.png > rows-now.txt
    cmp -s rows.txt rows-now.txt && [ -s rows.txt ] && return 0
    mv rows-now.txt rows.txt
  done
  fail "the panel's layout does not settle: $(tr '\n' ' ' < rows.txt)"
  finish
}
# header N: y is the Nth collapsing header's middle: 1 Render, 2 Selection, 3 Lights,
# 4 Materials, 5 Environment and lens, 6 Accelerators, 7 Controls.
header() {
  y=$(awk -v n="$1" '$1 == "header" && ++k == n { print $2 }' rows.txt)
  [ -n "$y" ] || { fail "no header $1 in the panel: $(tr '\n' ' ' < rows.txt)"; finish; }
}
# item N K: y is the middle of the Kth framed item under header N.
item() {
  y=$(awk -v n="$1" -v k="$2" '$1 == "header" { ++h; next } h == n && ++f == k { print $2; exit }' rows.txt)
  [ -n "$y" ] || { fail "no item $2 under header $1 in the panel: $(tr '\n' ' ' < rows.txt)"; finish; }
}
# toggle N: a click opens or folds header N.
toggle() {
  header "$1"
  xdotool mousemove --window "$wid" 100 "$y" click 1
  sleep 0.3
}
# enter X Y VALUE LOGGED: Ctrl+click at (X, Y), type VALUE and Enter; the log says LOGGED.
# ImGui sees a key only while it is down at a frame: Ctrl and Enter are held a while
# (longer than a frame takes on a busy machine).
enter() {
  xdotool mousemove --window "$wid" "$1" "$2"
  xdotool keydown --window "$wid" Control_L
  sleep 0.05
  xdotool click 1
  sleep 0.5
  xdotool keyup --window "$wid" Control_L
  xdotool type --window "$wid" "$3"
  xdotool keydown --window "$wid" Return
  sleep 0.5
  xdotool keyup --window "$wid" Return
  away
  local i
  for ((i = 0; i < 50; ++i)); do
    grep -qxF "view: panel: $4" log.txt && return 0
    sleep 0.1
  done
  fail "typing $3 at ($1, $2): no '$4' in the log: $(grep '^view: panel:' log.txt | tail -3)"
  finish
}
# capture FILE: once the image has converged since the last edit, the window without the
# panel (F1 hides it, and shows it again after).
shots=0
capture() {
  local i from
  from=$(grep -n '^view: panel: ' log.txt | tail -1 | cut -d: -f1)
  for ((i = 0; i < 900; ++i)); do
    tail -n +"${from:-1}" log.txt | grep -q "^view: converged at 4 spp" && break
    sleep 0.1
  done
  [ "$i" -lt 900 ] || { fail "no convergence after '$(sed -n "${from:-1}p" log.txt)'"; finish; }
  shots=$((shots + 1))
  xdotool key --window "$wid" F1
  wait_log "^view: panel hidden" $shots || finish
  sleep 0.3
  import -window "$wid" "$1"
  xdotool key --window "$wid" F1
  wait_log "^view: panel shown" $shots || finish
}

start_viewer scene.json
capture base.png
bg=$(srgb 0.25)
check base.png "$BG" "$(about r "$bg") && $(about g "$bg") && $(about b "$bg")" "the background is not the grey stripe"
check base.png "$MID" "g > r + 60 && g > b + 60" "the white sphere is not lit green from behind the camera"
[ "$(edge_width base.png "$EDGE")" -le 2 ] || fail "the pinhole's edge is blurred: $(edge_width base.png "$EDGE") columns"

# Render and Selection (text that wraps with the panel's width) folded, and the seven
# headers on the window; the environment and lens opened: its items are intensity,
# rotation, aperture radius, focus distance.
layout
toggle 1
layout
toggle 2
layout
[ "$(grep -c '^header' rows.txt)" -eq 7 ] || fail "not 7 headers in the panel: $(tr '\n' ' ' < rows.txt)"
toggle 5
layout

# The focal plane at 2.5 and an aperture of 0.15 blur the sphere's edge (4.87 away) over
# about 30 pixels; at 4.87 it is sharp again.
item 5 4
enter 100 "$y" 2.5 "focus distance 2.5"
item 5 3
enter 100 "$y" 0.15 "aperture radius 0.15"
capture blurred.png
n=$(edge_width blurred.png "$EDGE")
[ "$n" -ge 6 ] || fail "an aperture of 0.15 focused at 2.5 leaves the sphere's edge sharp ($n columns)"
item 5 4
enter 100 "$y" 4.87 "focus distance 4.87"
capture focused.png
n=$(edge_width focused.png "$EDGE")
[ "$n" -le 2 ] || fail "focused at 4.87 the sphere's edge is still blurred ($n columns)"

# The material: its items are type, base colour (R G B A), metallic, roughness, ...
toggle 5
toggle 4
layout
item 4 2
x=$(panel_fields panel.png $((y - 8)) | sed -n 2p)
[ -n "$x" ] || { fail "no green field in the base colour row at y = $y"; finish; }
# Base colour green 0.9 -> 0.05: the sphere, lit mostly by the green stripe, turns dark
# magenta: its green falls, its red stays.
enter "$x" "$y" 0.05 'material "ball": base colour [0.9, 0.05, 0.9, 1]'
capture magenta.png
g0=$(channel base.png "$MID" 2) r0=$(channel base.png "$MID" 1)
check magenta.png "$MID" "g < $g0 - 60 && r > $r0 - 15 && r < $r0 + 15" "base colour green 0.05 did not take the green out of the sphere (was $(rgb base.png $MID))"
# A smooth metal mirrors the stripes: red at its right, blue at its left (rough metal, or
# a smooth dielectric, shows a blurred mix there).
item 4 3
enter 100 "$y" 1 'material "ball": metallic 1'
item 4 4
enter 100 "$y" 0 'material "ball": roughness 0'
capture mirror.png
check mirror.png "$RIGHT" "r > g + 80 && r > b + 80" "the smooth metal does not mirror the red stripe at its right"
check mirror.png "$LEFT" "b > r + 80 && b > g + 80" "the smooth metal does not mirror the blue stripe at its left"

# The environment: intensity 2 doubles the background (and the sphere's reflections);
# rotated 90 degrees (counter-clockwise seen from above) the red stripe is ahead.
toggle 4
layout
toggle 5
layout
item 5 1
enter 100 "$y" 2 "environment intensity 2"
capture bright.png
bg=$(srgb 0.5)
check bright.png "$BG" "$(about r "$bg") && $(about g "$bg") && $(about b "$bg")" "intensity 2 does not double the grey background"
r1=$(channel mirror.png "$RIGHT" 1)
check bright.png "$RIGHT" "r > $r1 + 30" "intensity 2 does not brighten the sphere's red reflection (was $(rgb mirror.png $RIGHT))"
item 5 2
enter 100 "$y" 90 "environment rotation 90 deg"
capture rotated.png
r2=$(srgb 0.6) gb2=$(srgb 0.04)
check rotated.png "$BG" "$(about r "$r2") && $(about g "$gb2") && $(about b "$gb2")" "rotated 90 degrees, the background is not the red stripe (doubled)"

quit_viewer
[ -s err.txt ] && fail "stderr is not empty"
finish
