// The generic conformance suite (src/check/conformance.hpp, the one `srse check-plugin` runs)
// against every world plugin in the build tree, with every shipped world file it reads and each
// parameter set of kExtraParams: every property must hold. What the properties are is
// srse-check-plugin(1); the suite's own failures on broken plugins are tests/test_check_plugin.sh.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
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
        if (owner == so || (reads != kReadsWorldsOf.end() && Plugin::load(owner)->name() == reads->second))
          list.push_back(w);
      } catch (const PluginError&) {
      }
    }
  }
  return out;
}

// World parameters the conformance test also runs each of a plugin's worlds with, besides none:
// a plugin with options lists here the ones that change its behaviour (srse-plugin(7)).
const std::map<std::string, std::vector<std::vector<std::pair<std::string, std::string>>>>
    kExtraParams = {
        // The mask on each file; each perception on each file, whatever its header says.
        {"grid-maze", {{{"mask", "walls"}}, {{"perception", "walls"}}, {{"perception", "place"}}}},
        // Each perception on each file, whatever its header says.
        {"tmaze", {{{"perception", "aliased"}}, {{"perception", "distinct"}}}},
        // Without place recognition; places with IR and noise; no mask (walls bumped into).
        {"ir-robot", {{{"place", "off"}}, {{"ir", "on"}, {"noise", "0.02"}}, {{"mask", "none"}}}},
};

}  // namespace

TEST_CASE("every plugin in the build tree conforms to the world ABI") {
  const auto plugins = plugins_and_worlds();
  REQUIRE_FALSE(plugins.empty());
  for (const auto& [so, worlds] : plugins) {
    INFO("plugin " << so);
    REQUIRE_FALSE(worlds.empty());  // a plugin ships at least one world file to test with
    auto plugin = Plugin::load(so);
    std::vector<std::vector<std::pair<std::string, std::string>>> param_sets{{}};
    if (auto it = kExtraParams.find(plugin->name()); it != kExtraParams.end())
      param_sets.insert(param_sets.end(), it->second.begin(), it->second.end());
    for (const auto& file : worlds) {
      for (const auto& params : param_sets) {
        INFO("world " << file << ", " << params.size() << " parameter(s)"
                      << (params.empty() ? "" : ": " + params[0].first + "=" + params[0].second));
        check::Target target;
        target.plugin_file = so;
        target.world_file = file.string();
        target.params = params;
        target.seed = 5;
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
