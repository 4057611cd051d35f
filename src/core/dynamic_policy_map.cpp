#include "core/dynamic_policy_map.hpp"

#include <cmath>
#include <queue>
#include <stdexcept>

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

void DynamicPolicyMap::grow(std::size_t sign_count, std::size_t hypothesis_count) {
  if (stamp_.size() < sign_count) {
    stamp_.resize(sign_count, 0);
    pv_.resize(sign_count);
    level_.resize(sign_count);
    arc_.resize(sign_count);
    done_.resize(sign_count);
  }
  if (arc_stamp_.size() < hypothesis_count) {
    arc_stamp_.resize(hypothesis_count, 0);
    arc_cost_.resize(hypothesis_count);
  }
}

DynamicPolicyMap::Snapshot DynamicPolicyMap::snapshot() const {
  Snapshot out;
  out.builds = builds_;
  if (!built()) return out;
  out.goal = goal_;
  for (SignId s : settled_) out.settled.push_back(Node{s, pv_[s], level_[s], arc_[s]});
  for (std::size_t h = 0; h < arc_stamp_.size(); ++h)
    if (arc_stamp_[h] == epoch_) out.arcs.emplace_back(static_cast<HypothesisId>(h), arc_cost_[h]);
  out.max_level = max_level_;
  out.arcs_examined = arcs_examined_;
  return out;
}

void DynamicPolicyMap::restore(const Snapshot& s, std::size_t sign_count,
                               std::size_t hypothesis_count) {
  // Check everything first: a rejected snapshot leaves the map as it was.
  const bool has_goal = s.goal != kNone;
  if (has_goal && s.goal >= sign_count) throw std::invalid_argument("DPM goal out of range");
  if (!has_goal && (!s.settled.empty() || !s.arcs.empty()))
    throw std::invalid_argument("DPM without a goal has nodes");
  if (has_goal && (s.settled.empty() || s.settled[0].sign != s.goal))
    throw std::invalid_argument("DPM does not start at its goal");
  std::vector<std::uint8_t> seen(sign_count, 0);
  for (const Node& n : s.settled) {
    if (n.sign >= sign_count || seen[n.sign]) throw std::invalid_argument("DPM node out of range");
    seen[n.sign] = 1;
    if (n.arc != kNone && n.arc >= hypothesis_count)
      throw std::invalid_argument("DPM arc out of range");
  }
  HypothesisId last = kNone;
  for (const auto& [h, cost] : s.arcs) {
    if (h >= hypothesis_count || (last != kNone && h <= last))
      throw std::invalid_argument("DPM arc list out of range or order");
    last = h;
  }
  clear();
  builds_ = s.builds;
  if (!has_goal) return;
  grow(sign_count, hypothesis_count);
  goal_ = s.goal;
  for (const Node& n : s.settled) {
    stamp_[n.sign] = epoch_;
    pv_[n.sign] = n.pv;
    level_[n.sign] = n.level;
    arc_[n.sign] = n.arc;
    done_[n.sign] = 1;
    settled_.push_back(n.sign);
  }
  for (const auto& [h, cost] : s.arcs) {
    arc_stamp_[h] = epoch_;
    arc_cost_[h] = cost;
  }
  max_level_ = s.max_level;
  arcs_examined_ = s.arcs_examined;
}

void DynamicPolicyMap::build(SignId goal, const HypothesisStore& store,
                             const std::vector<double>& response_cost, std::size_t sign_count) {
  clear();
  ++builds_;
  goal_ = goal;
  grow(sign_count, store.size());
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
      const double ce = cost_estimate(store[h], response_cost);  // eqn 4 over t steps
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
