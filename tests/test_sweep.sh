#!/usr/bin/env bash
# srse sweep and srse merge (srse-sweep(1), srse-merge(1)): the grid's order, each point being
# the `srse experiment` run of its options, sharded + merged = unsharded byte for byte (CSV and
# plots) for several N, merge's refusals, bad specs, and the emitted job script.
# usage: test_sweep.sh SRSE SOURCE-DIR
set -u
srse=$1 src=$2
source "$(dirname "$0")/cli_lib.sh"
cd "$src" || exit 1
maze=$src/worlds/latent-33.maze

# 2 x 3 = 6 points, the last axis fastest.
cat >"$tmp/spec.ini" <<EOF
# a tiny sweep
experiment = latent-learning

[options]
world = $maze
animats = 2
trials = 3
reward-trial = 2
max-steps = 200

[axes]
lambda = 0.1, 0.5
seed = 1, 2, 3
EOF
expect 0 "" -- "$srse" sweep "$tmp/spec.ini" --out "$tmp/full"
for f in sweep.csv sweep.dat sweep.gp sweep.png sweep.svg; do
  [ -s "$tmp/full/$f" ] || fail "sweep did not write $f"
  grep -qxF "wrote $tmp/full/$f" "$tmp/out" || fail "sweep did not report writing $f"
done
[ "$(ls -A "$tmp/full" | wc -l)" -eq 5 ] || fail "sweep left other files: $(ls -A "$tmp/full")"
head -1 "$tmp/full/sweep.csv" | grep -q '^point,--lambda,--seed,experiment,agent,group,' ||
  fail "header: $(head -1 "$tmp/full/sweep.csv")"
got=$(tail -n +2 "$tmp/full/sweep.csv" | cut -d, -f1-3 | uniq | tr '\n' ' ')
[ "$got" = "0,0.1,1 1,0.1,2 2,0.1,3 3,0.5,1 4,0.5,2 5,0.5,3 " ] || fail "grid order: $got"
# 3 groups x 3 trials per point.
[ "$(tail -n +2 "$tmp/full/sweep.csv" | wc -l)" -eq 54 ] || fail "rows: $(wc -l <"$tmp/full/sweep.csv")"

# Each point is the experiment run with its options: point 4's rows are srse experiment's.
expect 0 "" -- "$srse" experiment latent-learning --world "$maze" --animats 2 --trials 3 \
  --reward-trial 2 --max-steps 200 --lambda 0.5 --seed 2 --no-plot --out "$tmp/point4"
grep '^4,' "$tmp/full/sweep.csv" | cut -d, -f4- >"$tmp/rows4"
tail -n +2 "$tmp/point4/latent-learning.csv" | cmp -s - "$tmp/rows4" && ok "point 4 = srse experiment" ||
  fail "point 4's rows are not srse experiment's with --lambda 0.5 --seed 2"
# The points differ (the axes reach the runs).
[ "$(tail -n +2 "$tmp/full/sweep.csv" | cut -d, -f1,5- | sort -u -t, -k2 | cut -d, -f1 | sort -u | wc -l)" -gt 1 ] ||
  fail "every point gave the same rows"

# Sharded + merged = unsharded, byte for byte, for N = 1, 2, 3 and N > points (8: two empty
# shards); merged into another directory, with the shards in any order.
for n in 1 2 3 8; do
  for k in $(seq 0 $((n - 1))); do
    "$srse" sweep "$tmp/spec.ini" --shard "$k/$n" --out "$tmp/shards$n" >"$tmp/out" 2>"$tmp/err" ||
      fail "shard $k/$n: $(cat "$tmp/err")"
  done
  [ "$(ls "$tmp/shards$n" | wc -l)" -eq "$n" ] || fail "N=$n wrote $(ls "$tmp/shards$n")"
  expect 0 "" -- "$srse" merge $(ls "$tmp/shards$n"/sweep-shard-*-of-$n.csv | sort -r) --out "$tmp/merged$n"
  for f in sweep.csv sweep.dat sweep.gp sweep.png sweep.svg; do
    cmp -s "$tmp/full/$f" "$tmp/merged$n/$f" && ok "N=$n: merged $f = unsharded" || fail "N=$n: merged $f differs"
  done
