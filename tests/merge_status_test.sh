#!/usr/bin/env bash
# octrace merge --status DIR end to end: a folder of checkpoints from tiny renders (some
# seeds missing, a merged checkpoint beside its parts, a damaged file, one of another
# size, a repeated seed) is listed with what is missing, and completes once the last
# seed is rendered; a folder of sample ranges of one seed says which range and share is
# missing; bad use gets a one-line error.
# Run by CTest with OCTRACE (the binary) and ROOT (the source tree) set.
set -u
O=$OCTRACE S=$ROOT/scenes/cornell-bunny.json T=$(mktemp -d) failures=0
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# has DESCRIPTION TEXT: the last status report contains TEXT.
has() { grep -qF -- "$2" "$T/status" || fail "$1: '$2' not in: $(cat "$T/status")"; }
status() { "$O" merge --status "$T/farm" "$@" > "$T/status" 2> "$T/err" || fail "status exit $?: $(cat "$T/err")"; }
small=(--width 24 --height 16 --spp 2 -q)
mkdir "$T/farm"
for seed in 0 1 3; do
  "$O" render "$S" "${small[@]}" --seed "$seed" --out "$T/farm/part-$seed.pfm" 2> /dev/null || fail "render seed $seed"
done

status --tasks 4 --expect-spp 8
has "header" "3 checkpoints (0 unreadable), 6 spp, seeds 0-1,3"
has "a part" "part-3.pfm.ckpt  2 spp  samples 0..1 of seed 3 (sobol)  24x16  depth"
has "missing task" "tasks: 3 of 4 done; missing seeds: 2"
has "missing samples" "samples: 6 of 8 spp done; 2 spp missing"
has "verdict" "incomplete"

# A merged checkpoint beside its parts: its samples count once.
"$O" merge "$T/farm/part-0.pfm.ckpt" "$T/farm/part-1.pfm.ckpt" --out "$T/m.pfm" --checkpoint "$T/farm/m01.ckpt" \
  2> /dev/null || fail "merge"
status --expect-spp 8
has "merged listed" "m01.ckpt  4 spp  samples 0..1 of seed 0 (sobol); samples 0..1 of seed 1 (sobol)  24x16"
has "merged marked" "merged"
has "merged counted once" "samples: 6 of 8 spp done"

# What merge would refuse, and what cannot be read.
head -c 100 "$T/farm/part-3.pfm.ckpt" > "$T/farm/cut.ckpt"
"$O" render "$S" --width 8 --height 8 --spp 1 -q --seed 7 --out "$T/farm/small.pfm" 2> /dev/null || fail "render 8x8"
"$O" render "$S" "${small[@]}" --seed 1 --out "$T/farm/again-1.pfm" 2> /dev/null || fail "render seed 1 again"
status --tasks 4
has "damaged" "cut.ckpt  unreadable:"
has "another size" "merge would refuse it: is 8x8, again-1.pfm.ckpt is 24x16"
has "repeated seed" "part-1.pfm.ckpt  2 spp  samples 0..1 of seed 1 (sobol)  24x16  depth 8"
has "overlap named" "overlaps again-1.pfm.ckpt"
has "seed beyond the tasks" "seeds beyond 0-3 are present too: 7"
rm "$T/farm/cut.ckpt" "$T/farm/small.pfm.ckpt" "$T/farm/again-1.pfm.ckpt"

# The last seed completes the farm.
"$O" render "$S" "${small[@]}" --seed 2 --out "$T/farm/part-2.pfm" 2> /dev/null || fail "render seed 2"
status --tasks 4 --expect-spp 8
has "all tasks" "tasks: 4 of 4 done; missing seeds: none"
has "all samples" "samples: 8 of 8 spp done; 0 spp missing"
has "complete" "complete"
grep -q incomplete "$T/status" && fail "a complete farm reported incomplete"

# A farm of sample ranges of one seed (--first-sample): the missing range and its task.
mkdir "$T/shards"
for first in 0 4 12; do
  "$O" render "$S" --width 24 --height 16 --spp 4 --first-sample "$first" -q --out "$T/shards/s$first.pfm" 2> /dev/null ||
    fail "render from sample $first"
done
"$O" merge --status "$T/shards" --tasks 4 --expect-spp 16 > "$T/status" 2> "$T/err" || fail "status of shards: $(cat "$T/err")"
has "shard listed" "s12.pfm.ckpt  4 spp  samples 12..15 of seed 0 (sobol)"
has "missing range" "samples: missing sample indices 8..11"
has "missing share" "tasks: 3 of 4 done; missing tasks (equal shares of 16 spp): 2"
has "shard samples" "samples: 12 of 16 spp done; 4 spp missing"

# Bad use.
"$O" merge --status "$T/nowhere" > /dev/null 2> "$T/err"
[ $? -eq 1 ] && grep -qx "octrace: error: $T/nowhere: is not a folder" "$T/err" || fail "status of a missing folder: $(cat "$T/err")"
"$O" merge > /dev/null 2> "$T/err"
[ $? -eq 1 ] && grep -qx "octrace: error: merge: needs checkpoints and --out (or --status DIR)" "$T/err" ||
  fail "merge without arguments: $(cat "$T/err")"

"$O" merge --status "$T/farm" "$T/farm/part-0.pfm.ckpt" > /dev/null 2> "$T/err"
[ $? -eq 1 ] && grep -qx "octrace: error: --status: lists a folder: give it no checkpoints and no --out" "$T/err" ||
  fail "status with checkpoints: $(cat "$T/err")"

[ "$failures" -eq 0 ] && echo "merge --status: all checks passed"
exit $((failures > 0))
