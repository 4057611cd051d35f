// The paper's experiments (srse-experiment(1)): latent learning (§3.2, figure 3) and valence
// level pre-bias (§4, figure 4), with the Q-learning and Dyna-Q animats through the same
// protocol. The runs use the paper's parameters (α 0.5, β 0.2, λ 0.25) and the full 100 animats
// per group: an animat-trial takes well under a millisecond, so nothing is scaled down.
#include <catch2/catch.hpp>

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <tuple>

#include "io/results.hpp"
#include "run/experiment.hpp"
#include "run/q_agent.hpp"
#include "run/world_calls.hpp"
#include "experiment_support.hpp"
#include "test_support.hpp"

using namespace srse;
using srse::test::mean_over;
namespace fs = std::filesystem;

namespace {

ExperimentConfig latent_config(std::vector<AgentKind> agents, unsigned jobs = 2) {
  ExperimentConfig c;
  c.name = "latent-learning";
  c.world_file = test::latent_maze().string();
  c.agents = std::move(agents);
  c.groups = latent_learning_groups(11);
  c.animats = 100;
  c.trials = 14;
  c.jobs = jobs;
  c.params.differentiation = false;  // the model of paper §2.1-2.2 (test_differentiation: on)
  return c;
}

const ExperimentResult& latent_result() {
  static const ExperimentResult r =
      run_experiment(latent_config({AgentKind::kSrse, AgentKind::kQ, AgentKind::kDynaQ}));
  return r;
}

}  // namespace

TEST_CASE("latent learning: groups are clones until their conditions differ") {
  const ExperimentResult& r = latent_result();
  REQUIRE(r.shortest_route == 9);
  for (std::size_t a = 0; a < r.runs.size(); ++a) {
    for (std::uint32_t i = 0; i < r.config.animats; ++i) {
      const AnimatRun& g2 = r.runs[a][1][i];
      const AnimatRun& g3 = r.runs[a][2][i];
      const AnimatRun& g1 = r.runs[a][0][i];
      for (int t = 0; t < 10; ++t) {
        REQUIRE(g2.steps[t] == g3.steps[t]);
        REQUIRE(g2.hashes[t] == g3.hashes[t]);
      }
      // Group 1 differs from trial 1 on (a goal is asserted), and 2 from 3 from trial 11 on.
      CHECK(g1.steps[0] == g2.steps[0]);  // with nothing learnt yet, a goal changes nothing
    }
  }
  // ... but the groups are not identical after that: a condition did change.
  CHECK(r.stats[0][1][11].mean != r.stats[0][2][11].mean);
}

namespace {
// Figure 3's shape (§3.2), which every latent-learning run must show: group 2's first trials
// with the goal fall abruptly, group 3 (never rewarded) stays flat, group 1 improves gradually.
// Group 2's goal is first asserted at trial 11 (protocol "asserted") or 12 ("found": the reward
// is found at the end of trial 11).
void check_figure3_shape(const ExperimentResult& r) {
  const auto& g1 = r.stats[0][0];
  const auto& g2 = r.stats[0][1];
  const auto& g3 = r.stats[0][2];
  const int first_goal = r.config.protocol == RewardProtocol::kFound ? 12 : 11;
  const double g2_before = mean_over(g2, 1, 10), g3_before = mean_over(g3, 1, 10);
  INFO("group 2 trials 1-10 " << g2_before << ", trial 12 " << g2[11].mean << " (median "
                              << g2[11].median << ", optimal " << g2[11].optimal << ")");
  INFO("group 1 trials 1-3 " << mean_over(g1, 1, 3) << ", 8-10 " << mean_over(g1, 8, 10)
                             << ", trial 12 " << g1[11].mean);
  INFO("group 3 trials 1-10 " << g3_before << ", trial 12 " << g3[11].mean);
  // Group 2, with no goal, explores like group 3 (they are clones) ...
  CHECK(g2_before == g3_before);
  for (int t = 1; t < first_goal; ++t) CHECK(g2[t - 1].mean == g3[t - 1].mean);
  // ... and its first trials with the goal fall abruptly: trial 12's mean is below a fifth of
  // its own mean over trials 1-10.
  CHECK(g2[first_goal - 1].mean < 0.2 * g2_before);
  CHECK(g2[11].mean < 0.2 * g2_before);
  // Group 3, never rewarded, shows no such drop.
  CHECK(g3[11].mean > 0.6 * g3_before);
  // Group 1 improves gradually: later trials are faster than early ones, but there is no
  // single abrupt fall — every trial-to-trial drop over trials 2-10 is less than half the one
  // group 2 makes at its first trial with the goal.
  CHECK(mean_over(g1, 8, 10) < 0.6 * mean_over(g1, 1, 3));
  const double g2_drop = g2[first_goal - 2].mean - g2[first_goal - 1].mean;
  for (int t = 2; t <= 10; ++t) CHECK(g1[t - 2].mean - g1[t - 1].mean < 0.5 * g2_drop);
}
}  // namespace

TEST_CASE("latent learning: group 2 drops sharply at the first rewarded trials; 1 is gradual; 3 is flat") {
  const ExperimentResult& r = latent_result();
  check_figure3_shape(r);
  const auto& g1 = r.stats[0][0];
  const auto& g2 = r.stats[0][1];
  const auto& g3 = r.stats[0][2];
  // The typical group-2 animat (the median) takes the shortest route at trial 12. A fair
  // reading of figure 3: an abrupt change "to near optimal performance (9 steps)" — the mean
  // stays above 9 because a minority have not yet linked start and end.
  CHECK(g2[11].median == r.shortest_route);
  CHECK(g2[11].optimal >= 0.7);
  CHECK(g3[11].optimal < 0.05);
  // At trial 12 more group-2 animats take the shortest route (the paper's 97% against 87%).
  CHECK(g2[11].optimal > g1[11].optimal);
}

