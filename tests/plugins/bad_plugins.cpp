// Deliberately broken world plugins, one per loader error (tests/test_loader.cpp). Each is built
// from this file with one BAD_* macro defined.
#include <memory>

#include "srse/world.hpp"

namespace {
[[maybe_unused]] std::unique_ptr<srse::World> create_world(const srse::WorldConfig&) {
#if defined(BAD_THROWS)
  throw srse::WorldError("refusing to create a world");
#elif defined(BAD_THROWS_INT)
  throw 42;
#else
  return nullptr;
#endif
}
}  // namespace

#if defined(BAD_NO_ABI)
BOOST_DLL_ALIAS(create_world, srse_create_world)
#elif defined(BAD_ABI_MISMATCH)
extern "C" BOOST_SYMBOL_EXPORT const std::uint32_t srse_world_abi = ::srse::kWorldAbi + 1000;
BOOST_DLL_ALIAS(create_world, srse_create_world)
#elif defined(BAD_NO_FACTORY)
extern "C" BOOST_SYMBOL_EXPORT const std::uint32_t srse_world_abi = ::srse::kWorldAbi;
#else
SRSE_WORLD_PLUGIN(create_world, "0.0.1")
#endif
