#include "run/plugin_loader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/dll/shared_library.hpp>

#include "run/world_compat.hpp"
#include "srse/types.hpp"

#ifndef SRSE_BUILD_PLUGIN_DIR
#define SRSE_BUILD_PLUGIN_DIR ""
#endif
#ifndef SRSE_INSTALL_PLUGIN_DIR
#define SRSE_INSTALL_PLUGIN_DIR ""
#endif
#ifndef SRSE_BUILD_ROOT
#define SRSE_BUILD_ROOT ""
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

// An exported NUL-terminated string, of which at most `max` bytes are read (a plugin's data is
// not trusted to be terminated).
std::string exported_string(const boost::dll::shared_library& lib, const fs::path& file,
                            const char* symbol, std::size_t max) {
  if (!lib.has(symbol))
    throw PluginError(plugin_label(file) + ": no " + symbol +
                      " symbol (define the ABI symbols with SRSE_WORLD_PLUGIN)");
  const char* s = &lib.get<const char>(symbol);
  return std::string(s, strnlen(s, max));
}

}  // namespace

bool toolchain_compatible(std::string_view plugin, std::string_view host) {
  // Every key=value field but compiler= must be present on both sides with the same value.
  auto fields = [](std::string_view s) {
    std::map<std::string, std::string, std::less<>> out;
    while (!s.empty()) {
      const auto space = s.find(' ');
      const std::string_view field = s.substr(0, space);
      s.remove_prefix(space == std::string_view::npos ? s.size() : space + 1);
      const auto eq = field.find('=');
      if (eq == std::string_view::npos) out.emplace(field, "");
      else if (field.substr(0, eq) != "compiler") out.emplace(field.substr(0, eq), field.substr(eq + 1));
    }
    return out;
  };
  const auto p = fields(plugin);
  return !p.empty() && p == fields(host);
}

std::shared_ptr<Plugin> Plugin::load(const fs::path& file) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) throw PluginError(plugin_label(file) + ": no such file");
  if (!fs::is_regular_file(status))  // a device or a FIFO is never opened: it could block or never end
    throw PluginError(plugin_label(file) + ": not a regular file (" +
                      (fs::is_directory(status) ? "a directory" : fs::is_fifo(status) ? "a FIFO"
                       : fs::is_character_file(status) ? "a character device"
                       : fs::is_block_file(status) ? "a block device" : "a socket") + ")");
  check_elf_file(file);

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
  // The ABI number first: nothing else in the library is trusted before it is one this srse
  // knows the layout of.
  if (!lib->has("srse_world_abi"))
    throw PluginError(plugin_label(file) + ": no srse_world_abi symbol (not an srse world plugin)");
  const std::uint32_t abi = lib->get<const std::uint32_t>("srse_world_abi");
  if (abi < compat::kOldestWorldAbi || abi > kWorldAbi)
    throw PluginError(plugin_label(file) + ": ABI mismatch: plugin has " + std::to_string(abi) + ", srse loads " +
                      std::to_string(compat::kOldestWorldAbi) + " to " + std::to_string(kWorldAbi) +
                      (abi > kWorldAbi ? " (the plugin was built for a newer srse)" : ""));
  // Then the toolchain: std::string and exceptions must mean the same on both sides. ABI 1 and 2
  // export no fingerprint; it is read from the library's symbols.
  const std::string exported = abi >= 3 ? exported_string(*lib, file, "srse_world_toolchain", 256) : "";
  const std::string toolchain = compat::effective_toolchain(abi, exported, file);
  if (!toolchain_compatible(toolchain, SRSE_WORLD_TOOLCHAIN))
    throw PluginError(plugin_label(file) + ": toolchain mismatch: plugin built with " + toolchain +
                      (abi >= 3 ? std::string()
                       : toolchain.find("cxx11-abi=") == std::string::npos && toolchain.find("libstdc++") != std::string::npos
                           ? " (read from its symbols, which do not tell which std::string it uses: ABI " +
                                 std::to_string(abi) + " exports no fingerprint; rebuild it)"
                           : " (read from its symbols: ABI " + std::to_string(abi) + " exports no fingerprint)") +
                      ", srse with " + SRSE_WORLD_TOOLCHAIN);
  auto plugin = std::shared_ptr<Plugin>(new Plugin());
  plugin->version_ = exported_string(*lib, file, "srse_world_version", 64);
  if (!lib->has("srse_create_world"))
    throw PluginError(plugin_label(file) + ": factory srse_create_world missing");
  // ABI 1 and 2 defined it with BOOST_DLL_ALIAS: a `const void*` holding the factory's address,
  // the same 8 bytes as ABI 3's `WorldFactory* const`.
  plugin->factory_ = lib->get<WorldFactory* const>("srse_create_world");
  if (plugin->factory_ == nullptr)
    throw PluginError(plugin_label(file) + ": factory srse_create_world is a null pointer");
  plugin->abi_ = abi;
  if (abi >= 6 && lib->has("srse_world_parameters")) {
    plugin->declares_parameters_ = true;
    try {
      ParamsFunction* const spec = lib->get<ParamsFunction* const>("srse_world_parameters");
      if (spec == nullptr) throw std::runtime_error("srse_world_parameters is a null pointer");
      const ParamSpec& declared = spec();
      plugin->parameters_ = declared.params();
      plugin->parameters_problem_ = declared.problem();
    } catch (const std::exception& e) {
      plugin->parameters_problem_ = std::string("srse_world_parameters() threw: ") + e.what();
    } catch (...) {
      plugin->parameters_problem_ = "srse_world_parameters() threw an unknown exception";
    }
  }
  plugin->path_ = file;
  plugin->name_ = name_of(file);
  plugin->toolchain_ = toolchain;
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
    holder->world = compat::create_world(abi_, factory_, config);
  } catch (const std::exception& e) {
    // Plugins may name themselves already ("grid-maze: ..."); do not say it twice.
    const std::string what = e.what();
    if (what.rfind(name_ + ": ", 0) == 0) throw PluginError("plugin " + what);
    throw PluginError("plugin " + name_ + ": " + what);
  } catch (...) {
    throw PluginError("plugin " + name_ + ": threw an unknown exception on creation");
  }
  if (!holder->world) throw PluginError("plugin " + name_ + ": factory returned no world");
  // One version: the exported one, which `srse worlds`, checkpoints and replays name.
  if (holder->world->info().version != version_)
    throw PluginError("plugin " + name_ + ": WorldInfo::version is '" +
                      holder->world->info().version + "', but the plugin exports '" + version_ +
                      "' (fill it from srse_world_version)");
  World* world = holder->world.get();
  return std::shared_ptr<World>(std::move(holder), world);
}

