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
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "core/hypothesis.hpp"
#include "srse/types.hpp"
#include "core/fields.hpp"

namespace srse {

class SignTable;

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
    SignId sign;         ///< the node: a sign, or a planning node (see node_count())
    double pv;
    std::uint32_t level;
    HypothesisId arc;
    SignId next = kNone;  ///< the node the arc leads to on the valenced path (kNone at the goal)
    friend bool operator==(const Node&, const Node&) = default;
  };
  /// An item of a node: token `base` (a world token) as it was `lag` steps before (0: now).
  /// Ordered by lag, then base, so that a node's current items come first.
  struct Item {
    TokenId base = 0;
    std::uint32_t lag = 0;
    friend bool operator==(const Item&, const Item&) = default;
    friend bool operator<(const Item& a, const Item& b) {
      return a.lag < b.lag || (a.lag == b.lag && a.base < b.base);
    }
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
               const std::vector<double>& response_cost, std::size_t sign_count,
               const SignTable* signs = nullptr);
  /// The same for the map a saved state gave (its field list loads into a Snapshot).
  void restore_loaded(const HypothesisStore& store, const std::vector<double>& response_cost,
                      std::size_t sign_count, const SignTable* signs = nullptr);

  /// Builds the map towards `goal` from every hypothesis in `store`; `response_cost[r]` is
  /// response_cost(r). Hypotheses whose Ce is not finite (Cm = 0) are not arcs.
  /// `signs`, when given and holding a conjunction, makes the map chain through conjunctive and
  /// temporal signs (srse-model(7), THE DYNAMIC POLICY MAP, "Conjunctive and temporal signs"); without it every arc
  /// is its hypothesis, s1 to s2.
  void build(SignId goal, const HypothesisStore& store, const std::vector<double>& response_cost,
             std::size_t sign_count, const SignTable* signs = nullptr);
  /// The same map as build(goal, ...) now; repaired incrementally when this is a complete map
  /// towards `goal` that can be repaired exactly. Returns true if it was repaired.
  bool update(SignId goal, const HypothesisStore& store, const std::vector<double>& response_cost,
              std::size_t sign_count, const SignTable* signs = nullptr);
  /// Begins a construction towards `goal` (the goal is reached; nothing is settled yet).
  void start(SignId goal, const HypothesisStore& store, const std::vector<double>& response_cost,
             std::size_t sign_count, const SignTable* signs = nullptr);
  /// Continues the construction: settles signs until at least `budget` arcs were examined in
  /// this call (a settled sign's arcs are examined together), or all is settled; budget 0 is
  /// unlimited. Returns complete().
  bool advance(const HypothesisStore& store, const std::vector<double>& response_cost,
               std::size_t sign_count, std::uint64_t budget, const SignTable* signs = nullptr);
  /// Hypothesis h's Cm changed in the store: its Ce is read again at the next construction.
  void note_cost_change(HypothesisId h) {
    if (h < synced_ && !changed_[h]) list_change(h);  // else not copied yet, or listed
  }
  /// The Ce the map gives hypothesis h (eqn 4).
  static double arc_cost(const Hypothesis& h, const std::vector<double>& response_cost) {
    return cost_estimate(h, response_cost);
  }
  /// Discards the map (the top goal was satisfied or withdrawn).
  void clear();
  /// Clears the map and drops its copy of the graph, which the next construction makes afresh
  /// from the store: for a store that lost hypotheses, or gained one under a reused id.
  void forget_graph();
  /// Ids below this are in the map's copy of the graph (or were free when it was made).
  std::size_t synced() const { return synced_; }
  /// The copy chains through conjunctive and temporal signs: a hypothesis is an arc into every
  /// node its prediction makes true, and the map has planning nodes besides the signs.
  bool regression() const { return regression_; }
  /// Nodes of the copy: the signs (ids below the sign count), then the planning nodes.
  std::size_t node_count() const { return hot_.size(); }
  /// The first planning node (the copy's sign count).
  std::size_t first_planning_node() const { return hot_.size() - planning_sign_.size(); }
  /// The items of node n (a copy that chains through conjunctive signs).
  const std::vector<Item>& node_items(SignId n) const { return node_items_[n]; }
  /// The sign of node n's current items: n itself for a sign.
  SignId node_sign(SignId n) const {
    return n < first_planning_node() ? n : planning_sign_[n - first_planning_node()];
  }
  /// The planning nodes whose current items are sign s (ascending).
  std::span<const SignId> planning_nodes_of(SignId s) const {
    if (s >= planning_by_sign_.size()) return {};
    return planning_by_sign_[s];
  }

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
  /// The node the best arc of s leads to (its s2, or a node its prediction makes true).
  SignId next(SignId s) const { return reached(s) && hot_[s].arc != kNone ? cold_[s].next : kNone; }
  /// Signs in the order they were settled (goal first, Pv non-decreasing).
  const std::vector<SignId>& settled() const { return settled_; }
  /// Ce of hypothesis h as it was when the map examined it; NaN if h is not an arc of it.
  double built_cost(HypothesisId h) const;
  /// Some arc of h (copied) leads into a node of this map.
  bool arc_reached(HypothesisId h) const;
  /// The copy no longer follows the store and the signs: a copy that chains through conjunctive
  /// signs is made afresh when hypotheses or signs were added (see sync()).
  bool stale(const HypothesisStore& store, const SignTable* signs) const;
  /// The highest valence level reached (V of eqn 5) and the arcs examined in the construction.
  std::uint32_t max_level() const { return max_level_; }
  std::size_t arcs_examined() const { return arcs_examined_; }
  /// Constructions begun plus incremental updates made.
  std::size_t builds() const { return builds_; }
  /// Incremental updates made (of builds()), for benchmarks and tests.
  std::size_t repairs() const { return repairs_; }

 private:
  /// note_cost_change's slow path: lists h in changes_.
  void list_change(HypothesisId h);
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
    SignId next = kNone;         // the node its best arc leads to
  };
  /// An arc of the copy: pool_[seg_[node].begin + slot], an arc into `node`.
  struct ArcRef {
    SignId node;
    std::uint32_t slot;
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
  /// Returns true when it made the copy afresh (a copy that chains through conjunctive signs is
  /// made afresh whenever hypotheses or signs were added: its planning nodes are then numbered
  /// as a copy made from nothing numbers them).
  bool sync(const HypothesisStore& store, const std::vector<double>& response_cost,
            std::size_t sign_count, const SignTable* signs);
  /// Makes the copy that chains through conjunctive and temporal signs (core/dpm_regression.cpp).
  void regress(const HypothesisStore& store, const std::vector<double>& response_cost,
               const SignTable& signs);
  /// Adds the arcs of the hypotheses added since (synced_ on) to that copy; false, and nothing
  /// changed, when they would need a node it does not have.
  bool regress_added(const HypothesisStore& store, const std::vector<double>& response_cost,
                     const SignTable& signs);
  /// Calls f(ArcRef) for every arc of hypothesis h.
  template <class F>
  void for_each_arc_of(HypothesisId h, F&& f) const {
    if (slot_[h] != kNone) f(ArcRef{target_[h], slot_[h]});
    if (h < extra_.size())
      for (const ArcRef& a : extra_[h]) f(a);
  }
  bool examined(const ArcRef& a) const {
    return reached(a.node) && a.slot < cold_[a.node].examined;
  }
  /// Reads again the Ce of changed arcs; with `settled_too` false, leaves (still pending) those
  /// into settled signs, which keep the Ce they were examined with.
  void apply_changes(const HypothesisStore& store, const std::vector<double>& response_cost,
                     bool settled_too);
  bool repair(const HypothesisStore& store);
  // The steps of repair() (dynamic_policy_map.cpp says why it is exact).
  void repair_mark(SignId s);
  void repair_offer(SignId x, double candidate, std::uint32_t level, HypothesisId h, SignId to);
  bool repair_offer_arc(const InArc& in, SignId to);
  bool repair_lose(std::size_t limit);
  bool repair_offer_settled(const HypothesisStore& store);
  bool repair_search(std::size_t limit);
  void repair_order();
  /// Puts s on this map, unsettled, with these values.
  void reach(SignId s, double pv, std::uint32_t level, HypothesisId arc, SignId next);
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
  // Chaining through conjunctive and temporal signs (regression_): the planning nodes (by node
  // id − the sign count) with their items and the sign of their current items; the planning
  // nodes by that sign (CSR); per hypothesis its arcs but the one into its s2 (CSR); per node
  // the arcs out of it (CSR, for update()).
  bool regression_ = false;
  std::size_t signs_synced_ = 0;
  std::vector<std::vector<Item>> node_items_;                // per node
  std::vector<SignId> planning_sign_;                        // per planning node
  std::vector<std::vector<SignId>> planning_by_sign_;        // per sign
  std::vector<std::vector<ArcRef>> extra_;                   // per hypothesis
  std::vector<std::vector<ArcRef>> out_;                     // per node
  // The nodes and the signs by their current items (the signs a hypothesis into a node may
  // predict, the nodes a new hypothesis may be an arc into).
  std::vector<std::pair<std::vector<Item>, std::vector<SignId>>> nodes_by_current_;
  std::vector<std::pair<std::vector<Item>, std::vector<SignId>>> signs_by_current_;
  std::map<std::vector<Item>, SignId> node_of_;  // items → node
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

  // The saved form, without a copy (snapshot() collects the same). Without chaining through
  // conjunctive signs an arc leads to its s2: a node's `next` is left at kNone (restore reads
  // s2), so that such a map saves and hashes as before the field.
  SignId saved_next(SignId s) const { return regression_ ? cold_[s].next : kNone; }
  auto settled_nodes() const {
    return sequence(built() ? settled_.size() : 0, [this](auto&& f) {
      for (SignId s : settled_) f(Node{s, hot_[s].pv, cold_[s].level, hot_[s].arc, regression_ ? next(s) : kNone});
    });
  }
  /// An arc of h examined into a settled node with a finite Ce, or nullptr. A hypothesis that
  /// is an arc into several nodes (chaining through conjunctive signs) holds one Ce.
  const InArc* examined_arc(HypothesisId h) const {
    const InArc* found = nullptr;
    for_each_arc_of(h, [&](ArcRef a) {
      if (found == nullptr && examined(a)) found = &pool_[seg_[a.node].begin + a.slot];
    });
    return found != nullptr && std::isfinite(found->ce) ? found : nullptr;
  }
  /// The arcs examined into settled nodes with a finite Ce, ascending id, each once, with that Ce.
  auto examined_arcs() const {
    std::size_t n = 0;
    if (built())
      for (std::size_t h = 0; h < synced_; ++h) n += examined_arc(static_cast<HypothesisId>(h)) != nullptr;
    return sequence(n, [this, n](auto&& f) {
      for (std::size_t h = 0; n > 0 && h < synced_; ++h)
        if (const InArc* in = examined_arc(static_cast<HypothesisId>(h)))
          f(std::make_pair(static_cast<HypothesisId>(h), in->ce));
    });
  }
  /// The nodes reached but not settled, ascending node.
  auto frontier_nodes() const {
    return sequence(heap_.size(), [this](auto&& f) {
      for (std::size_t s = 0; s < cold_.size() && !heap_.empty(); ++s)
        if (const std::uint32_t at = cold_[s].heap_pos; at != kNone)
          f(Node{static_cast<SignId>(s), heap_[at].pv, cold_[s].level, hot_[s].arc,
                 saved_next(static_cast<SignId>(s))});
    });
  }
  SRSE_FIELDS_ACCESS(DynamicPolicyMap);
};

SRSE_FIELDS(DynamicPolicyMap::Node, "DPM node") {
  v("sign", s.sign), v("pv", s.pv), v("level", s.level), v("arc", s.arc), v("next", s.next, 2, kNone);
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
