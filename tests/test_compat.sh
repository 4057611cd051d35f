#!/usr/bin/env bash
# The plugin ABI's compatibility promise (srse-plugin(7), COMPATIBILITY): a test plugin of every
# earlier ABI, kept verbatim in tests/plugins/compat/abiN/, built against today's headers (source
# compatibility) and against its own ABI's headers (binary compatibility, abiN/old-sdk/), is
# listed by `srse worlds` with the ABI it was built for, passes `srse check-plugin` with what its
# ABI had (a mask, counters, geometry and poses) really reaching the host, and runs: `srse run`,
# `srse run --trajectory` and a short `srse experiment` give the same output for both builds.
# Usage: test_compat.sh SRSE SOURCE-DIR BUILD-DIR
set -u
srse=$1
src=$2
build=$3
. "$(dirname "$0")/cli_lib.sh"
compat=$src/tests/plugins/compat
built=$build/tests/plugins/compat
abi=$(sed -n 's/^inline constexpr std::uint32_t kWorldAbi = \([0-9]*\);$/\1/p' "$src/src/srse/world.hpp")

# ABI, plugin file stem, world file (under compat/), plugin name and version, a line check-plugin
# must print (what its ABI has reached the host).
plugins=$(cat <<'EOF'
1|grid_maze|abi1/latent-33.maze|grid-maze 1.0.0|availability mask consistent: [0-9]+ masks, 0 unavailable responses
2|grid_maze|abi2/latent-33.maze|grid-maze 1.1.0|availability mask consistent: [0-9]+ masks, [1-9][0-9]* unavailable responses
3|corridor|abi3/corridor-6.world|corridor 1.0.0|availability mask consistent: [0-9]+ masks, 0 unavailable
4|counting|abi4/counting-6.world|counting 0.0.1|counters consistent: 2 counter\(s\) \{errors=0,steps=0\}
5|metric|abi5/metric-4.world|metric 0.0.1|geometry consistent: 4.2 x 1.2 m, 4 walls, robot radius 0.2; [1-9][0-9]* poses
5|corridor|abi5/corridor-world/corridor-6.world|corridor 1.0.0|counters consistent: no counters
EOF
)

