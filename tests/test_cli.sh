#!/usr/bin/env bash
# CLI behaviour: exit codes (0 ok, 1 runtime error, 2 usage error), one-line errors on stderr,
# --help on every command, reproducible output for a seed.
# Usage: test_cli.sh SRSE SOURCE-DIR TESTS-BUILD-DIR
set -u
srse=$1
src=$2
build_tests=$3  # the test plugins (counting.so)
maze=$src/worlds/latent-33.maze
. "$(dirname "$0")/cli_lib.sh"

expect 2 "" -- "$srse"
expect 0 "" -- "$srse" --help
expect 0 "" -- "$srse" --version
expect 2 "srse: frobnicate: unknown command" -- "$srse" frobnicate
expect 0 "" -- "$srse" run --help
expect 0 "" -- "$srse" worlds --help
expect 0 "" -- "$srse" worlds
grep -q '^grid-maze *1.2.0' "$tmp/out" || { echo "FAIL: srse worlds does not list grid-maze 1.2.0"; fails=$((fails + 1)); }
expect 2 "missing WORLD-FILE" -- "$srse" run
expect 2 "unrecognised option" -- "$srse" run "$maze" --no-such-option
expect 2 "--trials" -- "$srse" run "$maze" --trials 0
expect 2 "invalid" -- "$srse" run "$maze" --trials many
expect 2 "--alpha: must be in [0, 1]" -- "$srse" run "$maze" --alpha 2
expect 2 "--lambda: must be in [0, 1]" -- "$srse" run "$maze" --lambda -1
expect 2 "--goal: 'loc:99,99' is not a token of latent-33" -- "$srse" run "$maze" --goal loc:99,99
expect 2 "--param: expected key=value" -- "$srse" run "$maze" --param nonsense
expect 2 "--trials: must not be negative" -- "$srse" run "$maze" --trials -1
expect 2 "--seed: must not be negative" -- "$srse" run "$maze" --seed=-5
expect 2 "--max-steps: must not be negative" -- "$srse" run "$maze" --max-steps -1
expect 2 "--goal: must not be empty" -- "$srse" run "$maze" --goal ''
expect 2 "--creation-delays: a delay is given twice" -- "$srse" run "$maze" --creation-delays 1 1
expect 2 "--creation-delays: each delay must be in 1..trace-length" -- "$srse" run "$maze" --creation-delays 9
expect 1 "no such file" -- "$srse" run "$tmp/missing.maze"
printf 'name: bad\n#S#\n#x#\n#G#\n' >"$tmp/bad.maze"
expect 1 "bad.maze:3:2:" -- "$srse" run "$tmp/bad.maze"
expect 1 "unknown parameter" -- "$srse" run "$maze" --param size=3
expect 1 "plugin nowhere: not found" -- "$srse" run "$maze" --plugin nowhere
# The grid-maze mask: a parameter and a header line; bad values in the house forms.
expect 1 "plugin grid-maze: parameter mask: 'wall' is not walls or none" -- "$srse" run "$maze" --param mask=wall
printf 'name: m\nmask: sometimes\n#S.G#\n' >"$tmp/mask.maze"
expect 1 "mask.maze:2:7: mask must be 'walls' or 'none', not 'sometimes'" -- "$srse" run "$tmp/mask.maze"
expect 0 "" -- "$srse" run "$maze" --trials 3 --seed 4
cp "$tmp/out" "$tmp/no-mask"
expect 0 "" -- "$srse" run "$maze" --trials 3 --seed 4 --param mask=walls  # what the file says
cmp -s "$tmp/out" "$tmp/no-mask" || { echo "FAIL: --param mask=walls is not the run of latent-33's own mask: walls"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" run "$maze" --trials 3 --seed 4 --param mask=none
cmp -s "$tmp/out" "$tmp/no-mask" && { echo "FAIL: --param mask=none does not override the file's mask: walls"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" run "$maze" --trials 3 --seed 4 --param mask=walls --record "$tmp/walls.srr"
cmp -s "$tmp/out" "$tmp/no-mask" && { echo "FAIL: --param mask=walls changed nothing"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" replay "$tmp/walls.srr" --verify
printf 'name: m\nmask: walls\n#SG#\n' >"$tmp/walls.maze"  # only E is available at S
expect 0 "" -- "$srse" run "$tmp/walls.maze" --trials 3 -q
grep -q '^mean steps per trial: 1\.00 ' "$tmp/out" || { echo "FAIL: mask: walls in a 2-cell corridor: $(cat "$tmp/out")"; fails=$((fails + 1)); }
printf 'name: x\n' >"$tmp/world.txt"
expect 1 "cannot tell which plugin" -- "$srse" run "$tmp/world.txt"

# A run: one line per trial and a summary; the same seed gives the same output.
expect 0 "" -- "$srse" run "$maze" --trials 12 --goal end --goal-from-trial 11 --seed 5
cp "$tmp/out" "$tmp/run1"
[ "$(grep -cE '^ +[0-9]+ +[0-9]+ ' "$tmp/run1")" -eq 12 ] || { echo "FAIL: expected 12 trial lines"; cat "$tmp/run1"; fails=$((fails + 1)); }
grep -q '^mean steps per trial: .*without goal .* with goal' "$tmp/run1" || { echo "FAIL: no summary"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" run "$maze" --trials 12 --goal end --goal-from-trial 11 --seed 5
cmp -s "$tmp/out" "$tmp/run1" || { echo "FAIL: same seed, different output"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" run "$maze" --trials 12 --goal end --goal-from-trial 11 --seed 6
cmp -s "$tmp/out" "$tmp/run1" && { echo "FAIL: another seed, same output"; fails=$((fails + 1)); }

# srse experiment: errors and exit codes, the files written, the same result for any --jobs.
expect 0 "" -- "$srse" experiment --help
expect 2 "missing experiment" -- "$srse" experiment
expect 2 "unknown experiment 'maze-race'" -- "$srse" experiment maze-race
expect 2 "--agent: unknown agent 'sarsa'" -- "$srse" experiment latent-learning --agent sarsa
expect 2 "--reward-trial: 30 must be in 1..20 (--trials)" -- "$srse" experiment latent-learning --reward-trial 30
expect 2 "--reward-protocol: unknown reward protocol 'eventually' (asserted or found)" -- "$srse" experiment latent-learning --reward-protocol eventually
# The reward protocol decides when group 2's goal is first asserted: the CSV's goal column says so.
expect 0 "" -- "$srse" experiment latent-learning --animats 3 --trials 12 --world "$maze" --no-plot --out "$tmp/proto-found"
expect 0 "" -- "$srse" experiment latent-learning --animats 3 --trials 12 --world "$maze" --no-plot --out "$tmp/proto-asserted" --reward-protocol asserted
grep -q '^latent-learning,srse,group 2,"no reward until trial 11",11,1,0,' "$tmp/proto-found/latent-learning.csv" ||
  { echo "FAIL: found: group 2 has its goal on the reward day"; fails=$((fails + 1)); }
grep -q '^latent-learning,srse,group 2,"no reward until trial 11",11,1,1,' "$tmp/proto-asserted/latent-learning.csv" ||
  { echo "FAIL: asserted: group 2 has no goal on the reward day"; fails=$((fails + 1)); }
grep -q "reward protocol asserted" "$tmp/out" || { echo "FAIL: the table does not name the protocol"; fails=$((fails + 1)); }
expect 2 "--animats: must not be negative" -- "$srse" experiment latent-learning --animats -3
expect 2 "--jobs: must be in 1..256" -- "$srse" experiment latent-learning --jobs 0
expect 2 "--q-epsilon: must be in [0, 1]" -- "$srse" experiment latent-learning --q-epsilon 2
expect 2 "--vlpb: each experiment sets VLPB per group" -- "$srse" experiment latent-learning --vlpb
printf 'x' >"$tmp/a-file"
expect 1 "cannot create directory" -- "$srse" experiment latent-learning --animats 2 --trials 2 --reward-trial 2 --world "$maze" --out "$tmp/a-file/sub"
expect 1 "no such file" -- "$srse" experiment latent-learning --animats 2 --world "$tmp/none.maze" --out "$tmp/x"
expect 0 "" -- "$srse" experiment latent-learning --animats 4 --trials 12 --world "$maze" --agent all --out "$tmp/exp1" --jobs 1
for f in latent-learning.csv latent-learning.png latent-learning.svg latent-learning.gp latent-learning.dat; do
  [ -s "$tmp/exp1/$f" ] || { echo "FAIL: experiment did not write $f"; fails=$((fails + 1)); }
done
head -1 "$tmp/exp1/latent-learning.csv" | grep -q '^experiment,agent,group,label,trial,rewarded,goal,animats,mean,median,ci95_low,ci95_high,p2_5,p97_5,optimal_fraction,reached_fraction,shortest_route,errors_mean,errors_median,errors_ci95_low,errors_ci95_high,seconds_mean,seconds_median,seconds_ci95_low,seconds_ci95_high$' || { echo "FAIL: CSV header"; fails=$((fails + 1)); }
# grid-maze counts no errors and no time: the four error and four seconds columns are there,
# empty, after the old ones.
[ "$(tail -n +2 "$tmp/exp1/latent-learning.csv" | grep -cv ',9,,,,,,,,$')" -eq 0 ] ||
  { echo "FAIL: latent-learning rows do not end with shortest_route 9 and eight empty columns"; fails=$((fails + 1)); }
grep -q "simulated seconds" "$tmp/out" && fail "grid-maze: the table shows simulated seconds"
# A world that reports time_ms (the metric test plugin): the seconds columns filled, positive,
# mean within the interval, and the table shows them.
metric=("--world" "$src/tests/metric-4.world" "--plugin" "$build_tests/metric.so")
expect 0 "" -- "$srse" experiment latent-learning "${metric[@]}" --animats 3 --trials 3 --reward-trial 2 --no-plot --out "$tmp/sec"
grep -qF "(s: mean simulated seconds per trial, the world's time_ms)" "$tmp/out" || fail "metric: the table lacks the seconds: $(cat "$tmp/out")"
# Then the world's bumps counter, summarised in four more columns.
awk -F, 'NR > 1 { if ($18 != "" || $22 == "" || $22 + 0 <= 0 || $24 > $22 + 0 || $25 < $22 + 0 || NF != 29 || $26 == "") bad++ } END { exit bad > 0 || NR != 10 }' \
  "$tmp/sec/latent-learning.csv" || fail "metric: the seconds columns: $(head -3 "$tmp/sec/latent-learning.csv")"
[ "$(wc -l <"$tmp/exp1/latent-learning.csv")" -eq $((1 + 3 * 3 * 12)) ] || { echo "FAIL: CSV rows"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" experiment latent-learning --animats 4 --trials 12 --world "$maze" --agent all --out "$tmp/exp2" --jobs 2
cmp -s "$tmp/exp1/latent-learning.csv" "$tmp/exp2/latent-learning.csv" || { echo "FAIL: --jobs 2 changed the results"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" experiment vlpb --animats 3 --trials 3 --world "$maze" --out "$tmp/exp3" --no-plot
[ -s "$tmp/exp3/vlpb.csv" ] && [ ! -e "$tmp/exp3/vlpb.png" ] || { echo "FAIL: --no-plot"; fails=$((fails + 1)); }

# tolman-honzik (the test plugin that counts errors stands in for the T-maze): 17 days by
# default, reward for group 2 from day 11, errors per day in the table and the CSV, errors and
# steps plots, the same results for any --jobs, and a world without an errors counter refused.
counting=("--world" "$src/tests/counting-6.world" "--plugin" "$build_tests/counting.so")
expect 2 "--reward-trial: 11 (its default) must be in 1..5 (--trials)" -- "$srse" experiment tolman-honzik --trials 5 "${counting[@]}"
expect 1 "srse: experiment: $maze reports no 'errors' counter (tolman-honzik needs it)" -- \
  "$srse" experiment tolman-honzik --world "$maze" --animats 2 --no-plot --out "$tmp/th0"
[ -e "$tmp/th0" ] && [ -n "$(ls -A "$tmp/th0")" ] && { echo "FAIL: a refused tolman-honzik wrote results"; fails=$((fails + 1)); }
expect 1 "srse: experiment: $src/tests/counting-6.world reports no 'errors' counter (tolman-honzik needs it)" -- \
  "$srse" experiment tolman-honzik "${counting[@]}" --param errors-name=mistakes --animats 2 --no-plot --out "$tmp/th0"
expect 0 "" -- "$srse" experiment tolman-honzik "${counting[@]}" --animats 4 --agent all --out "$tmp/th1" --jobs 1
grep -q "^srse animats (4 per group, reward protocol found), mean errors per day \[mean steps\]$" "$tmp/out" ||
  { echo "FAIL: tolman-honzik's table is not errors per day: $(head -2 "$tmp/out")"; fails=$((fails + 1)); }
[ "$(grep -c '^ *17 ' "$tmp/out")" -eq 3 ] && ! grep -q '^ *18 ' "$tmp/out" ||
  { echo "FAIL: tolman-honzik does not run 17 days by default"; fails=$((fails + 1)); }
for f in tolman-honzik.csv tolman-honzik.dat tolman-honzik.gp tolman-honzik.png tolman-honzik.svg tolman-honzik-steps.png tolman-honzik-steps.svg; do
  [ -s "$tmp/th1/$f" ] || { echo "FAIL: tolman-honzik did not write $f"; fails=$((fails + 1)); }
  grep -qxF "wrote $tmp/th1/$f" "$tmp/out" || { echo "FAIL: tolman-honzik did not report writing $f"; fails=$((fails + 1)); }
done
[ "$(ls "$tmp/th1" | wc -l)" -eq 7 ] || { echo "FAIL: tolman-honzik wrote other files: $(ls "$tmp/th1")"; fails=$((fails + 1)); }
[ "$(wc -l <"$tmp/th1/tolman-honzik.csv")" -eq $((1 + 3 * 3 * 17)) ] || { echo "FAIL: tolman-honzik CSV rows"; fails=$((fails + 1)); }
grep -q '^tolman-honzik,q,group 2,"no reward until day 11",11,1,0,4,.*,[0-9.]*,[0-9.]*,-\?[0-9.]*,[0-9.]*$' "$tmp/th1/tolman-honzik.csv" ||
  { echo "FAIL: tolman-honzik CSV rows lack the errors statistics"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" experiment tolman-honzik "${counting[@]}" --animats 4 --agent all --out "$tmp/th2" --jobs 2 --no-plot
cmp -s "$tmp/th1/tolman-honzik.csv" "$tmp/th2/tolman-honzik.csv" || { echo "FAIL: tolman-honzik: --jobs 2 changed the results"; fails=$((fails + 1)); }

# Checkpoints: stop at agent step k, resume in a fresh process: the same end as the whole run.
full=$("$srse" run "$maze" --trials 3 --goal end --goal-from-trial 3 --seed 4 | tail -1)
for k in 1 2 17 499 812; do
  rm -f "$tmp/k.srck"
  expect 0 "" -- "$srse" run "$maze" --trials 3 --goal end --goal-from-trial 3 --seed 4 --checkpoint "$tmp/k.srck" --stop-at $k
  grep -q "^stopped at agent step " "$tmp/out" || { echo "FAIL: did not stop at $k"; fails=$((fails + 1)); }
  expect 0 "" -- "$srse" resume "$tmp/k.srck"
  [ "$(tail -1 "$tmp/out")" = "$full" ] || { echo "FAIL: resume from step $k ends '$(tail -1 "$tmp/out")', the run '$full'"; fails=$((fails + 1)); }
done
expect 0 "" -- "$srse" run "$maze" --trials 2 --seed 4 --checkpoint "$tmp/p.srck" --checkpoint-every 100 --record "$tmp/p.srr"
expect 0 "" -- "$srse" inspect "$tmp/p.srck"
expect 0 "" -- "$srse" inspect "$tmp/p.srr" --json
grep -q '"hypotheses": \[' "$tmp/out" || { echo "FAIL: inspect --json has no hypotheses"; fails=$((fails + 1)); }
expect 0 "" -- "$srse" replay "$tmp/p.srr" --verify
cp "$tmp/p.srr" "$tmp/bad.srr"
byte=$(od -An -tu1 -j300 -N1 "$tmp/bad.srr" | tr -d ' ')
printf "\\$(printf %03o $((byte ^ 1)))" | dd of="$tmp/bad.srr" bs=1 seek=300 conv=notrunc 2>/dev/null
cmp -s "$tmp/p.srr" "$tmp/bad.srr" && { echo "FAIL: the corruption changed nothing"; fails=$((fails + 1)); }
expect 1 "checksum: the payload checksum does not match" -- "$srse" replay "$tmp/bad.srr" --verify
expect 1 "magic: this is a checkpoint file, not a replay" -- "$srse" replay "$tmp/p.srck"
head -c 100 "$tmp/p.srck" >"$tmp/short.srck"
expect 1 "size: the file has 100 bytes" -- "$srse" inspect "$tmp/short.srck"
expect 1 "no such file" -- "$srse" resume "$tmp/none.srck"
expect 2 "--checkpoint-every: needs --checkpoint FILE" -- "$srse" run "$maze" --checkpoint-every 5
expect 2 "missing FILE.srr" -- "$srse" replay
(cd "$src" && "$srse" replay replays/valenced.srr --verify) >"$tmp/out" 2>&1 || { echo "FAIL: shipped replay does not verify"; cat "$tmp/out"; fails=$((fails + 1)); }

# --help agrees with the man page: every long option of `srse run --help` is documented.
# The subcommand table: what `srse --help` lists is what srse(1) lists, in the same order, and
# every subcommand has its own page.
help_cmds=$("$srse" --help | awk '/^Commands:/ {f = 1; next} f && /^  [a-z]/ {print $1}')
man_cmds=$(awk '/^\.SH COMMANDS/ {f = 1; next} /^\.SH/ {f = 0} f && /^\.B [a-z]/ {print $2}' "$src/man/srse.1")
[ -n "$help_cmds" ] && [ "$help_cmds" = "$man_cmds" ] || fail "srse --help lists '$(echo $help_cmds)', srse(1) '$(echo $man_cmds)'"
for cmd in $help_cmds; do
  page=$src/man/srse-$cmd.1
  [ -f "$page" ] || { echo "FAIL: no man page $page"; fails=$((fails + 1)); continue; }
  for opt in $("$srse" $cmd --help | grep -oE -- '--[a-z][a-z-]+' | sort -u); do
    grep -qF -- "${opt//-/\\-}" "$page" || grep -qF -- "$opt" "$page" || { echo "FAIL: $opt of srse $cmd is not in $page"; fails=$((fails + 1)); }
  done
done

echo "cli: $fails failure(s)"
[ "$fails" -eq 0 ]
