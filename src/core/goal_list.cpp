#include "core/goal_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace srse {

namespace {
// The top-goal order: higher priority first, then earlier assertion.
bool before(const Goal& a, const Goal& b) {
  if (a.priority != b.priority) return a.priority > b.priority;
  return a.asserted < b.asserted;
}
}  // namespace

void GoalList::assert_goal(SignId sign, double priority, bool rewarded) {
  for (Goal& g : goals_) {
    if (g.sign == sign) {
      g.priority = priority;
      g.rewarded = rewarded;
      return;
    }
  }
  goals_.push_back(Goal{sign, priority, next_++, rewarded});
}

bool GoalList::remove(SignId sign) {
  auto it = std::find_if(goals_.begin(), goals_.end(), [&](const Goal& g) { return g.sign == sign; });
  if (it == goals_.end()) return false;
  goals_.erase(it);
  return true;
}

std::vector<SignId> GoalList::satisfy(const std::vector<SignId>& active) {
  std::vector<SignId> satisfied;
  if (goals_.empty()) return satisfied;  // every exploratory step
  std::erase_if(goals_, [&](const Goal& g) {
    if (!std::binary_search(active.begin(), active.end(), g.sign)) return false;
    satisfied.push_back(g.sign);
    return true;
  });
  return satisfied;
}

const Goal* GoalList::top() const {
  const Goal* best = nullptr;
  for (const Goal& g : goals_)
    if (best == nullptr || before(g, *best)) best = &g;
  return best;
}

bool GoalList::rewarded(SignId sign) const {
  return std::any_of(goals_.begin(), goals_.end(),
                     [&](const Goal& g) { return g.sign == sign && g.rewarded; });
}

std::vector<Goal> GoalList::ordered() const {
  std::vector<Goal> out = goals_;
  std::sort(out.begin(), out.end(), before);
  return out;
}

void GoalList::check_loaded(std::size_t sign_count) const {
  const auto bad = [](const char* what) { throw std::invalid_argument(what); };
  for (std::size_t i = 0; i < goals_.size(); ++i) {
    const Goal& g = goals_[i];
    if (g.sign >= sign_count) bad("goal sign out of range");
    if (!std::isfinite(g.priority)) bad("goal priority is not finite");
    if (g.asserted >= next_) bad("goal assertion number out of range");
    for (std::size_t j = 0; j < i; ++j)
      if (goals_[j].sign == g.sign) bad("a goal appears twice");
  }
}

}  // namespace srse
