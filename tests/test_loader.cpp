// Each loader error of srse-plugin(7) gives one clear line naming the plugin and what failed.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

#include "run/plugin_loader.hpp"
#include "srse/types.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;

namespace {

fs::path bad(const std::string& name) { return fs::path(SRSE_TEST_PLUGIN_DIR) / (name + ".so"); }

std::string load_error(const fs::path& file) {
  try {
    auto plugin = Plugin::load(file);
    WorldConfig config;
    config.world_file = test::latent_maze().string();
    plugin->create(config);
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);  // one line
    return msg;
  }
  return "no error";
}

}  // namespace

TEST_CASE("loader errors: each names the plugin and the failure") {
  using Catch::Matchers::Contains;
  const std::string mismatch = "ABI mismatch: plugin has " + std::to_string(kWorldAbi + 1000) +
                               ", srse loads 1 to " + std::to_string(kWorldAbi) +
                               " (the plugin was built for a newer srse)";
  // ABI 6: every ABI since the first loads (srse-plugin(7), COMPATIBILITY).
  CHECK(mismatch == "ABI mismatch: plugin has 1006, srse loads 1 to 6 (the plugin was built for a newer srse)");
  const std::string toolchain = "toolchain mismatch: plugin built with " +
                                std::string(SRSE_WORLD_TOOLCHAIN).replace(
                                    std::string(SRSE_WORLD_TOOLCHAIN).find("cxx11-abi=1"), 11,
                                    "cxx11-abi=0") +
                                ", srse with " SRSE_WORLD_TOOLCHAIN;
  const struct {
    fs::path file;
    std::string expected;
  } cases[] = {
      {fs::path(SRSE_TEST_PLUGIN_DIR) / "does_not_exist.so", "no such file"},
      {test::source_dir() / "tests" / "plugins" / "not_a_library.so", "not a shared library"},
      {bad("bad_no_abi"), "no srse_world_abi symbol"},
      {bad("bad_abi_mismatch"), mismatch},
      {bad("bad_abi_zero"), "ABI mismatch: plugin has 0, srse loads 1 to 6"},
      // ABI 1 did not require a version; a plugin without one is refused by name.
      {bad("bad_abi1_no_version"), "no srse_world_version symbol (define the ABI symbols with SRSE_WORLD_PLUGIN)"},
      // Nor a fingerprint: one read from symbols that do not tell the std::string ABI is refused
      // (what else they tell depends on the compiler and its options: gcc's -O2 code nothing,
      // clang's ASan code the standard library).
      {bad("bad_abi1_untold"), "ABI 1 exports no fingerprint"},
      {bad("bad_no_factory"), "factory srse_create_world missing"},
      {bad("bad_throws"), "plugin bad-throws: refusing to create a world"},
      {bad("bad_throws_int"), "plugin bad-throws-int: threw an unknown exception"},
      {bad("bad_null_world"), "plugin bad-null-world: factory returned no world"},
      {bad("bad_cxx11_abi"), toolchain},
      {bad("bad_version_differs"),
       "plugin bad-version-differs: WorldInfo::version is '0.0.2', but the plugin exports "
       "'0.0.1' (fill it from srse_world_version)"},
  };
  for (const auto& c : cases) {
    INFO(c.file);
    const std::string msg = load_error(c.file);
    CHECK_THAT(msg, Contains(c.expected));
    if (c.expected.rfind("plugin bad-", 0) != 0)
      CHECK_THAT(msg, Contains(c.file.string()));
  }
}

TEST_CASE("every truncation of a real plugin is refused before dlopen (no SIGBUS)") {
  const fs::path real = find_plugin("grid-maze");
  const std::uintmax_t size = fs::file_size(real);
  const test::PrivateDir dir;
  const fs::path cut = fs::path(dir.path) / "truncated.so";
  std::vector<std::uintmax_t> lengths = {0, 1, 4, 63, 64, 65, 200, 2000, 4096, size - 1};
  for (std::uintmax_t n = 0; n < size; n += size / 64 + 1) lengths.push_back(n);
  for (std::uintmax_t n : lengths) {
    INFO("cut to " << n << " of " << size << " bytes");
    fs::copy_file(real, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, n);
    CHECK_THROWS_AS(check_elf_file(cut), PluginError);
    CHECK_THROWS_AS(Plugin::load(cut), PluginError);
  }
  CHECK_THAT(load_error(cut), Catch::Matchers::Contains("truncated"));
  fs::copy_file(real, cut, fs::copy_options::overwrite_existing);
  CHECK_NOTHROW(check_elf_file(cut));
}

TEST_CASE("a plugin name read from a file is a bare name") {
  for (const char* good : {"grid-maze", "tmaze", "ir_robot", "a", "x-1_2"}) CHECK(is_bare_plugin_name(good));
  for (const char* bad : {"", "/tmp/x/evil.so", "../evil", "evil.so", "Grid", "a b", "x\n",
                          "./x", "grid-maze/"})
    CHECK_FALSE(is_bare_plugin_name(bad));
  CHECK_FALSE(is_bare_plugin_name(std::string(65, 'a')));
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(find_plugin_by_name("/tmp/x/evil.so", "checkpoint c.srck"),
                    Contains("checkpoint c.srck: plugin '/tmp/x/evil.so': a plugin named in a file "
                             "must be a bare name"));
  CHECK_THROWS_WITH(plugin_for_world_text("; evil\nplugin: /tmp/x/evil.so\nname: e\n", "e.maze"),
                    Contains("e.maze:2: plugin '/tmp/x/evil.so'"));
  CHECK(plugin_for_world_text("\xEF\xBB\xBFplugin: grid-maze\n", "w.txt") == "grid-maze");
  // Only the command line may give a path, and it is used as it is.
  CHECK(find_plugin("/some/where/x.so") == "/some/where/x.so");
}

