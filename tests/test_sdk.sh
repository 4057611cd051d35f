#!/usr/bin/env bash
# The plugin SDK (srse-plugin(7)): what a plugin exports, the toolchain check, and the
# out-of-tree example built against a staged install with pkg-config alone.
# Usage: test_sdk.sh symbols|toolchain|example SRSE SOURCE-DIR BUILD-DIR
set -u
what=$1
srse=$2
src=$3
build=$4
. "$(dirname "$0")/cli_lib.sh"

abi_symbols="srse_create_world srse_world_abi srse_world_toolchain srse_world_version"

# exports_only_abi FILE [srse_world_parameters]: its defined dynamic symbols are exactly the ABI
# symbols, and srse_world_parameters when it is named (a plugin that declares its parameters).
exports_only_abi() {
  local got want
  got=$(nm -D --defined-only "$1" | awk '{print $NF}' | sort | tr '\n' ' ')
  want=$(echo $abi_symbols ${2:-} | tr ' ' '\n' | sort | tr '\n' ' ')
  if [ "$got" = "$want" ]; then
    ok "$1 exports the $(echo $want | wc -w) ABI symbols only"
  else
    fail "$1 exports $(echo $got | wc -w) symbols, not the ABI symbols only ($want): $got"
  fi
}

symbols() {  # every in-tree plugin (plugins/ and the conforming test plugins)
  local n=0
  for so in $(find "$build/plugins" -name '*.so' | sort); do
    exports_only_abi "$so" srse_world_parameters  # every in-tree plugin declares its parameters
    n=$((n + 1))
  done
  exports_only_abi "$build/tests/bad_cxx11_abi.so"
  [ "$n" -ge 2 ] || fail "found only $n plugins under $build/plugins"
}

toolchain() {  # a plugin built with _GLIBCXX_USE_CXX11_ABI=0 is refused by name
  local bad=$build/tests/bad_cxx11_abi.so line
  # compiler= names the one that built the tree (gcc for build/, clang for build-sanitize/).
  line="srse: plugin $tmp/dir/bad_cxx11_abi.so: toolchain mismatch: plugin built with stdlib=libstdc++ cxx11-abi=0 debug=0 compiler="
  mkdir -p "$tmp/dir"
  ln -s "$bad" "$tmp/dir/bad_cxx11_abi.so"
  SRSE_PLUGIN_PATH=$tmp/dir expect 1 "toolchain mismatch" -- "$srse" worlds
  grep -qF -- "$line" "$tmp/err" || fail "srse worlds: the refusal does not name both fingerprints: $(cat "$tmp/err")"
  grep -qF -- ", srse with stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=" "$tmp/err" ||
    fail "srse worlds: the refusal does not give srse's fingerprint: $(cat "$tmp/err")"
  grep -q bad-cxx11-abi "$tmp/out" && fail "srse worlds lists the mismatched plugin as usable: $(cat "$tmp/out")"
  grep -q '^grid-maze ' "$tmp/out" || fail "srse worlds no longer lists grid-maze beside it: $(cat "$tmp/out")"
  printf 'plugin: bad-cxx11-abi\n' >"$tmp/one.world"
  SRSE_PLUGIN_PATH=$tmp/dir expect 1 "$line" -- "$srse" run "$tmp/one.world" --trials 1
  expect 1 "plugin $bad: toolchain mismatch" -- "$srse" run "$tmp/one.world" --plugin "$bad" --trials 1
}