namespace {

#if defined(__x86_64__)
constexpr int kHostMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kHostMachine = EM_AARCH64;
#else
constexpr int kHostMachine = -1;  // not checked
#endif

// a + b <= limit, without overflow.
bool fits(std::uint64_t offset, std::uint64_t length, std::uint64_t limit) {
  return offset <= limit && length <= limit - offset;
}

}  // namespace

void check_elf_file(const fs::path& file) {
  const std::string label = plugin_label(file);
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const std::uint64_t size = fs::file_size(file, ec);
  if (!in || ec) throw PluginError(label + ": cannot be read");
  Elf64_Ehdr eh{};
  if (size < 4 || !in.read(reinterpret_cast<char*>(&eh), std::min<std::uint64_t>(size, sizeof eh)) ||
      std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    throw PluginError(label + ": not a shared library (no ELF header)");
  if (size < sizeof eh) throw PluginError(label + ": truncated: the ELF header is cut off");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB ||
      eh.e_ident[EI_VERSION] != EV_CURRENT)
    throw PluginError(label + ": not a shared library for this machine (ELF class or byte order)");
  if (eh.e_type != ET_DYN)
    throw PluginError(label + ": not a shared library (ELF type " + std::to_string(eh.e_type) + ")");
  if (kHostMachine >= 0 && eh.e_machine != kHostMachine)
    throw PluginError(label + ": built for another machine (ELF machine " +
                      std::to_string(eh.e_machine) + ")");
  if (eh.e_phentsize != sizeof(Elf64_Phdr) || eh.e_phnum == 0)
    throw PluginError(label + ": malformed ELF file: no usable program headers");
  const std::string has = ", the file has " + std::to_string(size) + " bytes";
  if (!fits(eh.e_phoff, std::uint64_t(eh.e_phnum) * sizeof(Elf64_Phdr), size))
    throw PluginError(label + ": truncated: the program headers end past the end of the file" + has);
  if (eh.e_shoff != 0 && !fits(eh.e_shoff, std::uint64_t(eh.e_shnum) * eh.e_shentsize, size))
    throw PluginError(label + ": truncated: the section headers end past the end of the file" + has);
  std::vector<Elf64_Phdr> ph(eh.e_phnum);
  in.seekg(static_cast<std::streamoff>(eh.e_phoff));
  if (!in.read(reinterpret_cast<char*>(ph.data()),
               static_cast<std::streamsize>(ph.size() * sizeof(Elf64_Phdr))))
    throw PluginError(label + ": cannot read the program headers");
  for (std::size_t i = 0; i < ph.size(); ++i) {
    if (!fits(ph[i].p_offset, ph[i].p_filesz, size))
      throw PluginError(label + ": truncated: segment " + std::to_string(i) + " ends at byte " +
                        std::to_string(ph[i].p_offset + ph[i].p_filesz) + has);
    if (ph[i].p_type == PT_LOAD && ph[i].p_filesz > ph[i].p_memsz)
      throw PluginError(label + ": malformed ELF file: segment " + std::to_string(i) +
                        " is larger in the file than in memory");
  }
}

