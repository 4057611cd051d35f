#include "core/dynamic_policy_map.hpp"

#include <cmath>
#include <queue>

namespace srse {

void DynamicPolicyMap::clear() {
  goal_ = kNone;
  settled_.clear();
  max_level_ = 0;
  arcs_examined_ = 0;
  ++epoch_;
}

double DynamicPolicyMap::built_cost(HypothesisId h) const {
  if (!built() || h >= arc_stamp_.size() || arc_stamp_[h] != epoch_) return std::nan("");
  return arc_cost_[h];
}

void DynamicPolicyMap::build(SignId goal, const HypothesisStore& store,
                             const std::vector<double>& response_cost, std::size_t sign_count) {
  clear();
  ++builds_;
  goal_ = goal;
  if (stamp_.size() < sign_count) {
    stamp_.resize(sign_count, 0);
    pv_.resize(sign_count);
    level_.resize(sign_count);
    arc_.resize(sign_count);
    done_.resize(sign_count);
  }
  if (arc_stamp_.size() < store.size()) {
    arc_stamp_.resize(store.size(), 0);
    arc_cost_.resize(store.size());
  }
  auto touch = [&](SignId s, double pv, std::uint32_t level, HypothesisId arc) {
    stamp_[s] = epoch_;
    pv_[s] = pv;
    level_[s] = level;
    arc_[s] = arc;
    done_[s] = 0;
  };

  // Min-heap on (Pv, sign): equal Pv settles the lower sign id first, so the order is total.
  using Item = std::pair<double, SignId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> frontier;
  touch(goal, 0.0, 0, kNone);
  frontier.emplace(0.0, goal);
  while (!frontier.empty()) {
    const auto [pv, s2] = frontier.top();
    frontier.pop();
    if (done_[s2] || pv != pv_[s2]) continue;  // a stale entry
    done_[s2] = 1;
    settled_.push_back(s2);
    if (level_[s2] > max_level_) max_level_ = level_[s2];
    for (const InArc& in : store.predicting(s2)) {
      const HypothesisId h = in.id;
      ++arcs_examined_;
      const double ce = response_cost[in.r1] / store[h].cm;  // eqn 4
      // Cm = 0 (or so small that Ce overflows) is no arc at all: nothing is reached through it.
      if (!std::isfinite(ce)) continue;
      arc_stamp_[h] = epoch_;
      arc_cost_[h] = ce;
      const SignId s1 = in.s1;
      const double candidate = pv + ce;  // eqn 3: summed along the path
      if (stamp_[s1] != epoch_) {
        touch(s1, candidate, level_[s2] + 1, h);
        frontier.emplace(candidate, s1);
      } else if (!done_[s1] && (candidate < pv_[s1] || (candidate == pv_[s1] && h < arc_[s1]))) {
        const bool cheaper = candidate < pv_[s1];
        pv_[s1] = candidate;
        level_[s1] = level_[s2] + 1;
        arc_[s1] = h;
        if (cheaper) frontier.emplace(candidate, s1);
      }
    }
  }
}

}  // namespace srse
