// Each loader error of DESIGN.md §4 gives one clear line naming the plugin and what failed.
#include <catch2/catch.hpp>

#include <fstream>

#include "run/plugin_loader.hpp"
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
  const struct {
    fs::path file;
    const char* expected;
  } cases[] = {
      {fs::path(SRSE_TEST_PLUGIN_DIR) / "does_not_exist.so", "no such file"},
      {test::source_dir() / "tests" / "plugins" / "not_a_library.so", "not a shared library"},
      {bad("bad_no_abi"), "no srse_world_abi symbol"},
      {bad("bad_abi_mismatch"), "ABI mismatch: plugin has 1001, srse needs 1"},
      {bad("bad_no_factory"), "factory srse_create_world missing"},
      {bad("bad_throws"), "plugin bad-throws: refusing to create a world"},
      {bad("bad_throws_int"), "plugin bad-throws-int: threw an unknown exception"},
      {bad("bad_null_world"), "plugin bad-null-world: factory returned no world"},
  };
  for (const auto& c : cases) {
    INFO(c.file);
    const std::string msg = load_error(c.file);
    CHECK_THAT(msg, Contains(c.expected));
    if (std::string(c.expected).rfind("plugin bad-", 0) != 0)
      CHECK_THAT(msg, Contains(c.file.string()));
  }
}

TEST_CASE("a truncated ELF file is rejected, not loaded") {
  const fs::path real = find_plugin("grid-maze");
  const fs::path cut = fs::temp_directory_path() / "srse_truncated_plugin.so";
  fs::copy_file(real, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, 200);
  CHECK_THAT(load_error(cut), Catch::Matchers::Contains("cannot be loaded"));
  fs::remove(cut);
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
  const fs::path f = fs::temp_directory_path() / "srse_world_without_plugin.txt";
  { std::ofstream(f) << "name: x\n#.#\n"; }
  CHECK_THROWS_WITH(plugin_for_world_file(f), Catch::Matchers::Contains("cannot tell which plugin"));
  fs::remove(f);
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
