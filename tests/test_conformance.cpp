// The generic conformance test every world plugin in the build tree must pass (OpenSpiel's
// RandomSimTest, adapted): random simulation with invariants, reset determinism, and save/load
// round trips that leave state_hash unchanged and the continuation identical, the availability
// mask (legal_responses) and what acting on an unavailable response does, and a rendering that
// does not depend on the canvas size.
#include <catch2/catch.hpp>

#include <map>
#include <string>
#include <utility>

#include "run/plugin_loader.hpp"
#include "srse/rng.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;

namespace {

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
    auto plugin = Plugin::load(so);
    auto& list = out[so];
    for (const auto& w : worlds) {
      try {
        if (find_plugin(plugin_for_world_file(w)) == so) list.push_back(w);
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
        {"grid-maze", {{{"mask", "walls"}}}},
};

std::vector<std::uint32_t> legal(const World& w) {
  std::vector<std::uint32_t> responses{0xdead};  // legal_responses() replaces, not appends
  w.legal_responses(responses);
  return responses;
}

// Sorted, unique, below `count`: what observe() and legal_responses() both promise.
bool is_id_set(const std::vector<std::uint32_t>& ids, std::size_t count) {
  return std::is_sorted(ids.begin(), ids.end()) &&
         std::adjacent_find(ids.begin(), ids.end()) == ids.end() &&
         std::all_of(ids.begin(), ids.end(), [&](std::uint32_t t) { return t < count; });
}

// The mask now: a set of responses, not empty while the trial is not over.
void check_mask(const World& w) {
  const auto mask = legal(w);
  REQUIRE(is_id_set(mask, w.info().responses.size()));
  if (!w.done()) REQUIRE_FALSE(mask.empty());
}

// Acting on each response the mask leaves out does not throw and leaves a valid observation;
// the state is restored after each.
void check_unavailable(World& w) {
  const auto mask = legal(w);
  const auto saved = w.save();
  std::vector<std::uint32_t> obs;
  for (std::uint32_t r = 0; r < w.info().responses.size(); ++r) {
    if (std::binary_search(mask.begin(), mask.end(), r)) continue;
    INFO("unavailable response " << r);
    REQUIRE_NOTHROW(w.act(r));
    REQUIRE_NOTHROW(w.observe(obs));
    REQUIRE(is_id_set(obs, w.info().tokens.size()));
    check_mask(w);
    w.load(saved);
  }
}

struct Trajectory {
  std::vector<std::uint64_t> hashes;
  std::vector<std::vector<std::uint32_t>> observations;
  std::vector<std::vector<std::uint32_t>> masks;
  bool operator==(const Trajectory&) const = default;
};

Trajectory simulate(World& w, Rng& rng, int steps) {
  Trajectory t;
  std::vector<std::uint32_t> obs;
  const auto& info = w.info();
  for (int i = 0; i < steps && !w.done(); ++i) {
    w.act(uniform_below(rng, static_cast<std::uint32_t>(info.responses.size())));
    w.observe(obs);
    t.observations.push_back(obs);
    t.hashes.push_back(w.state_hash());
    t.masks.push_back(legal(w));
  }
  return t;
}

// The first cell of `part` that differs from the same cell of `whole`, as "x,y: 'a' style n,
// not 'b' style m", or "" if none does.
std::string first_difference(const Canvas& part, const Canvas& whole) {
  for (int y = 0; y < part.height(); ++y) {
    for (int x = 0; x < part.width(); ++x) {
      const Cell &a = part.at(x, y), &b = whole.at(x, y);
      if (a.ch == b.ch && a.style == b.style) continue;
      return std::to_string(x) + "," + std::to_string(y) + ": '" + a.ch + "' style " +
             std::to_string(int(a.style)) + ", not '" + b.ch + "' style " +
             std::to_string(int(b.style));
    }
  }
  return "";
}

// Canvas::put clips, so a world draws in its own coordinates whatever the canvas: the viewer
// renders into one large canvas to find the map's extent and the robot, then shows the part
// that fits its panel. A world that laid itself out by the canvas size, or threw on a small
// one, would break that. So: the same cells in canvases of every shape, down to none, as in
// one of the viewer's size (256 x 256); something drawn at 80 x 24; one robot to follow.
void check_render(const World& world, const Overlay& overlay) {
  Canvas whole(256, 256);
  REQUIRE_NOTHROW(world.render(whole, overlay));
  int robots = 0;
  for (int y = 0; y < whole.height(); ++y)
    for (int x = 0; x < whole.width(); ++x) robots += whole.at(x, y).style == CellStyle::kRobot;
  CHECK(robots == 1);
  for (const auto& [w, h] : {std::pair{80, 24}, {3, 2}, {1, 1}, {0, 0}, {256, 1}, {1, 256}}) {
    INFO("canvas " << w << " x " << h);
    Canvas part(w, h);
    REQUIRE_NOTHROW(world.render(part, overlay));
    CHECK(first_difference(part, whole) == "");
  }
  Canvas screen(80, 24);
  world.render(screen, overlay);
  bool drew = false;
  for (int y = 0; y < screen.height(); ++y)
    drew = drew || screen.row_text(y).find_first_not_of(' ') != std::string::npos;
  CHECK(drew);
}

// Everything the ABI promises, for one world configuration.
void check_world(const Plugin& plugin, const WorldConfig& config) {
  auto world = plugin.create(config);
  const WorldInfo& info = world->info();

  // Info: a name, the exported version, responses with positive costs, a valid end token.
  CHECK(info.name == plugin.name());
  CHECK(info.version == plugin.version());
  REQUIRE_FALSE(info.responses.empty());
  for (const auto& r : info.responses) CHECK(r.cost > 0.0);
  REQUIRE_FALSE(info.tokens.empty());
  CHECK(info.end_token < info.tokens.size());

  // Random simulation: observations sorted, unique, in range; done only at the end token; the
  // mask a set of responses, not empty before the end; acting on what it leaves out is defined
  // (checked in the first episodes, where every step restores the state after each try).
  Rng rng(17, 1);
  for (int episode = 0; episode < 20; ++episode) {
    world->reset(mix_seed(3, episode));
    std::vector<std::uint32_t> obs;
    for (int step = 0; step < 2000 && !world->done(); ++step) {
      world->observe(obs);
      REQUIRE(is_id_set(obs, info.tokens.size()));
      check_mask(*world);
      if (episode < 3) check_unavailable(*world);
      world->act(uniform_below(rng, static_cast<std::uint32_t>(info.responses.size())));
    }
    check_mask(*world);
    if (world->done()) {
      world->observe(obs);
      CHECK(std::binary_search(obs.begin(), obs.end(), info.end_token));
    }
  }
  CHECK_THROWS_AS(world->act(static_cast<std::uint32_t>(info.responses.size())), WorldError);

  // reset with a seed is deterministic: two worlds, same seed, same actions, same hashes and
  // masks.
  auto other = plugin.create(config);
  for (std::uint64_t seed : {1ull, 2ull, 99ull}) {
    world->reset(seed);
    other->reset(seed);
    CHECK(world->state_hash() == other->state_hash());
    CHECK(legal(*world) == legal(*other));
    Rng ra(seed, 2), rb(seed, 2);
    CHECK(simulate(*world, ra, 300) == simulate(*other, rb, 300));
  }

  // save/load round trip at several points: same hash and mask, identical continuation.
  for (int cut : {0, 1, 7, 50}) {
    world->reset(11);
    Rng r(cut, 9);
    simulate(*world, r, cut);
    const auto bytes = world->save();
    const auto hash = world->state_hash();
    auto restored = plugin.create(config);
    restored->reset(12345);
    restored->load(bytes);
    CHECK(restored->state_hash() == hash);
    CHECK(restored->save() == bytes);
    CHECK(legal(*restored) == legal(*world));
    Rng ca(cut, 10), cb(cut, 10);
    CHECK(simulate(*world, ca, 200) == simulate(*restored, cb, 200));
  }

  // Bad saved state is rejected and leaves the state unchanged.
  const auto before = world->state_hash();
  auto garbage = world->save();
  garbage.resize(garbage.size() / 2);
  CHECK_THROWS_AS(world->load(garbage), WorldError);
  CHECK_THROWS_AS(world->load({}), WorldError);
  CHECK(world->state_hash() == before);

  Overlay overlay;
  overlay.goal_tokens = {info.end_token, 1u << 30};
  check_render(*world, overlay);
}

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
        WorldConfig config;
        config.world_file = file.string();
        config.params = params;
        config.seed = 5;
        check_world(*plugin, config);
      }
    }
  }
}