bool is_bare_plugin_name(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

bool running_from_build_tree() {
  static const bool inside = [] {
    const fs::path root = SRSE_BUILD_ROOT;
    if (root.empty()) return false;
    std::error_code e1, e2;
    const fs::path exe = fs::canonical("/proc/self/exe", e1);
    const fs::path tree = fs::canonical(root, e2);
    if (e1 || e2) return false;
    const auto [t, x] = std::mismatch(tree.begin(), tree.end(), exe.begin(), exe.end());
    return t == tree.end();
  }();
  return inside;
}

std::vector<PluginDirectory> plugin_search_dirs() {
  std::vector<PluginDirectory> dirs;
  auto add = [&](const fs::path& dir, const char* origin) {
    if (dir.empty()) return;
    for (const auto& d : dirs)
      if (d.path == dir) return;
    dirs.push_back({dir, origin});
  };
  if (const char* env = std::getenv("SRSE_PLUGIN_PATH")) {
    std::string_view rest = env;
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      add(fs::path(std::string(rest.substr(0, colon))), "SRSE_PLUGIN_PATH");
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  const fs::path build_dir = SRSE_BUILD_PLUGIN_DIR;
  std::error_code ec;
  if (running_from_build_tree() && !build_dir.empty() && fs::is_directory(build_dir, ec)) {
    add(build_dir, "build tree");
    std::vector<fs::path> subdirs;
    for (const auto& entry : fs::directory_iterator(build_dir, ec))
      if (entry.is_directory(ec)) subdirs.push_back(entry.path());
    std::sort(subdirs.begin(), subdirs.end());  // directory order is not deterministic
    for (const auto& d : subdirs) add(d, "build tree");
  }
  add(SRSE_INSTALL_PLUGIN_DIR, "install directory");
  return dirs;
}

std::vector<fs::path> plugin_search_path() {
  std::vector<fs::path> out;
  for (const auto& d : plugin_search_dirs()) out.push_back(d.path);
  return out;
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

fs::path find_plugin_by_name(const std::string& name, const std::string& source) {
  if (!is_bare_plugin_name(name))
    throw PluginError((source.empty() ? std::string() : source + ": ") + "plugin '" + name +
                      "': a plugin named in a file must be a bare name ([a-z0-9_-], at most 64), "
                      "looked up in the plugin search path (give a path with --plugin)");
  std::string file = name;
  std::replace(file.begin(), file.end(), '-', '_');
  file += ".so";
  const auto dirs = plugin_search_path();
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(dir / file, ec)) return dir / file;
  }
  std::string where;
  for (const auto& d : dirs) where += (where.empty() ? "" : ", ") + d.string();
  throw PluginError("plugin " + name + ": not found (searched " +
                    (where.empty() ? std::string("nothing; set SRSE_PLUGIN_PATH") : where) + ")");
}

fs::path find_plugin(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos) return name_or_path;
  return find_plugin_by_name(name_or_path, "--plugin");
}

std::string plugin_for_world_text(std::string_view text, const fs::path& world_file) {
  // A `plugin: NAME` line among the leading comment and header lines names the plugin.
  for (int n = 0; n < 64 && !text.empty(); ++n) {
    const auto eol = text.find('\n');
    std::string line(text.substr(0, eol));
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    if (n == 0 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 BOM
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == ';') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) break;
    if (line.compare(0, colon, "plugin") == 0) {
      std::string name = line.substr(colon + 1);
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      if (!name.empty()) {
        if (!is_bare_plugin_name(name))
          throw PluginError(world_file.string() + ":" + std::to_string(n + 1) + ": plugin '" + name +
                            "': a plugin named in a file must be a bare name ([a-z0-9_-], at "
                            "most 64), looked up in the plugin search path (give a path with "
                            "--plugin)");
        return name;
      }
    }
  }
  static const std::map<std::string, std::string> by_extension = {{".maze", "grid-maze"}};
  if (auto it = by_extension.find(world_file.extension().string()); it != by_extension.end())
    return it->second;
  throw PluginError(world_file.string() +
                    ": cannot tell which plugin reads it (give --plugin or a 'plugin:' line)");
}

