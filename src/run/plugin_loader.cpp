#include "run/plugin_loader.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include <dlfcn.h>

#include <boost/dll/shared_library.hpp>

#ifndef SRSE_BUILD_PLUGIN_DIR
#define SRSE_BUILD_PLUGIN_DIR ""
#endif
#ifndef SRSE_INSTALL_PLUGIN_DIR
#define SRSE_INSTALL_PLUGIN_DIR ""
#endif

namespace srse {

namespace fs = std::filesystem;

namespace {

std::string plugin_label(const fs::path& file) { return "plugin " + file.string(); }

std::string name_of(const fs::path& file) {
  std::string name = file.stem().string();
  std::replace(name.begin(), name.end(), '_', '-');
  return name;
}

bool is_elf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  return in.read(magic, 4) && magic[0] == 0x7f && magic[1] == 'E' && magic[2] == 'L' &&
         magic[3] == 'F';
}

void add_dir(std::vector<fs::path>& dirs, const fs::path& dir) {
  if (dir.empty()) return;
  if (std::find(dirs.begin(), dirs.end(), dir) == dirs.end()) dirs.push_back(dir);
}

}  // namespace

std::shared_ptr<Plugin> Plugin::load(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw PluginError(plugin_label(file) + ": no such file");
  if (!is_elf(file)) throw PluginError(plugin_label(file) + ": not a shared library");

  auto lib = std::make_shared<boost::dll::shared_library>();
  boost::dll::fs::error_code load_ec;
  lib->load(boost::dll::fs::path(file.string()),
            boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, load_ec);
  if (load_ec || !lib->is_loaded()) {
    // Boost reports only an errno; the dynamic loader's own reason is what a user needs.
    std::string why = load_ec.message();
    if (void* h = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      ::dlclose(h);
    } else if (const char* e = ::dlerror()) {
      why = e;
    }
    throw PluginError(plugin_label(file) + ": cannot be loaded: " + why);
  }
  // The ABI number first: nothing else in the library is trusted before it matches.
  if (!lib->has("srse_world_abi"))
    throw PluginError(plugin_label(file) + ": no srse_world_abi symbol (not an srse world plugin)");
  const std::uint32_t abi = lib->get<const std::uint32_t>("srse_world_abi");
  if (abi != kWorldAbi)
    throw PluginError(plugin_label(file) + ": ABI mismatch: plugin has " + std::to_string(abi) +
                      ", srse needs " + std::to_string(kWorldAbi));
  if (!lib->has("srse_create_world"))
    throw PluginError(plugin_label(file) + ": factory srse_create_world missing");

  auto plugin = std::shared_ptr<Plugin>(new Plugin());
  plugin->path_ = file;
  plugin->name_ = name_of(file);
  if (lib->has("srse_world_version")) {
    const char* v = &lib->get<const char>("srse_world_version");
    plugin->version_.assign(v, strnlen(v, 64));
  }
  plugin->factory_ = &lib->get_alias<WorldFactory>("srse_create_world");
  plugin->lib_ = std::move(lib);
  return plugin;
}

std::shared_ptr<World> Plugin::create(const WorldConfig& config) const {
  // Members are destroyed in reverse order: the world before the library that holds its code.
  struct Holder {
    std::shared_ptr<boost::dll::shared_library> lib;
    std::unique_ptr<World> world;
  };
  auto holder = std::make_shared<Holder>();
  holder->lib = lib_;
  try {
    holder->world = factory_(config);
  } catch (const std::exception& e) {
    // Plugins may name themselves already ("grid-maze: ..."); do not say it twice.
    const std::string what = e.what();
    if (what.rfind(name_ + ": ", 0) == 0) throw PluginError("plugin " + what);
    throw PluginError("plugin " + name_ + ": " + what);
  } catch (...) {
    throw PluginError("plugin " + name_ + ": threw an unknown exception on creation");
  }
  if (!holder->world) throw PluginError("plugin " + name_ + ": factory returned no world");
  World* world = holder->world.get();
  return std::shared_ptr<World>(std::move(holder), world);
}

std::vector<fs::path> plugin_search_path() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("SRSE_PLUGIN_PATH")) {
    std::string_view rest = env;
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      add_dir(dirs, fs::path(std::string(rest.substr(0, colon))));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  const fs::path build_dir = SRSE_BUILD_PLUGIN_DIR;
  std::error_code ec;
  if (!build_dir.empty() && fs::is_directory(build_dir, ec)) {
    add_dir(dirs, build_dir);
    std::vector<fs::path> subdirs;
    for (const auto& entry : fs::directory_iterator(build_dir, ec))
      if (entry.is_directory(ec)) subdirs.push_back(entry.path());
    std::sort(subdirs.begin(), subdirs.end());  // directory order is not deterministic
    for (const auto& d : subdirs) add_dir(dirs, d);
  }
  add_dir(dirs, SRSE_INSTALL_PLUGIN_DIR);
  return dirs;
}

std::vector<fs::path> plugin_files() {
  std::map<std::string, fs::path> by_name;
  for (const auto& dir : plugin_search_path()) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".so" && entry.is_regular_file(ec))
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) by_name.emplace(name_of(f), f);  // the first found wins
  }
  std::vector<fs::path> out;
  for (auto& [name, file] : by_name) out.push_back(file);
  return out;
}

fs::path find_plugin(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos) return name_or_path;
  std::string file = name_or_path;
  std::replace(file.begin(), file.end(), '-', '_');
  file += ".so";
  const auto dirs = plugin_search_path();
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(dir / file, ec)) return dir / file;
  }
  std::string where;
  for (const auto& d : dirs) where += (where.empty() ? "" : ", ") + d.string();
  throw PluginError("plugin " + name_or_path + ": not found (searched " +
                    (where.empty() ? std::string("nothing; set SRSE_PLUGIN_PATH") : where) + ")");
}

std::string plugin_for_world_file(const fs::path& world_file) {
  std::ifstream in(world_file);
  if (!in) throw PluginError(world_file.string() + ": cannot open");
  // A `plugin: NAME` line among the leading comment and header lines names the plugin.
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == ';') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) break;
    if (line.compare(0, colon, "plugin") == 0) {
      std::string name = line.substr(colon + 1);
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      if (!name.empty()) return name;
    }
  }
  static const std::map<std::string, std::string> by_extension = {{".maze", "grid-maze"}};
  if (auto it = by_extension.find(world_file.extension().string()); it != by_extension.end())
    return it->second;
  throw PluginError(world_file.string() +
                    ": cannot tell which plugin reads it (give --plugin or a 'plugin:' line)");
}

std::shared_ptr<World> open_world(const fs::path& world_file, const std::string& plugin_name,
                                  std::uint64_t seed,
                                  std::vector<std::pair<std::string, std::string>> params) {
  std::error_code ec;
  if (!fs::exists(world_file, ec)) throw PluginError(world_file.string() + ": no such file");
  const std::string name = plugin_name.empty() ? plugin_for_world_file(world_file) : plugin_name;
  auto plugin = Plugin::load(find_plugin(name));
  WorldConfig config;
  config.world_file = world_file.string();
  config.params = std::move(params);
  config.seed = seed;
  return plugin->create(config);
}

}  // namespace srse
