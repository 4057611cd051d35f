// Latent learning in miniature on latent-33.maze: an animat that explored with no goal and is
// then given the end location as goal reaches it in the next trial in far fewer steps than
// random exploration takes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "run/animat.hpp"
#include "test_support.hpp"

using namespace srse;

TEST_CASE("after unrewarded exploration, the first rewarded trial is near the shortest route") {
  constexpr int kSeeds = 60;
  constexpr int kExploreTrials = 10;
  constexpr std::uint64_t kNear = 15;  // the 13-step route plus a detour of one step each way
  std::vector<double> explore, goal;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    Animat animat(test::latent_source(), {}, Params{}, seed);
    TrialSpec spec;
    spec.max_steps = 5000;
    for (int t = 0; t < kExploreTrials; ++t) {
      const TrialResult r = animat.run_trial(spec);
      CHECK(r.steps_by_mode[int(Mode::kValenced)] == 0);  // no goal: no valenced step
      explore.push_back(double(r.steps));
    }
    spec.rewarded = true;
    const TrialResult r = animat.run_trial(spec);
    REQUIRE(r.reached_end);
    goal.push_back(double(r.steps));
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / double(v.size());
  };
  auto fraction_near = [&](const std::vector<double>& v) {
    return double(std::count_if(v.begin(), v.end(), [&](double x) { return x <= kNear; })) /
           double(v.size());
  };
  std::printf("latent-33 over %d animats: random exploration %.1f steps/trial (%.1f%% within %llu "
              "steps); first rewarded trial %.1f (%.1f%% within %llu)\n",
              kSeeds, mean(explore), 100 * fraction_near(explore),
              static_cast<unsigned long long>(kNear), mean(goal), 100 * fraction_near(goal),
              static_cast<unsigned long long>(kNear));
  // The bound: at least 75% of the animats reach the end within 15 steps in the first rewarded
  // trial. An animat misses it only when its hypotheses do not yet link start and end (the end
  // is seen once per trial, so an arc into it is learnt with probability 1 - 0.75^10 ≈ 94%).
  // Random walking fails the same bound by far: fewer than 5% of exploratory trials are that
  // short, and on average they take over four times as many steps as the rewarded trial.
  CHECK(fraction_near(goal) >= 0.75);
  CHECK(fraction_near(explore) < 0.05);
  CHECK(mean(goal) * 4 < mean(explore));
}

// The grid-maze mask (--param mask=walls): default exploration draws only moves that do not run
// into a wall, so an exploring step always moves the robot (every available move of latent-33
// leads to an open cell). Without it a random walk bumps into walls on a large share of steps:
// the check can tell the two apart.
namespace {
struct ExploringSteps {
  std::uint64_t total = 0;
  std::uint64_t stayed = 0;  // the observation did not change: the move hit a wall
};

ExploringSteps exploring_steps(const std::string& mask) {
  ExploringSteps count;
  std::vector<std::uint32_t> before, after;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Animat animat(test::latent_source(), {{"mask", mask}}, Params{}, seed);
    for (int t = 0; t < 4; ++t) {
      TrialSpec spec;
      spec.rewarded = t == 3;  // the last trial has a goal: exploring steps between valenced ones
      spec.max_steps = 5000;
      animat.begin_trial(spec);
      while (!animat.trial_over()) {
        animat.world().observe(before);
        const Decision d = animat.step();
        animat.world().observe(after);
        if (d.mode != Mode::kExploring) continue;
        ++count.total;
        count.stayed += before == after;
      }
      animat.end_trial();
    }
  }
  return count;
}
}  // namespace

TEST_CASE("mask walls: on latent-33 no exploring step runs into a wall") {
  const ExploringSteps walls = exploring_steps("walls");
  const ExploringSteps none = exploring_steps("none");
  INFO("walls: " << walls.stayed << " of " << walls.total << " exploring steps hit a wall; none: "
                 << none.stayed << " of " << none.total);
  CHECK(walls.total > 1000);
  CHECK(walls.stayed == 0);
  CHECK(none.stayed * 4 > none.total);  // over a quarter of a random walk's moves hit a wall
}
