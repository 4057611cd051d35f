#!/usr/bin/env bash
# srse run --protocol (srse-run(1), PROTOCOL): one animat follows a protocol's group, its steps
# those of the same animat in srse experiment; a checkpoint taken in a phase (in trial 16 of the
# detour, block B present) resumes in it, the continuation hash-identical to the uninterrupted
# run; a replay across the phase change verifies; and a resume under another protocol, or a
# changed one, is refused with one srse: line.
# Usage: test_run_protocol.sh SRSE SOURCE-DIR
set -u
srse=$1
src=$2
. "$(dirname "$0")/cli_lib.sh"

mkdir -p "$tmp/experiments" "$tmp/worlds"
cp "$src/experiments/tolman-honzik-detour.protocol" "$tmp/experiments/"
cp "$src/worlds/latent-33-detour.maze" "$tmp/worlds/"
protocol=$tmp/experiments/tolman-honzik-detour.protocol
group="group 1 (block B)"
run=("$srse" run --protocol "$protocol" --group "$group" --animat 0)

expect 0 "" -- "${run[@]}"
cp "$tmp/out" "$tmp/whole"
grep -q "protocol $protocol, group 1 (block B)" "$tmp/whole" || fail "the run's header names no protocol and group"
final=$(sed -n 's/.*final state hash: //p' "$tmp/whole")
[ -n "$final" ] || fail "no final state hash"

# The same animat in srse experiment: steps per trial equal the run's (the CSV's mean of 1).
expect 0 "" -- "$srse" experiment "$protocol" --animats 1 --agent srse --no-plot --out "$tmp/exp"
sed 's/"[^"]*"//' "$tmp/exp/tolman-honzik-detour.csv" | awk -F, '$3 == "group 1" && $NF == "B" { print $5, $9 + 0 }' >"$tmp/exp-steps"
awk '$1 ~ /^[0-9]+$/ && NF >= 6 { print $1, $2 }' "$tmp/whole" >"$tmp/run-steps"
[ "$(wc -l <"$tmp/run-steps")" -eq 20 ] && cmp -s "$tmp/exp-steps" "$tmp/run-steps" &&
  ok "srse run --protocol --animat 0 takes the experiment's animat 0's steps in every trial" ||
  fail "srse run --protocol's steps differ from srse experiment's: $(paste "$tmp/run-steps" "$tmp/exp-steps" | head -20 | tr '\n' ';')"

# Stop in trial 16 (block B is on from trial 15): halfway through it, by the agent's step counter
# (a response and a perception each trial more than the responses: see srse-run(1)).
before=$(awk '$1 ~ /^[0-9]+$/ && NF >= 6 && $1 <= 15 { s += $2 + 1 } END { print s }' "$tmp/whole")
t16=$(awk '$1 == 16 && NF >= 6 { print $2 }' "$tmp/whole")
stop=$((before + t16 / 2))
expect 0 "" -- "${run[@]}" --checkpoint "$tmp/c.srck" --stop-at "$stop" --quiet
grep -q "in trial 16" "$tmp/out" || fail "--stop-at $stop did not stop in trial 16: $(grep stopped "$tmp/out")"
cp "$tmp/c.srck" "$tmp/c0.srck"
expect 0 "" -- "$srse" resume "$tmp/c.srck"
resumed=$(sed -n 's/.*final state hash: //p' "$tmp/out")
[ "$resumed" = "$final" ] && ok "resumed in trial 16: final state hash $final, the uninterrupted run's" ||
  fail "resumed final hash $resumed, uninterrupted $final"
# The resumed trials are the uninterrupted run's, line for line (16 completes, then 17..20).
awk '$1 ~ /^[0-9]+$/ && NF >= 6 { print $1, $2 }' "$tmp/out" >"$tmp/resumed-steps"
tail -5 "$tmp/run-steps" | cmp -s - "$tmp/resumed-steps" && ok "trials 16..20 after the resume are the run's" ||
  fail "trials after the resume: $(tr '\n' ';' <"$tmp/resumed-steps")"
# srse inspect shows the schedule saved in the checkpoint, block B from trial 15.
expect 0 "" -- "$srse" inspect "$tmp/c0.srck" --json
grep -q '"block"' "$tmp/out" && grep -q '"B"' "$tmp/out" || fail "inspect --json shows no block B in the saved phases"

# A replay recorded across the phase change (trials 14..20) re-executes hash for hash.
expect 0 "" -- "${run[@]}" --record-from-trial 14 --record "$tmp/r.srr" --quiet
expect 0 "" -- "$srse" replay "$tmp/r.srr" --verify
grep -q "every hash matches; final state hash $final" "$tmp/out" || fail "the replay across trial 15: $(cat "$tmp/out")"

# Another protocol, a changed one, and a moved one.
cp "$tmp/c0.srck" "$tmp/c.srck"
expect 1 "protocol: $src/experiments/latent-learning.protocol is not the protocol the run follows" -- \
  "$srse" resume "$tmp/c.srck" --protocol "$src/experiments/latent-learning.protocol"
cp "$protocol" "$tmp/moved.protocol"
expect 0 "" -- "$srse" resume "$tmp/c.srck" --protocol "$tmp/moved.protocol" --quiet
grep -q "final state hash: $final" "$tmp/out" || fail "resumed with the moved protocol: another final hash"
cp "$tmp/c0.srck" "$tmp/c.srck"
echo "# a changed protocol" >>"$protocol"
expect 1 "protocol: $protocol has changed since the file was written (its hash differs)" -- "$srse" resume "$tmp/c.srck"
rm "$protocol"
expect 1 "(give --protocol FILE if it has moved)" -- "$srse" resume "$tmp/c.srck"
expect 0 "" -- "$srse" run "$src/worlds/latent-33.maze" --trials 1 --checkpoint "$tmp/nop.srck" --quiet
expect 1 "protocol: $tmp/moved.protocol: the run follows no protocol" -- \
  "$srse" resume "$tmp/nop.srck" --protocol "$tmp/moved.protocol"

# Usage: the goal is the phases', a group must exist, --group needs --protocol.
cp "$tmp/moved.protocol" "$protocol"
expect 2 "--goal: with --protocol, its phases give the goals" -- "${run[@]}" --goal end
expect 2 "--group: no group 'group 9' in" -- "$srse" run --protocol "$protocol" --group "group 9"
expect 2 "--group: needs --protocol FILE" -- "$srse" run "$src/worlds/latent-33.maze" --group "group 1"
expect 2 "--animat: $protocol's group has animats 0..99" -- "$srse" run --protocol "$protocol" --animat 100
expect 2 "--trials: the run follows" -- "$srse" resume "$tmp/c0.srck" --trials 30

[ "$fails" -eq 0 ]
