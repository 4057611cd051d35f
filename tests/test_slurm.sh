#!/usr/bin/env bash
# slurm-sweep: a sweep on a real Slurm. Starts a single-node cluster on localhost (munged,
# slurmctld, slurmd, with their state, spool, logs and munge socket in a private directory),
# submits the job array of `srse sweep --emit slurm` with `sbatch --wait`, merges the shards and
# compares every output with the unsharded local run, byte for byte (cmp). Stops every daemon it
# started, by pid. Where it cannot start the daemons (not root, or Slurm missing and not
# installable) it skips (exit 77) and says why; a daemon that does not come up as root fails.
# usage: test_slurm.sh SRSE SOURCE-DIR
set -u
srse=$1 src=$2
source "$(dirname "$0")/cli_lib.sh"
pids=()
stop_daemons() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  pids=()
}
trap 'stop_daemons; rm -rf "$tmp"' EXIT
die() { echo "FAIL: $*"; for f in "$tmp"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -20 "$f"; }; done; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }

# The cluster's daemons run as root (munged as user munge, SlurmUser=root).
[ "$(id -u)" -eq 0 ] || skip "the single-node Slurm cluster needs root to start its daemons (munged as user munge, SlurmUser=root)"

# The test's set-up, not the user's: Debian's Slurm and munge, installed if missing (scripts/test
# installs them before the meson tests; this is for a run of this test alone).
need=()
for p in slurmctld slurmd slurm-client munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >"$tmp/apt.log" 2>&1 ||
    { apt-get update -qq >/dev/null 2>&1 &&
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >"$tmp/apt.log" 2>&1; } ||
    skip "Slurm is not installed and cannot be: apt-get install ${need[*]}: $(tail -1 "$tmp/apt.log")"
fi
for prog in munged slurmctld slurmd sbatch sinfo; do
  command -v "$prog" >/dev/null || [ -x "/usr/sbin/$prog" ] || die "$prog not found after installing Slurm"
done
export PATH=$PATH:/usr/sbin

# munged runs as user munge: its socket directory, key, log and seed are munge's.
chmod 755 "$tmp"
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/shards"
if [ -f /etc/munge/munge.key ]; then
  cp /etc/munge/munge.key "$tmp/munge/munge.key"
else
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=128 count=1 status=none
fi
chown -R munge:munge "$tmp/munge"
chmod 755 "$tmp/munge"
chmod 400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket.2
setpriv --reuid=munge --regid=munge --init-groups munged -F --socket="$socket" \
  --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" >"$tmp/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || die "munged did not start: $(cat "$tmp/munge/munged.log" 2>/dev/null)"

# Ports of this test's own: another cluster (or a parallel run) keeps its own.
base=$((20000 + ($$ % 10000) * 2))
host=$(hostname -s)
cat >"$tmp/slurm.conf" <<EOF
ClusterName=srse-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -f "$SLURM_CONF" >"$tmp/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$tmp/slurmd.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && break
  sleep 0.2
done
[ "$(sinfo -h -o %t 2>/dev/null)" = idle ] || die "the node is not idle after 20 s: $(sinfo 2>&1 | tail -1)"
ok "single-node cluster up ($host, $(nproc) CPUs)"

# A tiny sweep: 2 x 3 points in 4 shards (uneven: two shards of two points, two of one).
cat >"$tmp/spec.ini" <<EOF
experiment = vlpb
[options]
world = $src/worlds/latent-33.maze
animats = 3
trials = 2
[axes]
seed = 7, 8, 9
beta = 0.1, 0.3
EOF
expect 0 "" -- "$srse" sweep "$tmp/spec.ini" --out "$tmp/local"
(cd "$tmp" && "$srse" sweep "$tmp/spec.ini" --emit slurm --shards 4 --out "$tmp/shards") >"$tmp/job.sh" 2>"$tmp/err" ||
  die "--emit slurm failed: $(cat "$tmp/err")"
grep -qx '#SBATCH --array=0-3' "$tmp/job.sh" || fail "the job script has no '#SBATCH --array=0-3': $(cat "$tmp/job.sh")"
(cd "$tmp" && timeout 300 sbatch --wait "$tmp/job.sh") >"$tmp/sbatch.log" 2>&1 ||
  die "sbatch --wait failed: $(cat "$tmp/sbatch.log"); $(cat "$tmp"/slurm-*.out 2>/dev/null | tail -5)"
ok "sbatch --wait: $(head -1 "$tmp/sbatch.log")"
[ "$(ls "$tmp/shards"/sweep-shard-*-of-4.csv | wc -l)" -eq 4 ] || fail "the array wrote $(ls "$tmp/shards")"
# Each shard ran as its own array task: Slurm's output file of tasks 0..3 reports its shard.
for k in 0 1 2 3; do
  grep -q "in shard $k/4" "$tmp"/slurm-*_"$k".out 2>/dev/null || fail "no Slurm output of array task $k running shard $k/4"
done
expect 0 "" -- "$srse" merge "$tmp/shards"/sweep-shard-*-of-4.csv --out "$tmp/merged"
for f in sweep.csv sweep.dat sweep.gp sweep.png sweep.svg; do
  cmp "$tmp/local/$f" "$tmp/merged/$f" && ok "merged $f = local $f" || fail "merged $f differs from the local run's"
done
stop_daemons
for f in "$tmp/slurmctld.pid" "$tmp/slurmd.pid"; do
  [ -f "$f" ] && kill -0 "$(cat "$f")" 2>/dev/null && fail "a daemon outlived the test: $f"
done
echo "slurm-sweep: $fails failure(s)"
[ "$fails" -eq 0 ]
