// core/agent_state.hpp — the complete state of an Agent as plain data.
//
// Agent::snapshot() fills it, Agent::from_state() rebuilds an identical agent from it (same
// state_hash, bit-identical continuation). It holds everything that can affect what the agent
// does next — the indices are not stored, they are rebuilt from the hypotheses in id order.
// Checkpoint files (src/io) serialise this struct; the model itself knows nothing of files.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/agent.hpp"

namespace srse {

struct AgentState {
  Params params;
  std::vector<double> response_cost;
  std::uint64_t rng_state = 0, rng_increment = 1;
  std::vector<std::string> tokens;             ///< token names, in id order
  std::vector<std::uint8_t> token_seen;        ///< per token
  std::vector<std::vector<TokenId>> signs;     ///< items of each sign, in id order
  std::vector<Hypothesis> hypotheses;          ///< in id order
  std::vector<Goal> goals;                     ///< in assertion order
  std::uint64_t goal_sequence = 0;
  std::vector<BehaviourRule> rules;
  std::vector<TraceEntry> trace;               ///< oldest first
  DynamicPolicyMap::Snapshot dpm;
  bool dpm_dirty = true;
  SignId dpm_goal = kNone;
  std::vector<std::pair<Step, HypothesisId>> pending;  ///< in due order
  std::vector<std::uint32_t> best_level;       ///< per sign
  std::vector<Step> predicted_at;              ///< per sign
  std::vector<Step> active_at;                 ///< per sign
  Step step = 0;
  bool in_step = false;
  // The events of the current step (what the viewer shows; decide() reads `active`).
  std::vector<TokenId> tokens_now;
  std::vector<SignId> active;
  std::vector<SignId> novel;
  std::vector<Corroboration> corroborations;
  std::vector<HypothesisId> created;
  std::vector<HypothesisId> predicted_now;
  // Hypothesis management (paper §2.3): all empty or zero while differentiation is off and no
  // cap is set, so such a state hashes as it did before these fields existed.
  std::vector<TemporalToken> temporal_tokens;   ///< ascending token id
  std::vector<HypothesisId> free_hypotheses;    ///< free ids below hypotheses + free, ascending
  std::vector<std::uint64_t> active_count;      ///< per sign (statistics)
  std::vector<Study> studies;                   ///< ascending hypothesis id
  std::vector<std::pair<HypothesisId, std::uint32_t>> study_marks;  ///< ascending id
  std::uint64_t differentiated_count = 0, discarded_count = 0, evicted_count = 0;
  std::vector<HypothesisId> differentiated_now;
  std::vector<Removal> removed_now;
  std::vector<HypothesisId> kept_arcs;          ///< ascending: the valenced arcs the cap keeps
};

/// The one list of the agent's state: Agent::state_hash hashes it, checkpoints save and load it
/// in this order, and `srse inspect` shows it. A new field of the agent is its member in Agent,
/// its member above and its line here, its copy in Agent::snapshot and its check in
/// Agent::from_state; what is listed here is then hashed, saved and loaded without more code
/// (tests/test_fields.cpp checks every leaf). A member of Agent left out of AgentState is
/// neither hashed nor saved, and no test can see it: that is the one rule to keep by hand.
SRSE_FIELDS(AgentState, "agent") {
  v("params", s.params), v("response_cost", s.response_cost);
  v("rng_state", s.rng_state), v("rng_increment", s.rng_increment);
  v("tokens", s.tokens), v("token_seen", s.token_seen), v("signs", s.signs);
  v("hypotheses", s.hypotheses), v("goals", s.goals), v("goal_sequence", s.goal_sequence);
  v("rules", s.rules), v("trace", s.trace);
  v("dpm", s.dpm), v("dpm_dirty", s.dpm_dirty), v("dpm_goal", s.dpm_goal);
  v("pending", s.pending), v("best_level", s.best_level);
  v("predicted_at", s.predicted_at), v("active_at", s.active_at);
  v("step", s.step), v("in_step", s.in_step);
  v("tokens_now", s.tokens_now), v("active", s.active), v("novel", s.novel);
  v("corroborations", s.corroborations), v("created", s.created);
  v("predicted_now", s.predicted_now);
  v("temporal_tokens", s.temporal_tokens, 2), v("free_hypotheses", s.free_hypotheses, 2);
  v("active_count", s.active_count, 2), v("studies", s.studies, 2);
  v("study_marks", s.study_marks, 2), v("differentiated_count", s.differentiated_count, 2);
  v("discarded_count", s.discarded_count, 2), v("evicted_count", s.evicted_count, 2);
  v("differentiated_now", s.differentiated_now, 2), v("removed_now", s.removed_now, 2);
  v("kept_arcs", s.kept_arcs, 3);
}

}  // namespace srse
