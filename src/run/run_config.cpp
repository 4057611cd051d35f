#include "run/run_config.hpp"

#include <algorithm>

#include "core/sign_table.hpp"

namespace srse {

namespace {

std::string out_of_range(const char* name, std::uint64_t value, std::uint64_t low, std::uint64_t high) {
  if (value >= low && value <= high) return {};
  return std::string(name) + ": must be in " + std::to_string(low) + ".." + std::to_string(high) + ", got " +
         std::to_string(value);
}

}  // namespace

std::string check_run_config(const RunConfig& run) {
  for (const std::string& why : {out_of_range("trials", run.trials, 1, kMaxTrials),
                                 out_of_range("max_steps", run.max_steps, 1, kMaxStepsPerTrial),
                                 out_of_range("goal_from_trial", run.goal_from_trial, 1, kMaxTrials)})
    if (!why.empty()) return why;
  for (const auto& [key, value] : run.world_params)
    if (key.empty()) return "world_params: a parameter without a name";
  if (run.protocol.empty() != run.phases.empty())
    return run.protocol.empty() ? "phases: a schedule without a protocol file" : "protocol: a protocol file without phases";
  if (!run.phases.empty() && !run.goal.empty()) return "goal: a run of a protocol takes its goals from its phases";
  if (const std::string why = check_phases(run.phases, run.trials); !why.empty()) return "phases: " + why;
  return {};
}

std::string check_run_goal(const RunConfig& run, const std::vector<std::string>& tokens,
                           const std::string& world_name) {
  std::vector<std::string> goals = {run.goal};
  for (const Phase& p : run.phases) goals.push_back(p.goal);
  for (const std::string& goal : goals) {
    if (goal.empty() || goal == "end") continue;
    for (const std::string& part : split_sign_text(goal))
      if (part.empty() || std::find(tokens.begin(), tokens.end(), part) == tokens.end())
        return "goal: '" + part + "' is not a token of " + world_name;
  }
  return {};
}

}  // namespace srse
