// tests/test_knowledge.cpp — ACS2's knowledge measure (run/knowledge.hpp), on worlds small enough
// to enumerate by hand.
#include <catch2/catch.hpp>

#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/agent.hpp"
#include "run/knowledge.hpp"
#include "run/plugin_loader.hpp"
#include "test_support.hpp"

namespace {

using namespace srse;

// A world file written into `dir`.
std::string write_maze(const test::PrivateDir& dir, const std::string& text) {
  const std::string path = dir.path + "/w.maze";
  std::ofstream(path) << text;
  return path;
}

using Named = std::tuple<std::string, std::string, std::string>;  // before, response, after

std::set<Named> named(const TransitionTable& table, const WorldInfo& info) {
  std::set<Named> out;
  for (const auto& t : table.transitions) {
    REQUIRE(t.before.size() == 1);
    REQUIRE(t.after.size() == 1);
    out.emplace(info.tokens[t.before[0]], info.responses[t.response].name, info.tokens[t.after[0]]);
  }
  return out;
}

// The corridor S . G: three cells, loc:0,0 loc:0,1 loc:0,2, four moves.
constexpr const char* kCorridor = "name: corridor\nplugin: grid-maze\nS.G\n";
constexpr ResponseId kEast = 1, kWest = 3;

// The corridor's world and its table.
struct Corridor {
  test::PrivateDir dir;
  std::shared_ptr<World> copy = WorldSource::open(write_maze(dir, kCorridor))->create(1);
  TransitionTable table = enumerate_transitions(*copy, 1, {}).value();
};

}  // namespace

TEST_CASE("knowledge: the transitions of a three-cell corridor, by hand", "[knowledge]") {
  test::PrivateDir dir;
  const auto source = WorldSource::open(write_maze(dir, kCorridor));
  const auto copy = source->create(1);
  // From S only E moves; from the middle E and W; from G nothing (the trial is over there). A
  // move into a wall leaves the cell as it was and is no transition.
  const auto table = enumerate_transitions(*copy, 1, {});
  REQUIRE(table);
  CHECK(table->states == 3);
  CHECK(named(*table, copy->info()) == std::set<Named>{{"loc:0,0", "E", "loc:0,1"},
                                                      {"loc:0,1", "E", "loc:0,2"},
                                                      {"loc:0,1", "W", "loc:0,0"}});
  // From a running world's state: the same table, and the running world is not touched.
  const auto running = source->create(1);
  running->reset(9);
  running->act(kEast);
  const auto hash = running->state_hash();
  const auto from_running = enumerate_transitions(*copy, 1, running->save());
  REQUIRE(from_running);
  CHECK(named(*from_running, copy->info()) == named(*table, copy->info()));
  CHECK(running->state_hash() == hash);
  // Too many states: no table.
  CHECK_FALSE(enumerate_transitions(*copy, 1, {}, 2));
}

TEST_CASE("knowledge: a transition is known when a hypothesis of Cm above the threshold predicts it", "[knowledge]") {
  const Corridor c;
  const TransitionTable* table = &c.table;
  const auto& tokens = c.copy->info().tokens;
  Agent agent(Params{}, {1.0, 1.0, 1.0, 1.0}, 3);
  const double threshold = agent.params().reliable_rate;  // 0.9
  REQUIRE(threshold == 0.9);
  // Nothing known by an agent that has seen nothing.
  CHECK(measure_knowledge(agent, tokens, *table, threshold).known == 0);
  CHECK(measure_knowledge(agent, tokens, *table, threshold).total == 3);

  const SignId a = agent.make_sign({agent.intern_token("loc:0,0")});
  const SignId b = agent.make_sign({agent.intern_token("loc:0,1")});
  const SignId g = agent.make_sign({agent.intern_token("loc:0,2")});
  agent.create_hypothesis(a, kEast, b, 1, 0.95);                      // known: S E -> middle
  const HypothesisId back = agent.create_hypothesis(b, kWest, a, 1, 0.85);  // below the threshold
  agent.create_hypothesis(b, kEast, g, 2, 0.99);                      // a delay of 2 is no step
  agent.create_hypothesis(b, kEast, a, 1, 0.99);                      // predicts what does not follow
  agent.create_hypothesis(a, kWest, b, 1, 0.99);                      // the response of no transition
  const Knowledge one = measure_knowledge(agent, tokens, *table, threshold);
  CHECK(one.known == 1);
  CHECK(one.total == 3);
  CHECK(one.share() == Approx(1.0 / 3));

  agent.set_cm(back, 0.95);
  CHECK(measure_knowledge(agent, tokens, *table, threshold).known == 2);
  const HypothesisId last = agent.create_hypothesis(b, kEast, g, 1, 0.9);  // at the threshold: not above
  CHECK(measure_knowledge(agent, tokens, *table, threshold).known == 2);
  agent.set_cm(last, 0.91);
  const Knowledge all = measure_knowledge(agent, tokens, *table, threshold);
  CHECK(all.known == 3);
  CHECK(all.share() == 1.0);
}

