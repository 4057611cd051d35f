// run/run_config.hpp — how a run was started: enough for `srse resume` to go on with it and for
// a replay to be re-executed, and the trial protocol it implies.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/fields.hpp"
#include "run/animat.hpp"

namespace srse {

struct RunConfig {
  std::string world_file;
  std::string plugin;  ///< the plugin's name
  std::vector<std::pair<std::string, std::string>> world_params;
  std::uint64_t seed = 1;
  std::uint64_t trials = 10;
  std::string goal;  ///< empty: no goal
  std::uint64_t goal_from_trial = 1;
  std::uint64_t max_steps = 100000;
  std::uint64_t checkpoint_every = 0;  ///< steps; 0: no periodic checkpoints
  std::string checkpoint_path;
  /// A run that follows a protocol's group (srse run --protocol, srse-protocol(5)): the file as
  /// given, the FNV-1a 64 of its bytes, the group's shown name, and its schedule resolved
  /// (covering trials 1..trials; goal, world and model parameters per phase). Empty: none, and
  /// the goal above says which trials are rewarded.
  std::string protocol;
  std::uint64_t protocol_hash = 0;
  std::string group;
  std::vector<Phase> phases;
};

/// Saved in checkpoints and replays in this order (core/fields.hpp).
SRSE_FIELDS(RunConfig, "run") {
  v("world_file", s.world_file), v("plugin", s.plugin), v("world_params", s.world_params);
  v("seed", s.seed), v("trials", s.trials), v("goal", s.goal);
  v("goal_from_trial", s.goal_from_trial), v("max_steps", s.max_steps);
  v("checkpoint_every", s.checkpoint_every), v("checkpoint_path", s.checkpoint_path);
  v("protocol", s.protocol, 2), v("protocol_hash", s.protocol_hash, 2), v("group", s.group, 2);
  v("phases", s.phases, 2);
}

/// The largest counts a run may have, from the command line or a file (srse-run(1),
/// srse-files(5)): large enough for any experiment, small enough that a typo or a forged file
/// is an error, not a run that never ends.
inline constexpr std::uint64_t kMaxTrials = 1'000'000'000;
inline constexpr std::uint64_t kMaxStepsPerTrial = 1'000'000'000;

/// Why `run` is not a run srse would start from its command line ("trials: must be in
/// 1..1000000000, got 9223372036854775808"), or empty: checked on every file loaded, before it
/// runs.
std::string check_run_config(const RunConfig& run);
/// Why the goal of `run` names no sign of the world `world_name` whose tokens are `tokens`
/// ("goal: 'x' is not a token of NAME"), or empty ('end' and no goal are always fine).
std::string check_run_goal(const RunConfig& run, const std::vector<std::string>& tokens,
                           const std::string& world_name);

/// The protocol of trial `trial` (1-based) of `run`: with phases, what trial_plan() says of
/// it; else rewarded from goal_from_trial on when the run has a goal, which is asserted at the
/// trial's start.
inline TrialSpec trial_spec(const RunConfig& run, std::uint64_t trial) {
  TrialSpec spec;
  if (!run.phases.empty()) {
    const TrialPlan plan = trial_plan(run.phases, trial);
    spec.rewarded = plan.asserted;
    if (plan.asserted) spec.goal = plan.goal;
    spec.max_steps = run.max_steps;
    return spec;
  }
  spec.rewarded = !run.goal.empty() && trial >= run.goal_from_trial;
  spec.goal = run.goal.empty() ? "end" : run.goal;
  spec.max_steps = run.max_steps;
  return spec;
}

}  // namespace srse
