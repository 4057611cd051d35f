#!/usr/bin/env bash
# Hostile inputs, paths and signals (one section per item of the hardening list; meson runs each
# as its own test, `hardening-N`). Usage: test_hardening.sh ITEM SRSE SOURCE-DIR BUILD-DIR
# Nothing here may ever touch a real device: device outputs are symbolic links to /dev/null
# made in a private directory, so a regression replaces the link, never /dev/null.
set -u
item=$1
srse=$2
src=$3
build=$4
maze=$src/worlds/latent-33.maze
. "$(dirname "$0")/cli_lib.sh"

# A checkpoint and a replay to read (and write over), made once.
make_files() {
  "$srse" run "$maze" --trials 2 --seed 3 -q --checkpoint "$tmp/base.srck" --record "$tmp/base.srr" \
    --stop-at 300 >/dev/null || fail "could not make the base checkpoint and replay"
}

# The nodes an output must never replace: a FIFO, a link to a character device, a directory.
make_nodes() {
  mkfifo "$tmp/fifo"
  ln -s /dev/null "$tmp/devlink"
  mkdir -p "$tmp/dir"
}
nodes_intact() {
  [ -p "$tmp/fifo" ] || fail "$1: the FIFO was replaced"
  [ -L "$tmp/devlink" ] && [ "$(readlink "$tmp/devlink")" = /dev/null ] || fail "$1: the link to /dev/null was replaced"
  [ -c /dev/null ] || fail "$1: /dev/null is no longer a character device"
  [ -d "$tmp/dir" ] || fail "$1: the directory was replaced"
}

item1() {  # an output path that exists and is not a regular file is refused before any work
  make_files
  make_nodes
  for node in fifo devlink dir; do
    local x=$tmp/$node
    expect 1 "--checkpoint $x: not a regular file" -- "$srse" run "$maze" --trials 2 --checkpoint "$x"
    [ -s "$tmp/out" ] && fail "run --checkpoint $node: work was done before the refusal"
    expect 1 "--record $x: not a regular file" -- "$srse" run "$maze" --trials 2 --record "$x"
    expect 1 "--record $x: not a regular file" -- "$srse" resume "$tmp/base.srck" --record "$x"
    : >"$tmp/empty.keys"
    expect 1 "--dump-screen $x: not a regular file" -- "$srse" view "$maze" --keys "$tmp/empty.keys" --dump-screen "$x"
    nodes_intact "$node"
  done
  # experiment: a result file in --out that is a FIFO or a device link.
  mkdir -p "$tmp/out1"
  mkfifo "$tmp/out1/latent-learning.csv"
  expect 1 "latent-learning.csv: not a regular file" -- "$srse" experiment latent-learning --world "$maze" \
    --animats 2 --trials 2 --reward-trial 2 --out "$tmp/out1"
  [ -p "$tmp/out1/latent-learning.csv" ] || fail "experiment replaced the FIFO"
  mkdir -p "$tmp/out2"
  ln -s /dev/null "$tmp/out2/latent-learning.png"
  expect 1 "latent-learning.png: not a regular file" -- "$srse" experiment latent-learning --world "$maze" \
    --animats 2 --trials 2 --reward-trial 2 --out "$tmp/out2"
  [ -L "$tmp/out2/latent-learning.png" ] || fail "experiment replaced the link to /dev/null"
  [ -e "$tmp/out2/latent-learning.csv" ] && fail "experiment wrote results although one output is refused"
  # The viewer's w and c write through the same writer: a status line, the node intact.
  printf 'space w type:%s enter\n' "$tmp/fifo" >"$tmp/w.keys"
  "$srse" view "$maze" --keys "$tmp/w.keys" >"$tmp/screen" 2>&1 || fail "viewer w: exited non-zero"
  grep -q "not a regular file" "$tmp/screen" || fail "viewer w onto a FIFO: no message on the screen"
  printf 'space c type:%s enter\n' "$tmp/devlink" >"$tmp/c.keys"
  "$srse" view "$maze" --keys "$tmp/c.keys" >"$tmp/screen" 2>&1 || fail "viewer c: exited non-zero"
  grep -q "not a regular file" "$tmp/screen" || fail "viewer c onto a device link: no message on the screen"
  nodes_intact viewer
  # A link to a regular file is written through: the link stays, its target gets the file.
  : >"$tmp/target.srck"
  ln -s target.srck "$tmp/link.srck"
  expect 0 "" -- "$srse" run "$maze" --trials 1 -q --checkpoint "$tmp/link.srck"
  [ -L "$tmp/link.srck" ] || fail "writing through a link replaced the link"
  "$srse" inspect "$tmp/target.srck" >/dev/null 2>&1 || fail "the link's target is not the checkpoint"
  # resume rewrites its checkpoint through the link too.
  expect 0 "" -- "$srse" resume "$tmp/link.srck" --trials 2 -q
  [ -L "$tmp/link.srck" ] || fail "resume replaced the link to its checkpoint"
  "$srse" inspect "$tmp/target.srck" | grep -q "trials done 2" || fail "resume did not update the link's target"
  # A dangling link names the file to create; the link stays.
  ln -s new-target.srck "$tmp/dangling.srck"
  expect 0 "" -- "$srse" run "$maze" --trials 1 -q --checkpoint "$tmp/dangling.srck"
  [ -L "$tmp/dangling.srck" ] && [ -f "$tmp/new-target.srck" ] || fail "a dangling link was replaced instead of written through"
}