example() {  # install srse into a staging directory, build the example against it, use it
  local stage=$tmp/stage pc bin plugins ex=$tmp/example
  meson install -C "$build" --destdir "$stage" --no-rebuild --quiet >"$tmp/install.log" 2>&1 ||
    { fail "meson install --destdir: $(tail -5 "$tmp/install.log")"; return; }
  pc=$(find "$stage" -name srse-world.pc -print -quit)
  bin=$(find "$stage" -path '*/bin/srse' -print -quit)
  plugins=$(find "$stage" -type d -path '*/srse/plugins' -print -quit)
  [ -n "$pc" ] && [ -x "$bin" ] && [ -n "$plugins" ] ||
    { fail "the install lacks srse-world.pc, bin/srse or the plugin directory"; return; }
  grep -q '^prefix=${pcfiledir}' "$pc" ||
    fail "srse-world.pc is not relocatable ($(grep '^prefix=' "$pc")): meson configure $build -Dpkgconfig.relocatable=true"
  grep -l 'DESIGN' "$(dirname "$pc")"/../../../include/srse/* 2>/dev/null &&
    fail "an installed header cites a document that is not installed"
  [ -f "$(dirname "$bin")/../share/srse/worlds/latent-33.maze" ] || fail "the world files are not installed"

  # pkg-config alone: no source-tree include path may reach the compiler.
  PKG_CONFIG_PATH=$(dirname "$pc") meson setup "$ex" "$src/examples/corridor-world" >"$tmp/setup.log" 2>&1 ||
    { fail "meson setup of the example: $(tail -5 "$tmp/setup.log")"; return; }
  ninja -C "$ex" >"$tmp/ninja.log" 2>&1 || { fail "building the example: $(tail -20 "$tmp/ninja.log")"; return; }
  ok "the example builds against the staged install with PKG_CONFIG_PATH only"
  grep -qF -- "$src/src" "$ex/build.ninja" && fail "the example's build uses the source tree's headers"
  exports_only_abi "$ex/corridor.so" srse_world_parameters
  local lines
  lines=$(wc -l <"$src/examples/corridor-world/corridor.cpp")
  [ "$lines" -lt 100 ] && ok "corridor.cpp has $lines lines" || fail "corridor.cpp has $lines lines (< 100)"
  # srse-plugin(7) shows the file itself.
  sed -n '/^\.\\" BEGIN examples\/corridor-world\/corridor.cpp/,/^\.\\" END/p' "$src/man/srse-plugin.7" |
    sed '1,2d;$d' | sed '$d' | sed -e 's/^\\&//' -e 's/\\(aq/\x27/g' -e 's/\\-/-/g' -e 's/\\e/\\/g' >"$tmp/man.cpp"
  cmp -s "$tmp/man.cpp" "$src/examples/corridor-world/corridor.cpp" && ok "srse-plugin(7) shows corridor.cpp as it is" ||
    fail "srse-plugin(7)'s EXAMPLES differ from examples/corridor-world/corridor.cpp: $(diff "$tmp/man.cpp" "$src/examples/corridor-world/corridor.cpp" | head -5)"

  # The installed srse runs it, found by name through SRSE_PLUGIN_PATH.
  local world=$src/examples/corridor-world/corridor-6.world
  SRSE_PLUGIN_PATH=$ex expect 0 "" -- "$bin" run "$world" --trials 4 --goal end --goal-from-trial 3
  grep -q '^# srse run corridor-6 (corridor 1.1.0)' "$tmp/out" || fail "srse run: unexpected header: $(head -1 "$tmp/out")"
  grep -q '^mean steps per trial' "$tmp/out" || fail "srse run: no summary: $(cat "$tmp/out")"
  SRSE_PLUGIN_PATH=$ex expect 0 "" -- "$bin" worlds
  local abi
  abi=$(sed -n 's/^inline constexpr std::uint32_t kWorldAbi = \([0-9]*\);$/\1/p' "$src/src/srse/world.hpp")
  grep -q "^corridor  *1.1.0  *abi $abi " "$tmp/out" || fail "srse worlds does not list corridor 1.1.0: $(cat "$tmp/out")"
  # The installed srse check-plugin passes it: every property holds.
  expect 0 "" -- "$bin" check-plugin "$ex/corridor.so" --world "$world"
  grep -q '^corridor 1.1.0: all [0-9]* properties hold$' "$tmp/out" ||
    fail "check-plugin on the example: $(tail -3 "$tmp/out")"
  # The example as it was shipped before ABI 6 (ecd4358, kept verbatim in tests/plugins/compat/abi5)
  # builds the same way, unchanged, and passes check-plugin: an outside plugin keeps building.
  local old=$tmp/example-abi5
  PKG_CONFIG_PATH=$(dirname "$pc") meson setup "$old" "$src/tests/plugins/compat/abi5/corridor-world" >"$tmp/setup5.log" 2>&1 ||
    { fail "meson setup of the ABI 5 example: $(tail -5 "$tmp/setup5.log")"; return; }
  ninja -C "$old" >"$tmp/ninja5.log" 2>&1 || { fail "building the ABI 5 example: $(tail -20 "$tmp/ninja5.log")"; return; }
  ok "the example of ABI 5 builds against the staged install with PKG_CONFIG_PATH only"
  expect 0 "" -- "$bin" check-plugin "$old/corridor.so" --world "$src/tests/plugins/compat/abi5/corridor-world/corridor-6.world"
  grep -q '^corridor 1.0.0: all [0-9]* properties hold$' "$tmp/out" ||
    fail "check-plugin on the ABI 5 example: $(tail -3 "$tmp/out")"
  SRSE_PLUGIN_PATH=$old expect 0 "" -- "$bin" run "$src/tests/plugins/compat/abi5/corridor-world/corridor-6.world" --trials 3
  # The installed srse finds the default experiment world in its own share/ directory.
  (cd "$tmp" && SRSE_PLUGIN_PATH=$plugins expect 0 "" -- "$bin" experiment latent-learning \
     --animats 1 --trials 2 --reward-trial 2 --no-plot --out "$tmp/results") || fails=$((fails + 1))
}

case $what in
  symbols | toolchain | example) $what ;;
  *) fail "unknown test '$what'" ;;
esac
[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
