// bench/step_count.cpp — srse-step-count: N steps of one agent on worlds/latent-33.maze through
// the real grid-maze plugin, in the harnesses of srse-bench's BM_SrseStep_Exploring (an Animat
// without hypothesis management, exploratory trials of at most 5000 steps) and BM_QStep (a
// tabular Q-learning step: choose, act, observe, learn; a trial ends at the end location), and
// nothing else, so that an instruction counter sees the steps alone:
//
//   srse-step-count srse|q STEPS
//
// The instructions of one step are the difference of two runs, which cancels the setup:
//   for n in 100000 300000; do valgrind --tool=callgrind --callgrind-out-file=cg.$n \
//     build-rel/bench/srse-step-count srse $n; done
//   (total Ir of cg.300000 − total Ir of cg.100000) / 200000
// Instruction counts do not depend on what else the machine runs, where wall time on a shared
// machine does (issue 25: the exploring SRS/E step against a Q-learning step). It prints the
// agent's state hash (srse) or a sum of the responses (q), so that two builds can be seen to do
// the same work. Built with -Dbenchmarks=enabled; registered nowhere.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/agent.hpp"
#include "run/animat.hpp"
#include "run/plugin_loader.hpp"
#include "run/q_agent.hpp"
#include "srse/rng.hpp"

namespace {

using namespace srse;

constexpr std::uint64_t kSeed = 1;
constexpr std::uint64_t kMaxSteps = 5000;  // srse-bench's trial cap

std::filesystem::path latent_maze() {
  return std::filesystem::path(SRSE_SOURCE_DIR) / "worlds" / "latent-33.maze";
}

void srse_steps(std::uint64_t steps) {
  Params params;
  params.differentiation = false;  // as srse-bench's unmanaged()
  Animat animat(WorldSource::open(latent_maze()), {}, params, kSeed);
  TrialSpec spec;
  spec.max_steps = kMaxSteps;
  animat.begin_trial(spec);
  for (std::uint64_t i = 0; i < steps; ++i) {
    if (animat.trial_over()) {
      animat.end_trial();
      animat.begin_trial(spec);
    }
    animat.step();
  }
  std::printf("srse: %llu steps, %zu hypotheses, state hash %016llx\n",
              static_cast<unsigned long long>(steps), animat.agent().hypotheses().size(),
              static_cast<unsigned long long>(animat.state_hash()));
}

void q_steps(std::uint64_t steps) {
  const std::shared_ptr<World> world = WorldSource::open(latent_maze())->create(kSeed);
  QAgent q(QParams{}, static_cast<std::uint32_t>(world->info().responses.size()), kSeed, false);
  std::vector<std::uint32_t> obs;
  std::uint64_t trial = 1, trial_steps = 0, sum = 0;
  world->reset(mix_seed(kSeed, trial));
  world->observe(obs);
  std::uint32_t s = q.state_of(obs);
  for (std::uint64_t i = 0; i < steps; ++i) {  // the loop of srse-bench's run_q_steps
    const std::uint32_t a = q.choose(s);
    world->act(a);
    world->observe(obs);
    const std::uint32_t s2 = q.state_of(obs);
    const bool done = world->done();
    q.learn(s, a, done ? 1.0 : 0.0, s2, done);
    s = s2;
    sum += a;
    if (done || ++trial_steps >= kMaxSteps) {
      trial_steps = 0;
      world->reset(mix_seed(kSeed, ++trial));
      world->observe(obs);
      s = q.state_of(obs);
    }
  }
  std::printf("q: %llu steps, sum of responses %llu\n", static_cast<unsigned long long>(steps),
              static_cast<unsigned long long>(sum));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc == 3 ? argv[1] : "";
  char* end = nullptr;
  const std::uint64_t steps = argc == 3 ? std::strtoull(argv[2], &end, 10) : 0;
  if ((which != "srse" && which != "q") || end == argv[2] || *end != '\0') {
    std::fprintf(stderr, "srse-step-count: usage: srse-step-count srse|q STEPS\n");
    return 2;
  }
  try {
    if (which == "srse") srse_steps(steps);
    else q_steps(steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "srse-step-count: %s\n", e.what());
    return 1;
  }
  return 0;
}
