// core/dynamic_policy_map.hpp — the Dynamic Policy Map of paper §2.2.
//
// Built by uniform-cost spreading activation backwards from the top goal over every μ-hypothesis
// known: an arc per hypothesis s1 + r1 ->t s2 from s1 to s2 with cost estimate
//     Ce = t · response_cost(r1) / Cm                               (eqn 4, per step of t)
// (an arc of delay t commits the animat to t responses before its prediction is validated, so
// it costs t responses' effort; with t = 1 this is eqn 4 exactly, srse-model(7))
// and for each sign reached the policy value
//     Pv(s1) = min over paths to the goal of the summed Ce           (eqn 3)
// with its valence level (the number of arcs on that least-cost path, whatever their t; the goal
// has level 0) and
// the first arc of that path (its best arc). Ties in Pv are broken by the lower hypothesis id.
// Construction visits each arc into a reached sign once, so it costs O(H_reached · log S),
// within the ½·H·V bound of eqn 5.
#pragma once

#include <limits>
#include <vector>

#include "core/hypothesis.hpp"
#include "srse/types.hpp"
#include "core/fields.hpp"

namespace srse {

/// Ce of hypothesis `h` (eqn 4 over its t steps): t · response_cost(r1) / Cm; infinite for
/// Cm = 0. For t = 1 the product is exact, so Ce is bit for bit response_cost(r1) / Cm.
inline double cost_estimate(const Hypothesis& h, const std::vector<double>& response_cost) {
  return response_cost[h.r1] * static_cast<double>(h.delay) / h.cm;
}

class DynamicPolicyMap {
 public:
  static constexpr double kUnreached = std::numeric_limits<double>::infinity();

  /// Everything a built map holds, in canonical order (for checkpoints: a map that is stale
  /// within dpm_rebuild_epsilon cannot be recomputed from the hypotheses, so it is saved).
  struct Node {
    SignId sign;
    double pv;
    std::uint32_t level;
    HypothesisId arc;
  };
  struct Snapshot {
    SignId goal = kNone;
    std::vector<Node> settled;                             ///< in settlement order
    std::vector<std::pair<HypothesisId, double>> arcs;     ///< Ce at build, ascending id
    std::uint32_t max_level = 0;
    std::uint64_t arcs_examined = 0;
    std::uint64_t builds = 0;
  };
  Snapshot snapshot() const;
  /// Restores a snapshot taken from a map over `sign_count` signs and `hypothesis_count`
  /// hypotheses. Throws std::invalid_argument (and changes nothing) if it does not fit them.
  void restore(const Snapshot& s, std::size_t sign_count, std::size_t hypothesis_count);

  /// Builds the map towards `goal` from every hypothesis in `store`; `response_cost[r]` is
  /// response_cost(r). Hypotheses whose Ce is not finite (Cm = 0) are not arcs.
  void build(SignId goal, const HypothesisStore& store, const std::vector<double>& response_cost,
             std::size_t sign_count);
  /// Discards the map (the top goal was satisfied or withdrawn).
  void clear();

  bool built() const { return goal_ != kNone; }
  SignId goal() const { return goal_; }
  bool reached(SignId s) const { return s < stamp_.size() && stamp_[s] == epoch_ && built(); }
  double pv(SignId s) const { return reached(s) ? pv_[s] : kUnreached; }
  /// Valence level of s, kNone if unreached.
  std::uint32_t level(SignId s) const { return reached(s) ? level_[s] : kNone; }
  /// The first arc of s's valenced path (kNone for the goal itself and unreached signs).
  HypothesisId best_arc(SignId s) const { return reached(s) ? arc_[s] : kNone; }
  /// Signs in the order they were settled (goal first, Pv non-decreasing).
  const std::vector<SignId>& settled() const { return settled_; }
  /// Ce of hypothesis h as it was when the map was built; NaN if h was not an arc of it.
  double built_cost(HypothesisId h) const;
  /// The highest valence level reached (V of eqn 5) and the arcs examined in the last build.
  std::uint32_t max_level() const { return max_level_; }
  std::size_t arcs_examined() const { return arcs_examined_; }
  std::size_t builds() const { return builds_; }

 private:
  /// Sizes the per-sign and per-hypothesis arrays (they only grow; stamps make reuse cheap).
  void grow(std::size_t sign_count, std::size_t hypothesis_count);

  SignId goal_ = kNone;
  std::uint64_t epoch_ = 0;
  std::vector<std::uint64_t> stamp_;  // per sign: reached in this build when == epoch_
  std::vector<double> pv_;
  std::vector<std::uint32_t> level_;
  std::vector<HypothesisId> arc_;
  std::vector<std::uint8_t> done_;    // per sign: settled (valid only where stamp_ == epoch_)
  std::vector<SignId> settled_;
  std::vector<std::uint64_t> arc_stamp_;  // per hypothesis: relaxed in this build when == epoch_
  std::vector<double> arc_cost_;
  std::uint32_t max_level_ = 0;
  std::size_t arcs_examined_ = 0;
  std::size_t builds_ = 0;
};

SRSE_FIELDS(DynamicPolicyMap::Node, "DPM node") {
  v("sign", s.sign), v("pv", s.pv), v("level", s.level), v("arc", s.arc);
}
SRSE_FIELDS(DynamicPolicyMap::Snapshot, "DPM") {
  v("goal", s.goal), v("settled", s.settled), v("arcs", s.arcs), v("max_level", s.max_level);
  v("arcs_examined", s.arcs_examined), v("builds", s.builds);
}

}  // namespace srse