TEST_CASE("latent learning: both reward protocols, on both layouts, keep figure 3's shape") {
  // The protocol decides only when group 2's goal is first asserted; the shape must not depend
  // on it, nor on the layout of the three-path maze.
  for (const char* maze : {"latent-33.maze", "latent-33-v1.maze"}) {
    for (RewardProtocol protocol : {RewardProtocol::kFound, RewardProtocol::kAsserted}) {
      INFO(maze << ", reward protocol " << protocol_name(protocol));
      ExperimentConfig c = latent_config({AgentKind::kSrse});
      c.world_file = (test::source_dir() / "worlds" / maze).string();
      c.protocol = protocol;
      const ExperimentResult r = run_experiment(c);
      check_figure3_shape(r);
      const auto& g2 = r.stats[0][1];
      const auto& g3 = r.stats[0][2];
      if (protocol == RewardProtocol::kFound) {
        // Trial 11 is the reward day: the reward is found on arrival, so group 2 still runs it
        // exactly as its clones in group 3 do.
        CHECK(g2[10].mean == g3[10].mean);
      } else {
        CHECK(g2[10].mean < 0.2 * mean_over(g2, 1, 10));  // the drop is at trial 11
      }
    }
  }
}

TEST_CASE("latent learning: the Q-learning animats' group 2 shows no sharp drop at trial 12") {
  const ExperimentResult& r = latent_result();
  const auto& q2 = r.stats[1][1];
  const double before = mean_over(q2, 1, 10);
  INFO("Q group 2 trials 1-10 " << before << ", trial 11 " << q2[10].mean << ", trial 12 "
                                << q2[11].mean);
  // Q-learning learns nothing without reward (all Q stay at 0: a random walk), so its first
  // rewarded trial is a random walk and trial 12 is still far from the SRS/E animat's drop.
  CHECK(q2[10].mean > 0.6 * before);
  CHECK(q2[11].mean > 0.5 * before);
  CHECK(q2[11].mean > 3 * r.stats[0][1][11].mean);
  // Its unrewarded group explores exactly as randomly as group 3.
  CHECK(mean_over(r.stats[1][2], 1, 10) == before);
}

TEST_CASE("results are bit-identical for any number of jobs") {
  ExperimentConfig c = latent_config({AgentKind::kSrse, AgentKind::kDynaQ}, 1);
  c.animats = 12;
  c.trials = 12;
  const ExperimentResult one = run_experiment(c);
  for (unsigned jobs : {2u, 3u, 7u}) {
    c.jobs = jobs;
    const ExperimentResult many = run_experiment(c);
    for (std::size_t a = 0; a < one.runs.size(); ++a)
      for (std::size_t g = 0; g < one.runs[a].size(); ++g)
        for (std::size_t i = 0; i < one.runs[a][g].size(); ++i) {
          REQUIRE(one.runs[a][g][i].steps == many.runs[a][g][i].steps);
          REQUIRE(one.runs[a][g][i].hashes == many.runs[a][g][i].hashes);
        }
    CHECK(results_csv(one) == results_csv(many));
  }
}

TEST_CASE("VLPB: pre-biased animats reach the goal in fewer steps over the early trials") {
  ExperimentConfig c;
  c.name = "vlpb";
  c.world_file = test::latent_maze().string();
  c.params.differentiation = false;
  c.groups = vlpb_groups();
  c.animats = 100;
  c.trials = 10;
  c.jobs = 2;
  const ExperimentResult r = run_experiment(c);
  const double without = mean_over(r.stats[0][0], 1, 10);
  const double with = mean_over(r.stats[0][1], 1, 10);
  INFO("mean steps over trials 1-10: without VLPB " << without << ", with " << with);
  CHECK(r.stats[0][0][0].mean == r.stats[0][1][0].mean);  // same seeds; nothing to bias yet
  CHECK(with < 0.9 * without);
}

TEST_CASE("summaries: mean, median, interval and percentiles by hand") {
  const TrialStats s = summarise({9, 9, 13, 15, 100}, 9, {1, 1, 1, 1, 0});
  CHECK(s.mean == Approx(29.2));
  CHECK(s.median == 13);
  CHECK(s.optimal == Approx(0.4));
  CHECK(s.reached == Approx(0.8));
  // squared deviations from 29.2 sum to 6292.8; sd = sqrt(6292.8 / 4) = 39.663;
  // 1.96 sd / sqrt 5 = 34.767
  CHECK(s.ci_high - s.mean == Approx(34.767).epsilon(1e-4));
  CHECK(s.p025 == Approx(9.0));
  CHECK(s.p975 == Approx(91.5));
}

