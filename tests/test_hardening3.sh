#!/usr/bin/env bash
# Hostile names, files and options, round 3 (one section per item; meson runs each as its own
# test, `hardening3-N`, and the property tests of the scripts srse writes as
# `hardening3-gnuplot` and `hardening3-slurm`). Usage: test_hardening3.sh ITEM SRSE SOURCE-DIR
# BUILD-DIR. Every command that might run injected code runs in a private scratch directory, and
# the code it would run only creates files there (PWN*), which the checks look for.
set -u
export LC_ALL=C  # names are bytes
item=$1
srse=$2
src=$3
build=$4
maze=$src/worlds/latent-33.maze
. "$(dirname "$0")/cli_lib.sh"
rewrite=${REWRITE_HEADER:-$build/tests/rewrite_header}  # (another build's srse may be tested with this tool)

# no_pwn WHAT: no file that injected code would have made exists anywhere under $tmp.
no_pwn() {
  local found
  found=$(find "$tmp" -name 'PWN*' -print -quit)
  [ -z "$found" ] && ok "$1: no injected code ran" || fail "$1: injected code ran: $found exists"
}

# snapshot DIR: every path under DIR, NUL-separated and sorted (names may hold any byte).
snapshot() { find "$1" -mindepth 1 -print0 | LC_ALL=C sort -z; }

# same_tree WHAT DIR BEFORE: the paths under DIR are those listed in BEFORE (a snapshot).
same_tree() {
  snapshot "$2" >"$tmp/after.lst"
  cmp -s "$3" "$tmp/after.lst" && ok "$1: no file made or removed" ||
    fail "$1: files made or removed: $(LC_ALL=C comm -z -3 "$3" "$tmp/after.lst" | tr '\0' '\n' | sed 's/^/  /' | od -c | head -5)"
}

# A tiny sweep spec: SPEC-FILE, then lines for after [options] (then, optionally, [axes] lines).
write_spec() {
  local file=$1
  shift
  printf 'experiment = latent-learning\n[options]\nanimats = 1\ntrials = 2\nreward-trial = 2\nmax-steps = 200\n' >"$file"
  local line
  for line in "$@"; do printf '%s\n' "$line" >>"$file"; done
}

# A checkpoint and a replay of a short run, to read and forge.
make_files() {
  "$srse" run "$maze" --trials 2 --seed 3 -q --checkpoint "$tmp/base.srck" --record "$tmp/base.srr" \
    --stop-at 300 >/dev/null || fail "could not make the base checkpoint and replay"
}

item1() {  # a newline (or any byte) in a path runs no code through gnuplot
  mkdir -p "$tmp/s1/elsewhere"
  cd "$tmp/s1" || return
  ln -s "$src/worlds" worlds  # the default world, as in the source tree
  # The issue's command: the directory is accepted (the script never names it).
  "$srse" experiment latent-learning --animats 2 --trials 3 --reward-trial 2 --out "$(printf "e'\n!touch PWNED #\n")" \
    >"$tmp/out" 2>"$tmp/err" || fail "experiment into a directory with a newline: $(cat "$tmp/err")"
  no_pwn "experiment --out with a newline and a quote"
  local dir
  dir="$tmp/s1/$(printf "e'\n!touch PWNED #\n")"
  [ -s "$dir/latent-learning.png" ] || fail "no plot was drawn in the directory"
  # The saved script redraws the plot from anywhere, and runs nothing either.
  rm -f "$dir/latent-learning.png"
  (cd elsewhere && gnuplot "$dir/latent-learning.gp") || fail "gnuplot DIR/latent-learning.gp failed"
  [ -s "$dir/latent-learning.png" ] || fail "the saved script did not redraw the plot beside it"
  (cd "$dir" && gnuplot latent-learning.gp) || fail "cd DIR && gnuplot latent-learning.gp failed"
  [ -z "$(ls -A elsewhere)" ] || fail "redrawing wrote into the directory it ran in: $(ls -A elsewhere)"
  no_pwn "the saved .gp redrawn"
  grep -qF "$tmp" "$dir/latent-learning.gp" && fail "the .gp embeds a path: $(grep -F "$tmp" "$dir/latent-learning.gp")"

  # The issue's second command: a trajectory file name is written into its .gp, and gnuplot
  # cannot quote a newline: refused with one line, before any work, nothing written.
  snapshot "$tmp/s1" >"$tmp/before.lst"
  expect 1 "a newline cannot be written into a gnuplot script" -- \
    "$srse" run "$maze" --trials 1 --plugin ir-robot --trajectory "$(printf "t'\n!touch PWNT #\n.csv")"
  [ -s "$tmp/out" ] && fail "--trajectory with a newline: the run was done before the refusal"
  same_tree "--trajectory with a newline" "$tmp/s1" "$tmp/before.lst"
  # Any other byte is quoted: a quote, a bang and a hash in the name run nothing.
  expect 0 "" -- "$srse" run "$maze" --trials 1 --plugin ir-robot --trajectory "t'!touch PWNT #.csv"
  [ -s "t'!touch PWNT #.png" ] || fail "the trajectory's plot was not drawn"
  (cd elsewhere && gnuplot "$tmp/s1/t'!touch PWNT #.gp") || fail "the trajectory's .gp does not redraw from elsewhere"
  no_pwn "--trajectory with a quote"
}

