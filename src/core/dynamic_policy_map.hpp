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
//
// Layout. The map keeps its own copy of the reversed hypothesis graph: per sign s2, the arcs
// into it (s1, id, Ce) in ascending id, contiguous, so that construction streams through memory
// instead of reading one scattered Hypothesis record per arc. The copy follows the store: new
// hypotheses are appended when the map is next brought up to date, and a changed Cm is told to
// the map (note_cost_change) and read from the store at the next construction. The frontier is
// a 4-ary heap with decrease-key over (Pv, sign), the same total order as before.
//
// The two economies of §2.2 (srse-model(7), "Dynamic Policy Map"):
//   update()   brings a complete map up to date after a few arcs' Ce changed (or arcs were
//              added) by repairing only the signs whose Pv, level or best arc can change. It
//              yields exactly the map build() would (same Pv, levels, best arcs, settlement
//              order, counters); where that cannot be guaranteed (a zero-cost step, an
//              overflowing Pv, a new goal, a restored map, a large repair) it builds in full.
//   start() + advance(budget)
//              the anytime map: construction spread over several calls, each settling signs
//              until `budget` arcs were examined. A partial map answers for its settled signs
//              only (their Pv, level and best arc are final for this construction).
#pragma once

#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <memory>
#include <span>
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

  /// Everything a map holds, in canonical order (for checkpoints: a map that is stale within
  /// dpm_rebuild_epsilon, or still under construction, cannot be recomputed from the
  /// hypotheses, so it is saved). The map's field list (below) saves it without a copy; a
  /// Snapshot is what a saved state loads into, and a copy to compare maps by.
  struct Node {
    SignId sign;
    double pv;
    std::uint32_t level;
    HypothesisId arc;
    friend bool operator==(const Node&, const Node&) = default;
  };
  struct Snapshot {
    SignId goal = kNone;
    std::vector<Node> settled;                             ///< in settlement order
    std::vector<std::pair<HypothesisId, double>> arcs;     ///< Ce when examined, ascending id
    std::uint32_t max_level = 0;
    std::uint64_t arcs_examined = 0;
    std::uint64_t builds = 0;
    /// A construction in progress (anytime map): the signs reached but not yet settled, with
    /// their tentative Pv, level and arc, ascending sign. Empty for a complete map.
    std::vector<Node> frontier;
  };
  Snapshot snapshot() const;
  /// Restores a snapshot taken from a map over the signs and hypotheses of `store` (and
  /// `sign_count` signs). Throws std::invalid_argument (and changes nothing) if it does not fit.
  void restore(const Snapshot& s, const HypothesisStore& store,
               const std::vector<double>& response_cost, std::size_t sign_count);
  /// The same for the map a saved state gave (its field list loads into a Snapshot).
  void restore_loaded(const HypothesisStore& store, const std::vector<double>& response_cost,
                      std::size_t sign_count);

  /// Builds the map towards `goal` from every hypothesis in `store`; `response_cost[r]` is
  /// response_cost(r). Hypotheses whose Ce is not finite (Cm = 0) are not arcs.
  void build(SignId goal, const HypothesisStore& store, const std::vector<double>& response_cost,
             std::size_t sign_count);
  /// The same map as build(goal, ...) now; repaired incrementally when this is a complete map
  /// towards `goal` that can be repaired exactly. Returns true if it was repaired.
  bool update(SignId goal, const HypothesisStore& store, const std::vector<double>& response_cost,
              std::size_t sign_count);
  /// Begins a construction towards `goal` (the goal is reached; nothing is settled yet).
  void start(SignId goal, const HypothesisStore& store, const std::vector<double>& response_cost,
             std::size_t sign_count);
  /// Continues the construction: settles signs until at least `budget` arcs were examined in
  /// this call (a settled sign's arcs are examined together), or all is settled; budget 0 is
  /// unlimited. Returns complete().
  bool advance(const HypothesisStore& store, const std::vector<double>& response_cost,
               std::size_t sign_count, std::uint64_t budget);
  /// Hypothesis h's Cm changed in the store: its Ce is read again at the next construction.
  void note_cost_change(HypothesisId h);
  /// Discards the map (the top goal was satisfied or withdrawn).
  void clear();
  /// Clears the map and drops its copy of the graph, which the next construction makes afresh
  /// from the store: for a store that lost hypotheses, or gained one under a reused id.
  void forget_graph();
  /// Ids below this are in the map's copy of the graph (or were free when it was made).
  std::size_t synced() const { return synced_; }

  bool built() const { return goal_ != kNone; }
  /// Built, and no construction in progress.
  bool complete() const { return built() && heap_.empty(); }
  SignId goal() const { return goal_; }
  /// Settled in this map (a sign on the frontier of a partial map is not reached yet).
  bool reached(SignId s) const { return built() && s < hot_.size() && hot_[s].tag == settled_tag(); }
  double pv(SignId s) const { return reached(s) ? hot_[s].pv : kUnreached; }
  /// Valence level of s, kNone if unreached.
  std::uint32_t level(SignId s) const { return reached(s) ? cold_[s].level : kNone; }
  /// The first arc of s's valenced path (kNone for the goal itself and unreached signs).
  HypothesisId best_arc(SignId s) const { return reached(s) ? hot_[s].arc : kNone; }
  /// Signs in the order they were settled (goal first, Pv non-decreasing).
  const std::vector<SignId>& settled() const { return settled_; }
  /// Ce of hypothesis h as it was when the map examined it; NaN if h is not an arc of it.
  double built_cost(HypothesisId h) const;
  /// The highest valence level reached (V of eqn 5) and the arcs examined in the construction.
  std::uint32_t max_level() const { return max_level_; }
  std::size_t arcs_examined() const { return arcs_examined_; }
  /// Constructions begun plus incremental updates made.
  std::size_t builds() const { return builds_; }
  /// Incremental updates made (of builds()), for benchmarks and tests.
  std::size_t repairs() const { return repairs_; }

 private:
  /// An arc into a sign: its source s1, its hypothesis and its Ce as last read.
  struct InArc {
    SignId s1;
    HypothesisId id;
    double ce;
  };
  /// What construction reads per arc, per sign s1 (16 bytes, so that the signs stay in cache).
  struct Hot {
    double pv = 0.0;
    std::uint32_t tag = 0;  // 2·epoch_: on this map, unsettled; 2·epoch_ + 1: settled
    HypothesisId arc = kNone;
  };
  /// The rest per sign.
  struct Cold {
    std::uint32_t level = 0;
    std::uint32_t heap_pos = kNone;
    std::uint32_t examined = 0;  // arcs of its segment examined when it was settled
    std::uint32_t mark = 0;      // scratch of update()
  };
  /// A frontier entry: its key inline, so that the heap compares without looking elsewhere.
  struct Entry {
    double pv;
    SignId sign;
  };

  std::uint32_t open_tag() const { return epoch_ << 1; }
  std::uint32_t settled_tag() const { return (epoch_ << 1) | 1u; }
  bool on_map(SignId s) const { return (hot_[s].tag >> 1) == epoch_; }
  /// Where a sign's arcs sit in pool_.
  struct Segment {
    std::uint32_t begin, size, capacity;
  };
  std::span<InArc> arcs_into(SignId s) { return {pool_.data() + seg_[s].begin, seg_[s].size}; }
  std::span<const InArc> arcs_into(SignId s) const {
    return {pool_.data() + seg_[s].begin, seg_[s].size};
  }
  InArc& arc_of(HypothesisId h) { return pool_[seg_[target_[h]].begin + slot_[h]]; }
  const InArc& arc_of(HypothesisId h) const { return pool_[seg_[target_[h]].begin + slot_[h]]; }
  /// Appends an arc into s2; returns its index in the segment.
  std::uint32_t append(SignId s2, const InArc& arc);
  /// Lays the pool out again in sign order, with `room` for sign `roomy`.
  void lay_out(SignId roomy, std::uint32_t room);
  /// Follows the store: sizes the per-sign arrays and appends the hypotheses not yet copied.
  void sync(const HypothesisStore& store, const std::vector<double>& response_cost,
            std::size_t sign_count);
  /// Reads again the Ce of changed arcs; with `settled_too` false, leaves (still pending) those
  /// into settled signs, which keep the Ce they were examined with.
  void apply_changes(const HypothesisStore& store, const std::vector<double>& response_cost,
                     bool settled_too);
  bool repair(const HypothesisStore& store);
  // The steps of repair() (dynamic_policy_map.cpp says why it is exact).
  void repair_mark(SignId s);
  void repair_offer(SignId x, double candidate, std::uint32_t level, HypothesisId h);
  bool repair_lose(std::size_t limit);
  bool repair_offer_settled(const HypothesisStore& store);
  bool repair_search(std::size_t limit);
  void repair_order();
  /// Puts s on this map, unsettled, with these values.
  void reach(SignId s, double pv, std::uint32_t level, HypothesisId arc);
  void settle_next();
  bool before(SignId a, SignId b) const {
    return hot_[a].pv < hot_[b].pv || (hot_[a].pv == hot_[b].pv && a < b);
  }
  static bool before(const Entry& a, const Entry& b) {
    return a.pv < b.pv || (a.pv == b.pv && a.sign < b.sign);
  }
  void heap_push_or_decrease(SignId s);
  SignId heap_pop();
  void sift_up(std::uint32_t i);
  void sift_down(std::uint32_t i);

  SignId goal_ = kNone;
  std::uint32_t epoch_ = 0;  // below 2^31 (tags are 2·epoch_ + 1); wraps by clearing the tags
  std::vector<Hot> hot_;
  std::vector<Cold> cold_;
  std::vector<InArc> pool_;             // the arcs into each sign, ascending id, by segment
  std::vector<Segment> seg_;            // per sign
  std::size_t abandoned_ = 0;           // pool_ entries left behind by moved segments
  std::vector<std::uint32_t> slot_;     // per hypothesis: its index in its s2's segment
  std::vector<SignId> target_;          // per hypothesis: its s2
  std::vector<std::uint8_t> changed_;   // per hypothesis: listed in changes_
  std::vector<HypothesisId> changes_;   // hypotheses whose Cm changed since their Ce was read
  std::size_t synced_ = 0;              // hypotheses copied into in_
  std::vector<Entry> heap_;
  std::vector<SignId> settled_;
  std::uint32_t max_level_ = 0;
  std::size_t arcs_examined_ = 0;
  std::size_t builds_ = 0;
  std::size_t repairs_ = 0;
  /// Every arc examined in this map raised Pv strictly and finitely (pv + Ce > pv, finite): the
  /// settlement order is then (Pv, sign) ascending, and update() can repair the map exactly.
  bool strictly_increasing_ = false;
  std::uint32_t mark_epoch_ = 0;
  std::vector<SignId> scratch_;  // update(): the signs it changed
  std::vector<SignId> lost_, merged_;
  std::vector<HypothesisId> changed_arcs_;
  LoadingSlot<Snapshot> loading_;  // what a saved state gave, until restore_loaded()

  // The saved form, without a copy (snapshot() collects the same).
  auto settled_nodes() const {
    return sequence(built() ? settled_.size() : 0, [this](auto&& f) {
      for (SignId s : settled_) f(Node{s, hot_[s].pv, cold_[s].level, hot_[s].arc});
    });
  }
  /// The arcs examined into settled signs with a finite Ce, ascending id, with that Ce.
  bool examined(HypothesisId h) const {
    const SignId s2 = target_[h];
    return s2 != kNone && reached(s2) && slot_[h] < cold_[s2].examined && std::isfinite(arc_of(h).ce);
  }
  auto examined_arcs() const {
    std::size_t n = 0;
    if (built())
      for (std::size_t h = 0; h < synced_; ++h) n += examined(static_cast<HypothesisId>(h));
    return sequence(n, [this, n](auto&& f) {
      for (std::size_t h = 0; n > 0 && h < synced_; ++h)
        if (examined(static_cast<HypothesisId>(h))) f(std::make_pair(static_cast<HypothesisId>(h), arc_of(static_cast<HypothesisId>(h)).ce));
    });
  }
  /// The signs reached but not settled, ascending sign.
  auto frontier_nodes() const {
    return sequence(heap_.size(), [this](auto&& f) {
      for (std::size_t s = 0; s < cold_.size() && !heap_.empty(); ++s)
        if (const std::uint32_t at = cold_[s].heap_pos; at != kNone)
          f(Node{static_cast<SignId>(s), heap_[at].pv, cold_[s].level, hot_[s].arc});
    });
  }
  SRSE_FIELDS_ACCESS(DynamicPolicyMap);
};

SRSE_FIELDS(DynamicPolicyMap::Node, "DPM node") {
  v("sign", s.sign), v("pv", s.pv), v("level", s.level), v("arc", s.arc);
}
/// A nested class of the agent's saved state (its own class version: the frontier came in 2).
SRSE_FIELDS(DynamicPolicyMap, "DPM") {
  const bool built = s.built();
  auto& loading = s.loading_.get();
  v("goal", saved(s.goal_, loading.goal));
  v("settled", saved(s.settled_nodes(), loading.settled));
  v("arcs", saved(s.examined_arcs(), loading.arcs));
  v("max_level", saved(built ? s.max_level_ : 0, loading.max_level));
  v("arcs_examined", saved(std::uint64_t{built ? s.arcs_examined_ : 0}, loading.arcs_examined));
  v("builds", saved(std::uint64_t{s.builds_}, loading.builds));
  v("frontier", saved(s.frontier_nodes(), loading.frontier), 2);
}

}  // namespace srse
