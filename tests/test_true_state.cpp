// The analysis-only true state (srse::TrueState, srse-plugin(7) TRUE STATE): the experiments'
// shortest-route search tells states apart by it, so that how a world is perceived does not
// change the route; a host can enumerate every state of a world from the start with save(),
// load(), act() and key() (what a share of the world's (state, response) transitions needs);
// and the host's checks of a world that breaks the contract.
#include <catch2/catch.hpp>

#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "run/experiment.hpp"
#include "run/plugin_loader.hpp"
#include "run/world_calls.hpp"
#include "test_support.hpp"

using namespace srse;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using WorldParams = std::vector<std::pair<std::string, std::string>>;

namespace {

fs::path world(const std::string& name) { return test::source_dir() / "worlds" / name; }

// The experiment's shortest route on a world (one animat, one short trial: the search comes first).
std::uint64_t shortest(const fs::path& file, const std::string& plugin = "", const WorldParams& params = {}) {
  ExperimentConfig c;
  c.name = "latent-learning";
  c.world_file = file.string();
  c.plugin = plugin;
  c.world_params = params;
  c.groups = latent_learning_groups(1);
  c.animats = 1;
  c.trials = 1;
  c.max_steps = 20;
  return run_experiment(c).shortest_route;
}

using Bytes = std::vector<std::uint8_t>;

// Every state reachable from reset(0), told apart by the true state's key: for each state and
// every response, load() its save(), act(), and key() the result (twice, to see it is one).
struct Enumerated {
  std::size_t states = 0, transitions = 0;
  std::set<std::vector<std::uint32_t>> observations;
};

Enumerated enumerate(World& w) {
  const TrueState* truth = find_capability<TrueState>(std::as_const(w));
  REQUIRE(truth != nullptr);
  Enumerated e;
  std::map<Bytes, Bytes> saved;  // key -> a save() of a state with it
  std::deque<Bytes> frontier;
  w.reset(0);
  Bytes key;
  truth->key(key);
  saved[key] = w.save();
  frontier.push_back(key);
  const auto n = static_cast<std::uint32_t>(w.info().responses.size());
  std::vector<std::uint32_t> obs;
  while (!frontier.empty()) {
    const Bytes state = saved[frontier.front()];
    frontier.pop_front();
    w.load(state);
    w.observe(obs);
    e.observations.insert(obs);
    for (std::uint32_t r = 0; r < n; ++r) {
      Bytes next, again;
      w.load(state);
      w.act(r);
      truth->key(next);
      w.load(state);
      w.act(r);
      truth->key(again);
      REQUIRE(next == again);  // a deterministic world: one key after each (state, response)
      ++e.transitions;
      if (saved.emplace(next, w.save()).second) frontier.push_back(next);
    }
  }
  e.states = saved.size();
  return e;
}

std::shared_ptr<World> make(const fs::path& file, const WorldParams& params = {}, const std::string& plugin = "") {
  return WorldSource::open(file, plugin)->create(0, params);
}

}  // namespace

TEST_CASE("true state: the shortest route does not depend on how the world is perceived") {
  // The latent-learning maze: 9 responses (paper §3.2, figure 2), seen as places or as walls.
  CHECK(shortest(world("latent-33.maze")) == 9);
  CHECK(shortest(world("latent-33.maze"), "", {{"perception", "walls"}}) == 9);
  // The aliased corridors and the 14-unit T-maze: the same route as the same maze with places
  // perceived (before the true state, the search told states apart by observation: 0).
  const std::uint64_t corridors = shortest(world("aliased-corridors.maze"), "", {{"perception", "place"}});
  CHECK(corridors == 11);
  CHECK(shortest(world("aliased-corridors.maze")) == corridors);
  const std::uint64_t tmaze = shortest(world("tolman-honzik-14.tmaze"));
  CHECK(tmaze == 59);
  CHECK(shortest(world("tolman-honzik-14-aliased.tmaze")) == tmaze);
  // The robot without place recognition, on the grid maze's cells.
  CHECK(shortest(world("latent-33.maze"), "ir-robot", {{"place", "off"}}) == 9);
  // A world without the capability is searched by its observations: ABI 2's grid-maze (through
  // the adapter), whose places identify its states.
  const fs::path abi2 = test::source_dir() / "tests" / "plugins" / "compat" / "abi2" / "latent-33.maze";
  const std::string abi2_plugin = (fs::path(SRSE_TEST_PLUGIN_DIR) / "plugins" / "compat" / "abi2" / "old-sdk" / "grid_maze.so").string();
  REQUIRE(find_capability<TrueState>(std::as_const(*make(abi2, {}, abi2_plugin))) == nullptr);
  CHECK(shortest(abi2, abi2_plugin) == 9);
}