item2() {  # --emit slurm: nothing in a name reaches bash as code
  local wd="$tmp/s2/$(printf 'w\ntouch PWN3\n')" spec out
  mkdir -p "$wd"
  cd "$wd" || return
  spec=$(printf 's\ntouch PWN1\n.ini')
  out=$(printf 'o\ntouch PWN2\n')
  write_spec "$spec" "world = $maze"
  expect 0 "" -- "$srse" sweep "$spec" --emit slurm --out "$out"
  cp "$tmp/out" s.sbatch
  # The issue's command.
  SLURM_ARRAY_TASK_ID=0 bash s.sbatch >"$tmp/job.out" 2>"$tmp/job.err" || fail "the job script failed: $(cat "$tmp/job.err")"
  no_pwn "the job script of a spec, --out and working directory with newlines"
  [ -s "$out/sweep-shard-0-of-1.csv" ] || fail "the job did not write its shard into --out: $(ls -A)"
  grep -q '^#SBATCH --chdir' s.sbatch && fail "#SBATCH --chdir holds a directory Slurm cannot take literally"
  # In a plain directory, Slurm is told where to run.
  mkdir -p "$tmp/plain" && cd "$tmp/plain" || return
  write_spec spec.ini "world = $maze"
  "$srse" sweep spec.ini --emit slurm --out o >s.sbatch || fail "emit in a plain directory"
  grep -qx "#SBATCH --chdir=$tmp/plain" s.sbatch || fail "no #SBATCH --chdir in a plain directory: $(cat s.sbatch)"
}

item3() {  # a sweep refuses to write over any file a point reads
  mkdir -p "$tmp/s3/wl"
  cd "$tmp/s3" || return
  cp "$maze" wl/sweep.dat
  cp "$maze" keep
  # The issue's case: the fixed world is one of the outputs.
  write_spec spec.ini "world = wl/sweep.dat"
  expect 1 "--out wl/sweep.dat: is the same file as the world file of point 0 wl/sweep.dat" -- \
    "$srse" sweep spec.ini --out wl
  cmp -s wl/sweep.dat keep || fail "the sweep replaced its world file with its data"
  # An axis: the second point's world is the plot.
  cp "$maze" a.maze
  cp "$maze" wl/sweep.png
  write_spec axis.ini "[axes]" "world = a.maze, wl/sweep.png"
  expect 1 "is the same file as the world file of point 1 wl/sweep.png" -- "$srse" sweep axis.ini --out wl
  cmp -s wl/sweep.png keep || fail "the sweep replaced the world of its second point"
  # A plugin given by path.
  cp "$build/plugins/grid_maze/grid_maze.so" wl/sweep.svg
  cp wl/sweep.svg plugin.keep
  write_spec plugin.ini "world = a.maze" "plugin = wl/sweep.svg"
  expect 1 "is the same file as the --plugin of point 0 wl/sweep.svg" -- "$srse" sweep plugin.ini --out wl
  cmp -s wl/sweep.svg plugin.keep || fail "the sweep replaced its plugin"
  # A shard's file.
  cp "$maze" wl/sweep-shard-0-of-1.csv
  write_spec shard.ini "world = wl/sweep-shard-0-of-1.csv"
  expect 1 "is the same file as the world file of point 0" -- "$srse" sweep shard.ini --shard 0/1 --out wl
  cmp -s wl/sweep-shard-0-of-1.csv keep || fail "the shard replaced its world file"
}