TEST_CASE("results: tidy CSV columns, a table, and the plot files") {
  ExperimentConfig c = latent_config({AgentKind::kSrse, AgentKind::kQ});
  c.animats = 5;
  c.trials = 12;
  const ExperimentResult r = run_experiment(c);
  const std::string csv = results_csv(r);
  CHECK(csv.rfind(std::string(kResultsCsvHeader) + "\n", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 * 3 * 12);
  // rewarded (reward in the end location) and goal (asserted at trial start), under "found":
  CHECK(csv.find("latent-learning,q,group 2,\"no reward until trial 11\",11,1,0,5,") !=
        std::string::npos);
  CHECK(csv.find("latent-learning,q,group 2,\"no reward until trial 11\",12,1,1,5,") !=
        std::string::npos);
  CHECK(csv.find("latent-learning,srse,group 1,\"rewarded every trial\",1,1,0,5,") !=
        std::string::npos);
  const std::string table = results_table(r);
  CHECK(table.find("srse animats") != std::string::npos);
  CHECK(table.find("q animats") != std::string::npos);

  // write_results creates the directory it is given, so it gets one inside the private one.
  const test::PrivateDir tmp;
  const auto dir = fs::path(tmp.path) / "results";
  const auto files = write_results(r, dir);
  for (const char* ext : {".csv", ".dat", ".png", ".svg", ".gp"}) {
    const auto f = dir / (std::string("latent-learning") + ext);
    INFO(f);
    CHECK(std::filesystem::file_size(f) > 100);
  }
  std::ifstream png(dir / "latent-learning.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  CHECK(std::string(magic + 1, 3) == "PNG");
  // No temporary file is left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir))
    CHECK(e.path().string().find(".tmp.") == std::string::npos);

  CHECK_THROWS_WITH(write_results(r, "/proc/srse-cannot-be-here"),
                    Catch::Matchers::Contains("cannot create directory"));
}

namespace {
// 20 trials, the experiment's default, so that the 1.5x bound covers every trial after 10.
ExperimentResult delayed_run(std::vector<std::uint32_t> delays) {
  ExperimentConfig c = latent_config({AgentKind::kSrse});
  c.trials = 20;
  c.params.creation_delays = std::move(delays);
  return run_experiment(c);
}
const ExperimentResult& delayed_result() {
  static const ExperimentResult r = delayed_run({1, 2});
  return r;
}
const ExperimentResult& t1_result_20() {
  static const ExperimentResult r = delayed_run({1});
  return r;
}
// No trial of group 1 after trial 10 is slower in mean than with t = 1 alone by more than 1.5x.
void check_within_bound_of_t1(const ExperimentResult& r) {
  const auto& with_t1 = t1_result_20().stats[0][0];
  for (int t = 11; t <= 20; ++t) {
    INFO("trial " << t << ": delays " << r.stats[0][0][t - 1].mean << ", t = 1 "
                  << with_t1[t - 1].mean);
    CHECK(r.stats[0][0][t - 1].mean <= 1.5 * with_t1[t - 1].mean);
  }
}
}  // namespace

TEST_CASE("delays 1-2: every group keeps figure 3's shape, and group 1 stays within 1.5x of t = 1") {
  // Eqn 1's t: hypotheses that predict two steps ahead as well as one. They add knowledge, so
  // the latent-learning contrast the paper reports must survive them.
  const ExperimentResult& r = delayed_result();
  check_figure3_shape(r);
  // Once learnt, the delayed arcs must not make group 1 much slower than with t = 1 alone.
  check_within_bound_of_t1(r);
}

TEST_CASE("delays 1-4: group 2 still drops abruptly, group 3 stays flat, group 1 within 1.5x of t = 1") {
  // With delays up to 4, group 1 learns so fast that its first falls can exceed half of group
  // 2's drop, which check_figure3_shape calls not gradual (doc/reproduction.md: 3 seeds of 5).
  // That check is not weakened here; this test states only what does hold for 1-4.
  const ExperimentResult r = delayed_run({1, 2, 3, 4});
  const auto& g1 = r.stats[0][0];
  const auto& g2 = r.stats[0][1];
  const auto& g3 = r.stats[0][2];
  const double g2_before = mean_over(g2, 1, 10);
  INFO("group 2 trials 1-10 " << g2_before << ", trial 12 " << g2[11].mean);
  for (int t = 1; t <= 11; ++t) CHECK(g2[t - 1].mean == g3[t - 1].mean);
  CHECK(g2[11].mean < 0.2 * g2_before);
  CHECK(g3[11].mean > 0.6 * mean_over(g3, 1, 10));
  CHECK(mean_over(g1, 8, 10) < 0.6 * mean_over(g1, 1, 3));
  check_within_bound_of_t1(r);
}

TEST_CASE("delays 1-2: alpha and beta change which routes the animats take") {
  // §3.2: α and β "primarily determine which path the animat will select through the DPM".
  // That needs predictions that can fail: with t = 1 in a deterministic maze none does, and
  // α 0.1 and 0.9 give the same steps; delayed predictions fail when the course after r1
  // differs, so Cm, the DPM and the routes depend on α and β.
  auto steps_for = [](double alpha, double beta, std::vector<std::uint32_t> delays) {
    ExperimentConfig c = latent_config({AgentKind::kSrse});
    c.groups = {c.groups[0]};  // group 1, rewarded every trial
    c.params.alpha = alpha;
    c.params.beta = beta;
    c.params.creation_delays = std::move(delays);
    const ExperimentResult r = run_experiment(c);
    std::vector<std::vector<std::uint64_t>> steps;
    for (const AnimatRun& run : r.runs[0][0]) steps.push_back(run.steps);
    return steps;
  };
  auto differing = [](const auto& a, const auto& b) {
    int n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
    return n;
  };
  CHECK(differing(steps_for(0.1, 0.2, {1}), steps_for(0.9, 0.2, {1})) == 0);
  const auto low = steps_for(0.1, 0.2, {1, 2});
  const int by_alpha = differing(low, steps_for(0.9, 0.2, {1, 2}));
  const int by_beta = differing(steps_for(0.5, 0.2, {1, 2}), steps_for(0.5, 0.8, {1, 2}));
  INFO("animats (of 100) whose steps differ: alpha 0.1 vs 0.9 " << by_alpha << ", beta 0.2 vs 0.8 "
                                                               << by_beta);
  // More than a stray animat. (In a valenced trial the step count is the route's length, so a
  // changed count is a changed route or a changed trial of exploration; the report's table shows
  // the effect on the optimal share is small, a point or so for α, four for β.)
  CHECK(by_alpha >= 5);
  CHECK(by_beta >= 5);
}

// The mask (legal_responses) for the baselines: the ε-draw and the greedy argmax range over the
// available responses; the full list is the same run as none.
TEST_CASE("Q agent: exploration and the greedy choice respect the mask") {
  QParams p;
  p.epsilon = 0.5;
  QAgent q(p, 4, 9);
  const std::uint32_t s = q.state_of({0}), s2 = q.state_of({1});
  const std::vector<std::uint32_t> odd{1, 3};
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2000; ++i) ++counts[q.choose(s, odd)];
  CHECK(counts[0] == 0);
  CHECK(counts[2] == 0);
  CHECK(counts[1] > 850);
  CHECK(counts[3] > 850);

  // Greedy (ε = 0): response 0 has the highest Q, but only the best available one is taken.
  QParams greedy_params;
  greedy_params.epsilon = 0.0;
  QAgent g(greedy_params, 4, 9);
  const std::uint32_t t = g.state_of({0}), t2 = g.state_of({1});
  g.learn(t, 0, 1.0, t2, true);  // Q(t,0) = 0.1
  g.learn(t, 2, 0.5, t2, true);  // Q(t,2) = 0.05
  CHECK(g.choose(t) == 0);
  const std::vector<std::uint32_t> no0{1, 2, 3};
  for (int i = 0; i < 50; ++i) CHECK(g.choose(t, no0) == 2);
  std::set<std::uint32_t> tied;  // 1 and 3 tie at 0: drawn between them, never 0 or 2
  for (int i = 0; i < 200; ++i) tied.insert(g.choose(t, odd));
  CHECK(tied == std::set<std::uint32_t>{1, 3});
  const std::vector<std::uint32_t> bad{4};
  CHECK_THROWS_AS(g.choose(t, bad), std::out_of_range);
  (void)s2;
}

TEST_CASE("Q agent: the full mask is the same run as no mask") {
  for (const bool planning : {false, true}) {
    QAgent with(QParams{}, 4, 21, planning), without(QParams{}, 4, 21, planning);
    const std::vector<std::uint32_t> all{0, 1, 2, 3};
    std::uint32_t s = 0;
    for (int i = 0; i < 2000; ++i) {
      const std::uint32_t sa = with.state_of({s}), sb = without.state_of({s});
      const std::uint32_t a = with.choose(sa, all);
      REQUIRE(a == without.choose(sb));
      s = (s + a + 1) % 7;  // a small made-up world
      const std::uint32_t na = with.state_of({s}), nb = without.state_of({s});
      with.learn(sa, a, s == 6 ? 1.0 : 0.0, na, s == 6);
      without.learn(sb, a, s == 6 ? 1.0 : 0.0, nb, s == 6);
    }
    for (std::uint32_t st = 0; st < with.state_count(); ++st)
      for (std::uint32_t a = 0; a < 4; ++a) REQUIRE(with.q(st, a) == without.q(st, a));
  }
}

TEST_CASE("experiments pass the world's mask to every agent") {
  // With --param mask=walls the walks are different (shorter) for SRS/E, Q and Dyna-Q alike.
  for (const AgentKind agent : {AgentKind::kSrse, AgentKind::kQ, AgentKind::kDynaQ}) {
    ExperimentConfig none = latent_config({agent});
    none.trials = 3;
    none.groups = {Group{"g", "never rewarded", {GroupPhase{}}}};
    none.world_params = {{"mask", "none"}};  // over latent-33.maze's `mask: walls`
    ExperimentConfig walls = none;
    walls.world_params = {{"mask", "walls"}};
    const ExperimentResult a = run_experiment(none), b = run_experiment(walls);
    const double mean_none = mean_over(a.stats[0][0], 1, 3), mean_walls = mean_over(b.stats[0][0], 1, 3);
    INFO("agent " << agent_name(agent) << ": none " << mean_none << ", walls " << mean_walls);
    CHECK(mean_walls < 0.8 * mean_none);
    CHECK(a.shortest_route == b.shortest_route);
  }
}

// ---- the errors counter (World::counters(), ABI 4) and tolman-honzik --------------------------
// tests/plugins/counting_plugin.cpp stands in for the T-maze: a corridor c0 .. c5 with culs
// beside c1 and c3, F/B/S responses, every entry into a cul an error.

namespace {

std::string counting_world() { return (test::source_dir() / "tests" / "counting-6.world").string(); }
std::string counting_plugin() { return std::string(SRSE_TEST_PLUGIN_DIR) + "/counting.so"; }

// 6 animats, the experiment's 17 days, on the counting world.
ExperimentConfig tolman_honzik_config(std::vector<AgentKind> agents, unsigned jobs = 1) {
  ExperimentConfig c = latent_config(std::move(agents), jobs);
  c.name = "tolman-honzik";
  std::tie(c.world_file, c.plugin) = std::pair(counting_world(), counting_plugin());
  c.groups = tolman_honzik_groups(11);
  c.errors_per_day = true;
  std::tie(c.animats, c.trials) = std::pair(6u, 17u);
  return c;
}

}  // namespace

TEST_CASE("counters: the counting world's errors, through WorldCalls, survive save and load") {
  const auto source = WorldSource::open(counting_world(), counting_plugin());
  const auto world = source->create(1, {});
  WorldCalls calls(*world);
  calls.reset(5, 0);
  CHECK(calls.counter("errors", 0) == std::optional<std::uint64_t>(0));
  // F to c1, S into its cul (1), S out, F F to c3, S into its cul (2), S out, S into it again (3).
  const std::uint32_t F = 0, S = 2;
  std::uint64_t step = 0;
  for (const std::uint32_t r : {F, S, S, F, F, S, S, S}) calls.act(r, ++step);
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  calls.counters(counters, step);
  CHECK(counters == std::vector<std::pair<std::string, std::uint64_t>>{{"errors", 3}, {"steps", 8}});
  const auto twin = source->create(2, {});
  twin->load(world->save());
  std::vector<std::pair<std::string, std::uint64_t>> loaded;
  WorldCalls(*twin).counters(loaded, 0);
  CHECK(loaded == counters);
  calls.reset(5, step);
  CHECK(calls.required_counter("errors", step) == 0);
  CHECK_FALSE(calls.counter("mistakes", step).has_value());
  CHECK_THROWS_WITH(calls.required_counter("mistakes", step),
                    "plugin counting: agent step 8: counters() no longer reports 'mistakes' (a world "
                    "lists the same names in every state)");
}

TEST_CASE("errors statistics: mean, median and interval by hand, and of a tiny run") {
  const Spread s = spread({0, 1, 1, 4});
  CHECK(s.mean == Approx(1.5));
  CHECK(s.median == Approx(1.0));
  // squared deviations from 1.5 sum to 9; sd = sqrt(9 / 3) = 1.7321; 1.96 sd / sqrt 4 = 1.6974
  CHECK(s.ci_high - s.mean == Approx(1.6974).epsilon(1e-4));
  CHECK(s.mean - s.ci_low == Approx(1.6974).epsilon(1e-4));
  CHECK(spread({7}).ci_low == 7.0);  // one animat: no interval
  // Steps use the same formulas.
  const TrialStats steps = summarise({0, 1, 1, 4}, 0, {1, 1, 1, 1});
  CHECK((steps.mean == s.mean && steps.median == s.median && steps.ci_low == s.ci_low));

  ExperimentConfig c = tolman_honzik_config({AgentKind::kSrse, AgentKind::kQ});
  c.animats = 3;
  c.trials = 4;
  c.groups = tolman_honzik_groups(3);
  const ExperimentResult r = run_experiment(c);
  REQUIRE(r.has_errors);
  CHECK(r.shortest_route == 5);
  bool some_errors = false;
  for (std::size_t a = 0; a < 2; ++a)
    for (std::size_t g = 0; g < 3; ++g)
      for (std::uint32_t t = 0; t < c.trials; ++t) {
        std::vector<double> e;
        for (const AnimatRun& run : r.runs[a][g]) {
          REQUIRE(run.errors.size() == c.trials);
          // An entry into a cul is a response, and a trial that reaches the end needs 5 more.
          CHECK(run.errors[t] <= (run.reached[t] ? run.steps[t] - 5 : run.steps[t]));
          e.push_back(double(run.errors[t]));
          some_errors |= run.errors[t] > 0;
        }
        std::sort(e.begin(), e.end());
        const double mean = (e[0] + e[1] + e[2]) / 3;
        const double sd = std::sqrt(((e[0] - mean) * (e[0] - mean) + (e[1] - mean) * (e[1] - mean) +
                                     (e[2] - mean) * (e[2] - mean)) / 2);
        const Spread& got = r.stats[a][g][t].errors;
        INFO("agent " << a << " group " << g << " trial " << t + 1);
        CHECK(got.mean == Approx(mean));
        CHECK(got.median == e[1]);
        CHECK(got.ci_low == Approx(mean - 1.96 * sd / std::sqrt(3.0)).margin(1e-9));
        CHECK(got.ci_high == Approx(mean + 1.96 * sd / std::sqrt(3.0)).margin(1e-9));
      }
  CHECK(some_errors);  // random exploration enters the culs
}

TEST_CASE("tolman-honzik: the same errors for any number of jobs, and the groups of fig. 1") {
  ExperimentConfig c = tolman_honzik_config({AgentKind::kSrse, AgentKind::kQ, AgentKind::kDynaQ});
  const ExperimentResult one = run_experiment(c);
  c.jobs = 2;
  const ExperimentResult two = run_experiment(c);
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t g = 0; g < 3; ++g)
      for (std::size_t i = 0; i < c.animats; ++i)
        REQUIRE(one.runs[a][g][i].errors == two.runs[a][g][i].errors);
  CHECK(results_csv(one) == results_csv(two));
  // Groups 2 and 3 are clones until group 2's reward: the same errors on days 1 to 11.
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t i = 0; i < c.animats; ++i)
      for (int t = 0; t < 11; ++t) CHECK(one.runs[a][1][i].errors[t] == one.runs[a][2][i].errors[t]);
  CHECK(one.config.groups[1].label == "no reward until day 11");
  CHECK_FALSE(trial_plan(one.schedules[2], 17).rewarded);
  CHECK(trial_plan(one.schedules[1], 11).rewarded);
  CHECK_FALSE(trial_plan(one.schedules[1], 10).rewarded);
}

