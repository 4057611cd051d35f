// bench/bench_management.cpp — srse-bench-management: what hypothesis management (paper §2.3:
// judging against chance, discarding, differentiation, the cap) costs per agent step.
//
// Two families, each printing its figures as Google Benchmark counters:
//   BM_ManagedStep/<world>/<phase>/<differentiation>
//       one Animat::step() through the real plugin, differentiation off or on (Params' other
//       management fields at their defaults, no cap), on three worlds:
//         latent      worlds/latent-33.maze (grid-maze; not aliased: on and off do the same work,
//                     so the ratio there is the bookkeeping's cost alone)
//         tmaze       worlds/tolman-honzik-14-aliased.tmaze (tmaze plugin, aliased)
//         corridors   worlds/aliased-corridors.maze (grid-maze, aliased)
//       in one of two phases of the experiments' protocol (srse run --goal end
//       --goal-from-trial 11):
//         exploring   after kWarmupTrials exploratory trials (not timed), kSteps steps of
//                     exploratory trials;
//         rewarded    after kExploreTrials exploratory trials (not timed), kSteps steps of
//                     trials with the goal `end` asserted.
//   BM_CapStep/<world>/<cap>
//       the same rewarded phase with differentiation on, with no cap or with --max-hypotheses
//       set below what the uncapped run grows to (200 on the T-maze, 100 on the corridors: the
//       hypotheses counter of cap:0 shows the uncapped size): the cost of evicting.
// Every benchmark runs exactly kSteps timed iterations (->Iterations), so each does the same
// work every time, and the trial change (world reset, goal assertion) is timed as part of the
// step, as in bench_srse.cpp. Counters: the live hypotheses (and at the start of the timed
// steps), signs and the store's memory_bytes() at the end, the totals differentiated, discarded
// and evicted in the timed steps, trials ended and steps per trial, and per step the active
// signs and the predictions validated (what most of a step's work is proportional to). After the runs, a summary prints the on/off ratios and
// the capped/uncapped ones. Every random choice comes from srse::Rng, so every run does the
// same work. Not part of the test suite: `meson test --benchmark` or
// build-release/bench/srse-bench-management.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/agent.hpp"
#include "run/animat.hpp"
#include "run/plugin_loader.hpp"
#include "summary_reporter.hpp"