item4() {  # the points' scratch directory: private, made anew, followed through no link
  mkdir -p "$tmp/s4/out" "$tmp/s4/victim"
  cd "$tmp/s4" || return
  echo precious >victim/latent-learning.csv
  write_spec spec.ini "world = $maze"
  # A link planted under the name the sweep would use (this host, the pid srse will have).
  sh -c 'ln -s ../victim "out/.sweep-points.$(hostname).$$" && exec "$0" sweep spec.ini --no-plot --out out' \
    "$srse" >"$tmp/out" 2>"$tmp/err" || fail "sweep beside a planted link: $(cat "$tmp/err")"
  [ "$(cat victim/latent-learning.csv 2>/dev/null)" = precious ] ||
    fail "the sweep wrote into or removed a file through the planted link"
  [ -s out/sweep.csv ] || fail "the sweep wrote no CSV"
  # Another shard's directory under that name (the same host and pid, in another container).
  mkdir -p "$tmp/s4/shared"
  sh -c 'mkdir "shared/.sweep-points.$(hostname).$$" && echo other >"shared/.sweep-points.$(hostname).$$/latent-learning.csv" &&
         exec "$0" sweep spec.ini --shard 0/2 --out shared' "$srse" >"$tmp/out" 2>"$tmp/err" ||
    fail "a shard beside another's scratch directory: $(cat "$tmp/err")"
  [ "$(cat shared/.sweep-points.*/latent-learning.csv 2>/dev/null)" = other ] ||
    fail "the shard used or removed another shard's scratch directory"
  [ -s shared/sweep-shard-0-of-2.csv ] || fail "the shard wrote no file"
  [ "$(ls -A out | grep -c '^\.sweep-points')" -eq 1 ] && [ -L out/.sweep-points.* ] ||
    fail "the planted link is not the one .sweep-points entry left (a scratch left, or the link removed): $(ls -A out)"
}

item5() {  # $1: a subcommand; an abbreviated long option is refused, never guessed
  make_files
  case $1 in
    run) expect 2 "run: unrecognised option '--trial'" -- "$srse" run "$maze" --trial 3 -q ;;
    worlds) expect 2 "worlds: unrecognised option '--pat'" -- "$srse" worlds --pat ;;
    experiment)  # the issue's command (small), from a directory without the default world
      (cd "$tmp" && expect 2 "experiment: unrecognised option '--trial'" -- "$srse" experiment latent-learning \
         --animats 2 --trial 3 --worl /nonexistent.maze --reward-trial 2 --no-plot --out "$tmp/e") || fails=$((fails + 1))
      [ -e "$tmp/e" ] && fail "experiment ran with guessed options" ;;
    resume) expect 2 "resume: unrecognised option '--trial'" -- "$srse" resume "$tmp/base.srck" --trial 3 -q ;;
    replay) expect 2 "replay: unrecognised option '--verif'" -- "$srse" replay "$tmp/base.srr" --verif ;;
    inspect) expect 2 "inspect: unrecognised option '--jso'" -- "$srse" inspect "$tmp/base.srck" --jso ;;
    view) expect 2 "view: unrecognised option '--key'" -- "$srse" view "$maze" --key /dev/null ;;
    check-plugin)
      expect 2 "check-plugin: unrecognised option '--wor'" -- "$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" --wor "$maze" ;;
    sweep)
      write_spec "$tmp/s.ini" "world = $maze"
      expect 2 "sweep: unrecognised option '--no-p'" -- "$srse" sweep "$tmp/s.ini" --no-p --out "$tmp/o"
      # In a spec (the issue's axis): refused, naming its line, before any point runs.
      write_spec "$tmp/worl.ini" "[axes]" "worl = a, b"
      expect 1 "worl.ini:8: unrecognised option '--worl=a'" -- "$srse" sweep "$tmp/worl.ini" --no-plot --out "$tmp/o"
      [ -e "$tmp/o" ] && fail "the sweep ran with a guessed option" ;;
    merge)
      write_spec "$tmp/s.ini" "world = $maze"
      "$srse" sweep "$tmp/s.ini" --shard 0/1 --out "$tmp/sh" >/dev/null 2>&1 || fail "could not make a shard"
      expect 2 "merge: unrecognised option '--no-p'" -- "$srse" merge "$tmp/sh/sweep-shard-0-of-1.csv" --no-p --out "$tmp/m" ;;
    *) fail "no such subcommand test: $1" ;;
  esac
  # Whole option names still work, and so do the short ones.
  case $1 in
    run) expect 0 "" -- "$srse" run "$maze" --trials 1 -q ;;
    experiment) expect 0 "" -- "$srse" experiment latent-learning --world "$maze" --animats 1 --trials 2 \
                  --reward-trial 2 --no-plot -j 1 --out "$tmp/e2" ;;
  esac
}

