// Hypothesis management on aliased worlds (paper §2.3, srse-model(7) HYPOTHESIS MANAGEMENT):
// the demonstrations of issue 14, through the experiments as `srse experiment` runs them, with
// the paper's α β λ and the management defaults. The bounds are the claims the feature is for,
// not this layout's output:
//   - where perception is place-like (latent-33) every hypothesis is reliable, so managing them
//     changes nothing the animat does;
//   - where cells alias (aliased-corridors: one token per wall configuration), the fig. 3
//     protocol's rewarded group "never settles on a short route" without differentiation, and
//     with it ends the 20 trials in under half the steps;
//   - on the aliased 14-unit T-maze the rewarded group enters fewer culs with differentiation
//     than without, on every day after day 5 (the first days are spent gathering the evidence
//     a hypothesis needs before it is judged: min_evidence predictions).
// doc/reproduction.md ("Hypothesis management on aliased worlds") reports these and the runs not asserted here (other
// seeds, the robot with place recognition off, group 2 on the aliased T-maze).
//
// Under the sanitizers (test::kSanitized) the first two run 25 animats a group, not 100: their
// claims hold there with a wide margin (checked on seeds 1-5). The T-maze's does not: at 50
// animats the days' means cross on 5 of the 12 days, so the claim is checked in the plain build
// only, whose numbers the sanitizer build's equal (a run is a function of its inputs and seed);
// the sanitizer build runs the same experiment small for what the sanitizers look for.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "run/experiment.hpp"
#include "experiment_support.hpp"
#include "test_support.hpp"

using namespace srse;
using srse::test::mean_over;

namespace {

ExperimentConfig config(const char* name, const char* world, bool differentiation,
                        int animats = test::kSanitized ? 25 : 100) {
  ExperimentConfig c;
  c.name = name;
  c.world_file = (test::source_dir() / "worlds" / world).string();
  c.agents = {AgentKind::kSrse};
  const bool tmaze = std::string(name) == "tolman-honzik";
  c.groups = tmaze ? tolman_honzik_groups(11) : latent_learning_groups(11);
  c.errors_per_day = tmaze;
  c.trials = tmaze ? 17 : 20;
  c.animats = animats;
  c.jobs = 2;
  c.params.differentiation = differentiation;
  return c;
}

}  // namespace

TEST_CASE("differentiation on the latent maze changes no trial of any group") {
  const ExperimentResult off = run_experiment(config("latent-learning", "latent-33.maze", false));
  const ExperimentResult on = run_experiment(config("latent-learning", "latent-33.maze", true));
  for (std::size_t g = 0; g < 3; ++g)
    for (std::size_t t = 0; t < off.stats[0][g].size(); ++t) {
      INFO("group " << g + 1 << " trial " << t + 1);
      CHECK(on.stats[0][g][t].mean == off.stats[0][g][t].mean);
      CHECK(on.stats[0][g][t].median == off.stats[0][g][t].median);
    }
}

TEST_CASE("aliased corridors: off, group 1 never settles; on, its trial 20 takes under half as long") {
  const ExperimentResult off = run_experiment(config("latent-learning", "aliased-corridors.maze", false));
  const ExperimentResult on = run_experiment(config("latent-learning", "aliased-corridors.maze", true));
  const auto& g1_off = off.stats[0][0];
  const auto& g1_on = on.stats[0][0];
  INFO("group 1 off: trials 1-3 " << mean_over(g1_off, 1, 3) << ", 16-20 " << mean_over(g1_off, 16, 20)
                                  << ", 20 " << g1_off[19].mean << "; on: trial 20 " << g1_on[19].mean
                                  << " (median " << g1_on[19].median << ")");
  // Never settles: its last five trials are no shorter than its first three.
  CHECK(mean_over(g1_off, 16, 20) >= mean_over(g1_off, 1, 3));
  CHECK(g1_on[19].mean < 0.5 * g1_off[19].mean);
}

#if !SRSE_TEST_SANITIZED
TEST_CASE("aliased T-maze: with differentiation group 1 enters fewer culs than without after day 5") {
  const ExperimentResult off =
      run_experiment(config("tolman-honzik", "tolman-honzik-14-aliased.tmaze", false));
  const ExperimentResult on =
      run_experiment(config("tolman-honzik", "tolman-honzik-14-aliased.tmaze", true));
  REQUIRE(on.has_errors);
  for (std::size_t day = 6; day <= 17; ++day) {
    INFO("day " << day << ": errors on " << on.stats[0][0][day - 1].errors.mean << ", off "
                << off.stats[0][0][day - 1].errors.mean);
    CHECK(on.stats[0][0][day - 1].errors.mean < off.stats[0][0][day - 1].errors.mean);
  }
}
#else
TEST_CASE("aliased T-maze: the experiment with and without differentiation, 10 animats a group") {
  for (bool differentiation : {false, true}) {
    const ExperimentResult r =
        run_experiment(config("tolman-honzik", "tolman-honzik-14-aliased.tmaze", differentiation, 10));
    REQUIRE(r.has_errors);
    CHECK(r.stats[0][0].size() == 17);
  }
}
#endif
