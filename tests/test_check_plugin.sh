#!/usr/bin/env bash
# srse check-plugin (srse-check-plugin(1)): every in-tree plugin passes with every shipped world
# file it reads; each deliberately broken plugin (tests/plugins/broken_plugins.cpp) fails
# exactly the property it breaks and no other; unusable input is one "srse: " line with exit
# 1 or 2; --help, the man page and the output name the same properties.
# Usage: test_check_plugin.sh SRSE SOURCE-DIR BUILD-DIR
set -u
srse=$1
src=$2
build=$3
. "$(dirname "$0")/cli_lib.sh"
page=$src/man/srse-check-plugin.1

# The property names, in order, from --help (the indented names under "Properties checked").
"$srse" check-plugin --help >"$tmp/help" || fail "check-plugin --help exited non-zero"
props=$(awk '/^Properties checked/ {f = 1; next} f && /^  [^ ]/ {sub(/^  /, ""); print}' "$tmp/help")
nprops=$(printf '%s\n' "$props" | grep -c .)
[ "$nprops" -ge 15 ] || fail "check-plugin --help lists $nprops properties: $(cat "$tmp/help")"
while IFS= read -r p; do
  grep -qxF -- ".B ${p//-/\\-}" "$page" || fail "property '$p' has no .B entry in srse-check-plugin(1)"
done <<<"$props"
for opt in $(grep -oE -- '--[a-z][a-z-]+' "$tmp/help" | sort -u); do
  grep -qF -- "${opt//-/\\-}" "$page" || fail "$opt of check-plugin --help is not in srse-check-plugin(1)"
done

# check OUT FAILING: the output is one line per property in --help's order, "ok    NAME: ..."
# for each except FAILING (empty: none), which is "FAIL  NAME: reason", then the verdict.
check() {
  local out=$1 failing=$2 i=0 name line
  [ "$(wc -l <"$out")" -eq $((nprops + 1)) ] || { fail "$out: not $nprops property lines and a verdict: $(cat "$out")"; return; }
  while IFS= read -r name; do
    i=$((i + 1))
    line=$(sed -n "${i}p" "$out")
    if [ "$name" = "$failing" ]; then
      case $line in "FAIL  $name: "?*) ;; *) fail "$out: line $i is not 'FAIL  $name: <reason>': $line" ;; esac
    else
      case $line in "ok    $name: "?*) ;; *) fail "$out: line $i is not 'ok    $name: ...': $line" ;; esac
    fi
  done <<<"$props"
  line=$(tail -1 "$out")
  if [ -z "$failing" ]; then
    case $line in *": all $nprops properties hold") ;; *) fail "$out: verdict '$line'" ;; esac
  else
    case $line in *": 1 of $nprops properties fails: $failing") ;; *) fail "$out: verdict '$line'" ;; esac
  fi
}

# Every in-tree plugin with the first shipped world file it reads: its properties hold, and the
# declared parameters it lists are its own. The whole matrix (every file, every declared choice,
# the sets of plugins/NAME/tests/conformance.params) is tests/test_conformance.cpp's; here the
# command's output, so ir-robot, the slow one, skips the choices (--no-choices).
"$srse" worlds >"$tmp/worlds" || fail "srse worlds"
checked=0
while read -r name _ _ _ so; do
  for world in "$src"/worlds/*; do
    wp=$(sed -n 's/^plugin: *\([a-z0-9_-]*\).*/\1/p' "$world" | head -1)
    [ -z "$wp" ] && [ "${world##*.}" = maze ] && wp=grid-maze
    # ir-robot reads the grid maze's files (srse-robot(7)).
    [ "$name" = ir-robot ] && [ "${world##*.}" = maze ] && wp=ir-robot
    [ "$wp" = "$name" ] || continue
    opts=()
    [ "$name" = ir-robot ] && opts=(--no-choices)
    expect 0 "" -- "$srse" check-plugin "$so" --world "$world" "${opts[@]}" && check "$tmp/out" ""
    checked=$((checked + 1))
    if [ "$name" = ir-robot ]; then
      grep -qF "declared choices: not run (--no-choices)" "$tmp/out" || fail "check-plugin --no-choices ran the choices"
    else
      grep -qE "^ok    declared choices: the other [0-9]+ properties hold with each of [a-z]" "$tmp/out" ||
        fail "check-plugin did not try $name's declared choices: $(grep 'declared choices' "$tmp/out")"
    fi
    grep -qE "^ok    parameters declared: [1-9][0-9]* declared \(" "$tmp/out" ||
      fail "check-plugin did not read $name's declared parameters: $(grep 'parameters declared' "$tmp/out")"
    break
  done
done <"$tmp/worlds"
[ "$checked" -eq 3 ] || fail "only $checked in-tree plugins were checked"
grep -qF "declared choices: the other 18 properties hold with each of mask=walls, mask=none, perception=place, perception=walls" \
  <("$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" --world "$src/worlds/latent-33.maze") ||
  fail "check-plugin does not list the grid maze's choices it tried"
# The test plugin that counts errors (counters(), ABI 4) passes too, its counters checked.
expect 0 "" -- "$srse" check-plugin "$build/tests/counting.so" --world "$src/tests/counting-6.world" && check "$tmp/out" ""
grep -qF "counters consistent: 2 counter(s) {errors=0,steps=0}" "$tmp/out" ||
  fail "check-plugin: the counting plugin's counters were not read: $(cat "$tmp/out")"