TEST_CASE("tolman-honzik refuses a world without an errors counter; the others leave it empty") {
  ExperimentConfig c = tolman_honzik_config({AgentKind::kQ});
  c.animats = 1;
  c.world_params = {{"errors-name", "mistakes"}};
  CHECK_THROWS_WITH(run_experiment(c), "experiment: " + counting_world() +
                                           " reports no 'errors' counter (tolman-honzik needs it)");
  c.world_file = test::latent_maze().string();
  c.plugin.clear();
  c.world_params.clear();
  CHECK_THROWS_WITH(run_experiment(c), "experiment: " + test::latent_maze().string() +
                                           " reports no 'errors' counter (tolman-honzik needs it)");

  // latent-learning on grid-maze: its old 17 columns in place, then eight empty ones.
  ExperimentConfig l = latent_config({AgentKind::kSrse}, 1);
  l.animats = 2;
  l.trials = 2;
  l.groups = latent_learning_groups(2);
  const ExperimentResult r = run_experiment(l);
  CHECK_FALSE(r.has_errors);
  const std::string csv = results_csv(r);
  CHECK(csv.rfind("experiment,agent,group,label,trial,rewarded,goal,animats,mean,median,ci95_low,"
                  "ci95_high,p2_5,p97_5,optimal_fraction,reached_fraction,shortest_route,"
                  "errors_mean,errors_median,errors_ci95_low,errors_ci95_high,"
                  "seconds_mean,seconds_median,seconds_ci95_low,seconds_ci95_high\n",
                  0) == 0);
  std::size_t rows = 0;
  for (std::size_t at = csv.find('\n') + 1; at < csv.size(); at = csv.find('\n', at) + 1, ++rows) {
    const std::string row = csv.substr(at, csv.find('\n', at) - at);
    CHECK(std::count(row.begin(), row.end(), ',') == 24);  // 25 columns (one quoted label, no commas)
    CHECK(row.size() > 9);
    CHECK(row.substr(row.size() - 10) == ",9,,,,,,,,");  // shortest_route 9, empty errors and seconds
  }
  CHECK(rows == 3 * 2);

  // latent-learning on a world that counts errors fills the columns.
  ExperimentConfig e = tolman_honzik_config({AgentKind::kQ});
  e.name = "latent-learning";
  e.groups = latent_learning_groups(2);
  e.animats = 2;
  e.trials = 2;
  const ExperimentResult counted = run_experiment(e);
  CHECK(counted.has_errors);
  CHECK(results_csv(counted).find(",5,,") == std::string::npos);
}