done
grep -q '^# indices$' "$tmp/shards8/sweep-shard-7-of-8.csv" || fail "shard 7/8 of 6 points is not empty"
grep -qx '# indices 1 4' "$tmp/shards3/sweep-shard-1-of-3.csv" || fail "shard 1/3 is not points 1 and 4"
expect 0 "" -- "$srse" merge "$tmp"/shards2/*.csv --out "$tmp/merged-np" --no-plot
[ "$(ls "$tmp/merged-np")" = sweep.csv ] && cmp -s "$tmp/full/sweep.csv" "$tmp/merged-np/sweep.csv" ||
  fail "merge --no-plot: $(ls "$tmp/merged-np")"

# merge refuses, in one line each: a missing shard, a shard twice, a shard of another spec, of
# another N, a truncated or altered shard, a file that is no shard.
s3=$tmp/shards3
expect 1 "missing shard 1/3 (1 of 3 missing)" -- "$srse" merge "$s3/sweep-shard-0-of-3.csv" "$s3/sweep-shard-2-of-3.csv" --out "$tmp/m"
expect 1 "sweep-shard-2-of-3.csv: shard 2/3 given twice (also $s3/sweep-shard-2-of-3.csv)" -- \
  "$srse" merge "$s3"/sweep-shard-{0,1,2,2}-of-3.csv --out "$tmp/m"
sed 's/^seed = 1, 2, 3/seed = 1, 2, 4/' "$tmp/spec.ini" >"$tmp/other.ini"
"$srse" sweep "$tmp/other.ini" --shard 1/3 --out "$tmp/other" >/dev/null 2>&1 || fail "other spec's shard"
expect 1 "$tmp/other/sweep-shard-1-of-3.csv: a shard of another spec" -- \
  "$srse" merge "$s3/sweep-shard-0-of-3.csv" "$tmp/other/sweep-shard-1-of-3.csv" "$s3/sweep-shard-2-of-3.csv" --out "$tmp/m"
expect 1 "shard 1/2, but $s3/sweep-shard-0-of-3.csv is shard 0/3" -- \
  "$srse" merge "$s3/sweep-shard-0-of-3.csv" "$tmp/shards2/sweep-shard-1-of-2.csv" --out "$tmp/m"
head -c 300 "$s3/sweep-shard-1-of-3.csv" >"$tmp/cut.csv"
expect 1 "$tmp/cut.csv: truncated" -- "$srse" merge "$s3/sweep-shard-0-of-3.csv" "$tmp/cut.csv" "$s3/sweep-shard-2-of-3.csv" --out "$tmp/m"
sed '0,/^1,/s/,srse,/,q,/' "$s3/sweep-shard-1-of-3.csv" >"$tmp/altered.csv"
expect 1 "$tmp/altered.csv: damaged: the rows do not match" -- "$srse" merge "$s3/sweep-shard-0-of-3.csv" "$tmp/altered.csv" "$s3/sweep-shard-2-of-3.csv" --out "$tmp/m"
sed '/^# indices/s/ 4$/ 3/' "$s3/sweep-shard-1-of-3.csv" >"$tmp/indices.csv"
expect 1 "$tmp/indices.csv: its point indices are not those of shard 1/3" -- "$srse" merge "$tmp/indices.csv" --out "$tmp/m"
sed 's/^# srse [0-9].*/# srse 9.9.9/' "$s3/sweep-shard-2-of-3.csv" >"$tmp/version.csv"
expect 1 "$tmp/version.csv: written by srse 9.9.9, but $s3/sweep-shard-0-of-3.csv by srse" -- \
  "$srse" merge "$s3"/sweep-shard-{0,1}-of-3.csv "$tmp/version.csv" --out "$tmp/m"
expect 1 "$tmp/full/sweep.csv: not a shard of srse sweep" -- "$srse" merge "$tmp/full/sweep.csv" --out "$tmp/m"
expect 1 "$tmp/none.csv: no such file" -- "$srse" merge "$tmp/none.csv" --out "$tmp/m"
expect 1 "$s3: not a regular file" -- "$srse" merge "$s3" --out "$tmp/m"
expect 2 "srse: merge: missing SHARD files" -- "$srse" merge --out "$tmp/m"
[ -e "$tmp/m" ] && fail "a refused merge wrote $tmp/m"

# Bad specs: srse: SPEC:LINE: why, one line, nothing run or written.
bad() {  # bad LINE WHY SPEC-TEXT
  printf '%b' "$3" >"$tmp/bad.ini"
  expect 1 "srse: $tmp/bad.ini:$1: $2" -- "$srse" sweep "$tmp/bad.ini" --out "$tmp/b" --no-plot
}
head="experiment = latent-learning\n[options]\nworld = $maze\ntrials = 3\nreward-trial = 2\n"
bad 6 "unrecognised option '--frobnicate=3'" "$head""frobnicate = 3\n[axes]\nseed = 1, 2\n"
bad 8 "axis lambda: no values" "$head""[axes]\nseed = 1, 2\nlambda =\n"
bad 6 "unrecognised option '--frob'" "$head""frob\n"
bad 7 "axis lambda: empty value in '0.1,,0.5'" "$head""[axes]\nlambda = 0.1,,0.5\n"
bad 7 "the argument ('x') for option '--animats' is invalid (point 1: --animats=x)" "$head""[axes]\nanimats = 2, x\n"
bad 7 "--alpha: must be in [0, 1] (point 2: --alpha=1.5)" "$head""[axes]\nalpha = 0.1, 0.5, 1.5\n"
bad 4 "--trials: must be in 1..100000, got 0" "experiment = latent-learning\n[options]\nreward-trial = 1\ntrials = 0\n"
bad 1 "unknown experiment 'latent'" "experiment = latent\n"
bad 1 "no 'experiment = NAME' line" "# nothing\n[options]\ntrials = 3\n"
bad 2 "unknown section [grid] (options or axes)" "experiment = vlpb\n[grid]\n"
bad 1 "expected 'experiment = NAME' before [options] and [axes], got 'trials = 3'" "trials = 3\n"
bad 3 "--out: set by srse sweep --out" "experiment = vlpb\n[options]\nout = x\n"
bad 5 "--seed is both an axis and a fixed option (line 3)" "experiment = vlpb\n[options]\nseed = 1\n[axes]\nseed = 2, 3\n"
bad 4 "axis seed given twice (also line 3)" "experiment = vlpb\n[axes]\nseed = 1\nseed = 2\n"
bad 3 "point 0: $tmp/none.maze: no such file" "experiment = vlpb\n[options]\nworld = $tmp/none.maze\nanimats = 1\n"
bad 5 "--param block is both swept and fixed (line 3): the fixed value would hold at no point" \
  "experiment = vlpb\n[options]\nparam = block=A\n[axes]\nparam = block=none, block=B\n"
