#!/usr/bin/env bash
# srse view: headless screen dumps against goldens (tig's style: a key script, a screen dump at
# a fixed size), an operator session recorded and verified, errors, and one real terminal in
# tmux. Run from the source root (the shipped replay names its world relative to it).
set -u
srse=$1
src=$2
cd "$src" || exit 1
tmp=$(mktemp -d)
export TMUX_TMPDIR=$tmp  # our own tmux server: never touch the user's
# The server first: it lives in $tmp, and removing that first would leave it running.
trap 'tmux kill-server 2>/dev/null; rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# view FILE KEYS [SIZE [options]]: the screen after a key script (given as text), on stdout.
view() {
  local file=$1 keys=$2 size=${3:-100x30}
  shift 2; [ $# -gt 0 ] && shift
  printf '%s\n' "$keys" >"$tmp/view.keys"
  "$srse" view "$file" "$@" --keys "$tmp/view.keys" --size "$size"
}

# Goldens: the screen after a key script at a fixed size (NAME:KEYS:FILE:SIZE[:OPTIONS]; the
# golden is tests/view/NAME.golden, the script tests/view/KEYS.keys). To update one on purpose:
#   srse view FILE OPTIONS --keys tests/view/KEYS.keys --size SIZE --dump-screen tests/view/NAME.golden
# and read the new screen before committing it.
manage="--goal end --differentiation on"
for case in replay-steps:replay-steps:replays/valenced.srr:100x30 \
            replay-steps-80x24:replay-steps:replays/valenced.srr:80x24 \
            replay-end:replay-end:replays/valenced.srr:100x30 \
            replay-end-80x24:replay-end:replays/valenced.srr:80x24 \
            help:help:replays/valenced.srr:100x30 \
            help-80x24:help:replays/valenced.srr:80x24 \
            help-end-80x24:help-end:replays/valenced.srr:80x24 \
            browser:browser:replays/valenced.srr:100x30 \
            browser-80x24:browser:replays/valenced.srr:80x24 \
            operator:operator:worlds/latent-33.maze:100x30 \
            operator-80x24:operator:worlds/latent-33.maze:80x24 \
            tmaze:tmaze:worlds/tolman-honzik-14.tmaze:100x30 \
            tmaze-80x24:tmaze:worlds/tolman-honzik-14.tmaze:80x24 \
            predictions:predictions:worlds/latent-33.maze:100x30 \
            predictions-80x24:predictions:worlds/latent-33.maze:80x24 \
            browser-ends:browser-ends:worlds/latent-33.maze:100x30 \
            "robot:robot:worlds/latent-33.maze:100x30:--plugin ir-robot" \
            "robot-80x24:robot:worlds/latent-33.maze:80x24:--plugin ir-robot" \
            "manage-events:manage-events:worlds/aliased-corridors.maze:100x30:$manage" \
            "manage-reliable:manage-reliable:worlds/aliased-corridors.maze:100x30:$manage" \
            "manage-partial:manage-partial:worlds/aliased-corridors.maze:100x30:$manage"; do
  IFS=: read -r name keys file size options <<<"$case"
  # shellcheck disable=SC2086
  if ! "$srse" view "$file" $options --keys "tests/view/$keys.keys" --dump-screen "$tmp/$name.txt" --size "$size" 2>"$tmp/err"; then
    fail "view $name: $(cat "$tmp/err")"; continue
  fi
  diff -u "tests/view/$name.golden" "$tmp/$name.txt" >"$tmp/diff" || { fail "screen $name differs:"; cat "$tmp/diff"; }
done
# ... and with the robot near the top, where the map panel's window leaves out the rows under
# the map, the sensor panel is drawn inside the window (Overlay::view_*), not lost below it.
printf 'g type:99 enter tick:5\n' >"$tmp/top.keys"
"$srse" view worlds/latent-33.maze --plugin ir-robot --keys "$tmp/top.keys" --dump-screen "$tmp/top.txt" --size 100x30 ||
  fail "view robot at step 100"
sed -n 2p "$tmp/top.txt" | grep -q "world: latent-33 -*+" || { fail "robot at step 100: the window is not at the top"; cat "$tmp/top.txt"; }
awk 'NR > 2 && /^\+/ { exit } NR > 2 { print }' "$tmp/top.txt" | grep -q "IR cm: 0 front" ||
  { fail "robot at step 100: no sensor panel in the map panel"; cat "$tmp/top.txt"; }
# The class filter (C) lists one class only, fewer than all, and says so in the title; checked
# on the screens just drawn (not the goldens), so a filter that did nothing fails here too.
# class_rows SCREEN: the class cell of each row of the large browser, found under its header.
class_rows() {
  awk 'NR == 3 { at = index($0, " class ") + 1 } NR > 3 && at > 1 && /^\|[ 0-9]*[0-9] / {
         split(substr($0, at), cell, " "); print cell[1] }' "$1"
}
for c in reliable:manage-reliable partial:manage-partial; do
  class=${c%%:*} screen=$tmp/${c#*:}.txt
  [ -s "$screen" ] || continue  # its view failed above
  rows=$(class_rows "$screen" | wc -l)
  others=$(class_rows "$screen" | grep -cvx "$class")
  matched=$(sed -n '2s/.* of \([0-9]*\),.*/\1/p' "$screen")
  live=$(tail -1 "$screen" | sed -n 's/.*| hyp\(otheses\)\{0,1\} \([0-9]*\) |.*/\2/p')
  { [ "$rows" -gt 0 ] && [ "$others" -eq 0 ] && sed -n 2p "$screen" | grep -q "^+- $class hypotheses " &&
    [ -n "$matched" ] && [ -n "$live" ] && [ "$matched" -lt "$live" ]; } ||
    { fail "C ($class): $rows rows, $others of another class, $matched of $live match"; cat "$screen"; }
done
# The reliable screen shows a hypothesis made by differentiation: its parent and what it adds.
grep -qE '^\|[ 0-9]+ .* reliable .* [0-9]+ walls:[-NESW]+@-[0-9]+ *\|$' "$tmp/manage-reliable.txt" ||
  fail "manage-reliable: no differentiated hypothesis with its parent and added token"
# ... and the events screen the competitor made at that step and the totals.
grep -qE '^\|.*\|\|[0-9]+ from [0-9]+ \+walls:' "$tmp/manage-events.txt" &&
  tail -1 "$tmp/manage-events.txt" | grep -qE '\| diff [1-9][0-9]* disc [0-9]+ evict [0-9]+ \|' ||
  { fail "manage-events: no differentiation event or no totals"; cat "$tmp/manage-events.txt"; }

# At the documented minimum size no number or word is cut: the path's Pv and the goal's reward.
for size in 80x24 100x30; do
  "$srse" view replays/valenced.srr --keys tests/view/replay-steps.keys --size $size >"$tmp/fit.txt"
  grep -q " 6\.016 " "$tmp/fit.txt" && grep -q " 1\.016 " "$tmp/fit.txt" && grep -q "p=1 reward " "$tmp/fit.txt" ||
    { fail "a field is cut at $size"; cat "$tmp/fit.txt"; }
done

# An operator session written from the viewer replays exactly.
printf 'space o 1 1 1 3 3 G type:loc:10,5 enter o space space space w type:%s enter q\n' "$tmp/op.srr" >"$tmp/op.keys"
"$srse" view worlds/latent-33.maze --seed 3 --keys "$tmp/op.keys" --dump-screen "$tmp/op.txt" || fail "operator session"
grep -q "wrote $tmp/op.srr" "$tmp/op.txt" || fail "the viewer did not say it wrote the replay"
"$srse" replay "$tmp/op.srr" --verify >"$tmp/out" 2>&1 || { fail "operator session does not verify"; cat "$tmp/out"; }
grep -q "every hash matches" "$tmp/out" || fail "no verification line"
"$srse" inspect "$tmp/op.srr" --json | grep -q '"events": 1[0-9]' || fail "the replay does not hold the session's events"

# Removing a goal is not satisfying it, even when its sign is active (the robot's own place).
printf 'space G type:10,5 enter x\n' >"$tmp/rm.keys"
"$srse" view worlds/latent-33.maze --keys "$tmp/rm.keys" >"$tmp/rm.txt"
grep -q "satisfied" "$tmp/rm.txt" && { fail "a goal removed with x is shown as satisfied"; head -20 "$tmp/rm.txt"; }
grep -q "(none: exploring)" "$tmp/rm.txt" || fail "x did not remove the goal"
# ...while a goal reached is (the valenced trial's last step).
grep -q "satisfied: loc:1,5" tests/view/replay-end.golden || fail "replay-end.golden lost its satisfied goal"

# A checkpoint written from the viewer resumes.
printf 'space space space c type:%s enter q\n' "$tmp/v.srck" >"$tmp/ck.keys"
"$srse" view worlds/latent-33.maze --keys "$tmp/ck.keys" --dump-screen "$tmp/ck.txt" || fail "checkpoint from the viewer"
"$srse" inspect "$tmp/v.srck" | grep -q "agent step 3" || fail "the viewer's checkpoint is not at step 3"

# A map larger than its panel follows the robot: a 60x60 maze starting near its bottom right.
# An open square maze of N cells a side, walled round, start near its bottom right, end at the
# top left: square_maze NAME N.
square_maze() {
  local last=$(($2 - 1)) start=$(($2 - 3)) r c line
  echo "name: $1"
  for r in $(seq 0 $last); do
    line=""
    for c in $(seq 0 $last); do
      if [ "$r" -eq 0 ] || [ "$r" -eq $last ] || [ "$c" -eq 0 ] || [ "$c" -eq $last ]; then line+="#"
      elif [ "$r" -eq $start ] && [ "$c" -eq $start ]; then line+="S"
      elif [ "$r" -eq 1 ] && [ "$c" -eq 1 ]; then line+="G"
      else line+="."; fi
    done
    echo "$line"
  done
}
square_maze big-60 60 >"$tmp/big.maze"
for size in 80x24 100x30; do
  for keys in "space space space space" "g type:300 enter"; do
    printf '%s\n' "$keys" >"$tmp/big.keys"
    "$srse" view "$tmp/big.maze" --keys "$tmp/big.keys" --size $size >"$tmp/big.txt" 2>&1 || fail "view big.maze: $(cat "$tmp/big.txt")"
    # The map panel: the rows below the title down to its frame, the columns inside it.
    awk -v w="${size%x*}" 'NR > 2 && /^\+/ { exit } NR > 2 { print substr($0, 2, int(w * 3 / 10) - 2) }' \
      "$tmp/big.txt" | grep -q "@" || { fail "$size, '$keys': the robot is not in the map panel"; cat "$tmp/big.txt"; }
    head -1 "$tmp/big.txt" | grep -q "big-60" || fail "big.maze: no title"
    sed -n 2p "$tmp/big.txt" | grep -q "world: big-60 -*^-" || { fail "$size: no mark of more map above"; sed -n 2p "$tmp/big.txt"; }
  done
done

# ... and the robot's map, four times as wide, follows it too: at the start and 40 steps on.
for size in 80x24 100x30; do
  for keys in "space" "g type:40 enter tick:5"; do
    printf '%s\n' "$keys" >"$tmp/big.keys"
    "$srse" view "$tmp/big.maze" --plugin ir-robot --keys "$tmp/big.keys" --size $size >"$tmp/big.txt" 2>&1 ||
      fail "view big.maze on ir-robot: $(cat "$tmp/big.txt")"
    awk -v w="${size%x*}" 'NR > 2 && /^\+/ { exit } NR > 2 { print substr($0, 2, int(w * 3 / 10) - 2) }' \
      "$tmp/big.txt" | grep -q "[<>^v]" || { fail "$size, '$keys': the robot is not in the ir-robot map panel"; cat "$tmp/big.txt"; }
    sed -n 2p "$tmp/big.txt" | grep -q "world: big-60 -*^-" || { fail "$size: ir-robot: no mark of more map above"; sed -n 2p "$tmp/big.txt"; }
  done
done

# A robot map wider than the viewer's first canvas (100 cells at 4 characters: 400 > 256)
# is drawn whole: the robot, at the bottom right, is still in the panel.
square_maze big-100 100 >"$tmp/big100.maze"
printf 'space\n' >"$tmp/big.keys"
"$srse" view "$tmp/big100.maze" --plugin ir-robot --keys "$tmp/big.keys" --size 100x30 >"$tmp/big.txt" 2>&1 ||
  fail "view big100.maze on ir-robot: $(cat "$tmp/big.txt")"
awk 'NR > 2 && /^\+/ { exit } NR > 2 { print substr($0, 2, 28) }' "$tmp/big.txt" | grep -q "[<>^v]" ||
  { fail "big-100: the robot is not in the ir-robot map panel"; cat "$tmp/big.txt"; }

# The T-maze (65 rows) at its start, in its bottom row: the map panel shows the animal there.
printf 'space\n' >"$tmp/t.keys"
"$srse" view worlds/tolman-honzik-14.tmaze --keys "$tmp/t.keys" --size 100x30 >"$tmp/t.txt" 2>&1 || fail "view tmaze: $(cat "$tmp/t.txt")"
awk 'NR > 2 && /^\+/ { exit } NR > 2 { print substr($0, 2, 28) }' "$tmp/t.txt" | grep -q '#\^#' ||
  { fail "the T-maze's animal is not in the map panel at the start"; cat "$tmp/t.txt"; }
sed -n 2p "$tmp/t.txt" | grep -qF -- "^-+" || { fail "tmaze: no mark of more map above"; sed -n 2p "$tmp/t.txt"; }

# Live-only options with a recording or a checkpoint would be ignored: they are usage errors.
for opt in "--seed 2" "--goal end" "--goal-from-trial 2" "--trials 3" "--max-steps 9" \
           "--plugin grid-maze" "--alpha 0.4" "--vlpb" "--reward-alpha 0.3"; do
  for f in replays/valenced.srr "$tmp/v.srck"; do
    # shellcheck disable=SC2086
    "$srse" view "$f" $opt --keys /dev/null >/dev/null 2>"$tmp/err"
    rc=$?
    [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
      grep -qxF "srse: view: ${opt%% *}: only for a live run (a WORLD-FILE), not for $f" "$tmp/err" ||
      { fail "view $f $opt: exit $rc, not the live-only usage error"; cat "$tmp/err"; }
  done
done
"$srse" view worlds/latent-33.maze --seed 2 --alpha 0.4 --keys /dev/null >/dev/null || fail "live options on a world file"

# --world: a recording or checkpoint whose world path is relative, viewed from elsewhere.
(
  cd "$tmp" || exit 1
  for f in "$src/replays/valenced.srr" "$tmp/v.srck"; do
    "$srse" view "$f" --keys /dev/null >/dev/null 2>"$tmp/err"
    rc=$?
    [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -qF "worlds/latent-33.maze" "$tmp/err" &&
      [ "$(grep -o "(give --world FILE if it has moved)" "$tmp/err" | wc -l)" -eq 1 ] &&
      grep -q "(give --world FILE if it has moved)$" "$tmp/err" ||
      { fail "view $f from elsewhere: exit $rc, the error does not mention --world"; cat "$tmp/err"; }
    "$srse" view "$f" --world "$src/worlds/latent-33.maze" --keys /dev/null >"$tmp/out" 2>"$tmp/err" &&
      tail -1 "$tmp/out" | grep -q "^ step " || { fail "view $f --world"; cat "$tmp/err"; }
  done
  # The session written from there names the world given.
  printf 'space w type:%s enter q\n' "$tmp/moved.srr" >"$tmp/mv.keys"
  "$srse" view "$tmp/v.srck" --world "$src/worlds/latent-33.maze" --keys "$tmp/mv.keys" >/dev/null &&
    "$srse" replay "$tmp/moved.srr" --verify >/dev/null || fail "a session written with --world does not replay"
  # The world must still be the same file (its hash).
  sed 's/^name: latent-33/name: other/' "$src/worlds/latent-33.maze" >"$tmp/other.maze"
  "$srse" view "$src/replays/valenced.srr" --world "$tmp/other.maze" --keys /dev/null >/dev/null 2>"$tmp/err"
  [ $? -eq 1 ] && grep -q "has changed since the file was written" "$tmp/err" || { fail "--world with another world"; cat "$tmp/err"; }
) || fail "--world tests"
"$srse" view worlds/latent-33.maze --world worlds/latent-33.maze --keys /dev/null >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -qxF "srse: view: --world: only for FILE.srr or FILE.srck, not for a WORLD-FILE (worlds/latent-33.maze)" "$tmp/err" ||
  { fail "--world with a WORLD-FILE"; cat "$tmp/err"; }

# Jumping: to an agent step (running the model forward when live), or to an event number.
printf 'g type:30 enter\n' >"$tmp/j.keys"
"$srse" view worlds/latent-33.maze --keys "$tmp/j.keys" | tail -1 | grep -q "^ step 30 | trial 1 " || fail "jump to step 30"
printf 'space space space space space g type:e2 enter\n' >"$tmp/j2.keys"
"$srse" view replays/valenced.srr --keys "$tmp/j2.keys" | tail -1 | grep -q "| event 2/11 |" || fail "jump to event 2"
# A long live seek goes on a chunk of events a tick, shows its progress and is cancelled by any
# key; a short one (above: step 30) is done at once.
status_step() { tail -1 "$1" | sed -n 's/^ step \([0-9]*\) .*/\1/p'; }
printf 'g type:99999999999 enter\n' >"$tmp/seek.keys"
timeout 20 "$srse" view worlds/latent-33.maze --keys "$tmp/seek.keys" >"$tmp/seek.txt"
grep -qE "^ seeking step [0-9]+ of 99999999999 -- any key cancels$" "$tmp/seek.txt" ||
  { fail "a long seek shows no progress"; tail -2 "$tmp/seek.txt"; }
printf 'g type:99999999999 enter tick:2 space\n' >"$tmp/seek.keys"
timeout 20 "$srse" view worlds/latent-33.maze --keys "$tmp/seek.keys" >"$tmp/seek.txt"
at=$(status_step "$tmp/seek.txt")
[ -n "$at" ] && grep -qF "g: cancelled at step $at (of 99999999999)" "$tmp/seek.txt" ||
  { fail "a key does not cancel a seek (or the seek did not stop there)"; tail -2 "$tmp/seek.txt"; }
printf 'g type:2500 enter tick:5\n' >"$tmp/seek.keys"
"$srse" view worlds/latent-33.maze --keys "$tmp/seek.keys" | tail -1 | grep -q "^ step 2500 | trial 13 " ||
  fail "ticks do not take a seek to its step"
printf 'g type:2500 enter\n' >"$tmp/seek.keys"
"$srse" view worlds/latent-33.maze --keys "$tmp/seek.keys" >"$tmp/seek.txt"
[ "$(status_step "$tmp/seek.txt")" -lt 2500 ] && grep -q "seeking step" "$tmp/seek.txt" ||
  fail "a seek of 2500 steps is done in one tick"
printf 'g type:2500 enter tick:5 g type:100 enter\n' >"$tmp/seek.keys"
"$srse" view worlds/latent-33.maze --keys "$tmp/seek.keys" | tail -1 | grep -q "^ step 100 | .* event 101/2513 " ||
  fail "a seek back is not done at once"

# A jump target is digits (after an e for an event): anything else is refused and says so.
for bad in -5 abc 1x e-3 e ''; do
  printf 'space space g type:%s enter\n' "$bad" >"$tmp/jb.keys"
  "$srse" view replays/valenced.srr --keys "$tmp/jb.keys" >"$tmp/jb.txt"
  grep -qF "g: expected a step number N or an event eN, not '$bad'" "$tmp/jb.txt" &&
    tail -1 "$tmp/jb.txt" | grep -q "| event 2/11 |" || { fail "jump to '$bad' is not refused"; tail -2 "$tmp/jb.txt"; }
done

# The help scrolls (up/down, j/k, pgup/pgdn) and any other key closes it.
printf '? pgdn k j space\n' >"$tmp/help.keys"
"$srse" view replays/valenced.srr --keys "$tmp/help.keys" --size 80x24 | grep -q -- "+- help" &&
  fail "space does not close the help"
printf '? pgdn q space\n' >"$tmp/help.keys"
"$srse" view replays/valenced.srr --keys "$tmp/help.keys" --size 80x24 | tail -1 | grep -q "| event 0/11 |" ||
  fail "q in the help does not quit"

# A key that can do nothing in this state says why on the message line.
says() {  # FILE KEYS TEXT [view options]: the screen after the keys shows TEXT
  local file=$1 keys=$2 text=$3
  shift 3
  printf '%s\n' "$keys" >"$tmp/says.keys"
  "$srse" view "$file" "$@" --keys "$tmp/says.keys" --size 80x24 >"$tmp/says.txt" 2>&1 ||
    { fail "view $file with '$keys': $(cat "$tmp/says.txt")"; return; }
  grep -qF -- "$text" "$tmp/says.txt" || { fail "'$keys' on $file does not say '$text'"; tail -2 "$tmp/says.txt"; }
}
fixed="a recorded run cannot be changed"
says replays/valenced.srr 'o' "o: $fixed"
says replays/valenced.srr 'G' "G: $fixed"
says replays/valenced.srr 'x' "x: $fixed"
says replays/valenced.srr '1' "1: $fixed"
says replays/valenced.srr 'left' "at the start: there is nothing to step back to"
says replays/valenced.srr 'b' "at the start: there is nothing to step back to"
says replays/valenced.srr 'g type:e11 enter space' "the end of the recording (11 events)"
says replays/valenced.srr 'g type:e11 enter n' "the end of the recording (11 events)"
says replays/valenced.srr 'g type:e11 enter r' "r: the end of the recording (11 events)"
says replays/valenced.srr 'g type:99999 enter' "g: stopped at step 1743: the end of the recording (11 events)"
says replays/valenced.srr 'Z' "unknown key 'Z' (? for help)"
says replays/valenced.srr 'enter' "enter does nothing here (? for help)"
says replays/valenced.srr '-' "-: already the slowest (x1)"
says replays/valenced.srr 'h T' "T: hides the traces, under the large browser (h for the normal layout)"
says replays/valenced.srr 'up' "up: at the top of the hypotheses"
says replays/valenced.srr 'h pgdn pgdn pgdn pgdn pgdn pgdn pgdn pgdn' "pgdn: at the end of the hypotheses"
says worlds/latent-33.maze 'space x' "x: there is no goal to remove"
says worlds/latent-33.maze 'space 2' "2: the model has control: press o to take it, then 1-4 choose a response"
says worlds/latent-33.maze 'space o 7' "no response 7: this world has 4 (1-4)"
says worlds/latent-33.maze 'space o r' "r: the operator has control: choose a response (1-4), or o to hand it back"
says worlds/latent-33.maze 'space o space' "the operator has control"
says worlds/latent-33.maze 'space G type:nosuch enter' "G: no known sign contains 'nosuch'"
says worlds/latent-33.maze 'n space' "the run is over: trial 1 of 1 has ended" --trials 1 --max-steps 5

# Too small a terminal shows a message instead of panels; not a terminal is an error.
"$srse" view worlds/latent-33.maze --keys /dev/null --size 60x20 >"$tmp/small.txt" || fail "small screen"
grep -q "terminal too small: 60x20, srse view needs 80x24" "$tmp/small.txt" || fail "no too-small message"
"$srse" view worlds/latent-33.maze </dev/null >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "^srse: view: not a terminal" "$tmp/err" || { fail "not a terminal: exit/err"; cat "$tmp/err"; }
"$srse" view worlds/latent-33.maze --keys <(echo "nosuchkey") >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "unknown key 'nosuchkey'" "$tmp/err" || fail "unknown key"
"$srse" view >/dev/null 2>&1; [ $? -eq 2 ] || fail "no file: exit 2"
for size in 80x24junk 80 x24 0x24 80x-1 1001x24; do
  "$srse" view worlds/latent-33.maze --keys /dev/null --size "$size" >/dev/null 2>"$tmp/err"
  [ $? -eq 2 ] && grep -qxF "srse: view: --size: expected WxH, e.g. 100x30" "$tmp/err" || fail "--size $size accepted"
done

# The man page lists every key of the command table.
"$srse" view --list-keys >"$tmp/keys.roff"
while IFS= read -r line; do
  case $line in .B*) grep -qF -- "$line" man/srse-view.1 || fail "srse-view(1) lacks the key line '$line'" ;; esac
done <"$tmp/keys.roff"

# --- Issue 21, the viewer's items: each check below failed on ecd4358 -----------------------

# Item 12: the predictions panel says which response the animat takes next and why, and what
# that response predicts; the next space takes exactly that response.
view worlds/latent-33.maze 'g type:599 enter' >"$tmp/next.txt"
said=$(sed -n 's/.*|next: \([A-Z]\) (exploring) .*/\1/p' "$tmp/next.txt")
grep -qE '\|  a draw among the [0-9] available: ' "$tmp/next.txt" && grep -q '|it predicts: ' "$tmp/next.txt" &&
  grep -qE '\|loc:[0-9,]+ +[NESW] loc:[0-9,]+ +@600 ' "$tmp/next.txt" ||
  { fail "item 12: no next response, reason and predictions at step 599"; cat "$tmp/next.txt"; }
view worlds/latent-33.maze 'g type:599 enter space' >"$tmp/taken.txt"
grep -qE "^\|.*\|\| 599 $said " "$tmp/taken.txt" ||
  { fail "item 12: step 599 did not take the announced response '$said'"; grep " 599 " "$tmp/taken.txt"; }
grep -q '|next: N (valenced) ' tests/view/replay-steps-80x24.golden &&
  grep -q '|loc:7,5 N loc:6,5 @1738 ' tests/view/replay-steps-80x24.golden || fail "item 12: replay-steps golden lost its next step"

# Item 13: the key script names every key the viewer maps (home, end, f1-f12, ^L, tab, ...).
view worlds/latent-33.maze 'g type:299 enter end' 80x24 | sed -n 12p | grep -qE 'hypotheses ([0-9]+)-([0-9]+)/\2' ||
  fail "item 13: end does not go to the last hypothesis"
view worlds/latent-33.maze 'g type:299 enter end home' 80x24 | sed -n 12p | grep -qE 'hypotheses 1-[0-9]+/[0-9]+' ||
  fail "item 13: home does not go back to the first hypothesis"
view replays/valenced.srr 'f1' | grep -q -- "+- help" || fail "item 13: f1 does not open the help"
view replays/valenced.srr 'f2' | grep -q "f2 does nothing here (? for help)" || fail "item 13: f2 does not say it does nothing"
view replays/valenced.srr '/ type:loc f1 backspace enter' | grep -q ", filter lo -" ||
  fail "item 13: f1 in a prompt is not ignored (backspace deletes one character)"

# Item 14: acting live before the newest event asks first, says how many events would go, and
# keeps them unless told y.
# (In the T-maze, as turn-about (4) is available everywhere.)
view worlds/tolman-honzik-14.tmaze 'g type:2000 enter tick:5 g type:500 enter o 4' >"$tmp/ask.txt"
grep -qE "^ 4 \(turn-about\) discards the [0-9]+ events after event [0-9]+: y discards, any other key keeps them" "$tmp/ask.txt" ||
  { fail "item 14: acting in the past does not ask first"; tail -2 "$tmp/ask.txt"; }
view worlds/tolman-honzik-14.tmaze 'g type:2000 enter tick:5 g type:500 enter o 4 n' >"$tmp/keep.txt"
kept=$(tail -1 "$tmp/keep.txt" | sed -n 's/.* event \([0-9]*\)\/\([0-9]*\) .*/\2/p')
grep -qE "^ kept the [0-9]+ events after event [0-9]+: nothing done" "$tmp/keep.txt" && [ "${kept:-0}" -gt 2000 ] ||
  { fail "item 14: another key does not keep the future"; tail -2 "$tmp/keep.txt"; }
view worlds/tolman-honzik-14.tmaze 'g type:2000 enter tick:5 g type:500 enter o 4 y' >"$tmp/drop.txt"
at=$(tail -1 "$tmp/drop.txt" | sed -n 's/.* event \([0-9]*\)\/\([0-9]*\) .*/\1 \2/p')
gone=$(sed -n 's/^ discarded the \([0-9]*\) events after event \([0-9]*\)$/\1 \2/p' "$tmp/drop.txt")
[ -n "$gone" ] && [ "${at% *}" = "${at#* }" ] && [ $(( ${gone% *} + ${gone#* } )) -eq "$kept" ] &&
  [ "${at% *}" -eq $(( ${gone#* } + 1 )) ] ||
  { fail "item 14: y does not discard the future and say how many events went ($gone; $at; $kept)"; tail -2 "$tmp/drop.txt"; }

# Item 15: a seek backwards goes a chunk at a time and any key cancels it (the figure per b is
# the benchmark's: build/bench/srse-bench-view).
view worlds/latent-33.maze 'g type:60000 enter tick:100 g type:e30000 enter' >"$tmp/back.txt"
grep -qE "^ seeking event [0-9]+ of 30000 -- any key cancels" "$tmp/back.txt" ||
  { fail "item 15: a long seek back is not on its way a chunk at a time"; tail -2 "$tmp/back.txt"; }
view worlds/latent-33.maze 'g type:60000 enter tick:100 g type:e30000 enter space' >"$tmp/back.txt"
at=$(tail -1 "$tmp/back.txt" | sed -n 's/.* event \([0-9]*\)\/.*/\1/p')
grep -qF "g: cancelled at event $at (of 30000)" "$tmp/back.txt" && [ "$at" -ne 30000 ] ||
  { fail "item 15: a key does not cancel a seek back"; tail -2 "$tmp/back.txt"; }

# Item 16: the operator's responses are the world's available ones (latent-33's mask: walls):
# the panel lists them, one that is not is refused with the list, and prompts give the range.
view worlds/latent-33.maze 'space o' 80x24 | grep -q "|  available: 1 N, 2 E, 4 W|" ||
  fail "item 16: the panel does not list the available responses"
view worlds/latent-33.maze 'space o 3' 80x24 >"$tmp/mask.txt"
grep -q "^ 3: 3 (S) is not available here; available: 1 N, 2 E, 4 W" "$tmp/mask.txt" &&
  tail -1 "$tmp/mask.txt" | grep -q "| event 1/1 |" || { fail "item 16: an unavailable response is taken"; tail -2 "$tmp/mask.txt"; }
view worlds/tolman-honzik-14.tmaze 'space o 2' 80x24 | grep -q "^ 2: 2 (left) is not available here; available: 1 forward, 4 turn-about" ||
  fail "item 16: the T-maze's unavailable left is taken"

# Item 17: the IR robot at 80x24 on trial 11 after latent learning: the map's window shows the
# robot and the next steps of its path, not the sensor panel over them.
view worlds/latent-33.maze 'n n n n n n n n n n space space space' 80x24 --plugin ir-robot --seed 2 --goal end --goal-from-trial 11 >"$tmp/r11.txt"
map_panel() { awk 'NR > 2 && /^\+/ { exit } NR > 2 { print substr($0, 2, 22) }' "$1"; }
[ "$(map_panel "$tmp/r11.txt" | grep -o '\*' | wc -l)" -ge 2 ] && map_panel "$tmp/r11.txt" | grep -q "o \^ o" ||
  { fail "item 17: the robot or its next steps are not in the map's window at 80x24"; cat "$tmp/r11.txt"; }

# Item 18: one numbering: the status line's step is the newest trace row's; the end of a trial
# says where and after how many steps (the T-maze also its errors); srse replay ends at the
# step the viewer showed.
view worlds/latent-33.maze 'space' 80x24 >"$tmp/one.txt"
tail -1 "$tmp/one.txt" | grep -q "^ step 0 | trial 1 " && grep -q "||   0 -        loc:10,5" "$tmp/one.txt" ||
  { fail "item 18: after one space the status and the trace disagree"; cat "$tmp/one.txt"; }
view worlds/latent-33.maze 'n' 80x24 | grep -qE "^ trial 1 ended at the end \(loc:1,5\) after [0-9]+ steps$" ||
  fail "item 18: the end of a trial is not said"
view worlds/tolman-honzik-14.tmaze 'n' 80x24 | grep -qE "^ trial 1 ended at the end after [0-9]+ steps \(errors [0-9]+," ||
  fail "item 18: the end of a T-maze trial does not give its errors"
view worlds/latent-33.maze "n n space space w type:$tmp/num.srr enter" 80x24 >"$tmp/num.txt"
shown=$(tail -1 "$tmp/num.txt" | sed -n 's/^ step \([0-9]*\) .*/\1/p')
"$srse" replay "$tmp/num.srr" --verify | grep -q "(.* to step $shown)" ||
  { fail "item 18: srse replay does not end at the viewer's step $shown"; "$srse" replay "$tmp/num.srr" --verify; }

# Item 19: no path says why, and the mode label is the next response's.
view worlds/latent-33.maze 'space o 1 1 o G type:loc:9,5 enter' >"$tmp/nopath.txt"
grep -q "||(no path from here: no hypothesis leads  |" "$tmp/nopath.txt" && grep -q "||to loc:9,5 yet)  " "$tmp/nopath.txt" &&
  tail -1 "$tmp/nopath.txt" | grep -q "| exploring |" || { fail "item 19: no reason, or a valenced label without a path"; cat "$tmp/nopath.txt"; }
# (The T-maze's doors let no way back to the third unit from the twelfth.)
view worlds/tolman-honzik-14.tmaze 'g type:250 enter G type:u3:arm:1/W enter' 80x24 >"$tmp/nopath.txt"
grep -qE "\|\|\(no path from here: +\|" "$tmp/nopath.txt" && grep -qE "\|\|u3:arm:1/W from 1 sign, +\|" "$tmp/nopath.txt" &&
  grep -qE "\|\|none active here +\|" "$tmp/nopath.txt" ||
  { fail "item 19: no reason when hypotheses lead to the goal from elsewhere"; cat "$tmp/nopath.txt"; }

# Item 20: a recording or checkpoint names itself in the title and says where it begins.
view replays/valenced.srr '' 80x24 >"$tmp/rec.txt"
head -1 "$tmp/rec.txt" | grep -q "^ srse view  replay valenced.srr  latent-33" &&
  grep -q "^ valenced.srr: recorded from step 1733, after 10 unrecorded trials (11 events)$" "$tmp/rec.txt" ||
  { fail "item 20: the recording does not say what it is"; head -1 "$tmp/rec.txt"; tail -2 "$tmp/rec.txt"; }
printf 'space space space c type:%s enter q\n' "$tmp/o.srck" >"$tmp/o.keys"
"$srse" view worlds/latent-33.maze --keys "$tmp/o.keys" >/dev/null || fail "item 20: no checkpoint written"
view "$tmp/o.srck" '' 80x24 >"$tmp/ck.txt"
head -1 "$tmp/ck.txt" | grep -q "^ srse view  checkpoint o.srck  latent-33" &&
  grep -q "^ o.srck: checkpoint of a run of seed 1, in trial 1 (step 2); live from there$" "$tmp/ck.txt" ||
  { fail "item 20: the checkpoint does not say where it came from"; head -1 "$tmp/ck.txt"; tail -2 "$tmp/ck.txt"; }

# Item 21: at 80x24 the T-maze's tables abbreviate response names before they cut a sign, and
# the map's "more above" mark leaves the title's last character alone.
grep -q '||u3:a~:1/E t u3:a~:1/W 1.000|' tests/view/tmaze-80x24.golden && ! grep -q 'turn-about u' tests/view/tmaze-80x24.golden ||
  fail "item 21: the T-maze's hypotheses are cut at 80x24"
view worlds/tolman-honzik-14.tmaze 'space' 80x24 | sed -n 2p | grep -qE '^\+- world: tolman-h[a-z-]*~-\^-\+' ||
  fail "item 21: the more-above mark overwrites the map's title"

# One real terminal: tmux at 100x30, keys sent, the screen captured. Every check waits for the
# state it expects (polling the pane, with a bound of a minute that only a hung viewer reaches),
# never for a time: no check depends on the machine's speed.
# poll SECONDS CMD...: runs CMD every tenth of a second until it succeeds, or fails after SECONDS.
poll() {
  local bound=$1 i
  shift
  for ((i = 0; i < bound * 10; i++)); do
    "$@" && return 0
    sleep 0.1
  done
  return 1
}
# pane PANE: the pane's text now, also kept in $tmp/pane.txt for the failure messages.
pane() { tmux capture-pane -t "$1" -p >"$tmp/pane.txt" 2>/dev/null && cat "$tmp/pane.txt"; }
shows() { pane "$1" | grep -qE -- "$2"; }  # shows PANE REGEX
pane_step() { pane "$1" | sed -n 's/^ step \([0-9]*\) .*/\1/p'; }
step_is_not() { [ "$(pane_step "$1")" != "$2" ]; }  # step_is_not PANE STEP
wait_for() {  # wait_for PANE REGEX WHAT: fails with WHAT (and the pane) if it never shows
  poll 60 shows "$1" "$2" || { fail "tmux: $3"; cat "$tmp/pane.txt"; }
}
if command -v tmux >/dev/null; then
  # Enough trials that the long seek below cannot reach the end of the run while it is watched.
  tmux new-session -d -s v -x 100 -y 30 "$srse view worlds/latent-33.maze --seed 2 --trials 1000000; echo VIEWER-EXITED; sleep 60"
  wait_for v " step - \| trial 0 " "no status line at start"
  pane v >"$tmp/before.txt"
  for _ in 1 2 3 4 5 6 7 8; do tmux send-keys -t v Space; done
  wait_for v " step 7 \| trial 1 " "the step counter did not advance"
  [ "$(grep -n '@' "$tmp/before.txt")" != "$(grep -n '@' "$tmp/pane.txt")" ] || fail "tmux: the robot did not move"
  # A long seek on a terminal: the loop polls, so the screen shows progress and a key cancels
  # it, also past 2^21 events (the timeline grows in blocks: no pause to copy it).
  tmux send-keys -t v g 99999999999 Enter
  wait_for v "seeking step .* of 99999999999 -- any key cancels" "a long seek shows no progress"
  at=$(pane_step v)
  poll 60 step_is_not v "$at" || fail "tmux: the seek does not advance on the screen"
  tmux send-keys -t v x
  wait_for v "g: cancelled at step" "a key does not cancel the seek"
  # Issue 21, item 13: the terminal's special keys, each mapped to a key of the viewer's own.
  # F1 opens the help (it was taken for backspace); any key closes it.
  tmux send-keys -t v F1
  wait_for v "\+- help" "F1 does not open the help"
  tmux send-keys -t v Escape
  poll 60 bash -c "! tmux capture-pane -t v -p | grep -q -- '+- help'" || fail "tmux: esc does not close the help"
  # F2 and F3 cancel a seek as any key does (F2 was taken for a resize, F3 for a tick).
  for key in F2 F3; do
    tmux send-keys -t v g 99999999999 Enter
    wait_for v "seeking step .* of 99999999999 -- any key cancels" "no seek to cancel with $key"
    tmux send-keys -t v "$key"
    wait_for v "g: cancelled at step" "$key does not cancel a seek"
  done
  # Home and End go to the first and last row of the browser (Home paged it down).
  tmux send-keys -t v h End
  wait_for v "hypotheses [0-9]+-([0-9]+) of \1, by Cm" "End does not go to the last hypothesis"
  tmux send-keys -t v Home
  wait_for v "hypotheses 1-[0-9]+ of [0-9]+, by Cm" "Home does not go to the first hypothesis"
  # Ctrl-L redraws (it was an unknown key); an unnamed key says it does nothing.
  tmux send-keys -t v F5
  wait_for v "f5 does nothing here \(\? for help\)" "F5 does not say it does nothing"
  # Text written to the terminal behind the viewer's back stays until the screen is repainted.
  printf '\033[6;40HXYZZY-NOT-THE-VIEWER' >"$(tmux display -p -t v '#{pane_tty}')"
  wait_for v "XYZZY-NOT-THE-VIEWER" "the text written to the terminal is not shown"
  tmux send-keys -t v C-l
  poll 60 bash -c "! tmux capture-pane -t v -p | grep -q XYZZY-NOT-THE-VIEWER" &&
    shows v "f5 does nothing here" || { fail "tmux: Ctrl-L does not repaint the screen"; cat "$tmp/pane.txt"; }
  tmux send-keys -t v q
  wait_for v "VIEWER-EXITED" "quit did not end the viewer"
  grep -q "srse view" "$tmp/pane.txt" && fail "tmux: the viewer's screen is still shown after quit (terminal not restored)"
  # The class filter on a real terminal: the partial hypotheses after 5000 steps with
  # differentiation, as the headless golden has them (tmux drops trailing blanks).
  # shellcheck disable=SC2086
  tmux new-session -d -s m -x 100 -y 30 "$srse view worlds/aliased-corridors.maze $manage; sleep 60"
  wait_for m " step - " "the managed viewer did not start"
  tmux send-keys -t m g 4999 Enter
  wait_for m "^ step 4999 " "g 4999 did not land"
  tmux send-keys -t m h M L C C
  same_as_golden() { sed 's/ *$//' tests/view/manage-partial.golden | diff -u - <(pane m | sed 's/ *$//') >"$tmp/diff"; }
  poll 60 same_as_golden || { fail "tmux: the partial hypotheses differ from manage-partial.golden:"; cat "$tmp/diff"; }
  tmux send-keys -t m q
  # SIGINT (Ctrl-C) ends the viewer like any interrupted srse: the screen restored, one line,
  # exit status 130.
  tmux new-session -d -s c -x 100 -y 30 "$srse view worlds/latent-33.maze; echo VIEWER-EXIT=\$?; sleep 60"
  wait_for c " step - " "the viewer did not start"
  tmux send-keys -t c C-c
  wait_for c "VIEWER-EXIT=" "Ctrl-C did not end the viewer"
  grep -q "VIEWER-EXIT=130" "$tmp/pane.txt" || { fail "tmux: Ctrl-C did not end the viewer with 130"; cat "$tmp/pane.txt"; }
  grep -q "srse: interrupted by SIGINT" "$tmp/pane.txt" || fail "tmux: Ctrl-C gave no 'interrupted' line"
  grep -q "srse view" "$tmp/pane.txt" && fail "tmux: the viewer's screen is still shown after Ctrl-C"
else
  fail "tmux is not installed"
fi

echo "view: $fails failure(s)"
[ "$fails" -eq 0 ]