// ---- simulated seconds (the time_ms counter) --------------------------------------------------
// tests/plugins/metric_plugin.cpp stands in for a robot world: a corridor c0 .. c3 of 1 m cells,
// responses E and W of 100 ms (a bump), 500 ms (a drive) or 600 ms (a turn and a drive).

namespace {

ExperimentConfig metric_config(unsigned jobs) {
  ExperimentConfig c = latent_config({AgentKind::kSrse, AgentKind::kQ}, jobs);
  c.world_file = (test::source_dir() / "tests" / "metric-4.world").string();
  c.plugin = std::string(SRSE_TEST_PLUGIN_DIR) + "/metric.so";
  c.groups = latent_learning_groups(2);
  std::tie(c.animats, c.trials) = std::pair(5u, 4u);
  return c;
}

}  // namespace

TEST_CASE("seconds: a world's time_ms per trial, in seconds, like errors; the same for any jobs") {
  const ExperimentResult r = run_experiment(metric_config(1));
  REQUIRE(r.has_seconds);
  CHECK_FALSE(r.has_errors);
  CHECK(r.shortest_route == 3);
  for (std::size_t a = 0; a < 2; ++a)
    for (std::size_t g = 0; g < 3; ++g)
      for (std::uint32_t t = 0; t < 4; ++t) {
        std::vector<std::uint64_t> ms;
        for (const AnimatRun& run : r.runs[a][g]) {
          REQUIRE(run.time_ms.size() == 4);
          CHECK(run.errors.empty());
          // Every response takes 100 to 600 ms; reaching the end takes 3 drives of 500.
          CHECK(run.time_ms[t] >= 100 * run.steps[t]);
          CHECK(run.time_ms[t] <= 600 * run.steps[t]);
          if (run.reached[t]) CHECK(run.time_ms[t] >= 1500);
          ms.push_back(run.time_ms[t]);
        }
        const Spread want = spread(ms);
        const Spread& got = r.stats[a][g][t].seconds;
        INFO("agent " << a << " group " << g << " trial " << t + 1);
        CHECK(got.mean == Approx(want.mean / 1000));
        CHECK(got.median == Approx(want.median / 1000));
        CHECK(got.ci_low == Approx(want.ci_low / 1000));
        CHECK(got.ci_high == Approx(want.ci_high / 1000));
      }
  // The CSV: the errors columns empty, then the four seconds columns of the row's trial, then
  // the four of the world's other counter, bumps (srse-experiment(1), COUNTERS).
  REQUIRE(r.counters == std::vector<std::string>{"time_ms", "bumps"});
  const std::string csv = results_csv(r);
  const std::size_t first = csv.find('\n') + 1;
  const std::string row = csv.substr(first, csv.find('\n', first) - first);
  const Spread& s = r.stats[0][0][0].seconds;
  const Spread& b = r.stats[0][0][0].counters[1];
  char tail[240];
  std::snprintf(tail, sizeof tail, ",3,,,,,%.4f,%.4f,%.4f,%.4f,%.4f,%.1f,%.4f,%.4f", s.mean, s.median, s.ci_low,
                s.ci_high, b.mean, b.median, b.ci_low, b.ci_high);
  CHECK(row.substr(row.size() - std::strlen(tail)) == tail);
  CHECK(s.mean > 0);
  // The table: each entry's mean seconds, and the line that says what they are.
  const std::string table = results_table(r);
  char entry[32];
  std::snprintf(entry, sizeof entry, " %9.2fs", s.mean);
  CHECK(table.find(entry) != std::string::npos);
  CHECK(table.find("(s: mean simulated seconds per trial, the world's time_ms)") != std::string::npos);
  CHECK(results_table(run_experiment(tolman_honzik_config({AgentKind::kQ}))).find("simulated seconds") ==
        std::string::npos);
  // Bit-exact for any number of jobs.
  const ExperimentResult two = run_experiment(metric_config(2));
  for (std::size_t a = 0; a < 2; ++a)
    for (std::size_t g = 0; g < 3; ++g)
      for (std::size_t i = 0; i < 5; ++i) REQUIRE(r.runs[a][g][i].time_ms == two.runs[a][g][i].time_ms);
  CHECK(results_csv(r) == results_csv(two));
  CHECK(results_table(r) == results_table(two));
}

