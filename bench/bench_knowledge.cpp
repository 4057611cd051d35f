// bench/bench_knowledge.cpp — srse-bench-knowledge: what ACS2's knowledge measure costs
// (run/knowledge.hpp; `srse run --knowledge`).
//
//   BM_KnowledgeStep/WORLD/off   one Animat::step() of an exploring animat, no measure;
//   BM_KnowledgeStep/WORLD/on    the same with the measure at each trial's end, as
//                                `srse run --knowledge` takes it (table and measure anew, on a
//                                world of its own): the difference is the measure's cost per step;
//   BM_KnowledgeMeasure/WORLD    one measure (enumerate the transitions, then match them), after
//                                the animat's warm-up: its cost, and the table's size.
// WORLD: latent-33 (33 places, 4 moves) and the aliased T-maze (tolman-honzik-14-aliased). The
// step with the measure is the same run as without (the measure never touches the animat's world
// or draws), so the two time the same steps. Not part of the test suite: `meson test --benchmark`.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "run/animat.hpp"
#include "run/knowledge.hpp"
#include "run/plugin_loader.hpp"

namespace {

using namespace srse;

constexpr std::uint64_t kSeed = 1;
constexpr int kWarmupTrials = 5;
constexpr benchmark::IterationCount kTimedSteps = 200000;

struct WorldCase {
  const char* name;
  const char* file;
};
constexpr WorldCase kWorlds[] = {
    {"latent", "latent-33.maze"},
    {"tmaze", "tolman-honzik-14-aliased.tmaze"},
};

std::shared_ptr<const WorldSource> source_of(const WorldCase& w) {
  return WorldSource::open(std::filesystem::path(SRSE_SOURCE_DIR) / "worlds" / w.file);
}

Knowledge measure(World& copy, const Animat& animat) {
  const auto table = enumerate_transitions(copy, kSeed, animat.world().save());
  if (!table) return {};
  return measure_knowledge(animat.agent(), copy.info().tokens, *table, animat.agent().params().reliable_rate);
}

void step(benchmark::State& state, const WorldCase& w, bool on) {
  const auto source = source_of(w);
  Animat animat(source, {}, Params{}, kSeed);
  const auto copy = source->create(kSeed);
  TrialSpec spec;
  for (int t = 0; t < kWarmupTrials; ++t) animat.run_trial(spec);
  std::uint64_t trials = 0;
  Knowledge last;
  animat.begin_trial(spec);
  for (auto _ : state) {
    if (animat.trial_over()) {
      animat.end_trial();
      if (on) last = measure(*copy, animat);
      ++trials;
      animat.begin_trial(spec);
    }
    benchmark::DoNotOptimize(animat.step());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["trials"] = static_cast<double>(trials);
  state.counters["steps_per_trial"] =
      trials > 0 ? static_cast<double>(state.iterations()) / static_cast<double>(trials) : 0.0;
  if (on) state.counters["knowledge_pct"] = 100.0 * last.share();
}

void measure_once(benchmark::State& state, const WorldCase& w) {
  const auto source = source_of(w);
  Animat animat(source, {}, Params{}, kSeed);
  const auto copy = source->create(kSeed);
  TrialSpec spec;
  for (int t = 0; t < kWarmupTrials; ++t) animat.run_trial(spec);
  Knowledge k;
  for (auto _ : state) benchmark::DoNotOptimize(k = measure(*copy, animat));
  const auto table = enumerate_transitions(*copy, kSeed, animat.world().save());
  state.counters["states"] = table ? static_cast<double>(table->states) : 0.0;
  state.counters["transitions"] = static_cast<double>(k.total);
  state.counters["knowledge_pct"] = 100.0 * k.share();
  state.counters["hypotheses"] = static_cast<double>(animat.agent().hypotheses().size());
}

void register_benchmarks() {
  for (const WorldCase& w : kWorlds) {
    for (bool on : {false, true})
      benchmark::RegisterBenchmark((std::string("BM_KnowledgeStep/") + w.name + (on ? "/on" : "/off")).c_str(),
                                   [&w, on](benchmark::State& s) { step(s, w, on); })
          ->Iterations(kTimedSteps);  // off and on time the same steps of the same run
    benchmark::RegisterBenchmark((std::string("BM_KnowledgeMeasure/") + w.name).c_str(),
                                 [&w](benchmark::State& s) { measure_once(s, w); });
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
