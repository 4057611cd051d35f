// bench/bench_robot.cpp — srse-bench-robot: what the ir-robot world (srse-robot(7)) costs.
//
//   BM_RobotResponse / BM_RobotResponse_Noise
//       one compound response (act()) of the plugin on worlds/latent-33.maze, chosen among the
//       available ones; `ticks` is the integration ticks per second, items the responses;
//   BM_RobotAnimatStep
//       one SRS/E Animat::step() on the robot (exploring; items = agent steps per second), the
//       trial change included, with the ticks a step took on average;
//   BM_RobotLatentLearning
//       the full `srse experiment latent-learning --plugin ir-robot` run: 100 animats per group,
//       20 trials, 2 jobs, place recognition on; its wall time (target: under 60 s on 2 jobs).
// Every random choice comes from srse::Rng, so each run does the same work. Not part of the
// test suite: `meson test --benchmark` or build/bench/srse-bench-robot.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "run/animat.hpp"
#include "run/experiment.hpp"
#include "run/plugin_loader.hpp"
#include "srse/rng.hpp"

namespace {

using namespace srse;

std::filesystem::path latent_maze() {
  return std::filesystem::path(SRSE_SOURCE_DIR) / "worlds" / "latent-33.maze";
}

std::shared_ptr<World> robot(std::vector<std::pair<std::string, std::string>> params = {}) {
  return WorldSource::open(latent_maze(), "ir-robot")->create(1, std::move(params));
}

std::uint64_t ticks_of(const World& w) {
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  w.counters(counters);
  for (const auto& [name, value] : counters)
    if (name == "ticks") return value;
  return 0;
}

void run_responses(benchmark::State& state, World& w) {
  Rng rng(7, 7);
  std::vector<std::uint32_t> legal;
  const std::uint64_t before = ticks_of(w);
  for (auto _ : state) {
    w.legal_responses(legal);
    w.act(uniform_among(rng, legal, 4));
  }
  state.SetItemsProcessed(state.iterations());
  const auto ticks = static_cast<double>(ticks_of(w) - before);
  state.counters["ticks"] = benchmark::Counter(ticks, benchmark::Counter::kIsRate);
  state.counters["ticks_per_response"] = ticks / static_cast<double>(state.iterations());
}

void BM_RobotResponse(benchmark::State& state) {
  const auto w = robot();
  run_responses(state, *w);
}
BENCHMARK(BM_RobotResponse);

void BM_RobotResponse_Noise(benchmark::State& state) {
  const auto w = robot({{"noise", "0.01"}});
  run_responses(state, *w);
}
BENCHMARK(BM_RobotResponse_Noise);

void BM_RobotAnimatStep(benchmark::State& state) {
  Params unmanaged;  // the model without hypothesis management, as these figures have always been
  unmanaged.differentiation = false;
  Animat animat(WorldSource::open(latent_maze(), "ir-robot"), {}, unmanaged, 1);
  TrialSpec spec;
  spec.max_steps = 5000;
  std::uint64_t ticks = 0;
  animat.begin_trial(spec);
  for (auto _ : state) {
    if (animat.trial_over()) {
      ticks += ticks_of(animat.world());
      animat.end_trial();
      animat.begin_trial(spec);
    }
    animat.step();
  }
  ticks += ticks_of(animat.world());
  state.SetItemsProcessed(state.iterations());
  state.counters["ticks_per_step"] = static_cast<double>(ticks) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RobotAnimatStep);

void BM_RobotLatentLearning(benchmark::State& state) {
  ExperimentConfig c;
  c.name = "latent-learning";
  c.world_file = latent_maze().string();
  c.plugin = "ir-robot";
  c.groups = latent_learning_groups(11);
  c.animats = 100;
  c.trials = 20;
  c.jobs = 2;
  c.params.differentiation = false;
  double steps = 0;
  for (auto _ : state) {
    const ExperimentResult r = run_experiment(c);
    for (const auto& group : r.runs[0])
      for (const AnimatRun& run : group)
        for (const std::uint64_t s : run.steps) steps += static_cast<double>(s);
  }
  state.counters["agent_steps"] = steps / static_cast<double>(state.iterations());
  state.counters["agent_steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RobotLatentLearning)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
