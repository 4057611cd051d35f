// run/world_compat.hpp — loading world plugins built for an earlier ABI (srse-plugin(7),
// COMPATIBILITY).
//
// Every ABI from 1 to 5 declared World with other virtual functions in another order, so a
// plugin built against one of them has that ABI's vtable. The host calls such a plugin's world
// through an adapter: a class that declares World exactly as that ABI did (the same functions
// in the same order, so the calls go through the right slots) and presents it as today's World,
// with the host's documented default for every function that ABI did not have. A plugin of ABI
// 1 or 2 also exports no toolchain fingerprint; the host reads it from the library's dynamic
// symbols instead.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "srse/world.hpp"

namespace srse::compat {

/// The oldest ABI the host loads: every ABI since the first.
inline constexpr std::uint32_t kOldestWorldAbi = 1;

/// Calls the factory of a plugin of ABI `abi` (kOldestWorldAbi .. kWorldAbi), read from its
/// srse_create_world, and gives the world as today's interface: the plugin's own object for
/// ABI kWorldAbi, an adapter for an earlier one; nullptr if the factory returned none. Whatever
/// the factory throws propagates.
std::unique_ptr<World> create_world(std::uint32_t abi, WorldFactory* factory, const WorldConfig& config);

/// The toolchain fingerprint of the plugin file, read from its ELF file: its standard library
/// (libstdc++ or libc++, from DT_NEEDED), libstdc++'s string ABI (cxx11-abi=1 when it refers to a
/// std::__cxx11 name, 0 when it refers to the copy-on-write std::string) and debug mode (a
/// std::__debug name), libc++'s ABI version (std::__1 or __2), and the compiler (its .comment).
/// A field it cannot tell is left out, so that toolchain_compatible() refuses the plugin.
std::string toolchain_from_symbols(const std::filesystem::path& file);

/// The fingerprint a plugin of ABI `abi` is checked with: the exported one (ABI 3 on), with
/// libstdc++'s debug field added from the symbols where it lacks it (ABI 3's first fingerprint,
/// which had none); for ABI 1 and 2, which export none, the one read from the symbols.
std::string effective_toolchain(std::uint32_t abi, std::string_view exported,
                                const std::filesystem::path& file);

}  // namespace srse::compat