# The metric test plugin (geometry() and poses(), ABI 5) passes, its geometry and poses checked.
expect 0 "" -- "$srse" check-plugin "$build/tests/metric.so" --world "$src/tests/metric-4.world" && check "$tmp/out" ""
grep -qE "geometry consistent: 4.2 x 1.2 m, 4 walls, robot radius 0.2; [1-9][0-9]* poses at [0-9]+ states, [1-9][0-9]* loads" "$tmp/out" ||
  fail "check-plugin: the metric plugin's geometry and poses were not checked: $(cat "$tmp/out")"

# The same output for the same seed; another seed draws other states.
"$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" --world "$src/worlds/latent-33.maze" >"$tmp/a"
"$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" --world "$src/worlds/latent-33.maze" --seed 1 >"$tmp/b"
cmp -s "$tmp/a" "$tmp/b" || fail "check-plugin: the same seed gave other output"
"$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" --world "$src/worlds/latent-33.maze" --seed 2 >"$tmp/b"
cmp -s "$tmp/a" "$tmp/b" && fail "check-plugin: --seed 2 gave the output of seed 1"

# Each broken plugin fails exactly its property; the control breaks nothing.
broken=$(cat <<'EOF'
control:
info:info stable
token_names:token names unique
end_token:end token in range
cost:response costs > 0
ignores_params:parameters passed through
observe_unsorted:observe sorted/unique/in range
done_elsewhere:end token observed when done
mask_unsorted:availability mask consistent
out_of_range_act:out-of-range response rejected
reset_keeps_position:reset independence
load_skips_rng:save/load round trip
load_partial:bad saved bytes rejected
shared_rng:concurrent worlds deterministic
render_throws:render never throws
render_by_size:render independent of canvas size
counters_unreset:counters consistent
stale_poses:geometry consistent
reset_after_many:reset independence
choice_refused:parameters declared
choice_breaks:declared choices
true_state_partial:true state consistent
EOF
)
while IFS=: read -r plugin property; do
  so=$build/tests/broken_$plugin.so
  [ -f "$so" ] || { fail "no $so"; continue; }
  if [ -z "$property" ]; then
    expect 0 "" -- "$srse" check-plugin "$so" && check "$tmp/out" ""
  else
    printf '%s\n' "$props" | grep -qxF -- "$property" || fail "broken_$plugin: '$property' is not a property"
    expect 1 "" -- "$srse" check-plugin "$so" && check "$tmp/out" "$property"
    [ -s "$tmp/err" ] && fail "broken_$plugin: a failing property wrote to stderr: $(cat "$tmp/err")"
  fi
done <<<"$broken"
# Every property is broken by one of them.
while IFS= read -r p; do
  printf '%s\n' "$broken" | cut -d: -f2 | grep -qxF -- "$p" || fail "no broken plugin fails '$p'"
done <<<"$props"
# Parameters reach the world: the corridor's own, and a bad value of it.
expect 0 "" -- "$srse" check-plugin "$build/tests/broken_control.so" --param length=9 && check "$tmp/out" ""
grep -q "among the 1 given" "$tmp/out" || fail "check-plugin --param: the given parameter was not used: $(cat "$tmp/out")"

# Unusable input: one line, exit 1 (runtime) or 2 (usage), nothing checked.
expect 2 "srse: check-plugin: missing FILE.so" -- "$srse" check-plugin
expect 2 "unrecognised option" -- "$srse" check-plugin "$build/tests/broken_control.so" --frobnicate
expect 2 "--param: expected key=value" -- "$srse" check-plugin "$build/tests/broken_control.so" --param length
expect 1 "plugin $tmp/none.so: no such file" -- "$srse" check-plugin "$tmp/none.so"
expect 1 "not a shared library (no ELF header)" -- "$srse" check-plugin "$src/tests/plugins/not_a_library.so"
[ -f "$build/tests/bad_no_abi.so" ] && expect 1 "no srse_world_abi symbol" -- "$srse" check-plugin "$build/tests/bad_no_abi.so"
# A plugin built with another standard-library ABI is refused by its toolchain fingerprint.
expect 1 "toolchain mismatch: plugin built with stdlib=libstdc++ cxx11-abi=0" -- "$srse" check-plugin "$build/tests/bad_cxx11_abi.so"
expect 1 "$tmp/none.maze: no such file" -- "$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" --world "$tmp/none.maze"
expect 1 "not a regular file" -- "$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" --world "$src/worlds"
expect 1 "plugin grid-maze: unknown parameter 'size'" -- "$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so" \
  --world "$src/worlds/latent-33.maze" --param size=3
expect 1 "(no --world was given)" -- "$srse" check-plugin "$build/plugins/grid_maze/grid_maze.so"
expect 1 "parameter length: 2 is outside [3, 64]" -- "$srse" check-plugin "$build/tests/broken_control.so" --param length=2
[ -s "$tmp/out" ] && fail "unusable input: properties were printed: $(cat "$tmp/out")"
# A relative path without a directory is the file in the current directory, not a library
# searched for elsewhere.
(cd "$build/tests" && "$srse" check-plugin broken_control.so >/dev/null 2>&1) ||
  fail "check-plugin broken_control.so in its own directory did not pass"

echo "check-plugin: $fails failure(s)"
[ "$fails" -eq 0 ]
