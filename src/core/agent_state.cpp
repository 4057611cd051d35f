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
  s.temporal_tokens = signs_.temporal_tokens();
  s.free_hypotheses = store_.free_ids();
  s.active_count = active_count_;
  s.studies = studies_;
  s.study_marks = study_marks_;
  s.differentiated_count = differentiated_count_;
  s.discarded_count = discarded_count_;
  s.evicted_count = evicted_count_;
  s.differentiated_now = differentiated_now_;
  s.removed_now = removed_now_;
  s.kept_arcs = kept_;
  return s;
}

// One check per field, in the order of the field list (core/agent_state.hpp), each using only
// what the ones before it established (the sign count, the hypothesis count, ...): kept as one
// linear checklist so that it can be read against the list; that is why it is long.
Agent Agent::from_state(const AgentState& s) {
  Agent a(s.params, s.response_cost, 0);  // validates the parameters and response costs
  if ((s.rng_increment & 1u) == 0) bad("RNG increment is even (not a pcg32 stream)");
  a.rng_.set_raw(s.rng_state, s.rng_increment);

  // Temporal tokens are made from their base (an earlier world token) where they stand.
  for (std::size_t i = 0; i < s.temporal_tokens.size(); ++i) {
    const TemporalToken& t = s.temporal_tokens[i];
    if (t.token >= s.tokens.size() || (i > 0 && t.token <= s.temporal_tokens[i - 1].token))
      bad("temporal token out of range or order");
    if (t.base >= t.token || t.lag < 1 || t.lag > s.params.trace_length)
      bad("temporal token's base or lag out of range");
  }
  std::size_t next_temporal = 0;
  for (std::size_t t = 0; t < s.tokens.size(); ++t) {
    if (next_temporal < s.temporal_tokens.size() && s.temporal_tokens[next_temporal].token == t) {
      const TemporalToken& tt = s.temporal_tokens[next_temporal++];
      if (a.signs_.temporal(tt.base) != nullptr) bad("temporal token of a temporal token");
      if (a.signs_.temporal_token(tt.base, tt.lag) != t || a.signs_.token_name(static_cast<TokenId>(t)) != s.tokens[t])
        bad("temporal token '" + s.tokens[t] + "' does not match its base and lag");
      continue;
    }
    if (a.signs_.intern_token(s.tokens[t]) != t) bad("token '" + s.tokens[t] + "' appears twice");
  }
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

  // The saved hypotheses are the live ones in id order; the ids between them are the free ones.
  const std::size_t n_hyps = s.hypotheses.size() + s.free_hypotheses.size();
  if (n_hyps >= kNone) bad("too many hypotheses");
  for (std::size_t i = 0; i < s.free_hypotheses.size(); ++i)
    if (s.free_hypotheses[i] >= n_hyps || (i > 0 && s.free_hypotheses[i] <= s.free_hypotheses[i - 1]))
      bad("free hypothesis id out of range or order");
  const auto is_free = [&](HypothesisId h) {
    return std::binary_search(s.free_hypotheses.begin(), s.free_hypotheses.end(), h);
  };
  HypothesisId id = 0;
  for (std::size_t i = 0; i < s.hypotheses.size(); ++i, ++id) {
    while (is_free(id)) ++id;
    const Hypothesis& h = s.hypotheses[i];
    if (h.s1 >= n_signs || h.s2 >= n_signs) bad("hypothesis sign out of range");
    if (h.r1 >= s.response_cost.size()) bad("hypothesis response out of range");
    if (h.delay < 1 || h.delay > s.params.trace_length) bad("hypothesis delay out of range");
    if (!(h.cm >= 0.0 && h.cm <= 1.0)) bad("hypothesis Cm outside [0, 1]");
    if (h.successes > h.activations) bad("hypothesis has more successes than predictions");
    if (h.parent != kNone && (h.parent >= n_hyps || h.parent == id || is_free(h.parent)))
      bad("hypothesis parent out of range");
    if (a.store_.add(h.s1, h.r1, h.s2, h.delay, h.cm, h.created, h.parent, id) != id)
      bad("a hypothesis appears twice");
    a.store_.restore_counts(id, h.activations, h.successes);
  }
  // Free ids after the last live one.
  while (a.store_.id_end() < n_hyps) {
    const HypothesisId next = static_cast<HypothesisId>(a.store_.id_end());
    a.store_.add_free(next);
  }
  a.store_.release_removed();  // puts the free ids in the order add() takes them
  const auto live = [&](HypothesisId h) { return a.store_.alive(h); };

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
    // The trace holds what the world reported, sorted (studies search it).
    if (!std::is_sorted(e.tokens.begin(), e.tokens.end()) ||
        std::adjacent_find(e.tokens.begin(), e.tokens.end()) != e.tokens.end())
      bad("trace tokens are not sorted and unique");
    for (TokenId t : e.tokens)
      if (a.signs_.temporal(t) != nullptr) bad("trace token is a temporal token");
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
    for (const Due& d : a.due_bucket(due))
      if (d.id == h) bad("a pending prediction appears twice");
    if (h >= n_hyps || !live(h)) bad("pending prediction hypothesis out of range");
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
  check_ids(s.differentiated_now, n_hyps, "differentiated hypothesis");
  for (HypothesisId h : s.created) if (!live(h)) bad("created hypothesis is not live");
  for (HypothesisId h : s.predicted_now) if (!live(h)) bad("prediction of a hypothesis not live");
  for (HypothesisId h : s.differentiated_now) if (!live(h)) bad("differentiated hypothesis is not live");
  for (const Corroboration& c : s.corroborations)
    if (c.hypothesis >= n_hyps || !live(c.hypothesis)) bad("corroboration out of range");
  for (const Removal& r : s.removed_now) {
    if (r.id >= n_hyps || live(r.id)) bad("removed hypothesis is live or out of range");
    const Hypothesis& h = r.hypothesis;
    if (h.s1 >= n_signs || h.s2 >= n_signs || h.r1 >= s.response_cost.size())
      bad("removed hypothesis names a sign or response out of range");
  }
  if (s.active_count.size() > n_signs) bad("more activity counts than signs");
  // A list of live hypotheses, ascending ids (`id` reads the id of an entry).
  const auto check_live_ascending = [&](const auto& list, auto id, const char* what) {
    for (std::size_t i = 0; i < list.size(); ++i)
      if (id(list[i]) >= n_hyps || !live(id(list[i])) || (i > 0 && id(list[i]) <= id(list[i - 1])))
        bad(std::string(what) + " out of range or order");
  };
  check_live_ascending(s.studies, [](const Study& st) { return st.hypothesis; }, "study of a hypothesis");
  for (const Study& st : s.studies) {
    for (const Candidate& c : st.candidates)
      if (c.token >= s.tokens.size() || a.signs_.temporal(c.token) != nullptr ||
          c.lag > s.params.trace_length ||
          c.successes > st.successes || c.failures > st.failures)
        bad("study candidate out of range");
  }
  check_live_ascending(s.study_marks, [](const auto& m) { return m.first; }, "study mark");
  a.active_count_ = s.active_count;
  a.studies_ = s.studies;
  a.study_marks_ = s.study_marks;
  a.differentiated_count_ = s.differentiated_count;
  a.discarded_count_ = s.discarded_count;
  a.evicted_count_ = s.evicted_count;
  a.differentiated_now_ = s.differentiated_now;
  a.removed_now_ = s.removed_now;
  check_live_ascending(s.kept_arcs, [](HypothesisId h) { return h; }, "kept arc");
  a.kept_ = s.kept_arcs;
  a.tokens_ = s.tokens_now;
  a.active_ = s.active;
  a.novel_ = s.novel;
  a.corroborations_ = s.corroborations;
  a.created_ = s.created;
  a.predicted_now_ = s.predicted_now;
  return a;
}

}  // namespace srse
