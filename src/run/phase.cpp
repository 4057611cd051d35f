#include "run/phase.hpp"

#include <stdexcept>

namespace srse {

const char* protocol_name(RewardProtocol p) {
  return p == RewardProtocol::kAsserted ? "asserted" : "found";
}

RewardProtocol parse_protocol(const std::string& name) {
  if (name == "asserted") return RewardProtocol::kAsserted;
  if (name == "found") return RewardProtocol::kFound;
  throw std::invalid_argument("unknown reward protocol '" + name + "' (asserted or found)");
}

const Phase* phase_of(const std::vector<Phase>& phases, std::uint64_t trial) {
  for (const Phase& p : phases)
    if (trial >= p.first && trial <= p.last) return &p;
  return nullptr;
}

TrialPlan trial_plan(const std::vector<Phase>& phases, std::uint64_t trial) {
  TrialPlan plan;
  plan.phase = phase_of(phases, trial);
  if (plan.phase == nullptr) return plan;
  plan.rewarded = !plan.phase->goal.empty();
  if (plan.rewarded && plan.phase->reward == RewardProtocol::kAsserted) {
    plan.asserted = true;
    plan.goal = plan.phase->goal;
    return plan;
  }
  // Found: the reward found at the end of the trial before has the goal asserted now.
  const Phase* before = trial > 1 ? phase_of(phases, trial - 1) : nullptr;
  if (before != nullptr && !before->goal.empty() && before->reward == RewardProtocol::kFound) {
    plan.asserted = true;
    plan.goal = before->goal;
  }
  return plan;
}

std::string check_phases(const std::vector<Phase>& phases, std::uint64_t trials) {
  std::uint64_t next = 1;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const Phase& p = phases[i];
    const std::string which = "phase " + std::to_string(i + 1) + " (trials " + std::to_string(p.first) + ".." +
                              std::to_string(p.last) + ")";
    if (p.first > p.last) return which + ": its first trial is after its last";
    if (p.reward != RewardProtocol::kAsserted && p.reward != RewardProtocol::kFound)
      return which + ": reward protocol " + std::to_string(static_cast<int>(p.reward)) + " is unknown";
    if (p.first != next)
      return which + (p.first < next ? ": overlaps the phase before it" : ": trial " + std::to_string(next) +
                                                                             " is in no phase");
    if (p.last > trials) return which + ": past the last trial, " + std::to_string(trials);
    if (const std::string why = p.params.validate(); !why.empty()) return which + ": " + why;
    for (const auto& [key, value] : p.world_params)
      if (key.empty()) return which + ": a world parameter without a name";
    next = p.last + 1;
  }
  if (!phases.empty() && next != trials + 1) return "trial " + std::to_string(next) + " is in no phase";
  return {};
}

}  // namespace srse
