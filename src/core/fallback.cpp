// core/fallback.cpp — the fallback from failed valenced choices (srse-model(7), RESPONSE
// SELECTION, "Failed valenced choices").
//
// In a goal episode (one top goal, within one trial), a valenced choice — an active sign's best
// arc, taken at a perception (the active signs) — fails when its prediction fails, or when it
// succeeds and the valenced choice at the next perception does not continue from a lower Pv
// (no progress: the sign reached has no usable path, or a costlier one than the choice that
// led to it promised). A failed choice is suspended: at that same perception, for the rest of
// the episode, the valenced choice passes over it (as over an unavailable response), and where
// every active sign is passed over the default behaviour chooses (§2.2: a DPM that offers no
// active sign a path). A choice that keeps succeeding and progressing is never disturbed.
#include "core/fallback.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/agent.hpp"

namespace srse {

namespace {
// Orders suspensions by perception alone, for the range of one perception.
struct ByPerception {
  bool operator()(const Suspension& s, const std::vector<SignId>& p) const { return s.perception < p; }
  bool operator()(const std::vector<SignId>& p, const Suspension& s) const { return p < s.perception; }
};

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }
}  // namespace

std::span<const Suspension> FallbackRecord::suspended_at(const std::vector<SignId>& perception) const {
  const auto [first, last] = std::equal_range(suspended_.begin(), suspended_.end(), perception, ByPerception{});
  return {first, last};
}

void FallbackRecord::check_loaded(const HypothesisStore& store, std::size_t sign_count, Step step) const {
  const std::size_t n_hyps = store.id_end();
  const auto live = [&](HypothesisId h) { return h < n_hyps && store.alive(h); };
  const auto check_attempt = [&](const ValencedAttempt& t) {
    if (t.arc == kNone) return;
    // next is a node of the map (a sign or a planning node): read only through the map's
    // bounds-checked accessors.
    if (!live(t.arc) || t.step > step || t.due < t.step) bad("valenced attempt out of range");
  };
  for (const ValencedAttempt& t : attempts_) check_attempt(t);
  check_attempt(progress_);
  for (std::size_t i = 0; i < suspended_.size(); ++i) {
    const Suspension& u = suspended_[i];
    if (!live(u.arc) || (i > 0 && !(suspended_[i - 1] < u))) bad("suspension out of range or order");
    for (std::size_t j = 0; j < u.perception.size(); ++j)
      if (u.perception[j] >= sign_count || (j > 0 && u.perception[j] <= u.perception[j - 1]))
        bad("suspension out of range or order");
  }
  if (episode_goal_ != kNone && episode_goal_ >= sign_count) bad("episode goal out of range");
}

bool Agent::in_episode() const {
  const Goal* top = goals_.top();
  return params_.fallback && top != nullptr && top->sign == fallback_.episode_goal();
}

void Agent::begin_episode() {
  const Goal* top = goals_.top();
  fallback_.begin_episode(top == nullptr ? kNone : top->sign);
}

std::span<const Suspension> Agent::suspended_here() const {
  if (fallback_.suspended().empty() || !in_episode()) return {};
  return fallback_.suspended_at(active_);
}

void Agent::suspend(Step at, HypothesisId arc) {
  const TraceEntry* entry = trace_.at_step(at);
  if (entry == nullptr) return;
  fallback_.suspend(Suspension{entry->signs, arc});
}

void Agent::note_fallback(const FallbackNote& note) {
  if (note.setback) suspend(fallback_.progress().step, fallback_.progress().arc);
  if (note.attempt.arc != kNone) fallback_.attempt(note.attempt);
  fallback_.set_progress(ValencedAttempt{});
}

// The valenced choices whose predictions fell due at perception n: a failed one is suspended;
// a corroborated one of t = 1 is judged for progress at this perception's decision.
void Agent::review_attempts(Step n) {
  fallback_.set_progress(ValencedAttempt{});
  for (const ValencedAttempt& a : fallback_.attempts()) {
    if (a.due != n) continue;
    const auto c = std::find_if(corroborations_.begin(), corroborations_.end(),
                                [&](const Corroboration& x) { return x.hypothesis == a.arc; });
    if (c == corroborations_.end()) continue;  // removed before it fell due
    if (!c->success) suspend(a.step, a.arc);
    else if (store_[a.arc].delay == 1) fallback_.set_progress(a);
  }
  fallback_.drop_due(n);
}

// The valenced choice in `map`, judging the corroborated choice that led here: `setback` is set
// when this perception offers no choice of lower Pv than it (decide() then suspends it). Where
// this is the very perception it was made at, the choice is made again without it.
ValencedArc Agent::choose(const DynamicPolicyMap& map, std::span<const ResponseId> available,
                          bool& setback) const {
  setback = false;
  ValencedArc choice = least_cost(map, available);
  const ValencedAttempt& progress = fallback_.progress();
  if (progress.arc == kNone || !in_episode() || choice.course) return choice;
  // Progress: this perception offers the path of the node the arc led to, or a cheaper one.
  if (choice.arc != kNone && choice.pv <= map.pv(progress.next)) return choice;
  setback = true;
  const TraceEntry* entry = trace_.at_step(progress.step);
  if (entry != nullptr && entry->signs == active_) choice = least_cost(map, available, progress.arc);
  return choice;
}

}  // namespace srse
