// core/params.hpp — every parameter of the Dynamic Expectancy Model in one place.
//
// Defaults are the paper's (α 0.5, β 0.2, λ 0.25, §3.2) or, where the paper is silent, the
// choices documented, with every field, in srse-model(7).
#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include "core/fields.hpp"

namespace srse {

/// The largest --dpm-budget (a negative value given on a command line wraps past it).
inline constexpr std::uint64_t kMaxDpmBudget = 1'000'000'000'000;
/// The largest --max-hypotheses (hypothesis ids are 32-bit, kNone excluded).
inline constexpr std::uint64_t kMaxHypothesisCap = 4'000'000'000;

struct Params {
  double alpha = 0.5;       ///< reinforcement rate α of eqn 2a, 0 <= α <= 1
  double beta = 0.2;        ///< extinction rate β of eqn 2b, 0 <= β <= 1
  double lambda = 0.25;     ///< learning probability rate λ, 0 <= λ <= 1
  double cm_initial = 0.5;  ///< Cm of a newly created μ-hypothesis, 0 < Cm <= 1
  std::uint32_t trace_length = 8;  ///< steps kept in the token, sign and response traces
  /// The delays t tried at each creation opportunity (each in 1..trace_length).
  std::vector<std::uint32_t> creation_delays{1};
  /// A Cm change alters an arc's cost estimate Ce; the DPM is rebuilt when some arc in it
  /// changed by more than this since the DPM was built (0: any change rebuilds).
  double dpm_rebuild_epsilon = 0.0;
  /// The anytime DPM (srse-model(7)): arcs examined per sense–act cycle while a map is under
  /// construction, so that construction is spread over several cycles; 0: unlimited (the whole
  /// map at once).
  std::uint64_t dpm_budget = 0;
  bool vlpb = false;        ///< valence level pre-bias (paper §4)
  double vlpb_gain = 0.5;   ///< weight of the pre-bias: λ' = λ + (1-λ)·gain/(1+level)
  bool reward_boost = false;  ///< use reward_alpha for corroborations that reach a rewarded goal
  double reward_alpha = 0.9;  ///< the boosted α (paper §4 alternative)
  double goal_priority = 1.0; ///< the priority of goals asserted by the trial protocol

  // --- hypothesis management (paper §2.3; srse-model(7), HYPOTHESIS MANAGEMENT) ---------------
  /// Judge hypotheses: discard those at or below chance and differentiate partial ones.
  bool differentiation = false;
  /// Predictions a hypothesis must have made before it is judged (and a study's length).
  std::uint32_t min_evidence = 20;
  /// A judged hypothesis whose success rate is at least this is reliable.
  double reliable_rate = 0.9;
  /// A judged hypothesis whose success rate is at most chance + this margin is at chance.
  double chance_margin = 0.0;
  /// Temporal tokens look back this many steps (1..): "token k was active d steps earlier".
  std::uint32_t differentiation_depth = 2;
  /// The most tokens a sign made by differentiation may hold (1: judge and discard only).
  std::uint32_t max_sign_items = 4;
  /// The most live hypotheses (0: no cap); past it the lowest-ranked are evicted.
  std::uint64_t max_hypotheses = 0;

  /// Whether the per-sign activity counts behind the chance rate are kept.
  bool keeps_statistics() const { return differentiation || max_hypotheses > 0; }

  /// Empty when every field is in range; otherwise "<field>: <why>" for the first bad field.
  std::string validate() const;
  /// Empty when an agent with these parameters may go on with `next` (a protocol's phase,
  /// srse-protocol(5)); otherwise "<option>: cannot change during a run" for the first field
  /// that lays out the agent's state: the trace length, and whether statistics are kept
  /// (differentiation, max-hypotheses) or the map is built over several cycles (dpm-budget).
  std::string change_problem(const Params& next) const;

  friend bool operator==(const Params&, const Params&) = default;
};

SRSE_FIELDS(Params, "parameter") {
  v("alpha", s.alpha), v("beta", s.beta), v("lambda", s.lambda), v("cm_initial", s.cm_initial);
  v("trace_length", s.trace_length), v("creation_delays", s.creation_delays);
  v("dpm_rebuild_epsilon", s.dpm_rebuild_epsilon), v("vlpb", s.vlpb), v("vlpb_gain", s.vlpb_gain);
  v("reward_boost", s.reward_boost), v("reward_alpha", s.reward_alpha);
  v("goal_priority", s.goal_priority);
  v("dpm_budget", s.dpm_budget, 2);
  v("differentiation", s.differentiation, 3), v("min_evidence", s.min_evidence, 3, 20);
  v("reliable_rate", s.reliable_rate, 3, 0.9), v("chance_margin", s.chance_margin, 3);
  v("differentiation_depth", s.differentiation_depth, 3, 2);
  v("max_sign_items", s.max_sign_items, 3, 4), v("max_hypotheses", s.max_hypotheses, 3);
}

}  // namespace srse