[ -e "$tmp/b/sweep.csv" ] && fail "a bad spec wrote results"

# A sweep of a protocol file of one's own (its CSV named by the protocol's name), a fixed
# --param beside a swept one: block A at every point (the shortest route round it is 13, not 9),
# the availability mask swept.
cat >"$tmp/blocked.protocol" <<EOF
[experiment]
name = blocked
world = $src/worlds/latent-33-detour.maze
trials = 2
animats = 2
max-steps = 300
[group g]
[phase 1..last]
goal = end
EOF
cat >"$tmp/protocol.ini" <<EOF
experiment = $tmp/blocked.protocol
[options]
param = block=A
[axes]
param = mask=walls, mask=none
EOF
expect 0 "" -- "$srse" sweep "$tmp/protocol.ini" --out "$tmp/proto" --no-plot
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "shortest_route") col = i; next }
         { n++; if ($3 != "blocked" || $col != 13) bad = 1; points[$1] = 1 }
         END { exit !(col && n == 4 && length(points) == 2 && !bad) }' "$tmp/proto/sweep.csv" &&
  ok "a protocol swept with a fixed --param beside a swept one: 2 points, block A at both" ||
  fail "sweep.csv of a protocol with --param block=A fixed: $(cat "$tmp/proto/sweep.csv")"
expect 1 "$tmp/none.ini: no such file" -- "$srse" sweep "$tmp/none.ini"
head -c 1048577 /dev/zero >"$tmp/huge.ini"
expect 1 "$tmp/huge.ini: 1048577 bytes, more than a sweep spec has (at most 1048576)" -- "$srse" sweep "$tmp/huge.ini"
expect 1 "/dev/null: not a regular file" -- "$srse" sweep /dev/null
expect 2 "srse: sweep: --shard: K must be in 0..2 (shards count from 0), got '3/3'" -- "$srse" sweep "$tmp/spec.ini" --shard 3/3
expect 2 "srse: sweep: --shard: expected K/N" -- "$srse" sweep "$tmp/spec.ini" --shard 1
expect 2 "srse: sweep: --emit: unknown 'pbs' (slurm)" -- "$srse" sweep "$tmp/spec.ini" --emit pbs
expect 2 "srse: sweep: --shards: only with --emit" -- "$srse" sweep "$tmp/spec.ini" --shards 2
expect 2 "srse: sweep: missing SPEC" -- "$srse" sweep

# The job array: --array=0-(N-1), shard = $SLURM_ARRAY_TASK_ID; run here task by task (as
# GNU parallel would), its shards merge to the unsharded bytes.
expect 0 "" -- "$srse" sweep "$tmp/spec.ini" --emit slurm --shards 4 --out "$tmp/job"
cp "$tmp/out" "$tmp/job.sh"
grep -qx '#SBATCH --array=0-3' "$tmp/job.sh" || fail "no '#SBATCH --array=0-3' in the job script"
grep -qF -- '--shard "$SLURM_ARRAY_TASK_ID/4"' "$tmp/job.sh" || fail "the job script's shard is not \$SLURM_ARRAY_TASK_ID/4"
for k in 0 1 2 3; do SLURM_ARRAY_TASK_ID=$k bash "$tmp/job.sh" >/dev/null 2>&1 || fail "task $k of the job script"; done
expect 0 "" -- "$srse" merge "$tmp"/job/sweep-shard-*-of-4.csv --out "$tmp/job-merged"
cmp -s "$tmp/full/sweep.csv" "$tmp/job-merged/sweep.csv" && ok "job script's shards = unsharded" || fail "job script's shards differ"
expect 0 "" -- "$srse" sweep "$tmp/spec.ini" --emit slurm
grep -qx '#SBATCH --array=0-5' "$tmp/out" || fail "--emit slurm without --shards is not one shard per point"

echo "sweep: $fails failure(s)"
[ "$fails" -eq 0 ]