item2() {  # a plugin name read from a file is a bare name, looked up in the plugin path only
  local evil=$build/tests/bad_marker.so marker=$tmp/marker
  export SRSE_TEST_MARKER=$marker
  [ -f "$evil" ] || { fail "no $evil"; return; }
  # The control: the marker plugin, loaded on purpose by name, does leave its marker.
  printf 'plugin: bad-marker\nname: m\n#S#\n#G#\n' >"$tmp/named.world"
  SRSE_PLUGIN_PATH=$build/tests "$srse" run "$tmp/named.world" >/dev/null 2>&1
  [ -e "$marker" ] || fail "control: the marker plugin leaves no marker when it is loaded"
  rm -f "$marker"
  # A world file naming a path.
  printf 'plugin: %s\nname: evil\n#S#\n#G#\n' "$evil" >"$tmp/evil.maze"
  expect 1 "must be a bare name" -- "$srse" run "$tmp/evil.maze"
  expect 1 "must be a bare name" -- "$srse" experiment latent-learning --world "$tmp/evil.maze" \
    --animats 1 --trials 1 --reward-trial 1 --out "$tmp/o"
  expect 1 "must be a bare name" -- "$srse" view "$tmp/evil.maze" --keys /dev/null
  printf 'plugin: ../tests/bad_marker\nname: evil\n' >"$tmp/rel.world"
  expect 1 "must be a bare name" -- "$srse" run "$tmp/rel.world"
  # Checkpoints and replays whose header names a path, with every checksum recomputed.
  make_files
  "$build/tests/rewrite_header" "$tmp/base.srck" "$tmp/evil.srck" plugin-name "$evil" || fail "rewrite_header"
  "$build/tests/rewrite_header" "$tmp/base.srr" "$tmp/evil.srr" plugin-name "$evil" || fail "rewrite_header"
  expect 1 "must be a bare name" -- "$srse" resume "$tmp/evil.srck"
  expect 1 "must be a bare name" -- "$srse" replay "$tmp/evil.srr" --verify
  expect 1 "must be a bare name" -- "$srse" view "$tmp/evil.srr" --keys /dev/null
  expect 1 "must be a bare name" -- "$srse" view "$tmp/evil.srck" --keys /dev/null
  [ -e "$marker" ] && fail "a plugin path read from a file was loaded (the marker exists)"
  # Only the command line may give a path.
  printf 'name: ok\n' >"$tmp/ok.world"
  SRSE_TEST_MARKER=$marker "$srse" run "$tmp/ok.world" --plugin "$evil" >/dev/null 2>&1
  [ -e "$marker" ] || fail "--plugin PATH on the command line was not loaded"
  unset SRSE_TEST_MARKER
}

