// run/plugin_loader.hpp — finding and loading world plugins (srse-plugin(7)).
//
// A plugin is a shared module exporting the ABI symbols of srse/world.hpp. The loader checks that
// the file is an ELF shared object, loads it with rtld_now | rtld_local, checks the ABI number
// before touching anything else (any ABI from compat::kOldestWorldAbi to kWorldAbi), then the
// toolchain fingerprint, then reads the version, the factory and the declared parameters. Every
// World it creates holds the library, so the code cannot be unloaded while a world object lives;
// a world of an earlier ABI is called through an adapter (run/world_compat.hpp).
//
// Search order for a plugin named NAME (file NAME with '-' → '_' plus ".so"):
//   each directory of $SRSE_PLUGIN_PATH (':'-separated); the build tree's plugin directory and
//   its sub-directories, only when this executable itself lies inside the build tree (the
//   uninstalled srse and the tests); then the install directory. A plugin name read from a
//   file (world, checkpoint, replay) must be a bare name; only the command line gives a path.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "srse/params.hpp"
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
  /// Loads the plugin at `file`. Throws PluginError: no such file, not a shared library, an ABI
  /// symbol missing, an ABI this srse does not load, toolchain mismatch.
  static std::shared_ptr<Plugin> load(const std::filesystem::path& file);

  /// Creates a world; the world keeps this plugin's library loaded. A plugin that throws is
  /// reported as PluginError "plugin NAME: <its message>"; so is a world whose
  /// WorldInfo::version is not the exported version.
  std::shared_ptr<World> create(const WorldConfig& config) const;

  const std::filesystem::path& path() const { return path_; }
  /// The file's stem with '_' → '-' (e.g. "grid-maze").
  const std::string& name() const { return name_; }
  /// The exported srse_world_version.
  const std::string& version() const { return version_; }
  /// The toolchain fingerprint the plugin was checked with: its srse_world_toolchain (or, for ABI
  /// 1 and 2, which export none, the one read from its symbols; compat::effective_toolchain).
  const std::string& toolchain() const { return toolchain_; }
  /// The ABI the plugin was built for (its srse_world_abi).
  std::uint32_t abi() const { return abi_; }
  /// The parameters it declares (srse_world_parameters, srse/params.hpp); empty when it declares
  /// none, as every plugin before ABI 6 does.
  const std::vector<ParamInfo>& parameters() const { return parameters_; }
  /// Whether it exports srse_world_parameters.
  bool declares_parameters() const { return declares_parameters_; }
  /// Why its declared parameters are wrong (ParamSpec::problem, or what their function threw),
  /// or "".
  const std::string& parameters_problem() const { return parameters_problem_; }

 private:
  Plugin() = default;
  std::filesystem::path path_;
  std::string name_;
  std::string version_;
  std::string toolchain_;
  std::uint32_t abi_ = 0;
  std::vector<ParamInfo> parameters_;
  bool declares_parameters_ = false;
  std::string parameters_problem_;
  std::shared_ptr<boost::dll::shared_library> lib_;
  WorldFactory* factory_ = nullptr;
};

/// Whether a plugin built with toolchain fingerprint `plugin` may be loaded by a host built with
/// `host` (SRSE_WORLD_TOOLCHAIN): every field but compiler= must be equal (srse-plugin(7),
/// COMPATIBILITY).
bool toolchain_compatible(std::string_view plugin, std::string_view host);

/// Checks, before dlopen, that `file` is an ELF shared object for this machine whose headers
/// and every segment lie inside the file (the dynamic loader trusts them: a truncated library
/// would kill srse with SIGBUS). Throws PluginError "plugin FILE: <why>".
void check_elf_file(const std::filesystem::path& file);

/// True for a plugin name a file may carry: 1 to 64 of [a-z0-9_-]. Such a name is looked up in
/// the plugin search path only; a path never is.
bool is_bare_plugin_name(std::string_view name);

/// Whether this process is the uninstalled srse (or a test) inside the build tree, which alone
/// searches the build tree's plugins.
bool running_from_build_tree();
/// A directory searched for plugins, and why: "SRSE_PLUGIN_PATH", "build tree" or "install
/// directory".
struct PluginDirectory {
  std::filesystem::path path;
  std::string origin;
};
/// The directories searched, in order: $SRSE_PLUGIN_PATH, then (uninstalled only) the build
/// tree's plugin directory and its sub-directories, then the install directory.
std::vector<PluginDirectory> plugin_search_dirs();
/// The same, paths only.
std::vector<std::filesystem::path> plugin_search_path();
/// Every plugin file (*.so) in the search path, first occurrence of each name, sorted by name.
std::vector<std::filesystem::path> plugin_files();
/// Resolves a bare plugin name ("grid-maze") in the search path; throws PluginError. `source`
/// says where the name was read ("world file x.maze"), for the error when it is not bare.
std::filesystem::path find_plugin_by_name(const std::string& name, const std::string& source);
/// Resolves a command-line --plugin: a bare name, or a path (containing '/') used as it is.
std::filesystem::path find_plugin(const std::string& name_or_path);
/// The plugin named by a world file's text: its `plugin: NAME` header line (a bare name), else
/// the file's extension (".maze" → "grid-maze"). Throws PluginError when neither tells.
std::string plugin_for_world_text(std::string_view text, const std::filesystem::path& world_file);
/// The same, reading the file.
std::string plugin_for_world_file(const std::filesystem::path& world_file);

/// A world file read once: the one way the host opens a world from a file, a plugin, a seed and
/// parameters (`srse run`, `view`, `experiment`, and every checkpoint and replay loaded):
/// `WorldSource::open(file, plugin, from)->create(seed, params)`. Its bytes are hashed (an
/// Animat keeps the source its world is made from, and the checkpoints and replays it writes
/// carry that source's hash), its plugin is chosen from them, and the plugin is
/// given the file itself — or, for a pipe or another file that cannot be read twice
/// (`/dev/stdin`), a private in-memory copy of the bytes read. Worlds can be created from it on
/// several threads at once (`srse experiment` makes every animat's world from one source).
class WorldSource {
 public:
  /// How the plugin is chosen: from the world file's text, from a file's header (a bare name),
  /// or from the command line (a bare name or a path).
  enum class PluginFrom { kWorldFile, kSavedFile, kCommandLine };
  static std::shared_ptr<const WorldSource> open(const std::filesystem::path& world_file,
                                                 const std::string& plugin = {},
                                                 PluginFrom from = PluginFrom::kCommandLine);
  ~WorldSource();

  const std::filesystem::path& world_file() const { return world_file_; }
  std::uint64_t hash() const { return hash_; }
  const Plugin& plugin() const { return *plugin_; }
  /// A new world from this file (WorldConfig::world_file is the path the plugin can read, seed
  /// and params as given), checked with check_world_info. Throws PluginError.
  std::shared_ptr<World> create(std::uint64_t seed,
                                std::vector<std::pair<std::string, std::string>> params = {}) const;

 private:
  WorldSource() = default;
  std::filesystem::path world_file_;
  std::string plugin_path_;  ///< what the plugin opens: world_file_ or /proc/self/fd/N
  int memfd_ = -1;
  std::uint64_t hash_ = 0;
  std::shared_ptr<Plugin> plugin_;
};

/// The host's rules on a new world's info() that the interface cannot express: token names are
/// unique (the animat interns tokens by name, so two world tokens of one name would be merged).
/// Throws PluginError "plugin NAME: token name 'x' is declared twice (tokens 3 and 7 of
/// info().tokens); token names must be unique".
void check_world_info(const World& world, const std::string& plugin_name);

}  // namespace srse