TEST_CASE("a world file that can be read only once (a pipe) is read once") {
  const std::string text = R"(name: pipe
#S.G#
)";
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  REQUIRE(::write(fds[1], text.data(), text.size()) == ssize_t(text.size()));
  ::close(fds[1]);
  const fs::path pipe_path = "/proc/self/fd/" + std::to_string(fds[0]);
  auto source = WorldSource::open(pipe_path, "grid-maze");
  ::close(fds[0]);
  // Two worlds from the one read, and the hash of exactly those bytes.
  auto a = source->create(1), b = source->create(2);
  CHECK(a->info().world_name == "pipe");
  CHECK(b->info().tokens == a->info().tokens);
  StateHasher h;
  h.bytes(text.data(), text.size());
  CHECK(source->hash() == h.value());
}

TEST_CASE("the tests, inside the build tree, search the build tree") {
  CHECK(running_from_build_tree());
  bool build_tree = false;
  for (const auto& d : plugin_search_dirs()) build_tree = build_tree || d.origin == "build tree";
  CHECK(build_tree);
}

TEST_CASE("plugins are found by name in the build tree and through SRSE_PLUGIN_PATH") {
  const fs::path p = find_plugin("grid-maze");
  CHECK(p.filename() == "grid_maze.so");
  CHECK_THROWS_WITH(find_plugin("no-such-world"), Catch::Matchers::Contains("not found"));
  setenv("SRSE_PLUGIN_PATH", SRSE_TEST_PLUGIN_DIR, 1);
  CHECK(find_plugin("bad-throws") == bad("bad_throws"));
  unsetenv("SRSE_PLUGIN_PATH");
  CHECK_THROWS(find_plugin("bad-throws"));
}

TEST_CASE("the world file names its plugin by a header line or its extension") {
  CHECK(plugin_for_world_file(test::latent_maze()) == "grid-maze");
  const test::PrivateDir dir;
  const fs::path f = fs::path(dir.path) / "world_without_plugin.txt";
  { std::ofstream(f) << "name: x\n#.#\n"; }
  CHECK_THROWS_WITH(plugin_for_world_file(f), Catch::Matchers::Contains("cannot tell which plugin"));
}

TEST_CASE("the library stays loaded while a world from it lives") {
  std::shared_ptr<World> world;
  {
    auto plugin = Plugin::load(find_plugin("grid-maze"));
    WorldConfig config;
    config.world_file = test::latent_maze().string();
    world = plugin->create(config);
  }  // the Plugin is gone; the world's code must still be mapped
  world->reset(1);
  std::vector<std::uint32_t> tokens;
  world->observe(tokens);
  CHECK(tokens.size() == 1);
  CHECK(world->info().name == "grid-maze");
}

TEST_CASE("the toolchain fingerprint: the standard library and its ABI must match, the compiler not") {
  const std::string host = SRSE_WORLD_TOOLCHAIN;
  // The compiler that built this test (and srse with it): the sanitizer tree is clang's.
#if defined(__clang__)
  const std::string compiler = "clang-" + std::to_string(__clang_major__);
#else
  const std::string compiler = "gcc-" + std::to_string(__GNUC__);
#endif
  CHECK(host == "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=" + compiler);
  CHECK(toolchain_compatible(host, host));
  CHECK(toolchain_compatible("stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=clang-16",
                             "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=gcc-12"));
  CHECK(toolchain_compatible("compiler=gcc-14 stdlib=libstdc++ debug=0 cxx11-abi=1",
                             "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=gcc-12"));
  CHECK_FALSE(toolchain_compatible("stdlib=libstdc++ cxx11-abi=0 debug=0 compiler=gcc-12",
                                   "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=gcc-12"));
  CHECK_FALSE(toolchain_compatible("stdlib=libstdc++ cxx11-abi=1 debug=1 compiler=gcc-12",
                                   "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=gcc-12"));
  CHECK_FALSE(toolchain_compatible("stdlib=libc++ abi=1 compiler=clang-16",
                                   "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=gcc-12"));
  CHECK_FALSE(toolchain_compatible("stdlib=libstdc++ compiler=gcc-12",
                                   "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=gcc-12"));
  CHECK_FALSE(toolchain_compatible("", host));
  CHECK_FALSE(toolchain_compatible("compiler=gcc-12", "compiler=gcc-12"));
}

TEST_CASE("a WorldError thrown in a plugin is caught as srse::WorldError by the host") {
  auto plugin = Plugin::load(bad("bad_throws_in_act"));
  WorldConfig config;
  auto world = plugin->create(config);
  world->reset(1);
  world->act(1);
  world->act(1);
  CHECK_THROWS_AS(world->act(1), WorldError);  // the third response: "the robot fell over"
}