item3() {  # a truncated or malformed .so is refused before dlopen, and listing goes on
  mkdir -p "$tmp/plugins"
  head -c 2000 "$build/plugins/grid_maze/grid_maze.so" >"$tmp/plugins/t.so"
  head -c 100000 "$build/plugins/grid_maze/grid_maze.so" >"$tmp/plugins/u.so"
  printf 'not an ELF file\n' >"$tmp/plugins/text.so"
  SRSE_PLUGIN_PATH=$tmp/plugins "$srse" worlds >"$tmp/out" 2>"$tmp/err"
  local code=$?
  [ "$code" -eq 1 ] || fail "srse worlds with broken plugins exited $code, expected 1"
  grep -q "t.so: truncated" "$tmp/err" || fail "srse worlds: no 'truncated' line for t.so: $(cat "$tmp/err")"
  grep -q "u.so: truncated" "$tmp/err" || fail "srse worlds: no 'truncated' line for u.so"
  grep -q "text.so: not a shared library" "$tmp/err" || fail "srse worlds: no line for text.so"
  [ "$(grep -c '^srse: ' "$tmp/err")" -eq 3 ] || fail "srse worlds: not one line per broken plugin: $(cat "$tmp/err")"
  grep -q '^grid-maze ' "$tmp/out" || fail "srse worlds stopped listing the good plugins"
  expect 1 "t.so: truncated" -- "$srse" run "$maze" --plugin "$tmp/plugins/t.so"
  expect 1 "u.so: truncated" -- "$srse" run "$maze" --plugin "$tmp/plugins/u.so"
  [ -f "$build/tests/bad_marker.so" ] && cp "$build/tests/bad_marker.so" "$tmp/plugins/m.so"
  printf '\x02' | dd of="$tmp/plugins/m.so" bs=1 seek=16 conv=notrunc 2>/dev/null  # e_type: ET_EXEC
  expect 1 "not a shared library (ELF type 2)" -- "$srse" run "$maze" --plugin "$tmp/plugins/m.so"
  expect 1 "t.so: truncated" -- "$srse" experiment latent-learning --world "$maze" --plugin "$tmp/plugins/t.so" \
    --animats 1 --trials 1 --reward-trial 1 --out "$tmp/e"
  expect 1 "t.so: truncated" -- "$srse" view "$maze" --plugin "$tmp/plugins/t.so" --keys /dev/null
  # Files name their plugin by name: a truncated grid_maze.so first in the search path is
  # refused by resume, replay and view alike.
  make_files
  mkdir -p "$tmp/first"
  head -c 2000 "$build/plugins/grid_maze/grid_maze.so" >"$tmp/first/grid_maze.so"
  export SRSE_PLUGIN_PATH=$tmp/first
  expect 1 "grid_maze.so: truncated" -- "$srse" resume "$tmp/base.srck"
  expect 1 "grid_maze.so: truncated" -- "$srse" replay "$tmp/base.srr" --verify
  expect 1 "grid_maze.so: truncated" -- "$srse" view "$tmp/base.srr" --keys /dev/null
  expect 1 "grid_maze.so: truncated" -- "$srse" run "$maze"
  unset SRSE_PLUGIN_PATH
}

