#include "core/agent_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace srse {

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

template <class T>
void check_ids(const std::vector<T>& ids, std::size_t limit, const char* what) {
  for (T id : ids)
    if (id >= limit) bad(std::string(what) + " out of range");
}

}  // namespace

AgentState Agent::snapshot() const {
  AgentState s;
  s.params = params_;
  s.response_cost = response_cost_;
  s.rng_state = rng_.raw_state();
  s.rng_increment = rng_.raw_increment();
  for (std::size_t t = 0; t < signs_.token_count(); ++t)
    s.tokens.push_back(signs_.token_name(static_cast<TokenId>(t)));
  s.token_seen = token_seen_;
  for (std::size_t i = 0; i < signs_.size(); ++i) s.signs.push_back(signs_.items(static_cast<SignId>(i)));
  s.hypotheses = store_.all();
  s.goals = goals_.goals();
  s.goal_sequence = goals_.next_sequence();
  s.rules = rules_;
  for (std::size_t age = trace_.size(); age-- > 0;) s.trace.push_back(trace_.back(age));
  s.dpm = dpm_.snapshot();
  s.dpm_dirty = dpm_dirty_;
  s.dpm_goal = dpm_goal_;
  s.pending = pending();
  s.best_level = best_level_;
  s.predicted_at = predicted_at_;
  s.active_at = active_at_;
  s.step = step_;
  s.in_step = in_step_;
  s.tokens_now = tokens_;
  s.active = active_;
  s.novel = novel_;
  s.corroborations = corroborations_;
  s.created = created_;
  s.predicted_now = predicted_now_;
  return s;
}

// One check per field, in the order of the field list (core/agent_state.hpp), each using only
// what the ones before it established (the sign count, the hypothesis count, ...): kept as one
// linear checklist so that it can be read against the list; that is why it is long.
Agent Agent::from_state(const AgentState& s) {
  Agent a(s.params, s.response_cost, 0);  // validates the parameters and response costs
  if ((s.rng_increment & 1u) == 0) bad("RNG increment is even (not a pcg32 stream)");
  a.rng_.set_raw(s.rng_state, s.rng_increment);

  for (std::size_t t = 0; t < s.tokens.size(); ++t)
    if (a.signs_.intern_token(s.tokens[t]) != t) bad("token '" + s.tokens[t] + "' appears twice");
  if (s.token_seen.size() > s.tokens.size()) bad("more token flags than tokens");
  for (auto f : s.token_seen)
    if (f > 1) bad("token flag is not 0 or 1");
  a.token_seen_ = s.token_seen;

  for (std::size_t i = 0; i < s.signs.size(); ++i) {
    const auto& items = s.signs[i];
    if (items.empty()) bad("a sign has no items");
    check_ids(items, s.tokens.size(), "sign item");
    if (!std::is_sorted(items.begin(), items.end()) ||
        std::adjacent_find(items.begin(), items.end()) != items.end())
      bad("sign items are not sorted and unique");
    if (a.signs_.make_sign(items) != i) bad("a sign appears twice");
  }
  const std::size_t n_signs = s.signs.size();

  for (std::size_t i = 0; i < s.hypotheses.size(); ++i) {
    const Hypothesis& h = s.hypotheses[i];
    if (h.s1 >= n_signs || h.s2 >= n_signs) bad("hypothesis sign out of range");
    if (h.r1 >= s.response_cost.size()) bad("hypothesis response out of range");
    if (h.delay < 1 || h.delay > s.params.trace_length) bad("hypothesis delay out of range");
    if (!(h.cm >= 0.0 && h.cm <= 1.0)) bad("hypothesis Cm outside [0, 1]");
    if (h.parent != kNone && h.parent >= i) bad("hypothesis parent out of range");
    if (a.store_.add(h.s1, h.r1, h.s2, h.delay, h.cm, h.created, h.parent) != i)
      bad("a hypothesis appears twice");
    a.store_.restore_counts(static_cast<HypothesisId>(i), h.activations, h.successes);
  }
  const std::size_t n_hyps = s.hypotheses.size();

  for (std::size_t i = 0; i < s.goals.size(); ++i) {
    const Goal& g = s.goals[i];
    if (g.sign >= n_signs) bad("goal sign out of range");
    if (!std::isfinite(g.priority)) bad("goal priority is not finite");
    if (g.asserted >= s.goal_sequence) bad("goal assertion number out of range");
    for (std::size_t j = 0; j < i; ++j)
      if (s.goals[j].sign == g.sign) bad("a goal appears twice");
  }
  a.goals_.restore(s.goals, s.goal_sequence);

  for (const BehaviourRule& r : s.rules)
    if (r.sign >= n_signs || r.response >= s.response_cost.size()) bad("behaviour rule out of range");
  a.rules_ = s.rules;

  if (s.trace.size() > s.params.trace_length) bad("trace longer than trace-length");
  for (std::size_t i = 0; i < s.trace.size(); ++i) {
    const TraceEntry& e = s.trace[i];
    if (i > 0 && e.step <= s.trace[i - 1].step) bad("trace steps are not increasing");
    if (e.step >= s.step) bad("trace step is not in the past");
    check_ids(e.tokens, s.tokens.size(), "trace token");
    check_ids(e.signs, n_signs, "trace sign");
    if (e.response != kNone && e.response >= s.response_cost.size())
      bad("trace response out of range");
    TraceEntry& slot = a.trace_.push(e.step);
    slot = e;
  }

  a.dpm_.restore(s.dpm, a.store_, a.response_cost_, n_signs);
  a.dpm_dirty_ = s.dpm_dirty;
  if (s.dpm_goal != kNone && s.dpm_goal >= n_signs) bad("DPM goal out of range");
  a.dpm_goal_ = s.dpm_goal;

  Step last_due = s.step;
  for (const auto& [due, h] : s.pending) {
    if (due < last_due || due >= s.step + a.due_.size()) bad("pending prediction due out of range");
    if (h >= n_hyps) bad("pending prediction hypothesis out of range");
    last_due = due;
    a.due_bucket(due).push_back(Due{h, a.store_.location(h)});
  }

  if (s.best_level.size() > n_signs || s.predicted_at.size() != s.best_level.size() ||
      s.active_at.size() != s.best_level.size())
    bad("per-sign arrays do not match the signs");
  a.best_level_ = s.best_level;
  a.predicted_at_ = s.predicted_at;
  // Validation asks active_ whether a sign is active now (core/agent.cpp); that equals asking
  // active_at_ only if no sign was active at a step not yet perceived.
  for (Step at : s.active_at)
    if (at > s.step) bad("a sign's last activity is after the current step");
  a.active_at_ = s.active_at;
  a.step_ = s.step;
  if (s.in_step && (s.trace.empty() || s.trace.back().step + 1 != s.step))
    bad("mid-step state without the current step's trace");
  a.in_step_ = s.in_step;

  check_ids(s.tokens_now, s.tokens.size(), "current token");
  check_ids(s.active, a.active_at_.size(), "active sign");
  check_ids(s.novel, n_signs, "novel sign");
  check_ids(s.created, n_hyps, "created hypothesis");
  check_ids(s.predicted_now, n_hyps, "prediction");
  for (const Corroboration& c : s.corroborations)
    if (c.hypothesis >= n_hyps) bad("corroboration out of range");
  a.tokens_ = s.tokens_now;
  a.active_ = s.active;
  a.novel_ = s.novel;
  a.corroborations_ = s.corroborations;
  a.created_ = s.created;
  a.predicted_now_ = s.predicted_now;
  return a;
}

}  // namespace srse
