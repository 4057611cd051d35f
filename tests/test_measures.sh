#!/usr/bin/env bash
# The measurements on the command line: srse experiment --per-animat FILE (its rows, its
# refusals before any run), and every counter a world declares shown per trial by srse run,
# srse replay and srse inspect (srse-experiment(1), srse-run(1), srse-inspect(1)).
# Usage: test_measures.sh SRSE SOURCE-DIR TEST-BUILD-DIR
set -u
srse=$1 src=$2 build_tests=$3
source "$(dirname "$0")/cli_lib.sh"

counting=("--world" "$src/tests/counting-6.world" "--plugin" "$build_tests/counting.so" "--param" "more-counters=on")
small=(--animats 3 --trials 4 --reward-trial 2 --max-steps 40 --no-plot)

# --per-animat: agents x groups x animats x trials rows after the header, and per (agent, group,
# trial) the mean of its rows' steps and cell is the summary's mean.
expect 0 "" -- "$srse" experiment latent-learning "${counting[@]}" "${small[@]}" --agent all --out "$tmp/e" --per-animat "$tmp/pa.csv"
grep -qxF "wrote $tmp/pa.csv" "$tmp/out" || fail "--per-animat: no 'wrote' line: $(tail -3 "$tmp/out")"
[ "$(head -1 "$tmp/pa.csv")" = "agent,group,animat,trial,steps,reached,errors,cell,in-cul,choice,route" ] ||
  fail "--per-animat header: $(head -1 "$tmp/pa.csv")"
[ "$(wc -l <"$tmp/pa.csv")" -eq $((1 + 3 * 3 * 3 * 4)) ] || fail "--per-animat rows: $(wc -l <"$tmp/pa.csv")"
awk -F, 'FNR == 1 { next }
  FILENAME ~ /pa.csv$/ { k = $1 "/" $2 "/" $4; steps[k] += $5; cell[k] += $8; n[k]++; next }
  { k = $2 "/" $3 "/" $5; rows++
    if (sprintf("%.4f", steps[k] / n[k]) != $9 || sprintf("%.4f", cell[k] / n[k]) != $26 || n[k] != 3) bad++ }
  END { exit bad > 0 || rows != 3 * 3 * 4 }' "$tmp/pa.csv" "$tmp/e/latent-learning.csv" &&
  ok "--per-animat rows agree with the summary" || fail "--per-animat rows disagree with $tmp/e/latent-learning.csv"
head -1 "$tmp/e/latent-learning.csv" | grep -q ',cell_mean,cell_median,cell_ci95_low,cell_ci95_high,in-cul_mean,' ||
  fail "the summary lacks the counters' columns: $(head -1 "$tmp/e/latent-learning.csv")"
grep -q '^q animats, mean in-cul per trial' "$tmp/out" || fail "the table lacks the in-cul block"

# Refused with one line before any run: nothing is written, not even the --out directory.
expect 1 "srse: --per-animat $tmp/no/such/pa.csv: " -- "$srse" experiment latent-learning "${counting[@]}" "${small[@]}" --out "$tmp/r1" --per-animat "$tmp/no/such/pa.csv"
[ -e "$tmp/r1" ] && fail "a refused --per-animat wrote $tmp/r1"
mkdir "$tmp/dir.csv"
expect 1 "srse: --per-animat $tmp/dir.csv: " -- "$srse" experiment latent-learning "${counting[@]}" "${small[@]}" --out "$tmp/r2" --per-animat "$tmp/dir.csv"
[ -e "$tmp/r2" ] && fail "a refused --per-animat wrote $tmp/r2"
expect 2 "--per-animat" -- "$srse" experiment latent-learning "${counting[@]}" "${small[@]}" --out "$tmp/r3" --per-animat ""
# Not over an input: the world file, the protocol file, or the summary CSV itself.
cp "$src/tests/counting-6.world" "$tmp/w.world"
before=$(sha256sum <"$tmp/w.world")
expect 1 "srse: --per-animat $tmp/w.world: is the same file as --world" -- "$srse" experiment latent-learning --world "$tmp/w.world" --plugin "$build_tests/counting.so" "${small[@]}" --out "$tmp/r4" --per-animat "$tmp/w.world"
[ "$(sha256sum <"$tmp/w.world")" = "$before" ] || fail "--per-animat overwrote the world file"
cp "$src/experiments/latent-learning.protocol" "$tmp/p.protocol"
sed -i "s|^world = .*|world = $src/worlds/latent-33.maze|" "$tmp/p.protocol"
before=$(sha256sum <"$tmp/p.protocol")
expect 1 "srse: --per-animat $tmp/p.protocol: is the same file as the protocol file" -- "$srse" experiment "$tmp/p.protocol" "${small[@]}" --out "$tmp/r5" --per-animat "$tmp/p.protocol"
[ "$(sha256sum <"$tmp/p.protocol")" = "$before" ] || fail "--per-animat overwrote the protocol file"
mkdir "$tmp/r6"
expect 1 "srse: --per-animat $tmp/r6/latent-learning.csv: is the same file as --out" -- "$srse" experiment latent-learning "${counting[@]}" "${small[@]}" --out "$tmp/r6" --per-animat "$tmp/r6/latent-learning.csv"
[ -n "$(ls -A "$tmp/r6")" ] && fail "a refused --per-animat wrote into $tmp/r6"