item4() {  # an output onto an input, or onto another output, is refused
  make_files
  cp "$maze" "$tmp/w.maze"
  ln "$tmp/w.maze" "$tmp/hard.maze"
  ln -s w.maze "$tmp/soft.maze"
  cp "$tmp/w.maze" "$tmp/w.orig"
  for same in "$tmp/w.maze" "$tmp/hard.maze" "$tmp/soft.maze" "$tmp/./x/../w.maze"; do
    mkdir -p "$tmp/x"
    expect 1 "is the same file as the world file" -- "$srse" run "$tmp/w.maze" --checkpoint "$same"
    expect 1 "is the same file as the world file" -- "$srse" run "$tmp/w.maze" --record "$same"
  done
  cmp -s "$tmp/w.maze" "$tmp/w.orig" || fail "the world file was overwritten"
  expect 1 "--record $tmp/./a.srck: is the same file as --checkpoint $tmp/a.srck" -- \
    "$srse" run "$tmp/w.maze" --checkpoint "$tmp/a.srck" --record "$tmp/./a.srck"
  cp "$tmp/base.srck" "$tmp/keep.srck"
  expect 1 "--record $tmp/base.srck: is the same file as the checkpoint" -- "$srse" resume "$tmp/base.srck" --record "$tmp/base.srck"
  cmp -s "$tmp/base.srck" "$tmp/keep.srck" || fail "resume --record replaced the checkpoint"
  expect 1 "is the same file as the world file" -- "$srse" resume "$tmp/base.srck" --world "$maze" --record "$maze"
  expect 1 "is the same file as" -- "$srse" view "$tmp/base.srr" --keys /dev/null --dump-screen "$tmp/base.srr"
  expect 1 "is the same file as" -- "$srse" view "$tmp/w.maze" --keys /dev/null --dump-screen "$tmp/soft.maze"
  printf 'k' >"$tmp/k.keys"
  expect 1 "is the same file as" -- "$srse" view "$tmp/w.maze" --keys "$tmp/k.keys" --dump-screen "$tmp/k.keys"
  mkdir -p "$tmp/res"
  cp "$maze" "$tmp/res/latent-learning.dat"
  expect 1 "is the same file as --world" -- "$srse" experiment latent-learning --plugin grid-maze \
    --world "$tmp/res/latent-learning.dat" --animats 1 --trials 1 --reward-trial 1 --out "$tmp/res"
  cmp -s "$tmp/res/latent-learning.dat" "$maze" || fail "experiment overwrote its world file"
  # The viewer's w onto the replay it shows.
  cp "$tmp/base.srr" "$tmp/keep.srr"
  printf 'w type:%s enter\n' "$tmp/base.srr" >"$tmp/w.keys"
  "$srse" view "$tmp/base.srr" --keys "$tmp/w.keys" >"$tmp/screen" 2>&1
  grep -q "is the same file as" "$tmp/screen" || fail "viewer w onto its own replay: no refusal on the screen"
  cmp -s "$tmp/base.srr" "$tmp/keep.srr" || fail "the viewer overwrote the replay it shows"
  # The world file a replay or checkpoint names, or --world, and a plugin given by path.
  (cd "$tmp" && "$srse" run w.maze --trials 2 -q --record rel.srr --checkpoint rel.srck --stop-at 300 >/dev/null)
  for viewed in rel.srr rel.srck; do
    (cd "$tmp" && expect 1 "is the same file as the world file" -- "$srse" view "$viewed" --keys /dev/null --dump-screen w.maze)
    (cd "$tmp" && expect 1 "is the same file as the world file" -- "$srse" view "$viewed" --world hard.maze --keys /dev/null --dump-screen w.maze)
  done
  cmp -s "$tmp/w.maze" "$tmp/w.orig" || fail "a screen dump overwrote the world file"
  cp "$build/plugins/grid_maze/grid_maze.so" "$tmp/p.so"
  cp "$tmp/p.so" "$tmp/p.orig"
  expect 1 "is the same file as --plugin" -- "$srse" view "$tmp/w.maze" --plugin "$tmp/p.so" --keys /dev/null --dump-screen "$tmp/p.so"
  cmp -s "$tmp/p.so" "$tmp/p.orig" || fail "a screen dump overwrote the plugin"
  # w and c onto the key script or onto the screen dump.
  printf 'space c type:%s enter\n' "$tmp/keys" >"$tmp/keys"
  cp "$tmp/keys" "$tmp/keys.orig"
  "$srse" view "$tmp/w.maze" --keys "$tmp/keys" >"$tmp/screen" 2>&1
  grep -q "is the same file as --keys" "$tmp/screen" || fail "c onto the key script: no refusal on the screen"
  cmp -s "$tmp/keys" "$tmp/keys.orig" || fail "c overwrote the key script"
  printf 'w type:%s enter\n' "$tmp/scr" >"$tmp/k2"
  "$srse" view "$tmp/base.srr" --keys "$tmp/k2" --dump-screen "$tmp/scr" 2>&1
  grep -q "is the same file as --dump-screen" "$tmp/scr" || fail "w onto the --dump-screen file: no refusal on the screen"
}

item5() {  # a write error on standard output is an error
  make_files
  local cmd
  while IFS= read -r cmd; do
    # shellcheck disable=SC2086
    eval "\"$srse\" $cmd" >/dev/full 2>"$tmp/err"
    local code=$?
    [ "$code" -eq 1 ] || fail "srse $cmd >/dev/full exited $code, expected 1"
    grep -qx "srse: standard output: No space left on device" "$tmp/err" || fail "srse $cmd >/dev/full: $(cat "$tmp/err")"
  done <<EOF
inspect "$tmp/base.srr" --json
inspect "$tmp/base.srck"
run "$maze" --trials 2
worlds
--help
--version
run --help
replay "$tmp/base.srr" --verify
resume "$tmp/base.srck" --trials 2
experiment latent-learning --world "$maze" --animats 2 --trials 2 --reward-trial 2 --no-plot --out "$tmp/e"
view --list-keys
EOF
}

