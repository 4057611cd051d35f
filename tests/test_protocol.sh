#!/usr/bin/env bash
# srse experiment FILE (srse-protocol(5)): a protocol of one's own runs, a shipped one run by its
# file gives the CSV of its name, the protocol's world is relative to the file, and a bad
# protocol is refused with FILE:LINE before any run (no output written).
# Usage: test_protocol.sh SRSE SOURCE-DIR
set -u
srse=$1
src=$2
. "$(dirname "$0")/cli_lib.sh"

# The extinction design of srse-protocol(5), EXAMPLES, its world beside it (relative).
mkdir -p "$tmp/design/worlds" "$tmp/design/protocols"
cp "$src/worlds/latent-33.maze" "$tmp/design/worlds/"
cat >"$tmp/design/protocols/extinction.protocol" <<'P'
[experiment]
name = extinction
world = ../worlds/latent-33.maze
trials = 6
animats = 3
agents = all

[group control]
label = reward withdrawn from trial 4
[phase 1..3]
goal = end
[phase 4..last]

[group slow extinction]
label = reward withdrawn from trial 4; beta 0.05 from then on
[phase 1..3]
goal = end
[phase 4..last]
model.beta = 0.05
P
expect 0 "" -- "$srse" experiment "$tmp/design/protocols/extinction.protocol" --no-plot --out "$tmp/ext"
csv=$tmp/ext/extinction.csv
[ "$(grep -c '^extinction,' "$csv")" -eq 36 ] || fail "extinction.csv: expected 3 agents x 2 groups x 6 trials rows"
# rewarded in trials 1-3 only, the goal asserted in trials 2-4 (found on arrival).
awk -F, 'NR > 1 { t = $(NF-20); r = $(NF-19); g = $(NF-18); if (r != (t <= 3) || g != (t >= 2 && t <= 4)) bad = 1 }
         END { exit bad }' "$csv" || fail "extinction.csv: rewarded/goal columns are not the phases'"
# The two groups are clones until the phase that differs: the same rows for trials 1..4 for srse.
diff <(grep '^extinction,srse,control,' "$csv" | cut -d, -f5- | sed -n 1,3p) \
     <(grep '^extinction,srse,slow extinction,' "$csv" | cut -d, -f5- | sed -n 1,3p) >/dev/null ||
  fail "the groups differ before their phases do"

# A shipped protocol by its file is the same experiment as by its name.
expect 0 "" -- "$srse" experiment latent-learning --animats 3 --trials 4 --reward-trial 2 --no-plot --out "$tmp/byname"
expect 0 "" -- "$srse" experiment "$src/experiments/latent-learning.protocol" --animats 3 --trials 4 --reward-trial 2 --no-plot --out "$tmp/byfile"
cmp -s "$tmp/byname/latent-learning.csv" "$tmp/byfile/latent-learning.csv" || fail "latent-learning by name and by file differ"
expect 2 "vlpb.protocol names no reward-trial" -- "$srse" experiment vlpb --reward-trial 3

# Bad protocols: one line FILE:LINE, exit 1, nothing written.
bad() {  # bad NAME EXPECTED-SUBSTRING (the protocol on stdin)
  cat >"$tmp/$1.protocol"
  expect 1 "srse: $tmp/$1.protocol:$2" -- "$srse" experiment "$tmp/$1.protocol" --no-plot --out "$tmp/out-$1"
  [ ! -e "$tmp/out-$1" ] || fail "$1: the refused protocol wrote $tmp/out-$1"
}
head="[experiment]
world = $src/worlds/latent-33-detour.maze
trials = 20
animats = 2"
bad unknown-key "6: unknown key 'colour' in [group]" <<P
$head
[group g]
colour = red
[phase 1..last]
P
bad overlap "8: [phase 10..20]: overlaps the phase before it (trials to 14)" <<P
$head
[group g]
[phase 1..14]
goal = end
[phase 10..last]
P
bad past-last "8: [phase 15..21]: past the last trial, 20" <<P
$head
[group g]
[phase 1..14]
goal = end
[phase 15..21]
P
bad unknown-world-param "8: g, phase 2: plugin grid-maze: unknown parameter 'blok'" <<P
$head
[group g]
[phase 1..14]
goal = end
[phase 15..last]
goal = end
world.blok = B
P
bad bad-goal "6: g, phase 1: goal: 'food' is not a token of" <<P
$head
[group g]
[phase 1..last]
goal = food
P
bad model-range "6: g, phase 1: beta" <<P
$head
[group g]
[phase 1..last]
model.beta = 1.5
P

# A protocol with variants is refused by srse sweep, before any run.
printf 'experiment = tolman-honzik-detour\n[axes]\nseed = 1, 2\n' >"$tmp/detour.sweep"
expect 1 "tolman-honzik-detour: a protocol with variants (vary.block) cannot be swept" -- \
  "$srse" sweep "$tmp/detour.sweep" --no-plot --out "$tmp/sweep-out"

# The shipped moved-goal design (a goal that is a cell, loc:6,1): it runs small by its name, its
# goal asserted in group 3 from trial 11 exactly (asserted, not found), in groups 1 and 2 (the
# end box found in trial 1) from trial 2.
expect 0 "" -- "$srse" experiment moved-goal --animats 3 --no-plot --out "$tmp/mg"
sed 's/"[^"]*"//' "$tmp/mg/moved-goal.csv" >"$tmp/mg.csv"
[ "$(grep -c '^moved-goal,srse,group [123],' "$tmp/mg.csv")" -eq 60 ] || fail "moved-goal.csv: expected 3 groups x 20 trials"
awk -F, 'NR > 1 { g = $3; t = $5; a = $7; want = g == "group 3" ? (t >= 11) : (t >= 2); if (a != want) bad = 1 }
         END { exit bad }' "$tmp/mg.csv" && ok "moved-goal: the goal asserted from trial 11 in group 3, from 2 in groups 1 and 2" ||
  fail "moved-goal.csv: the goal column is not the phases'"

echo "protocol: $fails failure(s)"
[ "$fails" -eq 0 ]