checked=0
while IFS='|' read -r n stem world who line; do
  name=${who% *} version=${who#* }
  for variant in source binary; do
    dir=$built/abi$n want=$abi
    [ $variant = binary ] && dir=$built/abi$n/old-sdk want=$n
    so=$dir/$stem.so
    [ -f "$so" ] || { fail "ABI $n ($variant): no $so"; continue; }
    label="ABI $n $name ($variant build)"
    # Listed with the ABI it was built for.
    SRSE_PLUGIN_PATH=$dir expect 0 "" -- "$srse" worlds || continue
    grep -qE "^$name +$version +abi $want +$so\$" "$tmp/out" ||
      fail "$label: srse worlds does not list it as abi $want: $(grep "$so" "$tmp/out")"
    # Every property holds, and what its ABI has is what check-plugin saw.
    expect 0 "" -- "$srse" check-plugin "$so" --world "$compat/$world" || { cat "$tmp/out"; continue; }
    grep -q "^$who: all [0-9]* properties hold\$" "$tmp/out" || fail "$label: check-plugin: $(tail -1 "$tmp/out")"
    grep -qE "^ok    $line" "$tmp/out" || fail "$label: check-plugin lacks '$line': $(cat "$tmp/out")"
    # A short run, and the same with the robot's poses; the output kept to compare the builds.
    expect 0 "" -- "$srse" run "$compat/$world" --plugin "$so" --trials 4 --seed 3 --goal end --goal-from-trial 3 || continue
    grep -q "^# srse run .* ($who), seed 3, 4 trials" "$tmp/out" || fail "$label: srse run: $(head -1 "$tmp/out")"
    grep -q '^mean steps per trial' "$tmp/out" || fail "$label: srse run printed no summary"
    cp "$tmp/out" "$tmp/run-$n-$stem-$variant"
    if [ "$stem" = metric ]; then
      expect 0 "" -- "$srse" run "$compat/$world" --plugin "$so" --trials 2 --seed 3 --no-plot \
        --trajectory "$tmp/path-$n-$stem-$variant.csv" || continue
      [ "$(wc -l <"$tmp/path-$n-$stem-$variant.csv")" -gt 10 ] || fail "$label: the trajectory has no poses"
    fi
    # A short experiment: the errors counter of ABI 4 reaches its CSV.
    expect 0 "" -- "$srse" experiment latent-learning --world "$compat/$world" --plugin "$so" --animats 2 \
      --trials 3 --reward-trial 2 --no-plot --out "$tmp/exp-$n-$stem-$variant" || continue
    checked=$((checked + 1))
  done
  # Both builds of one source behave alike: the same runs, poses and results.
  for pair in "run-$n-$stem-%s" "path-$n-$stem-%s.csv" "exp-$n-$stem-%s/latent-learning.csv"; do
    a=$tmp/$(printf "$pair" source) b=$tmp/$(printf "$pair" binary)
    [ -f "$a" ] || [ -f "$b" ] || continue
    what=${pair%%-*}
    cmp -s "$a" "$b" && ok "ABI $n $name: $what output is the same for both builds" ||
      fail "ABI $n $name: $what output differs between the source and the binary build: $(diff "$a" "$b" 2>&1 | head -4)"
  done
done <<<"$plugins"
[ "$checked" -eq 12 ] || fail "only $checked of 12 builds were checked to the end"
awk -F, 'NR == 1 {for (i = 1; i <= NF; ++i) if ($i == "errors_mean") c = i} NR > 1 && $c != "" {n++} END {exit !(n > 0)}' \
    "$tmp/exp-4-counting-binary/latent-learning.csv" ||
  fail "the ABI 4 binary's errors counter did not reach the experiment's CSV"

# ABI 1 exports no toolchain fingerprint: it is read from the library's symbols, so a build with
# libstdc++'s copy-on-write std::string is refused by name, before any world is made.
cow=$build/tests/bad_abi1_cxx11.so
expect 1 "plugin $cow: toolchain mismatch: plugin built with stdlib=libstdc++ cxx11-abi=0 debug=0 compiler=" -- \
  "$srse" check-plugin "$cow" --world "$compat/abi1/latent-33.maze"
grep -qF "(read from its symbols: ABI 1 exports no fingerprint), srse with stdlib=libstdc++ cxx11-abi=1" "$tmp/err" ||
  fail "the refusal does not say where the fingerprint came from: $(cat "$tmp/err")"

# The kept files are the history's, byte for byte (tests/plugins/compat/README), where the
# history is at hand.
if git -C "$src" cat-file -e ecd4358 2>/dev/null; then
  before=$fails
  while read -r rev path kept; do
    git -C "$src" show "$rev:$path" | cmp -s - "$compat/$kept" || fail "$kept is not $path of $rev, verbatim"
  done <<'EOF'
c1c1add plugins/grid_maze/grid_maze.cpp abi1/grid_maze.cpp
c1c1add plugins/grid_maze/grid_maze.hpp abi1/grid_maze.hpp
c1c1add plugins/grid_maze/maze_file.cpp abi1/maze_file.cpp
c1c1add plugins/grid_maze/maze_file.hpp abi1/maze_file.hpp
c1c1add worlds/latent-33.maze abi1/latent-33.maze
c1c1add src/srse/world.hpp abi1/old-sdk/include/srse/world.hpp
c1c1add src/srse/types.hpp abi1/old-sdk/include/srse/types.hpp
5b80215 plugins/grid_maze/grid_maze.cpp abi2/grid_maze.cpp
5b80215 plugins/grid_maze/grid_maze.hpp abi2/grid_maze.hpp
5b80215 plugins/grid_maze/maze_file.cpp abi2/maze_file.cpp
5b80215 plugins/grid_maze/maze_file.hpp abi2/maze_file.hpp
5b80215 worlds/latent-33.maze abi2/latent-33.maze
5b80215 src/srse/world.hpp abi2/old-sdk/include/srse/world.hpp
5b80215 src/srse/types.hpp abi2/old-sdk/include/srse/types.hpp
05fa791 examples/corridor-world/corridor.cpp abi3/corridor.cpp
05fa791 examples/corridor-world/corridor-6.world abi3/corridor-6.world
05fa791 src/srse/world.hpp abi3/old-sdk/include/srse/world.hpp
05fa791 src/srse/types.hpp abi3/old-sdk/include/srse/types.hpp
05fa791 src/srse/world_file.hpp abi3/old-sdk/include/srse/world_file.hpp
05fa791 src/srse/world-plugin.map abi3/old-sdk/world-plugin.map
e905229 tests/plugins/counting_plugin.cpp abi4/counting_plugin.cpp
e905229 tests/counting-6.world abi4/counting-6.world
e905229 src/srse/world.hpp abi4/old-sdk/include/srse/world.hpp
e905229 src/srse/types.hpp abi4/old-sdk/include/srse/types.hpp
e905229 src/srse/world_file.hpp abi4/old-sdk/include/srse/world_file.hpp
e905229 src/srse/world-plugin.map abi4/old-sdk/world-plugin.map
ecd4358 tests/plugins/metric_plugin.cpp abi5/metric_plugin.cpp
ecd4358 tests/plugins/saved_text.hpp abi5/saved_text.hpp
ecd4358 tests/metric-4.world abi5/metric-4.world
ecd4358 examples/corridor-world/corridor.cpp abi5/corridor-world/corridor.cpp
ecd4358 examples/corridor-world/corridor-6.world abi5/corridor-world/corridor-6.world
ecd4358 examples/corridor-world/meson.build abi5/corridor-world/meson.build
ecd4358 src/srse/world.hpp abi5/old-sdk/include/srse/world.hpp
ecd4358 src/srse/types.hpp abi5/old-sdk/include/srse/types.hpp
ecd4358 src/srse/world_file.hpp abi5/old-sdk/include/srse/world_file.hpp
ecd4358 src/srse/world-plugin.map abi5/old-sdk/world-plugin.map
EOF
  [ "$fails" -eq "$before" ] && ok "the kept plugins and headers are the history's, verbatim"
else
  ok "not a git checkout with the history: the kept files' provenance is not checked"
fi

echo "compat: $fails failure(s)"
[ "$fails" -eq 0 ]