namespace {

using namespace srse;
using bench::counter;
using bench::Figure;
using bench::SummaryReporter;

constexpr std::uint64_t kSeed = 1;
constexpr std::int64_t kSteps = 200000;        // timed steps per benchmark
constexpr int kWarmupTrials = 5;               // before the exploring phase
constexpr int kExploreTrials = 10;             // before the rewarded phase (latent learning)
constexpr std::uint64_t kMaxTrialSteps = 5000;  // the trial cap, as in bench_srse.cpp

struct WorldCase {
  const char* name;
  const char* file;  // under worlds/
  std::uint64_t cap;  // BM_CapStep's --max-hypotheses: below what the uncapped run grows to
};
constexpr WorldCase kWorlds[] = {
    {"latent", "latent-33.maze", 0},  // not aliased: nothing to differentiate, no BM_CapStep
    {"tmaze", "tolman-honzik-14-aliased.tmaze", 200},  // uncapped: ~11,000 after the timed steps
    {"corridors", "aliased-corridors.maze", 100},  // uncapped: ~150
};
constexpr const char* kPhases[] = {"exploring", "rewarded"};

std::filesystem::path world_path(const WorldCase& w) {
  return std::filesystem::path(SRSE_SOURCE_DIR) / "worlds" / w.file;
}

/// A fresh animat on `w` with `params`, taken through the untimed trials of `phase`; returns
/// the spec of the trials to time.
TrialSpec warm_up(Animat& animat, int phase) {
  TrialSpec spec;
  spec.max_steps = kMaxTrialSteps;
  const int trials = phase == 0 ? kWarmupTrials : kExploreTrials;
  for (int t = 0; t < trials; ++t) animat.run_trial(spec);
  spec.rewarded = phase == 1;
  spec.goal = "end";
  return spec;
}

void run_steps(benchmark::State& state, const WorldCase& w, int phase, Params params) {
  Animat animat(WorldSource::open(world_path(w)), {}, params, kSeed);
  const TrialSpec spec = warm_up(animat, phase);
  const Agent& agent = animat.agent();
  const std::uint64_t diff0 = agent.differentiated_count(), disc0 = agent.discarded_count(),
                      evic0 = agent.evicted_count();
  const std::size_t hyps0 = agent.hypotheses().size();
  std::uint64_t trials_ended = 0, validated = 0, active = 0;
  animat.begin_trial(spec);
  for (auto _ : state) {
    if (animat.trial_over()) {
      animat.end_trial();
      ++trials_ended;
      animat.begin_trial(spec);
    }
    benchmark::DoNotOptimize(animat.step());
    // Two loads each: the step's work is mostly these (predictions made from the active signs
    // are validated a step later), so they say why a step costs what it does.
    validated += agent.corroborations().size();
    active += agent.active_signs().size();
  }
  const auto steps = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
  state.counters["validated_per_step"] = static_cast<double>(validated) / steps;
  state.counters["active_signs_per_step"] = static_cast<double>(active) / steps;
  state.counters["hyps_start"] = static_cast<double>(hyps0);
  state.counters["hypotheses"] = static_cast<double>(agent.hypotheses().size());
  state.counters["id_end"] = static_cast<double>(agent.hypotheses().id_end());
  state.counters["signs"] = static_cast<double>(agent.signs().size());
  state.counters["store_KiB"] = static_cast<double>(agent.hypotheses().memory_bytes()) / 1024.0;
  state.counters["differentiated"] = static_cast<double>(agent.differentiated_count() - diff0);
  state.counters["discarded"] = static_cast<double>(agent.discarded_count() - disc0);
  state.counters["evicted"] = static_cast<double>(agent.evicted_count() - evic0);
  state.counters["trials"] = static_cast<double>(trials_ended);
  state.counters["steps_per_trial"] =
      trials_ended > 0 ? steps / static_cast<double>(trials_ended) : steps;
}

std::string managed_name(const WorldCase& w, int phase, bool on) {
  return std::string("BM_ManagedStep/") + w.name + "/" + kPhases[phase] + "/" + (on ? "on" : "off");
}

std::string cap_name(const WorldCase& w, std::uint64_t cap) {
  return std::string("BM_CapStep/") + w.name + "/cap:" + std::to_string(cap);
}

void register_benchmarks() {
  for (const WorldCase& w : kWorlds)
    for (int phase = 0; phase < 2; ++phase)
      for (bool on : {false, true}) {
        Params params;
        params.differentiation = on;
        benchmark::RegisterBenchmark(managed_name(w, phase, on).c_str(),
                                     [&w, phase, params](benchmark::State& s) {
                                       run_steps(s, w, phase, params);
                                     })
            ->Iterations(kSteps);
      }
  for (const WorldCase& w : kWorlds) {
    if (w.cap == 0) continue;
    for (std::uint64_t cap : {std::uint64_t{0}, w.cap}) {
      Params params;
      params.differentiation = true;
      params.max_hypotheses = cap;
      benchmark::RegisterBenchmark(cap_name(w, cap).c_str(), [&w, params](benchmark::State& s) {
        run_steps(s, w, 1, params);
      })->Iterations(kSteps);
    }
  }
}

// --- The summary -----------------------------------------------------------------------------

/// One line: a / b ns per step and the ratio, with both runs' final hypotheses and signs.
void print_ratio(const SummaryReporter& r, const std::string& what, const std::string& top,
                 const std::string& bottom) {
  // Benchmarks of fixed iterations are reported as "<name>/iterations:N".
  const std::string suffix = "/iterations:" + std::to_string(kSteps);
  const Figure* a = r.find(top + suffix);
  const Figure* b = r.find(bottom + suffix);
  if (a == nullptr || b == nullptr) {
    std::printf("  %-30s not in this run (needs %s and %s)\n", what.c_str(), top.c_str(),
                bottom.c_str());
    return;
  }
  std::printf("  %-30s %9.1f / %-9.1f ns = %5.2fx   hypotheses %6.0f / %-6.0f signs %5.0f / %-5.0f\n",
              what.c_str(), a->cpu_ns, b->cpu_ns, a->cpu_ns / b->cpu_ns,
              counter(*a, "hypotheses"), counter(*b, "hypotheses"), counter(*a, "signs"),
              counter(*b, "signs"));
}

void print_summary(const SummaryReporter& r) {
  std::printf("\nSummary (CPU time per step, this run; see bench/bench_management.cpp):\n");
  std::printf(" differentiation on / off:\n");
  for (const WorldCase& w : kWorlds)
    for (int phase = 0; phase < 2; ++phase)
      print_ratio(r, std::string(w.name) + ", " + kPhases[phase], managed_name(w, phase, true),
                  managed_name(w, phase, false));
  std::printf(" differentiation on, rewarded, --max-hypotheses N / no cap:\n");
  for (const WorldCase& w : kWorlds) {
    if (w.cap == 0) continue;
    print_ratio(r, std::string(w.name) + ", N = " + std::to_string(w.cap), cap_name(w, w.cap),
                cap_name(w, 0));
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_benchmarks();
  SummaryReporter summary(benchmark::CreateDefaultDisplayReporter());
  benchmark::RunSpecifiedBenchmarks(&summary);
  print_summary(summary);
  benchmark::Shutdown();
  return 0;
}