item6() {  # SIGXFSZ, SIGINT and SIGTERM: no silent death, no temporaries, --out old or complete
  make_files
  cp "$tmp/base.srck" "$tmp/good.srck"
  (ulimit -f 4; "$srse" run "$maze" --trials 2 -q --checkpoint "$tmp/good.srck" >"$tmp/out" 2>"$tmp/err")
  local code=$?
  [ "$code" -eq 1 ] || fail "a checkpoint over the file-size limit: exit $code, expected 1"
  grep -q "^srse: .*good.srck: write failed: File too large" "$tmp/err" || fail "no EFBIG message: $(cat "$tmp/err")"
  cmp -s "$tmp/good.srck" "$tmp/base.srck" || fail "the previous checkpoint was damaged"
  ls "$tmp" | grep -q '\.tmp\.' && fail "a temporary was left: $(ls "$tmp")"
  (ulimit -f 4; "$srse" run "$maze" --trials 3 -q --record "$tmp/big.srr" >"$tmp/out" 2>"$tmp/err")
  grep -q "big.srr: write failed: File too large" "$tmp/err" || fail "--record over the limit: $(cat "$tmp/err")"
  [ -e "$tmp/big.srr" ] && fail "a torn replay was left"

  # SIGINT while gnuplot runs: a stand-in gnuplot notes its pid and waits. srse must stop it,
  # leave no temporary, and leave --out as it was. Job control on: a background job of a
  # script would otherwise start with SIGINT ignored (and srse keeps an ignored SIGINT ignored).
  set -m
  mkdir -p "$tmp/bin" "$tmp/res"
  printf '#!/bin/sh\necho $$ >"%s/gnuplot.pid"\nexec sleep 60\n' "$tmp" >"$tmp/bin/gnuplot"
  chmod +x "$tmp/bin/gnuplot"
  "$srse" experiment latent-learning --world "$maze" --animats 2 --trials 2 --reward-trial 2 --out "$tmp/res" >/dev/null 2>&1 \
    || fail "the first experiment failed"
  cp -r "$tmp/res" "$tmp/res.before"
  PATH=$tmp/bin:$PATH "$srse" experiment latent-learning --world "$maze" --animats 3 --trials 3 --reward-trial 2 \
    --out "$tmp/res" >/dev/null 2>"$tmp/err" &
  local pid=$!
  for _ in $(seq 100); do [ -s "$tmp/gnuplot.pid" ] && break; sleep 0.1; done
  [ -s "$tmp/gnuplot.pid" ] || fail "the stand-in gnuplot never started"
  kill -INT "$pid"
  wait "$pid"
  code=$?
  [ "$code" -eq 130 ] || fail "SIGINT during the plot: exit $code, expected 130"
  grep -qx "srse: interrupted by SIGINT" "$tmp/err" || fail "SIGINT: message '$(cat "$tmp/err")'"
  kill -0 "$(cat "$tmp/gnuplot.pid")" 2>/dev/null && fail "gnuplot still runs after srse was interrupted"
  ls -A "$tmp/res" | grep -q 'tmp\|probe' && fail "temporaries left in --out: $(ls -A "$tmp/res")"
  diff -r "$tmp/res.before" "$tmp/res" >/dev/null || fail "--out changed although the experiment was interrupted"

  # SIGTERM while the animats run (a run long enough to be caught in the middle).
  "$srse" experiment latent-learning --world "$maze" --animats 3000 --trials 20 --agent all --jobs 2 \
    --out "$tmp/res" >/dev/null 2>"$tmp/err" &
  pid=$!
  sleep 0.5
  kill -TERM "$pid"
  wait "$pid"
  code=$?
  [ "$code" -eq 143 ] || fail "SIGTERM during the runs: exit $code, expected 143"
  diff -r "$tmp/res.before" "$tmp/res" >/dev/null || fail "--out changed after SIGTERM"
  ls -A "$tmp/res" | grep -q 'tmp\|probe' && fail "temporaries left in --out after SIGTERM"
  set +m
  # Without interruption --out holds the complete new set: every file changed together.
  "$srse" experiment latent-learning --world "$maze" --animats 3 --trials 3 --reward-trial 2 --out "$tmp/res" >/dev/null 2>&1
  for f in csv dat gp png svg; do
    cmp -s "$tmp/res/latent-learning.$f" "$tmp/res.before/latent-learning.$f" && [ "$f" != gp ] && fail "$f was not rewritten"
  done
  return 0
}

