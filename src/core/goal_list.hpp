// core/goal_list.hpp — the goal list of paper §2.1.
//
// Any known sign can be a goal. Goals are held with a priority; the top goal is the one of
// highest priority (ties: the earliest asserted) and is the only one that motivates behaviour.
// A goal is satisfied, and removed, when its sign becomes active.
#pragma once

#include <cstdint>
#include <vector>

#include "srse/types.hpp"
#include "core/fields.hpp"

namespace srse {

struct Goal {
  SignId sign = kNone;
  double priority = 1.0;
  std::uint64_t asserted = 0;  ///< assertion sequence number (earlier wins ties)
  bool rewarded = false;       ///< asserted as a rewarded location by the trial protocol
};

SRSE_FIELDS(Goal, "goal") {
  v("sign", s.sign), v("priority", s.priority), v("asserted", s.asserted), v("rewarded", s.rewarded);
}

class GoalList {
 public:
  /// Asserts `sign` as a goal; re-asserting a goal already held updates its priority and flag.
  void assert_goal(SignId sign, double priority, bool rewarded);
  /// Removes the goal on `sign`; false if it was not held.
  bool remove(SignId sign);
  /// Removes every goal whose sign is in `active` (ascending); returns the satisfied signs.
  std::vector<SignId> satisfy(const std::vector<SignId>& active);
  /// The top goal, or nullptr when the list is empty.
  const Goal* top() const;
  /// True if `sign` is a goal asserted as rewarded.
  bool rewarded(SignId sign) const;
  /// Goals in priority order (top first).
  std::vector<Goal> ordered() const;
  const std::vector<Goal>& goals() const { return goals_; }  ///< in assertion order
  bool empty() const { return goals_.empty(); }
  std::uint64_t next_sequence() const { return next_; }
  void clear() { goals_.clear(); }
  /// What a loaded list must satisfy: goals on distinct signs below `sign_count`, of finite
  /// priority, asserted before the next sequence number. Throws std::invalid_argument.
  void check_loaded(std::size_t sign_count) const;

 private:
  SRSE_FIELDS_ACCESS(GoalList);
  std::vector<Goal> goals_;  // kept in assertion order
  std::uint64_t next_ = 0;
};

/// Part of the agent's saved state.
SRSE_FIELDS(GoalList, "goals") { v("goals", s.goals_), v("goal_sequence", s.next_); }

}  // namespace srse
