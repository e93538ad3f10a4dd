#!/usr/bin/env bash
# Installing and packaging: `cmake --install` into a temporary prefix gives bin/octrace,
# whose --version carries `git describe` (the project version alone outside git), and share/octrace with the scenes, the default
# scene's model and the documents; the default scene renders from there. cpack makes a
# .deb whose Depends come from dpkg-shlibdeps (the libraries octrace links); unpacked
# with dpkg -x into a temporary root, its octrace renders the default scene from there.
# Run by CTest with BUILD (the build tree) and ROOT (the source tree) set.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
small=(--width 32 --height 32 --spp 2 -q)

cmake --install "$BUILD" --prefix "$T/prefix" > "$T/install.log" 2>&1 || fail "cmake --install: $(tail -3 "$T/install.log")"
for f in bin/octrace share/octrace/scenes/cornell-bunny.json share/octrace/assets/models/bunny/bunny_336.obj \
  share/octrace/doc/README.md; do
  [ -e "$T/prefix/$f" ] || fail "cmake --install did not install $f"
done
version=$("$T/prefix/bin/octrace" --version)
# In a git checkout: "octrace VERSION (DESCRIPTION)", DESCRIPTION naming a commit of it.
if git -C "$ROOT" rev-parse --git-dir > /dev/null 2>&1; then
  described=$(sed -n 's/^octrace [0-9.]* (\(.*\))$/\1/p' <<< "$version")
  commit=$(sed 's/-dirty$//; s/.*-g//' <<< "$described")
  [ -n "$described" ] && git -C "$ROOT" rev-parse --quiet --verify "$commit^{commit}" > /dev/null ||
    fail "--version '$version' does not carry a git description of this repository"
fi
# Outside a git checkout (a source tarball): the project version alone.
mkdir -p "$T/no-git"
cmake -DSOURCE_DIR="$T/no-git" -DVERSION=9.8.7 -DOUT="$T/no-git/v.h" -P "$ROOT/cmake/version.cmake"
grep -qx '#define OCTRACE_VERSION "9.8.7"' "$T/no-git/v.h" || fail "outside git: $(cat "$T/no-git/v.h")"
(cd "$T" && prefix/bin/octrace render prefix/share/octrace/scenes/cornell-bunny.json "${small[@]}" --out installed.png) ||
  fail "the installed octrace did not render the installed default scene"
[ -s "$T/installed.png" ] || fail "no image from the installed octrace"

(cd "$BUILD" && cpack -G DEB -B "$T/pkg" > "$T/cpack.log" 2>&1) || fail "cpack: $(tail -5 "$T/cpack.log")"
deb=$(ls "$T"/pkg/octrace_*.deb 2> /dev/null | head -1)
if [ -z "$deb" ]; then
  fail "cpack made no .deb: $(ls "$T/pkg")"
else
  depends=$(dpkg-deb -f "$deb" Depends)
  echo "$(basename "$deb"): Depends: $depends"
  for lib in libassimp libepoxy libc6 libopenexr; do
    [[ $depends == *"$lib"* ]] || fail "Depends lacks $lib (dpkg-shlibdeps): $depends"
  done
  dpkg -x "$deb" "$T/root"
  (cd "$T" && root/usr/bin/octrace render root/usr/share/octrace/scenes/cornell-bunny.json "${small[@]}" --out deb.png) ||
    fail "the .deb's octrace did not render its default scene"
  [ -s "$T/deb.png" ] || fail "no image from the .deb's octrace"
  cmp -s "$T/installed.png" "$T/deb.png" || fail "the .deb's image differs from the installed one"
fi
[ "$failures" -eq 0 ] && echo "install and .deb: all checks passed"
exit $((failures > 0))