# Not in a sweep: every point would write the same file.
printf 'experiment = latent-learning\n[options]\nper-animat = %s\n' "$tmp/pa2.csv" >"$tmp/s.ini"
expect 1 "srse: $tmp/s.ini:3: --per-animat: not an option of a sweep (every point would write the same file)" -- "$srse" sweep "$tmp/s.ini" --out "$tmp/s"
[ -e "$tmp/pa2.csv" ] && fail "a refused sweep wrote $tmp/pa2.csv"

# A protocol's measure = naming what the world lacks: FILE:LINE, before any run.
printf '[experiment]\nworld = %s\n[group g]\n[phase 1..last]\nmeasure = steps, bumps\n' "$src/tests/counting-6.world" >"$tmp/m.protocol"
expect 1 "srse: $tmp/m.protocol:4: g, phase 1: measure: 'bumps' is not a measure of $src/tests/counting-6.world (steps, errors, cell, in-cul)" -- \
  "$srse" experiment "$tmp/m.protocol" --plugin "$build_tests/counting.so" --param more-counters=on --animats 2 --trials 2 --no-plot --out "$tmp/r7"
[ -e "$tmp/r7" ] && fail "a refused measure wrote $tmp/r7"

# srse run: each trial's line ends with the world's counters; replay and inspect show them too.
expect 0 "" -- "$srse" run "$src/worlds/tolman-honzik-14.tmaze" --trials 2 --record "$tmp/t.srr" --checkpoint "$tmp/t.srck"
run_lines=$(grep -E '^ +[0-9]+ ' "$tmp/out")
[ "$(echo "$run_lines" | grep -cE '  errors [0-9]+, steps [0-9]+$')" -eq 2 ] || fail "srse run: the trial lines lack the counters: $run_lines"
# The world's steps counter is the trial's responses, the second column.
echo "$run_lines" | awk '{ if ($2 != $NF) bad++ } END { exit bad > 0 }' || fail "srse run: steps counter is not the steps: $run_lines"
last_errors=$(echo "$run_lines" | tail -1 | sed 's/.*errors \([0-9]*\),.*/\1/')
expect 0 "" -- "$srse" replay "$tmp/t.srr"
[ "$(grep -E '^ +[0-9]+ ' "$tmp/out")" = "$run_lines" ] || fail "srse replay's trial lines differ from the run's: $(cat "$tmp/out")"
expect 0 "" -- "$srse" inspect "$tmp/t.srck"
grep -qxE "world counters:  errors $last_errors, steps [0-9]+" "$tmp/out" || fail "srse inspect: $(grep counters "$tmp/out")"
expect 0 "" -- "$srse" inspect "$tmp/t.srr" --json
grep -q "\"errors\": $last_errors" "$tmp/out" || fail "srse inspect --json: no world_counters errors $last_errors"
# A world it cannot restore: the counters are said to be unread, the rest is shown.
expect 0 "" -- "$srse" run "$src/tests/counting-6.world" --plugin "$build_tests/counting.so" --trials 1 --checkpoint "$tmp/c.srck"
expect 0 "" -- "$srse" inspect "$tmp/c.srck"
grep -q '^world counters:  (not read: ' "$tmp/out" && grep -q '^management:' "$tmp/out" ||
  fail "srse inspect of a world whose plugin is not found: $(cat "$tmp/out")"
# A world without counters.
expect 0 "" -- "$srse" run "$src/worlds/latent-33.maze" --trials 1 --checkpoint "$tmp/g.srck"
grep -E '^ +1 ' "$tmp/out" | grep -q 'errors' && fail "srse run on grid-maze shows counters"
expect 0 "" -- "$srse" inspect "$tmp/g.srck"
grep -qx 'world counters:  (none)' "$tmp/out" || fail "srse inspect on grid-maze: $(grep counters "$tmp/out")"

[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "all passed"