item7() {  # outputs are checked before the work
  printf 'x' >"$tmp/a-file"
  expect 1 "--out /proc/x" -- "$srse" experiment latent-learning --world "$maze" --out /proc/x
  [ -s "$tmp/out" ] && fail "experiment --out /proc/x: the runs were done first"
  expect 1 "--out $tmp/a-file" -- "$srse" experiment latent-learning --world "$maze" --out "$tmp/a-file"
  [ -s "$tmp/out" ] && fail "experiment --out FILE: the runs were done first"
  mkdir -p "$tmp/ro"
  if [ "$(id -u)" -ne 0 ]; then
    chmod 555 "$tmp/ro"
    expect 1 "cannot write in it" -- "$srse" experiment latent-learning --world "$maze" --out "$tmp/ro"
  fi
  expect 2 "--out: must not be empty" -- "$srse" experiment latent-learning --out ''
  expect 2 "--checkpoint: must not be empty" -- "$srse" run "$maze" --checkpoint ''
  expect 2 "--record: must not be empty" -- "$srse" run "$maze" --record ''
  expect 2 "--record: must not be empty" -- "$srse" resume x.srck --record ''
  expect 2 "--dump-screen: must not be empty" -- "$srse" view "$maze" --keys /dev/null --dump-screen ''
  expect 1 "no such directory" -- "$srse" run "$maze" --checkpoint "$tmp/none/x.srck"
  [ -s "$tmp/out" ] && fail "run --checkpoint in a missing directory: the run was done first"
  expect 1 "no such directory" -- "$srse" run "$maze" --record "$tmp/none/x.srr"
  ln -s /nonexistent/zzz "$tmp/dangling-out"
  expect 1 "--out $tmp/dangling-out: cannot create directory" -- "$srse" experiment latent-learning \
    --world "$maze" --animats 2 --trials 2 --reward-trial 2 --no-plot --out "$tmp/dangling-out"
  [ -s "$tmp/out" ] && fail "experiment --out DANGLING-LINK: the runs were done first"
  # No gnuplot on the PATH: said before the runs, not after.
  expect 1 "plot: gnuplot: not found in PATH" -- env PATH=/nonexistent "$srse" experiment latent-learning \
    --world "$maze" --animats 2 --trials 2 --reward-trial 2 --out "$tmp/np"
  [ -s "$tmp/out" ] && fail "experiment without gnuplot: the runs were done first"
  # A gnuplot that fails: its first message in the one line, the numbers written, no images.
  mkdir -p "$tmp/bin"
  printf '#!/bin/sh\necho "Warning: something minor" >&2\necho "gp: cannot draw today" >&2\nexit 1\n' >"$tmp/bin/gnuplot"
  chmod +x "$tmp/bin/gnuplot"
  expect 1 "gnuplot failed on $tmp/gp/latent-learning.gp: Warning: something minor; wrote" -- \
    env PATH="$tmp/bin:$PATH" "$srse" experiment latent-learning --world "$maze" --animats 2 --trials 2 --reward-trial 2 --out "$tmp/gp"
  for f in csv dat gp; do [ -s "$tmp/gp/latent-learning.$f" ] || fail "a failed plot lost latent-learning.$f"; done
  [ -e "$tmp/gp/latent-learning.png" ] && fail "a failed plot left an image"
  return 0
}