item6() {  # every point and every output is checked before any work
  cd "$tmp" || return
  # An axis naming a missing world: the axis's line and the point, before point 0 runs.
  write_spec worlds.ini "[axes]" "world = $maze, $tmp/missing.maze"
  expect 1 "worlds.ini:8: point 1 (--world=$tmp/missing.maze): $tmp/missing.maze: no such file" -- \
    "$srse" sweep worlds.ini --no-plot --out "$tmp/o6"
  [ -s "$tmp/out" ] && fail "a point ran before the missing world was found: $(cat "$tmp/out")"
  # A world parameter the plugin refuses, likewise.
  write_spec params.ini "world = $maze" "[axes]" "param = mask=walls, mask=bogus"
  expect 1 "params.ini:9: point 1 (--param=mask=bogus): plugin grid-maze: parameter mask: 'bogus'" -- \
    "$srse" sweep params.ini --no-plot --out "$tmp/o6"
  [ -s "$tmp/out" ] && fail "a point ran before its parameter was refused"
  [ -e "$tmp/o6" ] && fail "the refused sweep made its output directory"
  # A dangling link into a missing directory, among the outputs of each command.
  mkdir -p o7 o8 o9 o10
  ln -s "$tmp/none/x.csv" o7/latent-learning.csv
  expect 1 "--out o7/latent-learning.csv: a symbolic link to $tmp/none/x.csv, in $tmp/none, which does not exist" -- \
    "$srse" experiment latent-learning --world "$maze" --animats 2 --trials 2 --reward-trial 2 --out o7
  [ -s "$tmp/out" ] && fail "experiment: the runs were done before the dangling link was found"
  ln -s "$tmp/none/x.svg" o8/latent-learning.svg
  expect 1 "a symbolic link to $tmp/none/x.svg" -- \
    "$srse" experiment latent-learning --world "$maze" --animats 2 --trials 2 --reward-trial 2 --out o8
  [ -s "$tmp/out" ] && fail "experiment: the runs were done before the dangling plot link was found"
  write_spec s.ini "world = $maze"
  ln -s "$tmp/none/s.png" o9/sweep.png
  expect 1 "--out o9/sweep.png: a symbolic link to $tmp/none/s.png" -- "$srse" sweep s.ini --out o9
  [ -s "$tmp/out" ] && fail "sweep: a point ran before the dangling link was found"
  ln -s "$tmp/none/shard.csv" o10/sweep-shard-0-of-2.csv
  expect 1 "--out o10/sweep-shard-0-of-2.csv: a symbolic link to $tmp/none/shard.csv" -- \
    "$srse" sweep s.ini --shard 0/2 --out o10
  [ -s "$tmp/out" ] && fail "sweep --shard: a point ran before the dangling link was found"
  "$srse" sweep s.ini --shard 0/1 --out sh >/dev/null 2>&1 || fail "could not make a shard"
  mkdir -p o11
  ln -s "$tmp/none/sweep.csv" o11/sweep.csv
  expect 1 "--out o11/sweep.csv: a symbolic link to $tmp/none/sweep.csv" -- \
    "$srse" merge sh/sweep-shard-0-of-1.csv --no-plot --out o11
}

