// run/plugin_loader.hpp — finding and loading world plugins (DESIGN.md §4).
//
// A plugin is a shared module exporting `srse_world_abi` and the `srse_create_world` alias. The
// loader checks that the file is an ELF shared object, loads it with rtld_now | rtld_local,
// checks the ABI number before touching anything else, then looks up the factory. Every World it
// creates holds the library, so the code cannot be unloaded while a world object lives.
//
// Search order for a plugin named NAME (file NAME with '-' → '_' plus ".so"):
//   each directory of $SRSE_PLUGIN_PATH (':'-separated), the build tree's plugin directory and
//   its sub-directories, then the install directory.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "srse/world.hpp"

namespace boost::dll {
class shared_library;
}

namespace srse {

/// A plugin problem; what() is "<what>: <why>", ready to be printed after "srse: ".
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Plugin {
 public:
  /// Loads the plugin at `file`. Throws PluginError: no such file, not a shared library, no srse
  /// ABI symbol, ABI mismatch, factory missing.
  static std::shared_ptr<Plugin> load(const std::filesystem::path& file);

  /// Creates a world; the world keeps this plugin's library loaded. A plugin that throws is
  /// reported as PluginError "plugin NAME: <its message>".
  std::shared_ptr<World> create(const WorldConfig& config) const;

  const std::filesystem::path& path() const { return path_; }
  /// The file's stem with '_' → '-' (e.g. "grid-maze").
  const std::string& name() const { return name_; }
  /// The exported srse_world_version, or "unknown" if the plugin exports none.
  const std::string& version() const { return version_; }

 private:
  Plugin() = default;
  std::filesystem::path path_;
  std::string name_;
  std::string version_ = "unknown";
  std::shared_ptr<boost::dll::shared_library> lib_;
  WorldFactory* factory_ = nullptr;
};

/// The directories searched, in order.
std::vector<std::filesystem::path> plugin_search_path();
/// Every plugin file (*.so) in the search path, first occurrence of each name, sorted by name.
std::vector<std::filesystem::path> plugin_files();
/// Resolves a plugin name ("grid-maze") or a path (containing '/') to a file; throws PluginError.
std::filesystem::path find_plugin(const std::string& name_or_path);
/// The plugin that reads `world_file`: its `plugin: NAME` header line, else its extension
/// (".maze" → "grid-maze"). Throws PluginError when neither tells.
std::string plugin_for_world_file(const std::filesystem::path& world_file);

/// Loads the plugin for `world_file` (or `plugin_name` if not empty) and creates the world.
std::shared_ptr<World> open_world(const std::filesystem::path& world_file,
                                  const std::string& plugin_name, std::uint64_t seed,
                                  std::vector<std::pair<std::string, std::string>> params = {});

}  // namespace srse
