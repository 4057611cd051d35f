// run/phase.hpp — a schedule of phases by trial range (srse-protocol(5), PHASES): what holds in
// each trial of a run — the goal and when it is asserted, the world's parameters and the
// model's. Each group of an experiment has one (run/experiment.hpp).
//
// The reward protocol of a phase says when its goal is asserted (srse-experiment(1), REWARD
// PROTOCOL): `asserted`, at the start of each of its trials; `found`, the reward is found on
// arrival in each of its trials and the goal is asserted at the start of the trial after each
// (the next phase's first trial included). A trial whose phase has a goal is rewarded: its end
// location holds the reward (what the Q-learning baselines are paid on arrival).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/fields.hpp"
#include "core/params.hpp"

namespace srse {

enum class RewardProtocol : std::uint8_t {
  kAsserted,  ///< the goal is asserted at the start of every trial of the phase
  kFound,     ///< the reward is found on arrival; the goal is asserted from the next trial on
};
const char* protocol_name(RewardProtocol p);
/// "asserted" or "found"; throws std::invalid_argument otherwise.
RewardProtocol parse_protocol(const std::string& name);

/// A world's parameters, KEY=VALUE pairs in the order given.
using WorldParams = std::vector<std::pair<std::string, std::string>>;

/// One phase: trials first..last (1-based, inclusive) and what holds in them.
struct Phase {
  std::uint64_t first = 1, last = 1;
  std::string goal;  ///< "" no goal (nothing rewarded), "end", or a sign "tok&tok"
  RewardProtocol reward = RewardProtocol::kFound;
  WorldParams world_params;  ///< every parameter of the phase's world (not only those it changes)
  Params params;             ///< the SRS/E model's parameters in its trials, all of them
};

SRSE_FIELDS(Phase, "phase") {
  v("first", s.first), v("last", s.last), v("goal", s.goal), v("reward", s.reward);
  v("world_params", s.world_params), v("params", s.params);
}

/// The phase trial `trial` is in, or nullptr.
const Phase* phase_of(const std::vector<Phase>& phases, std::uint64_t trial);

/// What a schedule says of one trial.
struct TrialPlan {
  const Phase* phase = nullptr;  ///< the trial's phase (nullptr without a schedule)
  bool rewarded = false;         ///< its phase has a goal: the reward is in the end location
  bool asserted = false;         ///< a goal is asserted at the trial's start ...
  std::string goal;              ///< ... this one
};
/// Trial `trial` of `phases` (srse-protocol(5), PHASES): asserted by its own phase (reward
/// asserted) or, found, by the phase of the trial before it.
TrialPlan trial_plan(const std::vector<Phase>& phases, std::uint64_t trial);

/// Why `phases` is not a schedule of trials 1..trials, or "": each phase's first <= last, the
/// phases in order and disjoint, covering every trial, each one's model parameters valid and
/// its world parameters named.
std::string check_phases(const std::vector<Phase>& phases, std::uint64_t trials);

}  // namespace srse
