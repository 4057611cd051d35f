#include "core/params.hpp"

#include <algorithm>
#include <cmath>

namespace srse {

namespace {
bool unit_interval(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }
}  // namespace

std::string Params::validate() const {
  if (!unit_interval(alpha)) return "alpha: must be in [0, 1]";
  if (!unit_interval(beta)) return "beta: must be in [0, 1]";
  if (!unit_interval(lambda)) return "lambda: must be in [0, 1]";
  if (!unit_interval(cm_initial) || cm_initial == 0.0) return "cm-initial: must be in (0, 1]";
  if (trace_length < 1 || trace_length > 64) return "trace-length: must be in 1..64";
  if (creation_delays.empty()) return "creation-delays: at least one delay is needed";
  for (std::size_t i = 0; i < creation_delays.size(); ++i) {
    const auto t = creation_delays[i];
    if (t < 1 || t > trace_length) return "creation-delays: each delay must be in 1..trace-length";
    for (std::size_t j = 0; j < i; ++j)
      if (creation_delays[j] == t) return "creation-delays: a delay is given twice";
  }
  if (!std::isfinite(dpm_rebuild_epsilon) || dpm_rebuild_epsilon < 0.0)
    return "dpm-epsilon: must be >= 0";
  if (dpm_budget > kMaxDpmBudget) return "dpm-budget: must be in 0..1000000000000";
  if (!unit_interval(vlpb_gain)) return "vlpb-gain: must be in [0, 1]";
  if (!unit_interval(reward_alpha)) return "reward-alpha: must be in [0, 1]";
  if (!std::isfinite(goal_priority)) return "goal-priority: must be finite";
  if (min_evidence < 1 || min_evidence > 1'000'000) return "min-evidence: must be in 1..1000000";
  if (!unit_interval(reliable_rate) || reliable_rate == 0.0) return "reliable-rate: must be in (0, 1]";
  if (!unit_interval(chance_margin)) return "chance-margin: must be in [0, 1]";
  std::uint32_t longest = 0;
  for (auto t : creation_delays) longest = std::max(longest, t);
  // The trace must still hold the step before an activation when its prediction falls due.
  if (differentiation_depth < 1) return "differentiation-depth: must be at least 1";
  if (differentiation && differentiation_depth + longest > trace_length)
    return "differentiation-depth: " + std::to_string(differentiation_depth) +
           " steps before a creation delay of " + std::to_string(longest) + " need trace-length " +
           std::to_string(differentiation_depth + longest) + " or more (give --trace-length, a smaller " +
           "--differentiation-depth, or --differentiation off)";
  if (max_sign_items < 1 || max_sign_items > 64) return "max-sign-items: must be in 1..64";
  if (max_hypotheses > kMaxHypothesisCap) return "max-hypotheses: must be in 0..4000000000";
  return {};
}

std::string Params::change_problem(const Params& next) const {
  const auto fixed = [](const char* option) { return std::string(option) + ": cannot change during a run"; };
  if (next.trace_length != trace_length) return fixed("trace-length");
  if (next.differentiation != differentiation) return fixed("differentiation");
  if (next.max_hypotheses != max_hypotheses) return fixed("max-hypotheses");
  if (next.dpm_budget != dpm_budget) return fixed("dpm-budget");
  return {};
}

}  // namespace srse