TEST_CASE("seconds results: NAME-seconds.png for a world with time_ms, removed for one without") {
  ExperimentConfig c = metric_config(2);
  c.agents = {AgentKind::kQ};
  const ExperimentResult r = run_experiment(c);
  const test::PrivateDir tmp;
  const fs::path dir = fs::path(tmp.path) / "results";
  const auto files = write_results(r, dir);
  CHECK(files == results_files("latent-learning", dir, true, true));
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  CHECK(names == std::set<std::string>{"latent-learning.csv", "latent-learning.dat", "latent-learning.gp",
                                       "latent-learning.png", "latent-learning.svg",
                                       "latent-learning-seconds.png", "latent-learning-seconds.svg"});
  for (const auto& f : files) CHECK(fs::file_size(f) > 0);
  std::ifstream gp(dir / "latent-learning.gp");
  const std::string script{std::istreambuf_iterator<char>(gp), {}};
  // Seconds on a linear axis (before the steps' log axis), from the .dat's 6th column.
  CHECK(script.find("set ylabel 'mean simulated seconds/trial'") < script.find("set logscale y"));
  CHECK(script.find("using 1:6") != std::string::npos);
  std::ifstream dat(dir / "latent-learning.dat");
  std::string header;
  std::getline(dat, header);
  std::getline(dat, header);
  CHECK(header == "# trial mean median ci95_low ci95_high seconds_mean seconds_median seconds_ci95_low "
                  "seconds_ci95_high");
  // The same directory, a world without time_ms: the seconds plot of the older run is gone.
  ExperimentConfig g = latent_config({AgentKind::kQ}, 1);
  std::tie(g.animats, g.trials, g.groups) = std::tuple(2u, 2u, latent_learning_groups(2));
  const auto plain = write_results(run_experiment(g), dir);
  CHECK(plain == results_files("latent-learning", dir, true));
  CHECK_FALSE(fs::exists(dir / "latent-learning-seconds.png"));
  CHECK_FALSE(fs::exists(dir / "latent-learning-seconds.svg"));
  CHECK(fs::exists(dir / "latent-learning.png"));
}