TEST_CASE("true state: a host enumerates every state of a world, which observations cannot") {
  // The T-maze perceived as places and headings: every state reachable is one token (tmaze.hpp).
  const auto distinct = make(world("tolman-honzik-14.tmaze"));
  const auto aliased = make(world("tolman-honzik-14-aliased.tmaze"));
  const Enumerated d = enumerate(*distinct), a = enumerate(*aliased);
  CHECK(d.states == distinct->info().tokens.size());
  CHECK(d.observations.size() == d.states);
  CHECK(a.states == d.states);  // the same maze, whatever the animal perceives
  CHECK(a.transitions == a.states * 4);
  CHECK(a.observations.size() < a.states / 4);  // a handful of views for hundreds of states
  // The aliased corridors: one state per open cell reachable from the start, as perceived by place.
  const auto by_place = make(world("aliased-corridors.maze"), {{"perception", "place"}});
  const auto by_walls = make(world("aliased-corridors.maze"));
  const Enumerated p = enumerate(*by_place), w = enumerate(*by_walls);
  CHECK(p.states == by_place->info().tokens.size());
  CHECK(w.states == p.states);
  CHECK(w.observations.size() < w.states);
}

TEST_CASE("true state: the host refuses a key or a route that breaks the contract, naming the call") {
  const auto plugin = Plugin::load(fs::path(SRSE_TEST_PLUGIN_DIR) / "bad_true_state.so");
  const auto w = plugin->create(WorldConfig{});
  WorldCalls calls(*w);
  REQUIRE(calls.has_true_state());
  calls.reset(0, 0);
  Bytes key;
  calls.true_state_key(key, 0);
  CHECK(key == Bytes{0, 0});
  CHECK(calls.true_state_route(0) == 0);
  calls.act(1, 1);
  calls.act(1, 2);
  CHECK_THROWS_MATCHES(calls.true_state_route(2), PluginError,
                       Catch::Matchers::Message("plugin bad-corridor: agent step 2: route() reported route 4, but route_names() lists 1"));
  calls.act(1, 3);
  CHECK_THROWS_MATCHES(calls.true_state_key(key, 3), PluginError,
                       Catch::Matchers::Message("plugin bad-corridor: agent step 3: key() reported an empty key (a true state's key is not empty)"));
  // The experiment's search meets it too, and stops with that line.
  ExperimentConfig c;
  c.name = "latent-learning";
  c.world_file = world("latent-33.maze").string();  // any file: the plugin reads none
  c.plugin = (fs::path(SRSE_TEST_PLUGIN_DIR) / "bad_true_state.so").string();
  c.groups = latent_learning_groups(1);
  c.animats = 1;
  c.trials = 1;
  CHECK_THROWS_WITH(run_experiment(c), Contains("key() reported an empty key"));
  // A world of an earlier ABI offers no capability, whatever it is asked.
  const auto old = Plugin::load(fs::path(SRSE_TEST_PLUGIN_DIR) / "plugins" / "compat" / "abi5" / "old-sdk" / "metric.so");
  WorldConfig mc;
  mc.world_file = (test::source_dir() / "tests" / "plugins" / "compat" / "abi5" / "metric-4.world").string();
  CHECK_FALSE(WorldCalls(*old->create(mc)).has_true_state());
}