TEST_CASE("knowledge: a conjunction counts where all its tokens are observed, a temporal sign never", "[knowledge]") {
  const Corridor c;
  const TransitionTable* table = &c.table;
  const auto& tokens = c.copy->info().tokens;
  Agent agent(Params{}, {1.0, 1.0, 1.0, 1.0}, 3);
  const TokenId ta = agent.intern_token("loc:0,0"), tb = agent.intern_token("loc:0,1");
  const SignId b = agent.make_sign({tb});
  // "loc:0,0 and loc:0,1 at once" never holds in a world of one token a cell; "loc:0,0 a step
  // ago" needs the trace, which a state does not give.
  agent.create_hypothesis(agent.make_sign({ta, tb}), kEast, b, 1, 0.99);
  const TokenId before = agent.temporal_token(tb, 1);
  agent.create_hypothesis(agent.make_sign({ta, before}), kEast, b, 1, 0.99);
  CHECK(measure_knowledge(agent, tokens, *table, 0.9).known == 0);
}

TEST_CASE("knowledge: Woods1's transitions are the king's moves of a 3x3 room, less the end's", "[knowledge]") {
  // Nine cells, each joined to each of its up to eight neighbours: 6 + 6 side by side and 8
  // diagonal, 20 pairs, 40 moves; the end, a corner, has three, which are never taken.
  const auto copy = WorldSource::open(test::source_dir() / "worlds" / "woods1.maze")->create(1);
  const auto table = enumerate_transitions(*copy, 1, {});
  REQUIRE(table);
  CHECK(table->states == 9);
  CHECK(table->transitions.size() == 37);
}

TEST_CASE("knowledge: srse run --knowledge prints it and runs exactly the run without it", "[knowledge]") {
  const std::string world = (test::source_dir() / "worlds" / "woods1.maze").string();
  const std::string with = test::srse_output("run " + world + " --trials 6 --seed 3 --knowledge");
  const std::string without = test::srse_output("run " + world + " --trials 6 --seed 3");
  const auto last_line = [](const std::string& out) {
    const auto end = out.find_last_not_of('\n');
    return out.substr(out.rfind('\n', end) + 1, end - out.rfind('\n', end));
  };
  // The final state hash is the animat's whole state: the measure took nothing from it.
  CHECK(last_line(with) == last_line(without));
  CHECK(last_line(with).find("final state hash") != std::string::npos);
  CHECK(with.find("knowledge\n") != std::string::npos);             // the column's header
  CHECK(with.find("knowledge: ") != std::string::npos);            // the summary line
  CHECK(with.find(" of 37 transitions at the end") != std::string::npos);
  CHECK(without.find("knowledge") == std::string::npos);
}

TEST_CASE("knowledge: srse experiment --knowledge adds one last CSV column and changes nothing else", "[knowledge]") {
  test::PrivateDir dir;
  const std::string args = "experiment latent-learning --world " +
                           (test::source_dir() / "worlds" / "woods1.maze").string() +
                           " --animats 2 --trials 3 --reward-trial 2 --agent all --no-plot --out ";
  test::srse_output(args + dir.path + "/off > /dev/null");
  test::srse_output(args + dir.path + "/on --knowledge > /dev/null");
  const auto lines = [](const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  const auto off = lines(dir.path + "/off/latent-learning.csv");
  const auto on = lines(dir.path + "/on/latent-learning.csv");
  REQUIRE(off.size() == on.size());
  REQUIRE(off.size() > 1);
  CHECK(on[0] == off[0] + ",knowledge_mean");
  std::size_t srse_rows = 0;
  for (std::size_t i = 1; i < on.size(); ++i) {
    INFO(on[i]);
    REQUIRE(on[i].rfind(off[i] + ",", 0) == 0);  // the row as it was, then the column
    const std::string value = on[i].substr(off[i].size() + 1);
    if (on[i].rfind("latent-learning,srse,", 0) == 0) {
      ++srse_rows;
      REQUIRE_FALSE(value.empty());
      CHECK(std::stod(value) >= 0.0);
      CHECK(std::stod(value) <= 1.0);
    } else {
      CHECK(value.empty());  // the baselines have no hypotheses
    }
  }
  CHECK(srse_rows == 9);  // three groups, three trials
}