namespace {

constexpr std::uint64_t kMaxWorldFileBytes = 1ull << 28;

std::uint64_t hash_bytes(std::string_view bytes) {
  StateHasher h;
  h.bytes(bytes.data(), bytes.size());
  return h.value();
}

// The whole file, read once through one descriptor (a pipe can be read only once).
std::string read_world_bytes(const fs::path& path, bool& regular) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw PluginError(path.string() + ": " + (err == ENOENT ? std::string("no such file") : std::strerror(err)));
  }
  struct stat st {};
  ::fstat(fd, &st);
  regular = S_ISREG(st.st_mode);
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw PluginError(path.string() + ": is a directory, not a world file");
  }
  std::string bytes;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw PluginError(path.string() + ": cannot read: " + std::strerror(err));
    }
    if (n == 0) break;
    bytes.append(buf, static_cast<std::size_t>(n));
    if (bytes.size() > kMaxWorldFileBytes) {
      ::close(fd);
      throw PluginError(path.string() + ": larger than " + std::to_string(kMaxWorldFileBytes) +
                        " bytes: not a world file");
    }
  }
  ::close(fd);
  return bytes;
}

}  // namespace

std::string plugin_for_world_file(const fs::path& world_file) {
  bool regular = true;
  return plugin_for_world_text(read_world_bytes(world_file, regular), world_file);
}

std::shared_ptr<const WorldSource> WorldSource::open(const fs::path& world_file,
                                                     const std::string& plugin, PluginFrom from) {
  auto s = std::shared_ptr<WorldSource>(new WorldSource());
  s->world_file_ = world_file;
  bool regular = true;
  const std::string bytes = read_world_bytes(world_file, regular);
  s->hash_ = hash_bytes(bytes);
  fs::path plugin_file;
  if (plugin.empty()) plugin_file = find_plugin_by_name(plugin_for_world_text(bytes, world_file), "");
  else if (from == PluginFrom::kCommandLine) plugin_file = find_plugin(plugin);
  else plugin_file = find_plugin_by_name(plugin, "");
  s->plugin_ = Plugin::load(plugin_file);
  s->plugin_path_ = world_file.string();
  if (!regular) {
    // The plugin reads its file by name; give it the bytes already read, not the drained pipe.
    s->memfd_ = ::memfd_create("srse-world", MFD_CLOEXEC);
    if (s->memfd_ < 0 || ::write(s->memfd_, bytes.data(), bytes.size()) != ssize_t(bytes.size()))
      throw PluginError(world_file.string() + ": cannot keep a copy of the world file: " +
                        std::strerror(errno));
    s->plugin_path_ = "/proc/self/fd/" + std::to_string(s->memfd_);
  }
  return s;
}

WorldSource::~WorldSource() {
  if (memfd_ >= 0) ::close(memfd_);
}

std::shared_ptr<World> WorldSource::create(
    std::uint64_t seed, std::vector<std::pair<std::string, std::string>> params) const {
  WorldConfig config;
  config.world_file = plugin_path_;
  config.params = std::move(params);
  config.seed = seed;
  try {
    auto world = plugin_->create(config);
    check_world_info(*world, plugin_->name());
    return world;
  } catch (const PluginError& e) {
    if (memfd_ < 0) throw;
    // Messages name the file as the user gave it, not the private copy.
    std::string msg = e.what();
    for (auto at = msg.find(plugin_path_); at != std::string::npos; at = msg.find(plugin_path_))
      msg.replace(at, plugin_path_.size(), world_file_.string());
    throw PluginError(msg);
  }
}

void check_world_info(const World& world, const std::string& plugin_name) {
  const auto& tokens = world.info().tokens;
  std::vector<std::uint32_t> order(tokens.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  // Stable: of equal names, the first two declared are next to each other, in order.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return tokens[a] < tokens[b]; });
  std::uint32_t first = 0, second = 0;
  bool found = false;
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (tokens[order[i]] != tokens[order[i - 1]]) continue;
    // Of all duplicated names, report the one whose second declaration comes first.
    if (!found || order[i] < second) first = order[i - 1], second = order[i];
    found = true;
    while (i + 1 < order.size() && tokens[order[i + 1]] == tokens[order[i]]) ++i;
  }
  if (found)
    throw PluginError("plugin " + plugin_name + ": token name '" + tokens[first] +
                      "' is declared twice (tokens " + std::to_string(first) + " and " +
                      std::to_string(second) + " of info().tokens); token names must be unique");
}

}  // namespace srse