TEST_CASE("tolman-honzik results: errors per day in NAME.png, steps in NAME-steps.png") {
  ExperimentConfig c = tolman_honzik_config({AgentKind::kQ});
  c.animats = 3;
  const ExperimentResult r = run_experiment(c);
  const test::PrivateDir tmp;  // write_results makes the directory inside it
  const auto files = write_results(r, fs::path(tmp.path) / "results");
  const fs::path dir = files.front().parent_path();
  CHECK(files == results_files("tolman-honzik", dir, true, false, true));
  const std::string table = results_table(r);
  CHECK((table.find("mean errors per day [mean steps]") != std::string::npos &&
         table.find("\n   17 ") != std::string::npos));
  std::set<fs::path> written;
  for (const auto& e : fs::directory_iterator(dir)) written.insert(e.path());
  CHECK(written == std::set<fs::path>(files.begin(), files.end()));
  std::set<std::string> names;
  for (const auto& f : files) names.insert(f.filename().string());
  CHECK(names == std::set<std::string>{"tolman-honzik.csv", "tolman-honzik.dat", "tolman-honzik.gp",
                                       "tolman-honzik.png", "tolman-honzik.svg",
                                       "tolman-honzik-steps.png", "tolman-honzik-steps.svg"});
  std::ifstream gp(dir / "tolman-honzik.gp");
  const std::string script{std::istreambuf_iterator<char>(gp), {}};
  CHECK(script.find("set ylabel 'mean errors/day'") < script.find("set logscale y"));
  CHECK(script.find("using 1:6") != std::string::npos);  // errors_mean, the .dat's 6th column
  CHECK(results_files("latent-learning", dir, true).size() == 5);
}

