// bench/literature.cpp — srse-literature: srse on the mazes of the anticipatory classifier
// literature (worlds/woods1.maze, woods14, maze4, mazef1..mazef4; srse-maze(5)). A report, not a
// test: it prints two tables.
//
// 1. Knowledge (srse-model(7), KNOWLEDGE): on each maze, for seeds 1..S, an exploring animat
//    (no goal, random starts) is measured after every step; the table gives the exploring steps
//    until knowledge first reaches 100% (median, min, max over the seeds that reach it within
//    the budget), how many reach it, and the mean knowledge where each seed stopped (100% for
//    one that reached it, its knowledge at the budget for one that did not).
// 2. Steps to the goal after learning: for seeds 1..S, E exploring trials, then G trials with
//    the end asserted as the goal (the trial protocol of srse-model(7), TRIALS: `srse run
//    --goal end --goal-from-trial E+1`); the table gives the mean steps of the goal trials, the
//    maze's optimum (the mean fewest moves over the start cells), the mean fewest moves from the
//    goal trials' own starts (the random starts drawn) and the ratio of the two means, the share
//    of goal trials that took a shortest route from their start, and the share that met the cap.
// Default model parameters throughout. Usage: srse-literature [SEEDS [STEP-BUDGET]].
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "run/animat.hpp"
#include "run/knowledge.hpp"
#include "run/plugin_loader.hpp"

namespace {

using namespace srse;

struct Maze {
  const char* file;
  double optimum;  // mean fewest moves to the end over the start cells (srse-maze(5))
};
constexpr Maze kMazes[] = {{"woods1.maze", 1.625}, {"maze4.maze", 3.5},   {"woods14.maze", 9.5},
                           {"mazef1.maze", 1.8},   {"mazef2.maze", 2.5}, {"mazef3.maze", 3.375},
                           {"mazef4.maze", 4.3}};
constexpr int kExploreTrials = 50;
constexpr int kGoalTrials = 100;
constexpr std::uint64_t kGoalCap = 1000;

std::shared_ptr<const WorldSource> source_of(const Maze& m) {
  return WorldSource::open(std::filesystem::path(SRSE_SOURCE_DIR) / "worlds" / m.file);
}

Knowledge measure(World& copy, const Animat& animat, std::uint64_t seed) {
  const auto table = enumerate_transitions(copy, seed, animat.world().save());
  if (!table) return {};
  return measure_knowledge(animat.agent(), copy.info().tokens, *table, animat.agent().params().reliable_rate);
}

// The fewest responses from the state `start` (saved bytes) of `copy` to a done state, breadth
// first over true states; -1 if none reaches it.
int fewest_moves(World& copy, const std::vector<std::uint8_t>& start) {
  const TrueState* truth = find_capability<TrueState>(std::as_const(copy));
  std::map<std::vector<std::uint8_t>, int> seen;
  std::deque<std::pair<std::vector<std::uint8_t>, int>> frontier{{start, 0}};
  std::vector<std::uint8_t> key;
  std::vector<std::uint32_t> responses;
  copy.load(start);
  truth->key(key);
  seen.emplace(key, 0);
  while (!frontier.empty()) {
    auto [bytes, d] = frontier.front();
    frontier.pop_front();
    copy.load(bytes);
    if (copy.done()) return d;
    copy.legal_responses(responses);
    for (const std::uint32_t r : responses) {
      copy.load(bytes);
      copy.act(r);
      truth->key(key);
      if (seen.emplace(key, d + 1).second) frontier.emplace_back(copy.save(), d + 1);
    }
  }
  return -1;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

void knowledge_table(int seeds, std::uint64_t budget) {
  std::printf("Knowledge: exploring steps until 100%% (seeds 1..%d, budget %llu steps)\n", seeds,
              static_cast<unsigned long long>(budget));
  std::printf("%-14s %11s %8s %8s %8s %8s %14s\n", "maze", "transitions", "reached", "median", "min", "max",
              "mean at stop");
  for (const Maze& m : kMazes) {
    const auto source = source_of(m);
    std::vector<double> reached;
    double at_budget = 0;
    std::size_t total = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto s = static_cast<std::uint64_t>(seed);
      Animat animat(source, {}, Params{}, s);
      const auto copy = source->create(s);
      TrialSpec spec;
      animat.begin_trial(spec);
      std::uint64_t steps = 0;
      bool done = false;
      Knowledge k;
      while (steps < budget) {
        if (animat.trial_over()) {
          animat.end_trial();
          animat.begin_trial(spec);
        }
        animat.step();
        ++steps;
        k = measure(*copy, animat, s);
        total = k.total;
        if (!done && k.total > 0 && k.known == k.total) {
          reached.push_back(static_cast<double>(steps));
          done = true;
          break;
        }
      }
      at_budget += k.share();
    }
    const auto [lo, hi] = reached.empty() ? std::pair{0.0, 0.0}
                                          : std::pair{*std::min_element(reached.begin(), reached.end()),
                                                      *std::max_element(reached.begin(), reached.end())};
    std::printf("%-14s %11zu %5zu/%-2d %8.0f %8.0f %8.0f %13.1f%%\n", m.file, total, reached.size(), seeds,
                median(reached), lo, hi, 100.0 * at_budget / seeds);
  }
}

void goal_table(int seeds) {
  std::printf("\nSteps to the goal after %d exploring trials: %d goal trials a seed (seeds 1..%d, cap %llu)\n",
              kExploreTrials, kGoalTrials, seeds, static_cast<unsigned long long>(kGoalCap));
  std::printf("%-14s %8s %10s %10s %8s %9s %9s\n", "maze", "optimum", "mean", "own-start", "x opt",
              "shortest", "capped");
  for (const Maze& m : kMazes) {
    const auto source = source_of(m);
    std::vector<double> steps;
    std::size_t capped = 0, shortest = 0;
    double own_optimum = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto s = static_cast<std::uint64_t>(seed);
      Animat animat(source, {}, Params{}, s);
      const auto copy = source->create(s);
      TrialSpec explore;
      for (int t = 0; t < kExploreTrials; ++t) animat.run_trial(explore);
      TrialSpec goal;
      goal.rewarded = true;
      goal.goal = "end";
      goal.max_steps = kGoalCap;
      for (int t = 0; t < kGoalTrials; ++t) {
        animat.begin_trial(goal);
        const int best = fewest_moves(*copy, animat.world().save());  // from this trial's start
        while (!animat.trial_over()) animat.step();
        const TrialResult r = animat.end_trial();
        steps.push_back(static_cast<double>(r.steps));
        own_optimum += best;
        if (r.reached_end && static_cast<int>(r.steps) == best) ++shortest;
        if (!r.reached_end) ++capped;
      }
    }
    double sum = 0;
    for (const double x : steps) sum += x;
    const double n = static_cast<double>(steps.size());
    const double mean = sum / n;
    own_optimum /= n;
    std::printf("%-14s %8.3f %10.3f %10.3f %8.2f %8.1f%% %8.1f%%\n", m.file, m.optimum, mean, own_optimum,
                mean / own_optimum, 100.0 * static_cast<double>(shortest) / n,
                100.0 * static_cast<double>(capped) / n);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 10;
  const std::uint64_t budget = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 20000;
  if (seeds < 1 || budget < 1) {
    std::fprintf(stderr, "srse-literature: usage: srse-literature [SEEDS [STEP-BUDGET]]\n");
    return 2;
  }
  knowledge_table(seeds, budget);
  goal_table(seeds);
  return 0;
}