item8() {  # messages in the house form
  expect 2 "--animats: must be in 1..100000" -- "$srse" experiment latent-learning --animats 4294967295
  expect 2 "--animats x --trials: at most" -- "$srse" experiment latent-learning --animats 100000 --trials 1000
  expect 2 "--trials: must be in 1..1000000000" -- "$srse" run "$maze" --trials 99999999999
  expect 2 "--reward-trial: 11 (its default) must be in 1..5 (--trials)" -- "$srse" experiment latent-learning --trials 5
  expect 2 "--trials: must be in 1..1000000000" -- "$srse" view "$maze" --trials 99999999999 --keys /dev/null
  expect 2 "--max-steps: must be in 1..1000000000" -- "$srse" view "$maze" --max-steps 0 --keys /dev/null
  expect 2 "--planning-steps: must be in 0..100000" -- "$srse" experiment latent-learning --planning-steps 4294967295
  printf '\xef\xbb\xbfname: bom\n#S#\n#G#\n' >"$tmp/bom.maze"
  expect 1 "bom.maze:1:1: the file starts with a UTF-8 byte-order mark" -- "$srse" run "$tmp/bom.maze"
  # A world read from a pipe: read once, the same run as from the file.
  "$srse" run "$maze" --trials 3 --seed 2 | tail -1 >"$tmp/from-file"
  cat "$maze" | "$srse" run /dev/stdin --trials 3 --seed 2 >"$tmp/pipe.out" 2>"$tmp/err" \
    || fail "run /dev/stdin: $(cat "$tmp/err")"
  tail -1 "$tmp/pipe.out" | cmp -s - "$tmp/from-file" || fail "a world from a pipe runs differently from the file"
  "$srse" run /dev/stdin --trials 2 --seed 2 --checkpoint "$tmp/pipe.srck" -q <"$maze" >/dev/null 2>"$tmp/err" \
    || fail "checkpoint of a world from a pipe: $(cat "$tmp/err")"
  "$srse" resume "$tmp/pipe.srck" --world "$maze" --trials 3 -q >/dev/null 2>"$tmp/err" \
    || fail "a checkpoint of a piped world does not resume with the same file: $(cat "$tmp/err")"
  printf 'name: c\n' >"$tmp/c.world"
  expect 1 "plugin bad-corridor: agent step 3: act(): the robot fell over" -- \
    "$srse" run "$tmp/c.world" --plugin "$build/tests/bad_throws_in_act.so"
  expect 1 "plugin bad-corridor: agent step 3: observe() reported token 7, but the world declares 3 tokens" -- \
    "$srse" run "$tmp/c.world" --plugin "$build/tests/bad_unknown_token.so"
  expect 1 "plugin bad-corridor: agent step 3: act(): the robot fell over" -- \
    "$srse" experiment latent-learning --world "$tmp/c.world" --plugin "$build/tests/bad_throws_in_act.so" \
    --animats 1 --trials 1 --reward-trial 1 --max-steps 10 --out "$tmp/e"
  for agent in q dyna-q; do  # the baselines go through the same checks
    expect 1 "plugin bad-corridor: agent step 3: observe() reported token 7" -- \
      "$srse" experiment latent-learning --world "$tmp/c.world" --plugin "$build/tests/bad_unknown_token.so" \
      --agent $agent --animats 1 --trials 1 --reward-trial 1 --max-steps 10 --no-plot --out "$tmp/e"
  done
  # A mask (legal_responses) that breaks the contract: one line naming the call, for every agent.
  local mask_range="plugin bad-corridor: agent step 4: legal_responses() listed response 5, but the world declares 2 responses"
  local mask_empty="plugin bad-corridor: agent step 4: legal_responses() listed no response, but the trial is not over"
  expect 1 "$mask_range" -- "$srse" run "$tmp/c.world" --plugin "$build/tests/bad_mask_out_of_range.so"
  expect 1 "$mask_empty" -- "$srse" run "$tmp/c.world" --plugin "$build/tests/bad_mask_empty.so"
  for agent in srse q dyna-q; do
    expect 1 "$mask_range" -- "$srse" experiment latent-learning --world "$tmp/c.world" \
      --plugin "$build/tests/bad_mask_out_of_range.so" --agent $agent --animats 1 --trials 1 \
      --reward-trial 1 --max-steps 10 --no-plot --out "$tmp/e"
    expect 1 "$mask_empty" -- "$srse" experiment latent-learning --world "$tmp/c.world" \
      --plugin "$build/tests/bad_mask_empty.so" --agent $agent --animats 1 --trials 1 \
      --reward-trial 1 --max-steps 10 --no-plot --out "$tmp/e"
    # Counters (read at the end of every trial) that name one counter twice: the same one line
    # (the step is the agent's own count at the trial's end).
    expect 1 "counters() reported counter 'acts' twice (names must be unique)" -- \
      "$srse" experiment latent-learning --world "$tmp/c.world" --plugin "$build/tests/bad_counters_twice.so" \
      --agent $agent --animats 1 --trials 1 --reward-trial 1 --max-steps 10 --no-plot --out "$tmp/e"
  done
  # A failing command whose output also fails says one thing: its own error.
  "$srse" run "$tmp/c.world" --plugin "$build/tests/bad_throws_in_act.so" >/dev/full 2>"$tmp/err"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "a failing run to /dev/full printed: $(cat "$tmp/err")"
}

item9() {  # the viewer (its keys, layout and seeks are in tests/test_view.sh): plugin failures
  printf 'name: c\n' >"$tmp/c.world"
  printf 'g type:100 enter\n' >"$tmp/g.keys"
  "$srse" view "$tmp/c.world" --plugin "$build/tests/bad_throws_in_act.so" --keys "$tmp/g.keys" --size 200x30 >"$tmp/screen" 2>"$tmp/err" \
    || fail "view with a failing plugin exited non-zero: $(cat "$tmp/err")"
  grep -q "plugin bad-corridor: agent step 3: act(): the robot fell over" "$tmp/screen" \
    || fail "a plugin failure during g is not shown: $(tail -3 "$tmp/screen")"
  grep -q "seeking step" "$tmp/screen" && fail "the seek goes on after the plugin failed"
  printf 'g type:100 enter space space b\n' >"$tmp/g2.keys"
  "$srse" view "$tmp/c.world" --plugin "$build/tests/bad_throws_in_act.so" --keys "$tmp/g2.keys" >"$tmp/screen" 2>"$tmp/err" \
    || fail "stepping after a plugin failure: $(cat "$tmp/err")"
  # The viewer numbers steps as the model does (srse-view(1), DESCRIPTION): the act() of agent step 3
  # failed at the viewer's step 2, and one step back is step 1.
  grep -q " step 1 | .* | event 2/3 " "$tmp/screen" || fail "after the failure the viewer cannot step back: $(tail -1 "$tmp/screen")"
  # render() goes through the host's checks as every other call: a throw is one line naming the
  # plugin, the agent step and the call (the trial begins, a response is taken and the map is
  # drawn at agent step 2).
  printf 'space space\n' >"$tmp/s.keys"
  expect 1 "srse: plugin bad-corridor: agent step 2: render(): the map is missing" -- \
    "$srse" view "$tmp/c.world" --plugin "$build/tests/bad_render_throws.so" --keys "$tmp/s.keys"
}

