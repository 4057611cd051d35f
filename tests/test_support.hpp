// Helpers shared by the tests that load real plugins from the build tree.
#pragma once

#include <filesystem>
#include <string>

#include "run/plugin_loader.hpp"

namespace srse::test {

inline std::filesystem::path source_dir() { return SRSE_SOURCE_DIR; }
inline std::filesystem::path latent_maze() { return source_dir() / "worlds" / "latent-33.maze"; }

inline std::shared_ptr<World> open_latent(std::uint64_t seed = 1) {
  return open_world(latent_maze(), "", seed);
}

}  // namespace srse::test
