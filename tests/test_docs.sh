#!/usr/bin/env bash
# Numbers and lists the documents quote that the code defines, checked against the code: the world
# ABI (src/srse/world.hpp) wherever a document names the current one, the class versions of
# srse-files(5) (the CEREAL_CLASS_VERSION lines of src/io/state_archive.hpp). The tables of
# doc/reproduction.md are the reproduce-check test's.
# Usage: test_docs.sh SRSE SOURCE-DIR
set -u
srse=$1 src=$2
source "$(dirname "$0")/cli_lib.sh"

abi=$(sed -n 's/^inline constexpr std::uint32_t kWorldAbi = \([0-9]*\);$/\1/p' "$src/src/srse/world.hpp")
[ -n "$abi" ] || fail "no kWorldAbi in src/srse/world.hpp"

# The current ABI, as README.md, doc/architecture.md and srse-worlds(1) give it.
for f in README.md doc/architecture.md; do
  got=$(grep -o '`world.hpp`, ABI [0-9]*' "$src/$f" | grep -o '[0-9]*$' | sort -u | tr '\n' ' ')
  [ "$got" = "$abi " ] && ok "$f: ABI $abi" || fail "$f names the current ABI as '$got', world.hpp says $abi"
done
got=$(sed -n 's/.*(currently \([0-9]*\)).*/\1/p; s/.*says \([0-9]*\), whatever ABI.*/\1/p; s/^[a-z\\-]* *[0-9.]* *abi \([0-9]*\) .*/\1/p' \
  "$src/man/srse-worlds.1" | sort -u | tr '\n' ' ')
[ "$got" = "$abi " ] && ok "srse-worlds(1): ABI $abi" || fail "srse-worlds(1) gives the current ABI as '$got', world.hpp says $abi"

# srse-files(5)'s class versions: "NAME at version N" against CEREAL_CLASS_VERSION(TYPE, N).
version_of() { sed -n "s/^CEREAL_CLASS_VERSION(srse::$1, \([0-9]*\))$/\1/p" "$src/src/io/state_archive.hpp"; }
man_version() {  # the version after ".B NAME" (the next "at version N")
  awk -v name="$1" '$0 == ".B " name { on = 1; next } on && match($0, /at version [0-9]+/) {
    print substr($0, RSTART + 11, RLENGTH - 11); exit }' "$src/man/srse-files.5"
}
for pair in "agent Agent" "DPM DynamicPolicyMap" "parameter Params" "trial result TrialResult"; do
  name=${pair% *} type=${pair##* }
  want=$(version_of "$type")
  got=$(man_version "$name")
  [ -n "$want" ] && [ "$got" = "$want" ] && ok "srse-files(5): $name at version $want" ||
    fail "srse-files(5) gives $name version '$got', state_archive.hpp gives $type version '$want'"
done

[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
