// Latent learning (paper §3.2, figure 3) on the ir-robot world with place recognition on: the
// fig. 3 protocol over 100 animats per group, with the grid maze's bounds, and the robot's runs
// against grid-maze's. The robot's compound responses each end on the next cell's centre, so the
// animat perceives the same locations and masks as in the grid maze.
#include <catch2/catch.hpp>

#include "run/experiment.hpp"
#include "experiment_support.hpp"
#include "test_support.hpp"

using namespace srse;
using srse::test::mean_over;

namespace {

ExperimentConfig robot_latent_config(std::string plugin) {
  ExperimentConfig c;
  c.name = "latent-learning";
  c.world_file = test::latent_maze().string();
  c.plugin = std::move(plugin);
  c.groups = latent_learning_groups(11);
  c.animats = 100;
  c.trials = 14;
  c.jobs = 2;
  c.params.differentiation = false;  // the model of paper §2.1-2.2, as doc/reproduction.md's robot tables
  return c;
}

}  // namespace

TEST_CASE("ir-robot latent learning (place on): figure 3's shape with the grid maze's bounds") {
  const ExperimentResult r = run_experiment(robot_latent_config("ir-robot"));
  REQUIRE(r.shortest_route == 9);
  const auto& g1 = r.stats[0][0];
  const auto& g2 = r.stats[0][1];
  const auto& g3 = r.stats[0][2];
  const double g2_before = mean_over(g2, 1, 10), g3_before = mean_over(g3, 1, 10);
  INFO("group 2 trials 1-10 " << g2_before << ", trial 12 " << g2[11].mean << " (optimal "
                              << g2[11].optimal << ")");
  INFO("group 1 trials 1-3 " << mean_over(g1, 1, 3) << ", 8-10 " << mean_over(g1, 8, 10));
  INFO("group 3 trials 1-10 " << g3_before << ", trial 12 " << g3[11].mean);
  // The bounds of check_figure3_shape (tests/test_experiment.cpp), protocol found (the goal
  // from trial 12): group 2 explores as its clones in group 3, then drops abruptly ...
  for (int t = 1; t < 12; ++t) CHECK(g2[t - 1].mean == g3[t - 1].mean);
  CHECK(g2[11].mean < 0.2 * g2_before);
  // ... group 3 stays flat ...
  CHECK(g3[11].mean > 0.6 * g3_before);
  // ... and group 1 improves gradually: no trial-to-trial drop over trials 2-10 as large as half
  // of group 2's at trial 12.
  CHECK(mean_over(g1, 8, 10) < 0.6 * mean_over(g1, 1, 3));
  const double g2_drop = g2[10].mean - g2[11].mean;
  for (int t = 2; t <= 10; ++t) CHECK(g1[t - 2].mean - g1[t - 1].mean < 0.5 * g2_drop);
  CHECK(g2[11].median == r.shortest_route);

  // Every response of the robot ends on the cell grid-maze's move reaches and the IR mask is the
  // wall mask, so each animat takes exactly the steps it takes in the grid maze.
  const ExperimentResult grid = run_experiment(robot_latent_config("grid-maze"));
  for (std::size_t g = 0; g < 3; ++g)
    for (std::uint32_t i = 0; i < r.config.animats; ++i) {
      INFO("group " << g + 1 << " animat " << i);
      REQUIRE(r.runs[0][g][i].steps == grid.runs[0][g][i].steps);
    }
}