item7() {  # the installed srse runs every experiment, and names a directory once
  local stage=$tmp/stage bin plugins prefix
  meson install -C "$build" --destdir "$stage" --no-rebuild --quiet >"$tmp/install.log" 2>&1 ||
    { fail "meson install --destdir: $(tail -5 "$tmp/install.log")"; return; }
  bin=$(find "$stage" -path '*/bin/srse' -print -quit)
  plugins=$(find "$stage" -type d -path '*/srse/plugins' -print -quit)
  [ -x "$bin" ] && [ -n "$plugins" ] || { fail "the install lacks bin/srse or the plugins"; return; }
  local f
  for f in "$src"/worlds/*; do
    [ -f "$(dirname "$bin")/../share/srse/worlds/$(basename "$f")" ] || fail "worlds/$(basename "$f") is not installed"
  done
  for f in "$src"/experiments/*; do
    [ -f "$(dirname "$bin")/../share/srse/experiments/$(basename "$f")" ] || fail "experiments/$(basename "$f") is not installed"
  done
  mkdir -p "$tmp/empty"
  # The staged (relocated) install, from a directory without worlds/.
  (cd "$tmp/empty" && SRSE_PLUGIN_PATH=$plugins expect 0 "" -- "$bin" experiment tolman-honzik \
     --animats 1 --trials 2 --reward-trial 2 --no-plot --out "$tmp/th") || fails=$((fails + 1))
  # At its own prefix (the staged tree mounted there, in a private mount namespace): the same
  # run, and without the .tmaze the message names the install directory once.
  prefix=${bin%/bin/srse}
  prefix=${prefix#"$stage"}
  unshare -r -m true 2>/dev/null || { fail "this test needs unshare -r -m (a private mount namespace)"; return; }
  at_prefix() {
    unshare -r -m sh -c 'mount --bind "$1" "$2" && cd "$3" && shift 3 && exec "$@"' sh \
      "$stage$prefix" "$prefix" "$tmp/empty" "$prefix/bin/srse" "$@"
  }
  at_prefix experiment tolman-honzik --animats 1 --trials 2 --reward-trial 2 --no-plot --out "$tmp/th2" \
    >"$tmp/out" 2>"$tmp/err" || fail "the installed srse at $prefix: $(cat "$tmp/err")"
  rm "$stage$prefix/share/srse/worlds/tolman-honzik-14.tmaze"
  at_prefix experiment tolman-honzik --no-plot --out "$tmp/th3" >"$tmp/out" 2>"$tmp/err"
  local line="srse: --world: $prefix/share/srse/worlds/tolman-honzik-14.tmaze (the default, $prefix/share/srse/experiments/tolman-honzik.protocol:8) does not exist; give --world FILE"
  [ "$(cat "$tmp/err")" = "$line" ] && ok "the missing default names $prefix/share/srse/worlds once" ||
    fail "the missing default world: '$(cat "$tmp/err")', expected '$line'"
}

# bytes_read FILE COMMAND...: the bytes COMMAND reads from FILE (strace), into $tmp/read.
bytes_read() {
  local file=$1
  shift
  strace -qq -f -P "$file" -e trace=read,pread64 -o "$tmp/strace" "$@" >"$tmp/out" 2>"$tmp/err"
  awk -F'= ' '$NF ~ /^[0-9]+$/ { s += $NF } END { print s + 0 }' "$tmp/strace" >"$tmp/read"
}

item8() {  # forged files cost neither memory nor time without bound
  make_files
  cd "$tmp" || return
  # A shard whose header moves the point column onto an axis of huge numbers (the plot made
  # a vector of that many labels).
  write_spec s.ini "world = $maze" "[axes]" "seed = 1, 100000000000000000"
  "$srse" sweep s.ini --shard 0/1 --out sh >/dev/null 2>&1 || fail "could not make a shard"
  sed '6s/^point,--seed,/--seed,point,/' sh/sweep-shard-0-of-1.csv >forged.csv
  expect 1 "forged.csv: damaged: line 6 should be the header, beginning 'point,'" -- "$srse" merge forged.csv --out m
  sed '6s/,mean,/,median,/' sh/sweep-shard-0-of-1.csv >columns.csv
  expect 1 "columns.csv: line 6: the header is not that of srse sweep" -- "$srse" merge columns.csv --out m
  # Files of 64 MiB that are none of srse's: refused having read little of them.
  local f
  for f in big.srck big.srr big.csv; do truncate -s 64M "$f"; done
  bytes_read big.srck "$srse" resume big.srck
  grep -qx "srse: big.srck: magic: not an srse file" "$tmp/err" || fail "resume big.srck: $(cat "$tmp/err")"
  [ "$(cat "$tmp/read")" -lt 1000000 ] && ok "resume read $(cat "$tmp/read") bytes of 64 MiB" ||
    fail "resume read $(cat "$tmp/read") bytes of a 64 MiB file before refusing it"
  bytes_read big.srck "$srse" inspect big.srck
  [ "$(cat "$tmp/read")" -lt 1000000 ] || fail "inspect read $(cat "$tmp/read") bytes of a 64 MiB file"
  bytes_read big.srr "$srse" replay big.srr --verify
  grep -qx "srse: big.srr: magic: not an srse file" "$tmp/err" || fail "replay big.srr: $(cat "$tmp/err")"
  [ "$(cat "$tmp/read")" -lt 1000000 ] || fail "replay read $(cat "$tmp/read") bytes of a 64 MiB file"
  bytes_read big.srr "$srse" view big.srr --keys /dev/null
  [ "$(cat "$tmp/read")" -lt 1000000 ] || fail "view read $(cat "$tmp/read") bytes of a 64 MiB file"
  bytes_read big.csv "$srse" merge big.csv --out m
  grep -qx "srse: big.csv: not a shard of srse sweep (no '# srse sweep shard K/N' line)" "$tmp/err" ||
    fail "merge big.csv: $(cat "$tmp/err")"
  [ "$(cat "$tmp/read")" -lt 1000000 ] && ok "merge read $(cat "$tmp/read") bytes of 64 MiB" ||
    fail "merge read $(cat "$tmp/read") bytes of a 64 MiB file before refusing it"
  # A checkpoint (and a replay) whose run has 2^63 trials: refused before it runs, by name.
  "$rewrite" base.srck trials.srck run-trials 9223372036854775808 || fail "rewrite_header run-trials"
  "$rewrite" base.srr trials.srr run-trials 9223372036854775808 || fail "rewrite_header run-trials"
  local why="payload: run settings: trials: must be in 1..1000000000, got 9223372036854775808"
  expect 1 "trials.srck: $why" -- timeout 60 "$srse" resume trials.srck -q
  expect 1 "trials.srck: $why" -- "$srse" inspect trials.srck
  expect 1 "trials.srr: $why" -- "$srse" replay trials.srr --verify
  expect 1 "trials.srr: $why" -- "$srse" view trials.srr --keys /dev/null
  # inspect shows the settings a resume goes on with.
  expect 0 "" -- "$srse" inspect base.srck
  grep -qx "run:             2 trials, at most 100000 steps each, goal (none)" "$tmp/out" ||
    fail "inspect does not show the run's settings: $(cat "$tmp/out")"
}

item9() {  # merge refuses shards computed on different worlds
  mkdir -p "$tmp/s9" && cd "$tmp/s9" || return
  cp "$maze" w.maze
  write_spec s.ini "world = w.maze" "[axes]" "seed = 1, 2"
  "$srse" sweep s.ini --shard 0/2 --out sh >/dev/null 2>&1 || fail "shard 0/2"
  cp "$src/worlds/latent-33-v1.maze" w.maze  # the same spec, another maze
  "$srse" sweep s.ini --shard 1/2 --out sh >/dev/null 2>&1 || fail "shard 1/2 on the other maze"
  expect 1 "sh/sweep-shard-1-of-2.csv: a shard of another spec" -- \
    "$srse" merge sh/sweep-shard-0-of-2.csv sh/sweep-shard-1-of-2.csv --no-plot --out m
  [ -e m ] && fail "merge wrote results of two worlds"
  # The control: shard 1/2 again on the first maze merges.
  cp "$maze" w.maze
  "$srse" sweep s.ini --shard 1/2 --out sh >/dev/null 2>&1 || fail "shard 1/2 again"
  expect 0 "" -- "$srse" merge sh/sweep-shard-0-of-2.csv sh/sweep-shard-1-of-2.csv --no-plot --out m
}

# only_files DIR NAME...: DIR holds exactly these files.
only_files() {
  local dir=$1
  shift
  local want got
  want=$(printf '%s\n' "$@" | sort)
  got=$(ls -A "$dir" | sort)
  [ "$got" = "$want" ] && ok "$dir holds $*" || fail "$dir holds $(echo $got), expected $*"
}

item10() {  # --no-plot leaves no older plot beside the new CSV
  cd "$tmp" || return
  local e=(experiment latent-learning --world "$maze" --animats 2 --trials 2 --reward-trial 2)
  "$srse" "${e[@]}" --out r >/dev/null 2>&1 || fail "experiment with plots"
  expect 0 "" -- "$srse" "${e[@]}" --seed 5 --no-plot --out r
  only_files r latent-learning.csv
  write_spec s.ini "world = $maze"
  "$srse" sweep s.ini --out s >/dev/null 2>&1 || fail "sweep with plots"
  expect 0 "" -- "$srse" sweep s.ini --no-plot --out s
  only_files s sweep.csv
  "$srse" sweep s.ini --shard 0/1 --out sh >/dev/null 2>&1 || fail "shard"
  "$srse" merge sh/sweep-shard-0-of-1.csv --out m >/dev/null 2>&1 || fail "merge with plots"
  expect 0 "" -- "$srse" merge sh/sweep-shard-0-of-1.csv --no-plot --out m
  only_files m sweep.csv
  mkdir -p t
  local metric=(run "$src/tests/metric-4.world" --plugin "$build/tests/metric.so" --trials 2 -q)
  "$srse" "${metric[@]}" --trajectory t/x.csv >/dev/null 2>&1 || fail "trajectory with a plot"
  expect 0 "" -- "$srse" "${metric[@]}" --trajectory t/x.csv --no-plot
  only_files t x.csv
}

item11() {  # messages: one line, what and why
  make_files
  cd "$tmp" || return
  # A forged shard: a trial that is not a number (was "srse: stoull").
  write_spec s.ini "world = $maze"
  "$srse" sweep s.ini --shard 0/1 --out sh >/dev/null 2>&1 || fail "shard"
  sed '7s/^\(0,latent-learning,srse,group 1,"rewarded every trial",\)1,/\1x,/' sh/sweep-shard-0-of-1.csv >edited.csv
  "$rewrite" edited.csv forged.csv shard-checksum || fail "rewrite_header shard-checksum"
  expect 1 "forged.csv: line 7: trial 'x' is not a trial number" -- "$srse" merge forged.csv --out m
  # view --keys tick:x (was "srse: k.txt: stoi").
  printf 'tick:x\n' >k.txt
  expect 1 "k.txt: 'tick:x': expected tick:N" -- "$srse" view "$maze" --keys k.txt
  # A closed standard output, said at once (was "/dev/null: Bad file descriptor" after point 0).
  "$srse" sweep s.ini --no-plot --out closed >&- 2>"$tmp/err"
  [ $? -eq 1 ] && [ "$(cat "$tmp/err")" = "srse: standard output: Bad file descriptor (it is closed)" ] ||
    fail "sweep with a closed standard output: $(cat "$tmp/err")"
  [ -e closed ] && fail "the sweep ran with its standard output closed"
  # A failing gnuplot named by the final script, not a temporary that is gone.
  mkdir -p bin
  printf '#!/bin/sh\necho "\\"$2\\" line 3: cannot draw today" >&2\nexit 1\n' >bin/gnuplot
  chmod +x bin/gnuplot
  expect 1 "plot: gnuplot failed on p/sweep.gp: \"p/sweep.gp\" line 3: cannot draw today" -- \
    env PATH="$tmp/bin:$PATH" "$srse" sweep s.ini --out p
  grep -q '\.tmp\.' "$tmp/err" && fail "the gnuplot failure names a temporary: $(cat "$tmp/err")"
  # A byte-order mark in a spec.
  printf '\xef\xbb\xbfexperiment = latent-learning\n' >bom.ini
  expect 1 "bom.ini:1:1: the file starts with a UTF-8 byte-order mark" -- "$srse" sweep bom.ini --out b
  # A forged goal token: the file is named.
  "$rewrite" base.srck goal.srck run-goal zzz || fail "rewrite_header run-goal"
  expect 1 "goal.srck: payload: run settings: goal: 'zzz' is not a token of latent-33" -- "$srse" resume goal.srck -q
  # --plugin on a device or a FIFO (was "no such file").
  ln -s /dev/zero zero.so
  mkfifo fifo.so
  expect 1 "plugin ./zero.so: not a regular file (a character device)" -- "$srse" run "$maze" --plugin ./zero.so
  expect 1 "plugin ./fifo.so: not a regular file (a FIFO)" -- "$srse" run "$maze" --plugin ./fifo.so
  expect 1 "plugin ./none.so: no such file" -- "$srse" run "$maze" --plugin ./none.so
  # --goal-from-trial past the run, or without a goal (was accepted silently).
  expect 2 "--goal-from-trial: must be in 1..3 (--trials), got 99999999999" -- \
    "$srse" run "$maze" --trials 3 --goal end --goal-from-trial 99999999999
  expect 2 "--goal-from-trial: needs --goal" -- "$srse" run "$maze" --trials 3 --goal-from-trial 2
  # No shortest route known (places that look alike, and no true state to tell them apart:
  # the robot with noisy IR offers none, srse-robot(7)): said so, not "0 steps".
  expect 0 "" -- "$srse" experiment latent-learning --world "$src/worlds/aliased-corridors.maze" --plugin ir-robot \
    --param place=off --param noise=0.05 --animats 1 --trials 2 --reward-trial 2 --max-steps 200 --no-plot --out ac
  head -1 "$tmp/out" | grep -q "mean steps per trial (the shortest route is unknown)$" ||
    fail "aliased world: $(head -1 "$tmp/out")"
  grep -q "0 steps\]\|%\]" "$tmp/out" && fail "a share of the shortest route is printed: $(head -3 "$tmp/out")"
}

# The bytes 0x01-0xff but '/' (which separates names), in a name of 254 bytes; and names that
# would be commands in gnuplot or bash if they were written unquoted, each beginning with what
# a language reads specially at the start (a pipe, a redirection, an option, a blank).
all_bytes() {
  local b
  for b in $(seq 1 255); do [ "$b" -ne 47 ] && printf "\\$(printf %03o "$b")"; done
}
hostile_names() {
  printf '%s\0' "|touch PWN1" "<touch PWN2" "-e x" \
    " \$(touch PWN3) \`touch PWN4\` !touch PWN5 '; !touch PWN6 #\"; system(\"touch PWN7\") #"
}
names=()
load_names() {
  local name
  names=("$(all_bytes)")
  while IFS= read -r -d '' name; do names+=("$name"); done < <(hostile_names)
}

itemgnuplot() {  # every .gp srse writes, in directories and of files of every byte
  mkdir -p "$tmp/g/elsewhere"
  cd "$tmp/g" || return
  load_names
  local i=0 name gp
  for name in "${names[@]}"; do
    i=$((i + 1))
    mkdir -p "$i"
    local base=${name:0:240}  # a file name of at most 255 bytes with its extension
    cp "$maze" "$i/$base.maze"  # its name is in the plot's title
    # An experiment's directory holds any byte (the script never names it).
    "$srse" experiment latent-learning --world "$i/$base.maze" --animats 1 --trials 2 --reward-trial 2 \
      --out "$i/$name" >/dev/null 2>"$tmp/err" || fail "experiment --out name $i: $(cat "$tmp/err")"
    [ -s "$i/$name/latent-learning.png" ] || fail "name $i: no experiment plot"
    # A trajectory's file name, which its .gp names, holds any byte but a newline; a name with a
    # newline is refused in one line before the run.
    case $base in
      *$'\n'*)
        expect 1 "a newline cannot be written into a gnuplot script" -- "$srse" run "$src/tests/metric-4.world" \
          --plugin "$build/tests/metric.so" --trials 1 -q --trajectory "$i/$base.csv"
        [ -e "$i/$base.csv" ] && fail "name $i: a refused trajectory was written"
        local one_line=${base//$'\n'/}
        "$srse" run "$src/tests/metric-4.world" --plugin "$build/tests/metric.so" --trials 1 -q \
          --trajectory "$i/$one_line.csv" >/dev/null 2>"$tmp/err" || fail "trajectory name $i: $(cat "$tmp/err")"
        [ -s "$i/$one_line.png" ] || fail "name $i: no trajectory plot" ;;
      *)
        "$srse" run "$src/tests/metric-4.world" --plugin "$build/tests/metric.so" --trials 1 -q \
          --trajectory "$i/$base.csv" >/dev/null 2>"$tmp/err" || fail "trajectory name $i: $(cat "$tmp/err")"
        [ -s "$i/$base.png" ] || fail "name $i: no trajectory plot" ;;
    esac
    no_pwn "srse writing the plots of name $i"
  done
  # A sweep into a directory of every byte, its axis values (world files whose names hold any
  # byte but a comma and a newline) in the plot's labels.
  local label
  label=$(all_bytes | tr -d ',\n')
  cp "$maze" "$tmp/g/w$label"
  cp "$maze" "$tmp/g/|touch PWN8"
  write_spec "$tmp/g/s.ini" "plugin = grid-maze" "[axes]" "world = w$label, |touch PWN8"
  "$srse" sweep "$tmp/g/s.ini" --out "sw/${names[0]}" >/dev/null 2>"$tmp/err" || fail "sweep into every byte: $(cat "$tmp/err")"
  [ -s "sw/${names[0]}/sweep.png" ] || fail "the sweep drew no plot"
  no_pwn "srse writing the sweep's plot"
  # Each script, run from elsewhere (and those of every byte from beside them too), touches
  # nothing but its own images.
  snapshot "$tmp/g" >"$tmp/before.lst"
  local n=0
  while IFS= read -r -d '' gp; do
    n=$((n + 1))
    (cd elsewhere && gnuplot "$gp" 2>"$tmp/err") || fail "gnuplot $gp (from elsewhere): $(cat "$tmp/err")"
    case $gp in
      "$tmp/g/1/"* | "$tmp/g/sw/"*)
        (cd "$(dirname "$gp")" && gnuplot "./$(basename "$gp")" 2>"$tmp/err") || fail "gnuplot beside $gp: $(cat "$tmp/err")" ;;
    esac
  done < <(find "$tmp/g" -name '*.gp' -print0)
  [ "$n" -ge 11 ] && ok "ran $n scripts" || fail "found only $n scripts to run"
  same_tree "redrawing every plot" "$tmp/g" "$tmp/before.lst"
  no_pwn "every saved .gp"
}

itemslurm() {  # the Slurm script of a spec, --out and working directory of every byte
  load_names
  local i=0 name wd
  for name in "${names[@]}"; do
    i=$((i + 1))
    wd="$tmp/sl/$i/$name"  # the working directory: #SBATCH --chdir and the job's cd
    mkdir -p "$wd"
    local spec="./${name:0:240}.ini"  # at most 255 bytes; ./ so that "-e" is no option
    write_spec "$wd/$spec" "world = $maze"
    (cd "$wd" && "$srse" sweep "$spec" --emit slurm --out "o$name") >"$tmp/sl/$i.sbatch" 2>"$tmp/err" ||
      { fail "name $i: emit: $(cat "$tmp/err")"; continue; }
    bash -n "$tmp/sl/$i.sbatch" || fail "name $i: the script does not parse"
    [ "$(grep -c '' "$tmp/sl/$i.sbatch")" -eq 10 ] || fail "name $i: the script is not one line per line: $(cat -A "$tmp/sl/$i.sbatch")"
    # Run where sbatch would be run: nothing appears but --out and its shard.
    snapshot "$tmp/sl" >"$tmp/before.lst"
    (cd "$tmp/sl" && SLURM_ARRAY_TASK_ID=0 bash "$i.sbatch" >/dev/null 2>"$tmp/err") || fail "name $i: the job failed: $(cat "$tmp/err")"
    snapshot "$tmp/sl" >"$tmp/after.lst"
    printf '%s\0' "$wd/o$name" "$wd/o$name/sweep-shard-0-of-1.csv" | LC_ALL=C sort -z >"$tmp/expected.lst"
    LC_ALL=C comm -z -13 "$tmp/before.lst" "$tmp/after.lst" >"$tmp/made.lst"
    LC_ALL=C comm -z -23 "$tmp/before.lst" "$tmp/after.lst" >"$tmp/gone.lst"
    cmp -s "$tmp/made.lst" "$tmp/expected.lst" && [ ! -s "$tmp/gone.lst" ] && ok "name $i: the job made --out and its shard only" ||
      fail "name $i: the job made $(tr '\0' '\n' <"$tmp/made.lst" | od -c | head -3) and removed $(tr '\0' '\n' <"$tmp/gone.lst")"
    no_pwn "the job script of name $i"
  done
}

case $item in
  5-*) item5 "${item#5-}" ;;
  *) "item$item" ;;
esac
echo "hardening3 $item: $fails failure(s)"
[ "$fails" -eq 0 ]