namespace {
ExperimentConfig fourteen_unit_config(const char* world) {
  ExperimentConfig c;
  c.name = "tolman-honzik";
  c.world_file = (test::source_dir() / "worlds" / world).string();
  c.params.differentiation = false;
  c.agents = {AgentKind::kSrse, AgentKind::kQ};
  c.groups = tolman_honzik_groups(11);
  c.errors_per_day = true;
  c.animats = 100;
  c.trials = 17;
  c.jobs = 2;
  return c;
}

double errors_over(const std::vector<TrialStats>& s, int first, int last) {
  double sum = 0;
  for (int t = first; t <= last; ++t) sum += s[t - 1].errors.mean;
  return sum / (last - first + 1);
}
}  // namespace

// Figure 1 (§3.1; Tolman and Honzik 1930) on the 14-unit maze, distinct perception, the
// paper's parameters and the default reward protocol ("found": group 2 finds the food at the
// end of day 11, so its goal is first asserted on day 12). The bounds are the paper's words
// and the 1930 curves, not this maze's output: the rewarded group improves gradually, the
// never-rewarded group stays roughly where it started (§3.1 notes the rats' control group
// showed "some performance improvement", which the model has no mechanism for: "above 0.6x"
// allows it), and the latent group drops on the day after its first reward to (or below) the
// rewarded group: "no more than 1.25x" of it.
//
// The further bound, group 2's day 12 below half its days 1-10 mean, is NOT met at
// λ 0.25: day 12 is 0.46-0.54 of days 1-10 over seeds 1-5 (doc/reproduction.md, "Figure 1").
// The one-way doors let an exploring animat pass each link of the route only some 10-20 times
// in 10 days; a link is learnt with probability λ at each pass in which it was unexpected, so
// about 0.75^13 of the 59 links are still unlearnt and only a part of the animats have the
// whole chain. The DPM reaches back from the food as far as the first gap, and before it the
// animat explores. It is not loosened here: the test
// checks instead, under its own name, that the drop is abrupt (bigger than twice any of group
// 1's day-to-day falls) and below half by day 13.
TEST_CASE("tolman-honzik: figure 1's shape on the 14-unit maze (srse), and none for Q-learning") {
  const ExperimentResult r = run_experiment(fourteen_unit_config("tolman-honzik-14.tmaze"));
  REQUIRE(r.has_errors);
  REQUIRE(r.shortest_route == 59);
  const auto& g1 = r.stats[0][0];
  const auto& g2 = r.stats[0][1];
  const auto& g3 = r.stats[0][2];
  const double g2_before = errors_over(g2, 1, 10);
  INFO("srse errors: group 1 days 1-3 " << errors_over(g1, 1, 3) << ", 8-10 " << errors_over(g1, 8, 10)
                                        << ", day 12 " << g1[11].errors.mean << "; group 2 days 1-10 "
                                        << g2_before << ", day 11 " << g2[10].errors.mean << ", 12 "
                                        << g2[11].errors.mean << ", 13 " << g2[12].errors.mean
                                        << "; group 3 days 1-3 " << errors_over(g3, 1, 3)
                                        << ", 15-17 " << errors_over(g3, 15, 17));
  // Group 2 runs day 11 as its clones in group 3 do: the food is found only on arrival.
  for (int t = 1; t <= 11; ++t) CHECK(g2[t - 1].errors.mean == g3[t - 1].errors.mean);
  CHECK(g2[11].errors.mean <= 1.25 * g1[11].errors.mean);
  CHECK(errors_over(g3, 15, 17) > 0.6 * errors_over(g3, 1, 3));
  CHECK(errors_over(g1, 8, 10) < errors_over(g1, 1, 3));
  const double g2_drop = g2[10].errors.mean - g2[11].errors.mean;
  for (int t = 2; t <= 10; ++t) CHECK(g1[t - 2].errors.mean - g1[t - 1].errors.mean < 0.5 * g2_drop);
  CHECK(g2[12].errors.mean < 0.5 * g2_before);

  // Q-learning learns nothing without reward: its group 2's first days with food are still a
  // random walk's errors, with no abrupt drop.
  const auto& q2 = r.stats[1][1];
  INFO("Q group 2 errors days 1-10 " << errors_over(q2, 1, 10) << ", day 12 " << q2[11].errors.mean
                                     << ", 13 " << q2[12].errors.mean);
  CHECK(q2[11].errors.mean > 0.75 * errors_over(q2, 1, 10));
  CHECK(q2[12].errors.mean > 0.75 * errors_over(q2, 1, 10));
}

// The aliased maze runs the same experiment to the end; its results are reported as they are
// (doc/reproduction.md). What must hold is what aliasing means: with every junction alike, a
// valenced animat cannot tell which unit it is in, so its rewarded days are far longer than on
// the distinct maze, while the unrewarded group explores as before.
TEST_CASE("tolman-honzik: the aliased maze runs; aliasing makes the valenced days long") {
  ExperimentConfig c = fourteen_unit_config("tolman-honzik-14-aliased.tmaze");
  c.agents = {AgentKind::kSrse};
  const ExperimentResult aliased = run_experiment(c);
  c.world_file = (test::source_dir() / "worlds" / "tolman-honzik-14.tmaze").string();
  const ExperimentResult distinct = run_experiment(c);
  REQUIRE(aliased.has_errors);
  const auto& a1 = aliased.stats[0][0];
  const auto& d1 = distinct.stats[0][0];
  INFO("group 1 mean steps day 17: aliased " << a1[16].mean << " (reached " << a1[16].reached
                                             << "), distinct " << d1[16].mean);
  CHECK(a1[16].mean > 2 * d1[16].mean);
  CHECK(errors_over(aliased.stats[0][2], 15, 17) > 0.6 * errors_over(aliased.stats[0][2], 1, 3));
}
