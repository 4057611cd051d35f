// The generic conformance suite (src/check/conformance.hpp, the one `srse check-plugin` runs)
// against every world plugin in the build tree, with every shipped world file it reads: with no
// parameters (on the first of its files also with each declared choice, the property "declared
// choices") and with each parameter set of the plugin's plugins/NAME/tests/conformance.params
// (on the first file): every property must hold. What the properties are is
// srse-check-plugin(1); the suite's own failures on broken plugins are tests/test_check_plugin.sh.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "check/conformance.hpp"
#include "run/plugin_loader.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;

namespace {

// Plugins that read another plugin's world files: ir-robot reads the grid maze's (srse-robot(7)).
const std::map<std::string, std::string> kReadsWorldsOf = {{"ir-robot", "grid-maze"}};

// Whether a world file says `moves: 8` (srse-maze(5)): a grid of eight moves is grid-maze's
// alone; ir-robot, whose robot turns and drives in four directions, refuses it.
bool eight_moves(const fs::path& file) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("moves:", 0) == 0) return line.find('8') != std::string::npos;
  return false;
}

// Every plugin built into the build tree, with the shipped world files that it reads.
std::map<fs::path, std::vector<fs::path>> plugins_and_worlds() {
  std::map<fs::path, std::vector<fs::path>> out;
  std::vector<fs::path> built;
  for (const auto& e : fs::recursive_directory_iterator(SRSE_BUILD_PLUGIN_DIR))
    if (e.path().extension() == ".so") built.push_back(e.path());
  std::vector<fs::path> worlds;
  for (const auto& e : fs::directory_iterator(test::source_dir() / "worlds")) worlds.push_back(e.path());
  std::sort(worlds.begin(), worlds.end());
  for (const auto& so : built) {
    const auto reads = kReadsWorldsOf.find(Plugin::load(so)->name());  // every built plugin loads
    auto& list = out[so];
    for (const auto& w : worlds) {
      try {
        const fs::path owner = find_plugin(plugin_for_world_file(w));
        if (owner == so || (reads != kReadsWorldsOf.end() && Plugin::load(owner)->name() == reads->second &&
                            !eight_moves(w)))
          list.push_back(w);
      } catch (const PluginError&) {
      }
    }
  }
  return out;
}

using Params = std::vector<std::pair<std::string, std::string>>;

// The parameter sets of plugins/DIR/tests/conformance.params, DIR the plugin's folder (the one
// its .so is built in): one set a line, KEY=VALUE separated by spaces, '#' comments.
std::vector<Params> extra_params(const fs::path& so) {
  std::vector<Params> sets;
  std::ifstream in(test::source_dir() / "plugins" / so.parent_path().filename() / "tests" / "conformance.params");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    Params set;
    std::istringstream words(line);
    for (std::string kv; words >> kv;) {
      const auto eq = kv.find('=');
      REQUIRE(eq != std::string::npos);
      set.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

std::string describe(const Params& params) {
  std::string s;
  for (const auto& [k, v] : params) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s.empty() ? "no parameters" : s;
}

}  // namespace

TEST_CASE("every plugin in the build tree conforms to the world ABI") {
  const auto plugins = plugins_and_worlds();
  REQUIRE_FALSE(plugins.empty());
  for (const auto& [so, worlds] : plugins) {
    INFO("plugin " << so);
    REQUIRE_FALSE(worlds.empty());  // a plugin ships at least one world file to test with
    const auto extras = extra_params(so);
    for (std::size_t f = 0; f < worlds.size(); ++f) {
      // The first file with every declared choice and every extra set; the others as they are.
      std::vector<Params> sets{{}};
      if (f == 0) sets.insert(sets.end(), extras.begin(), extras.end());
      for (const auto& params : sets) {
        INFO("world " << worlds[f] << ", " << describe(params));
        check::Target target;
        target.plugin_file = so;
        target.world_file = worlds[f].string();
        target.params = params;
        target.seed = 5;
        target.each_choice = f == 0 && params.empty();
        const auto outcomes = check::Checker(target).run();
        REQUIRE(outcomes.size() == check::properties().size());
        for (const auto& o : outcomes) {
          INFO(o.line());
          CHECK(o.held);
        }
      }
    }
  }
}