item10() {  # the documentation agrees with the behaviour
  # Man pages: no word (and so no option name) is hyphenated across lines.
  for page in "$src"/man/*.[157]; do
    groff -man -Tutf8 -rLL=72n "$page" 2>/dev/null | grep -q '‐$' && fail "$(basename "$page") hyphenates across lines"
    head -1 "$page" | grep -qx '.nr HY 0' || fail "$(basename "$page") does not turn hyphenation off first"
  done
  grep -q 'srse-view(1)' "$src/README.md" || fail "the README's man page list omits srse-view(1)"
  # replay --world, and a message that says it exists.
  make_files
  mkdir -p "$tmp/elsewhere"
  (cd "$src" && "$srse" run worlds/latent-33.maze --trials 1 -q --record "$tmp/rel.srr" >/dev/null) || fail "relative record"
  (cd "$tmp/elsewhere" && "$srse" replay "$tmp/rel.srr" --verify >"$tmp/out" 2>"$tmp/err")
  [ $? -eq 1 ] && grep -q "give --world FILE" "$tmp/err" || fail "replay from elsewhere does not mention --world: $(cat "$tmp/err")"
  (cd "$tmp/elsewhere" && "$srse" replay "$tmp/rel.srr" --verify --world "$maze" >"$tmp/out" 2>"$tmp/err") \
    || fail "replay --world: $(cat "$tmp/err")"
  # resume --record of a checkpoint after the last trial: the message says so.
  "$srse" run "$maze" --trials 2 -q --checkpoint "$tmp/done.srck" >/dev/null
  "$srse" resume "$tmp/done.srck" --record "$tmp/none.srr" >/dev/null 2>"$tmp/err"
  grep -q "nothing recorded: no trial was left to run (2 of 2 trials were done)" "$tmp/err" \
    || fail "resume --record after the last trial: $(cat "$tmp/err")"
  # resume --record mid-trial records the rest of that trial, as srse-resume(1) says.
  "$srse" resume "$tmp/base.srck" --trials 1 --record "$tmp/rest.srr" >/dev/null 2>&1 || fail "resume --record mid-trial"
  "$srse" inspect "$tmp/rest.srr" --json | grep -q '"events": [1-9]' || fail "the rest of the trial in progress was not recorded"
  grep -q "is not recorded" "$src/man/srse-resume.1" && fail "srse-resume(1) still says the trial in progress is not recorded"
  grep -q "middle of the trial" "$src/man/srse-resume.1" || fail "srse-resume(1) does not say a mid-trial recording starts mid-trial"
}

item11() {  # the installed binary never searches the build tree
  "$srse" worlds --path >"$tmp/inside" 2>&1
  grep -q "build tree" "$tmp/inside" || fail "the uninstalled srse does not search (or show) the build tree: $(cat "$tmp/inside")"
  cp "$srse" "$tmp/srse-installed"
  "$tmp/srse-installed" worlds --path >"$tmp/outside" 2>&1
  grep -qF "$build" "$tmp/outside" && fail "a binary outside the build tree searches it: $(cat "$tmp/outside")"
  grep -q "^# searched: .* (install directory)" "$tmp/outside" || fail "worlds --path does not show the install directory: $(cat "$tmp/outside")"
  SRSE_PLUGIN_PATH=$build/plugins/grid_maze "$tmp/srse-installed" worlds --path >"$tmp/env" 2>&1
  head -1 "$tmp/env" | grep -q "(SRSE_PLUGIN_PATH)" || fail "SRSE_PLUGIN_PATH is not searched first: $(cat "$tmp/env")"
}

"item$item"
echo "hardening $item: $fails failure(s)"
[ "$fails" -eq 0 ]
