#!/usr/bin/env bash
# srse run --trajectory (srse-run(1), TRAJECTORY): the CSV has a row per pose the world reported
# after every reset() and act(), t never decreases within a trial, every pose is inside the map,
# and the plot is a PNG; a world without metric geometry, an unwritable path and a plugin that
# breaks the contract of geometry() or poses() each give one "srse: " line and leave no file.
# The world is the metric test plugin (tests/plugins/metric_plugin.cpp): a corridor of 4 cells
# of 1 m in a 4.2 m x 1.2 m box, 5 ticks per cell driven, 1 more to turn, 1 for a bump.
# Usage: test_trajectory.sh SRSE SOURCE-DIR TESTS-BUILD-DIR
set -u
srse=$1
src=$2
build_tests=$3
. "$(dirname "$0")/cli_lib.sh"
metric=("$src/tests/metric-4.world" --plugin "$build_tests/metric.so")
maze=$src/worlds/latent-33.maze

expect 0 "" -- "$srse" run "${metric[@]}" --trials 3 --seed 4 --trajectory "$tmp/t.csv"
cp "$tmp/out" "$tmp/run.out"
[ "$(head -1 "$tmp/t.csv")" = "trial,step,tick,t,x,y,heading" ] || fail "trajectory header: $(head -1 "$tmp/t.csv")"
rows=$(($(wc -l <"$tmp/t.csv") - 1))
grep -qx "wrote $rows poses to $tmp/t.csv and its plot $tmp/t.png" "$tmp/run.out" ||
  fail "the run does not report the $rows rows written: $(tail -3 "$tmp/run.out")"
# The per-trial lines of the run: "trial steps ...", steps the number of responses.
awk '$1 ~ /^[0-9]+$/ && NF >= 5 {print $1, $2}' "$tmp/run.out" >"$tmp/steps"
[ "$(wc -l <"$tmp/steps")" -eq 3 ] || fail "not 3 trial lines: $(cat "$tmp/run.out")"
# Row by row: every trial begins with the one pose of its reset (step 0, tick 0, t 0); then per
# response 1 (bump), 2 (turn and bump), 5 (drive) or 6 (turn and drive) poses, ticks 0.. in order, 0.1 s apart,
# steps 1.. in order; t never decreases; every pose inside the map; the trial's last pose at
# the centre of the end cell (x 3.6), where it stopped.
awk -F, -v steps="$tmp/steps" '
  BEGIN { while ((getline line < steps) > 0) { split(line, f, " "); want[f[1]] = f[2] } }
  function bad(why) { print "row " NR ": " why ": " $0; errors++ }
  function close_step() { if (n > 0 && n != 1 && n != 2 && n != 5 && n != 6 && step > 0) bad(n " poses for one response") }
  NR == 1 { next }
  {
    if ($1 != trial) {
      if (trial != "" && laststep != want[trial]) bad("trial " trial " has " laststep " responses, the run says " want[trial])
      if (trial != "" && lastx != 3.6) bad("trial " trial " ends at x " lastx)
      close_step()
      if ($1 != trial + 1 || $2 != 0 || $3 != 0 || $4 != 0) bad("a trial does not begin with its reset pose")
      trial = $1; step = 0; n = 1; laststep = 0; t = $4
    } else if ($2 != step) {
      close_step()
      if ($2 != step + 1 || $3 != 0) bad("the next response does not begin at tick 0")
      step = $2; n = 1; laststep = $2
    } else {
      if ($3 != n) bad("tick " $3 ", not " n)
      n++
    }
    if ($4 + 0 < t + 0) bad("t decreases")
    if (NR > 2 && $2 > 0 && ($4 - t < 0.0999 || $4 - t > 0.1001)) bad("not 0.1 s after the pose before")
    t = $4; lastx = $5
    if ($5 < 0 || $5 > 4.2 || $6 < 0 || $6 > 1.2) bad("outside the map")
    rows++
  }
  END {
    close_step()
    if (laststep != want[trial]) bad("trial " trial " has " laststep " responses, the run says " want[trial])
    if (lastx != 3.6) bad("the last trial ends at x " lastx)
    if (trial != 3) bad("the trials are 1.." trial ", not 1..3")
    exit errors > 0
  }' "$tmp/t.csv" >"$tmp/check" || fail "trajectory rows: $(head -5 "$tmp/check")"
