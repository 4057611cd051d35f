// core/fallback.hpp — what the fallback from failed valenced choices remembers (srse-model(7),
// RESPONSE SELECTION, "Failed valenced choices"): the valenced choices whose outcome is awaited,
// the corroborated one judged for progress at this decision, the choices suspended in this goal
// episode, and the goal of the episode.
//
// The rules that read the rest of the agent (the DPM, the trace, the corroborations) are the
// Agent's, in core/fallback.cpp; this component keeps what they remember between steps, and
// its field list is that part of the saved state. All of it is empty while Params::fallback is
// off.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "core/fields.hpp"
#include "core/hypothesis.hpp"
#include "srse/types.hpp"

namespace srse {

/// A valenced choice whose outcome is awaited.
struct ValencedAttempt {
  Step step = 0;             ///< the decision's step (its perception is the trace's entry)
  HypothesisId arc = kNone;  ///< the arc taken
  SignId next = kNone;       ///< the map's node the arc leads to
  Step due = 0;              ///< when the arc's prediction is validated
  friend bool operator==(const ValencedAttempt&, const ValencedAttempt&) = default;
};
SRSE_FIELDS(ValencedAttempt, "valenced attempt") {
  v("step", s.step), v("arc", s.arc), v("next", s.next), v("due", s.due);
}

/// A valenced choice that failed: in this goal episode it is not taken again at this
/// perception.
struct Suspension {
  std::vector<SignId> perception;  ///< the active signs when it was chosen (ascending)
  HypothesisId arc = kNone;
  friend auto operator<=>(const Suspension&, const Suspension&) = default;
  friend bool operator==(const Suspension&, const Suspension&) = default;
};
SRSE_FIELDS(Suspension, "suspension") { v("perception", s.perception), v("arc", s.arc); }

class FallbackRecord {
 public:
  /// The top goal the suspensions are for (kNone: no episode).
  SignId episode_goal() const { return episode_goal_; }
  /// An episode for `goal` begins unless it is the current one's: what was remembered for
  /// another goal is forgotten.
  void begin_episode(SignId goal) {
    if (goal == episode_goal_) return;
    clear();
    episode_goal_ = goal;
  }
  /// No episode (a trial begins).
  void clear() {
    attempts_.clear();
    progress_ = ValencedAttempt{};
    suspended_.clear();
    episode_goal_ = kNone;
  }

  /// The valenced choices whose predictions are pending, in decision order.
  const std::vector<ValencedAttempt>& attempts() const { return attempts_; }
  void attempt(const ValencedAttempt& a) { attempts_.push_back(a); }
  /// Forgets the attempts due at or before step n.
  void drop_due(Step n) {
    std::erase_if(attempts_, [n](const ValencedAttempt& a) { return a.due <= n; });
  }
  /// A t = 1 attempt corroborated at this perception (arc kNone: none).
  const ValencedAttempt& progress() const { return progress_; }
  void set_progress(const ValencedAttempt& a) { progress_ = a; }

  /// The suspended choices, ascending.
  const std::vector<Suspension>& suspended() const { return suspended_; }
  /// Those suspended at `perception` (a range of suspended()).
  std::span<const Suspension> suspended_at(const std::vector<SignId>& perception) const;
  /// Suspends s (once).
  void suspend(Suspension s) {
    const auto pos = std::lower_bound(suspended_.begin(), suspended_.end(), s);
    if (pos == suspended_.end() || *pos != s) suspended_.insert(pos, std::move(s));
  }

  /// Forgets every attempt and suspension of the hypotheses for which gone(h) holds (removed).
  template <class Gone>
  void forget(Gone&& gone) {
    std::erase_if(suspended_, [&](const Suspension& s) { return gone(s.arc); });
    std::erase_if(attempts_, [&](const ValencedAttempt& a) { return gone(a.arc); });
    if (progress_.arc != kNone && gone(progress_.arc)) progress_ = ValencedAttempt{};
  }

  /// What a loaded state must satisfy: attempts name live hypotheses, a step no later than
  /// `step` and a due step no earlier than their own; suspensions name live hypotheses and
  /// perceptions of known signs in ascending order, and are themselves ascending; the goal is a
  /// known sign. Throws std::invalid_argument naming the first that does not.
  void check_loaded(const HypothesisStore& store, std::size_t sign_count, Step step) const;

 private:
  SRSE_FIELDS_ACCESS(FallbackRecord);
  std::vector<ValencedAttempt> attempts_;
  ValencedAttempt progress_;
  std::vector<Suspension> suspended_;  // ascending
  SignId episode_goal_ = kNone;
};

/// Part of the agent's saved state (class versions are the agent's: the fallback came in 4).
SRSE_FIELDS(FallbackRecord, "fallback") {
  v("attempts", s.attempts_, 4), v("progress", s.progress_, 4);
  v("suspended", s.suspended_, 4), v("episode_goal", s.episode_goal_, 4, kNone);
}

}  // namespace srse
