// run/q_agent.hpp — the conventional baselines: tabular Q-learning (Watkins 1989) and Dyna-Q
// (Sutton 1990), run through the same worlds and trial protocol as the SRS/E animat.
//
// States are the world's observations (each distinct sorted token set is one state), actions
// are the world's responses. Selection is ε-greedy with the project's RNG; greedy ties are
// broken uniformly at random, so an agent that knows nothing (all Q equal) walks at random.
// Both the ε-draw and the greedy argmax range over the responses the world lists as available
// (legal_responses(), srse-plugin(7)); with every response listed it is the same run as without
// a mask. The bootstrap max_a' Q(s',a') is over every response: a response never taken keeps
// Q = q_initial, and a planning update does not know the mask of its s' (so with an optimistic
// q_initial the estimate of a masked state stays optimistic).
// One-step Q update:
//   Q(s,a) += α_q · (r + γ · max_a' Q(s',a') − Q(s,a))        (no bootstrap at a terminal s')
// with r = 1 only on reaching the end location in a rewarded trial, 0 otherwise. Dyna-Q adds a
// learned deterministic model (s,a) → (r, s', terminal) and, after every real step, n planning
// updates on (s,a) pairs drawn uniformly from those experienced.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <vector>

#include "srse/rng.hpp"
#include "srse/types.hpp"

namespace srse {

struct QParams {
  double alpha = 0.1;      ///< learning rate α_q
  double gamma = 0.9;      ///< discount γ
  double epsilon = 0.1;    ///< exploration probability ε
  double q_initial = 0.0;  ///< initial Q(s,a)
  std::uint32_t planning_steps = 10;  ///< Dyna-Q: n planning updates per real step
};

class QAgent {
 public:
  /// `planning` = true makes it Dyna-Q.
  QAgent(QParams params, std::uint32_t responses, std::uint64_t seed, bool planning = false)
      : params_(params), responses_(responses), planning_(planning), rng_(seed, kAgentStream) {}

  /// The state id of an observation (sorted world tokens), created if new.
  std::uint32_t state_of(const std::vector<std::uint32_t>& tokens) {
    auto [it, inserted] = states_.emplace(tokens, static_cast<std::uint32_t>(states_.size()));
    if (inserted) q_.resize(q_.size() + responses_, params_.q_initial);
    return it->second;
  }

  /// ε-greedy response in state s among `available` (ascending, each < responses; empty: all).
  /// Throws std::out_of_range for an entry out of range.
  std::uint32_t choose(std::uint32_t s, std::span<const std::uint32_t> available = {}) {
    for (std::uint32_t a : available)
      if (a >= responses_) throw std::out_of_range("choose: available response out of range");
    if (bernoulli(rng_, params_.epsilon)) return uniform_among(rng_, available, responses_);
    // Greedy, ties broken uniformly: count the maxima, then draw one of them. The i-th
    // candidate is available[i], or response i when every response is available.
    const auto count = available.empty() ? responses_ : static_cast<std::uint32_t>(available.size());
    const auto at = [&](std::uint32_t i) { return available.empty() ? i : available[i]; };
    double best = q(s, at(0));
    for (std::uint32_t i = 1; i < count; ++i) best = std::max(best, q(s, at(i)));
    std::uint32_t ties = 0;
    for (std::uint32_t i = 0; i < count; ++i) ties += q(s, at(i)) == best;
    std::uint32_t pick = uniform_below(rng_, ties);
    for (std::uint32_t i = 0; i < count; ++i)
      if (q(s, at(i)) == best && pick-- == 0) return at(i);
    return at(0);
  }

  /// Learns from one real step: taking a in s gave reward r and state s2 (terminal or not).
  void learn(std::uint32_t s, std::uint32_t a, double r, std::uint32_t s2, bool terminal) {
    update(s, a, r, s2, terminal);
    if (!planning_) return;
    const std::uint64_t key = std::uint64_t{s} * responses_ + a;
    auto [it, inserted] = model_.emplace(key, Outcome{r, s2, terminal});
    if (inserted) experienced_.push_back(key);  // insertion order: draws stay deterministic
    else it->second = Outcome{r, s2, terminal};
    for (std::uint32_t i = 0; i < params_.planning_steps; ++i) {
      const std::uint64_t k =
          experienced_[uniform_below(rng_, static_cast<std::uint32_t>(experienced_.size()))];
      const Outcome& o = model_.at(k);
      update(static_cast<std::uint32_t>(k / responses_), static_cast<std::uint32_t>(k % responses_),
             o.reward, o.next, o.terminal);
    }
  }

  double q(std::uint32_t s, std::uint32_t a) const { return q_[std::size_t{s} * responses_ + a]; }
  double max_q(std::uint32_t s) const {
    double best = q(s, 0);
    for (std::uint32_t a = 1; a < responses_; ++a) best = std::max(best, q(s, a));
    return best;
  }
  std::size_t state_count() const { return states_.size(); }
  const QParams& params() const { return params_; }

 private:
  struct Outcome {
    double reward;
    std::uint32_t next;
    bool terminal;
  };
  void update(std::uint32_t s, std::uint32_t a, double r, std::uint32_t s2, bool terminal) {
    const double target = r + (terminal ? 0.0 : params_.gamma * max_q(s2));
    double& x = q_[std::size_t{s} * responses_ + a];
    x = x + params_.alpha * (target - x);
  }

  QParams params_;
  std::uint32_t responses_;
  bool planning_;
  Rng rng_;
  std::map<std::vector<std::uint32_t>, std::uint32_t> states_;
  std::vector<double> q_;
  std::map<std::uint64_t, Outcome> model_;
  std::vector<std::uint64_t> experienced_;
};

}  // namespace srse