[ "$rows" -gt 3 ] || fail "only $rows rows"
# The plot: a PNG, and the script that redraws it by itself.
[ "$(head -c 8 "$tmp/t.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "t.png is not a PNG"
grep -q "set size ratio -1" "$tmp/t.gp" || fail "the plot's axes are not equal scales: $(cat "$tmp/t.gp")"
[ "$(grep -c '^set object [0-9]* rect' "$tmp/t.gp")" -eq 4 ] || fail "the plot does not draw the 4 walls"
grep -q "^set label 'start'" "$tmp/t.gp" && grep -q "^set label 'end'" "$tmp/t.gp" || fail "start and end are not marked"
rm -f "$tmp/t.png"
(cd "$tmp" && gnuplot t.gp) && [ -s "$tmp/t.png" ] || fail "t.gp does not redraw t.png by itself"
# The same seed, the same trajectory.
expect 0 "" -- "$srse" run "${metric[@]}" --trials 3 --seed 4 --trajectory "$tmp/u.csv" --no-plot
cmp -s "$tmp/t.csv" "$tmp/u.csv" || fail "the same seed gave another trajectory"
# --no-plot: the CSV only; a name without .csv gets the suffixes appended.
[ -e "$tmp/u.png" ] || [ -e "$tmp/u.gp" ] && fail "--no-plot drew a plot"
expect 0 "" -- "$srse" run "${metric[@]}" --trials 1 --trajectory "$tmp/plain"
[ -s "$tmp/plain" ] && [ -s "$tmp/plain.png" ] && [ -s "$tmp/plain.gp" ] || fail "--trajectory plain: not plain, plain.png, plain.gp"
expect 2 "--no-plot: needs --trajectory" -- "$srse" run "${metric[@]}" --no-plot
expect 2 "--trajectory: must not be empty" -- "$srse" run "${metric[@]}" --trajectory ''

# A world without metric geometry: refused before the run, no file.
expect 1 "srse: --trajectory: $maze: the world has no metric geometry" -- "$srse" run "$maze" --trajectory "$tmp/g.csv"
[ -s "$tmp/out" ] && fail "grid-maze --trajectory: the run was done first: $(cat "$tmp/out")"
ls "$tmp"/g.* >/dev/null 2>&1 && fail "grid-maze --trajectory left a file: $(ls "$tmp"/g.*)"
# Unwritable paths: one line, before the run, and nothing left behind.
expect 1 "no such directory" -- "$srse" run "${metric[@]}" --trajectory "$tmp/none/t.csv"
[ -s "$tmp/out" ] && fail "--trajectory in a missing directory: the run was done first"
[ -e "$tmp/none" ] && fail "--trajectory in a missing directory made it"
mkdir "$tmp/dir.csv"
expect 1 "not a regular file" -- "$srse" run "${metric[@]}" --trajectory "$tmp/dir.csv"
mkdir "$tmp/d" && mkdir "$tmp/d/x.png"
expect 1 "--trajectory $tmp/d/x.png: " -- "$srse" run "${metric[@]}" --trajectory "$tmp/d/x.csv"
[ -e "$tmp/d/x.csv" ] && fail "--trajectory with an unwritable image left the CSV"
expect 1 "the same file" -- "$srse" run "${metric[@]}" --trajectory "$tmp/r.csv" --record "$tmp/r.csv"
[ -e "$tmp/r.csv" ] && fail "--trajectory and --record the same file: a file was left"
# No gnuplot: said before the run; with --no-plot none is needed.
expect 1 "plot: gnuplot: not found in PATH" -- env PATH=/nonexistent "$srse" run "${metric[@]}" --trajectory "$tmp/np.csv"
[ -e "$tmp/np.csv" ] && fail "--trajectory without gnuplot left a CSV"
expect 0 "" -- env PATH=/nonexistent "$srse" run "${metric[@]}" --trajectory "$tmp/np.csv" --no-plot

# A plugin that breaks the contract of geometry() or poses(): the host's one line, no file.
printf 'plugin: bad-corridor\n' >"$tmp/c.world"
expect 1 "srse: plugin bad-corridor: agent step 3: poses(): pose t=3 (5,0.5) heading 0 lies outside the extent 3 x 1" -- \
  "$srse" run "$tmp/c.world" --plugin "$build_tests/bad_pose_outside.so" --max-steps 10 --trajectory "$tmp/b.csv"
expect 1 "poses(): pose t=0.5 (" -- \
  "$srse" run "$tmp/c.world" --plugin "$build_tests/bad_time_backwards.so" --max-steps 10 --trajectory "$tmp/b.csv"
grep -qF "is earlier than the pose before it, t=2" "$tmp/err" || fail "time backwards: $(cat "$tmp/err")"
expect 1 "srse: plugin bad-corridor: agent step 0: geometry(): wall 1 (2.5,0.1)-(2.4,1) is empty or inverted" -- \
  "$srse" run "$tmp/c.world" --plugin "$build_tests/bad_wall_inverted.so" --trajectory "$tmp/b.csv"
[ -e "$tmp/b.csv" ] && fail "a failed trajectory left a file"
# Without --trajectory the host does not read poses: the same plugins run.
expect 0 "" -- "$srse" run "$tmp/c.world" --plugin "$build_tests/bad_pose_outside.so" --max-steps 10 --trials 1

echo "trajectory: $fails failure(s)"
[ "$fails" -eq 0 ]
