// core/management.cpp — hypothesis management (paper §2.3): judging hypotheses against chance,
// discarding those at chance, differentiating partial ones, and the cap on live hypotheses.
//
// The rules, and why they are these, are in srse-model(7), HYPOTHESIS MANAGEMENT. In short:
//   judge       every validated prediction of a hypothesis with at least min_evidence
//               validated predictions (those still pending are not counted) classifies it
//               from its success rate p and its chance rate c:
//               reliable (p >= reliable_rate), at chance (p <= c + chance_margin), else partial.
//   discard     a hypothesis judged at chance is removed at the end of the perception.
//   study       a partial hypothesis (whose s1 can take one more token) is studied over its next
//               min_evidence validated predictions: which features — a world token active with
//               s1, or a world token active `lag` steps earlier (1..differentiation_depth) —
//               were present at its successes and at its failures.
//   differentiate  at the study's end, the feature that makes a reliable competitor and removes
//               at least half of the failures (rate p_f >= max(reliable_rate, p + (1 − p)/2)
//               among the studied predictions it was present at, seen at a quarter of the
//               successes or more, and at least two) is added to s1: the
//               competitor s1 & f + r1 ->t s2, whose parent is the studied hypothesis. A current
//               token is preferred to a temporal one; then the higher p_f, the shorter lag, the
//               more successes, the lower token id. The next study of the same hypothesis waits
//               until its activations have doubled.
//   cap         with max_hypotheses N, when a perception leaves more than N live hypotheses, the
//               lowest-ranked are evicted down to N − N/32 (a batch, so that the ranking, which
//               reads every hypothesis, runs once per N/32 creations): at chance first, then
//               the lowest Cm, then the lowest id; never an arc of a valenced path from a sign
//               active now in the last DPM.
#include "core/agent.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace srse {

const char* class_name(HypothesisClass c) {
  switch (c) {
    case HypothesisClass::kUnjudged: return "unjudged";
    case HypothesisClass::kReliable: return "reliable";
    case HypothesisClass::kPartial: return "partial";
    case HypothesisClass::kAtChance: return "at-chance";
  }
  return "?";
}

namespace {
bool holds(const TraceEntry* entry, TokenId t) {
  return entry != nullptr && std::binary_search(entry->tokens.begin(), entry->tokens.end(), t);
}
}  // namespace

// The tokens that activate signs now: the world's, and every temporal token whose base was
// active its lag steps ago (the trace holds steps n − 1 back; a trial's first steps have none).
// Without temporal tokens these are the world's tokens themselves, not a copy.
const std::vector<TokenId>& Agent::derive_temporal_tokens(Step n) {
  if (signs_.temporal_tokens().empty()) return tokens_;  // perceive() does not call it then
  sign_tokens_ = tokens_;
  std::uint32_t deepest = 0;
  for (const TemporalToken& t : signs_.temporal_tokens()) deepest = std::max(deepest, t.lag);
  for (std::uint32_t lag = 1; lag <= deepest && lag <= n; ++lag)
    if (const TraceEntry* past = trace_.at_step(n - lag))
      for (TokenId base : past->tokens) signs_.temporal_of(base, lag, sign_tokens_);
  std::sort(sign_tokens_.begin(), sign_tokens_.end());
  return sign_tokens_;
}

// The perceptions counted in active_count_: the current one too while perceive() runs (it
// counts the signs active now before validating), so judging and reading agree.
double Agent::perceptions_counted() const {
  return static_cast<double>(step_) + (perceiving_ ? 1.0 : 0.0);
}

double Agent::chance_rate(HypothesisId h) const {
  const OutArc& a = store_.at(store_.location(h));
  return chance_of(h, a.activations, a.successes, a.s2, a.r1, a.delay);
}

// The index of delay t among the creation delays (the per-response counts are kept per delay
// tried), or kNone.
std::uint32_t Agent::delay_index(std::uint32_t t) const {
  const auto& d = params_.creation_delays;
  const auto at = std::find(d.begin(), d.end(), t);
  return at == d.end() ? kNone : static_cast<std::uint32_t>(at - d.begin());
}

// Counts, at perception n, what followed each response taken t steps before (for each delay t
// tried): the perceptions after it, and at how many of them each active sign was active.
void Agent::count_response_statistics(Step n) {
  const std::size_t responses = response_cost_.size(), delays = params_.creation_delays.size();
  std::vector<std::uint64_t>& taken = manager_.response_taken();
  std::vector<std::uint64_t>& followed = manager_.response_followed();
  if (taken.empty()) taken.assign(responses * delays, 0);
  if (followed.size() < signs_.size() * responses * delays) followed.resize(signs_.size() * responses * delays, 0);
  for (std::size_t d = 0; d < delays; ++d) {
    const std::uint32_t t = params_.creation_delays[d];
    if (n < t) continue;
    const TraceEntry* past = trace_.at_step(n - t);
    if (past == nullptr || past->response == kNone) continue;
    const std::size_t r = past->response;
    ++taken[r * delays + d];
    for (SignId s : active_) ++followed[(s * responses + r) * delays + d];
  }
}

// The response statistics of (r1, s2, t): {perceptions t steps after r1, those with s2 active}.
std::array<std::uint64_t, 2> Agent::response_counts(SignId s2, ResponseId r1, std::uint32_t delay) const {
  const std::uint32_t d = delay_index(delay);
  const std::vector<std::uint64_t>& taken = manager_.response_taken();
  const std::vector<std::uint64_t>& followed = manager_.response_followed();
  if (d == kNone || taken.empty()) return {0, 0};
  const std::size_t delays = params_.creation_delays.size(), responses = response_cost_.size();
  const std::size_t at = (static_cast<std::size_t>(s2) * responses + r1) * delays + d;
  return {taken[r1 * delays + d], at < followed.size() ? followed[at] : 0};
}

void Agent::note_chance_base(HypothesisId h) {
  auto& bases = manager_.chance_base();
  if (bases.size() <= h) bases.resize(h + std::size_t{1}, {0, 0});
  const OutArc& a = store_.at(store_.location(h));
  const auto counts = response_counts(a.s2, a.r1, a.delay);
  bases[h] = {counts[0], counts[1]};
}

// The chance rate of hypothesis h with these counts (srse-model(7), Statistics).
double Agent::chance_of(HypothesisId h, std::uint32_t activations, std::uint32_t successes, SignId s2,
                        ResponseId r1, std::uint32_t delay) const {
  if (!params_.keeps_statistics()) return 0.0;
  double others = 0.0, seen = 0.0;
  if (params_.chance_rate == ChanceRate::kResponse) {
    const auto now = response_counts(s2, r1, delay);
    const auto& bases = manager_.chance_base();
    const auto base = h < bases.size() ? bases[h] : std::pair<std::uint64_t, std::uint64_t>{0, 0};
    others = static_cast<double>(now[0] - base.first) - activations;
    seen = static_cast<double>(now[1] - base.second) - successes;
  } else {
    others = perceptions_counted() - activations;
    seen = static_cast<double>(activity(s2)) - successes;
  }
  if (!(others > 0.0)) return 0.0;
  return std::clamp(seen / others, 0.0, 1.0);
}

HypothesisClass Agent::classify_counts(HypothesisId h, std::uint32_t activations, std::uint32_t successes,
                                       SignId s2, ResponseId r1, std::uint32_t delay) const {
  if (activations < params_.min_evidence) return HypothesisClass::kUnjudged;
  const double p = static_cast<double>(successes) / activations;
  if (p >= params_.reliable_rate) return HypothesisClass::kReliable;
  // Against the response-conditioned rate, which counts what followed r1 since the perception
  // that made the hypothesis, that perception counts as the hypothesis's: s1 was active, r1
  // taken and s2 followed.
  const double q = params_.chance_rate == ChanceRate::kResponse
                       ? static_cast<double>(successes + 1) / (activations + 1.0)
                       : p;
  if (q <= chance_of(h, activations, successes, s2, r1, delay) + params_.chance_margin)
    return HypothesisClass::kAtChance;
  return HypothesisClass::kPartial;
}

HypothesisClass Agent::classify(HypothesisId h) const {
  const OutArc& a = store_.at(store_.location(h));
  return classify_counts(a.id, a.activations, a.successes, a.s2, a.r1, a.delay);
}

Census Agent::census() const {
  Census c;
  for (SignId s = 0; s < signs_.size(); ++s)
    for (const OutArc& a : store_.from(s))
      ++c.count[static_cast<std::size_t>(classify_counts(a.id, a.activations, a.successes, a.s2, a.r1, a.delay))];
  return c;
}

std::vector<TokenId> Agent::extra_tokens(HypothesisId h) const {
  const Hypothesis hyp = store_[h];
  std::vector<TokenId> extra;
  if (hyp.parent == kNone || !store_.alive(hyp.parent)) return extra;
  const auto& mine = signs_.items(hyp.s1);
  const auto& theirs = signs_.items(store_[hyp.parent].s1);
  std::set_difference(mine.begin(), mine.end(), theirs.begin(), theirs.end(),
                      std::back_inserter(extra));
  return extra;
}

// Called for each validated prediction of h (Cm and counters already updated), made at step
// `activated`.
// Predictions of h made after `activated` and not yet due: those of the steps since, at which
// its s1 was active and its r1 taken (the trace holds them: t <= trace_length). A pending
// prediction is neither a success nor a failure yet, so it is not judged.
std::uint32_t Agent::still_pending(SignId s1, ResponseId r1, Step activated) const {
  std::uint32_t pending = 0;
  for (Step k = activated + 1; k < step_; ++k)
    if (const TraceEntry* e = trace_.at_step(k);
        e != nullptr && e->response == r1 && std::binary_search(e->signs.begin(), e->signs.end(), s1))
      ++pending;
  return pending;
}

void Agent::judge(HypothesisId h, HypothesisStore::Location at, bool success, Step activated) {
  OutArc a = store_.at(at);
  if (a.delay > 1) a.activations -= still_pending(at.s1, a.r1, activated);
  Study* study = manager_.study(h);
  const HypothesisClass c = classify_counts(a.id, a.activations, a.successes, a.s2, a.r1, a.delay);
  if (c == HypothesisClass::kAtChance) {
    manager_.discard(h);
    return;
  }
  // A study begins at a corroborated prediction, whose features are the candidates (with the
  // unconditional rate, as before it: at any prediction).
  if (study == nullptr && (success || !params_.conditioned()) && c == HypothesisClass::kPartial &&
      signs_.items(at.s1).size() < params_.max_sign_items)
    study = manager_.begin_study(h, a.activations);
  if (study == nullptr) return;
  observe_study(*study, at.s1, success, activated);
  // It lasts min_evidence predictions, and until it has seen the two successes a feature needs
  // (with the unconditional rate, as before it: min_evidence predictions).
  if (study->successes + study->failures < params_.min_evidence ||
      (params_.conditioned() && study->successes < 2))
    return;
  conclude_study(*study, activated);
  manager_.end_study(h, a.activations);
}

// One studied prediction: the features present at its activation are counted.
void Agent::observe_study(Study& study, SignId s1, bool success, Step activated) {
  const auto& items = signs_.items(s1);
  const auto in_s1 = [&](TokenId t) { return std::binary_search(items.begin(), items.end(), t); };
  // A temporal feature already in s1 as its temporal token is no candidate.
  const auto in_s1_at = [&](TokenId base, std::uint32_t lag) {
    std::vector<TokenId> found;
    signs_.temporal_of(base, lag, found);
    return !found.empty() && in_s1(found.front());
  };
  const auto entry = [&](std::uint32_t lag) {
    return activated >= lag ? trace_.at_step(activated - lag) : nullptr;
  };
  if (success && study.successes == 0) {
    // The first corroborated prediction names the candidates: every feature present at it,
    // and (with the response-conditioned rate) where s1 can take two more tokens, every pair.
    for (std::uint32_t lag = 0; lag <= params_.differentiation_depth; ++lag)
      if (const TraceEntry* e = entry(lag))
        for (TokenId t : e->tokens) {
          if (lag == 0 ? in_s1(t) : in_s1_at(t, lag)) continue;
          study.candidates.push_back(Candidate{t, lag, 0, study.failures});
        }
    if (params_.conditioned() && items.size() + 2 <= params_.max_sign_items) {
      const std::size_t singles = study.candidates.size();
      for (std::size_t i = 0; i < singles; ++i)
        for (std::size_t j = i + 1; j < singles; ++j) {
          Candidate pair = study.candidates[i];
          pair.token2 = study.candidates[j].token;
          pair.lag2 = study.candidates[j].lag;
          study.candidates.push_back(pair);
        }
    }
  }
  if (success) ++study.successes;
  else ++study.failures;
  for (Candidate& c : study.candidates)
    if (holds(entry(c.lag), c.token) && (c.token2 == kNone || holds(entry(c.lag2), c.token2)))
      ++(success ? c.successes : c.failures);
}

// The end of a study: the competitor to make, if a feature makes a reliable one.
void Agent::conclude_study(const Study& study, Step /*n*/) {
  const double p = static_cast<double>(study.successes) / (study.successes + study.failures);
  const double need = std::max(p + (1.0 - p) / 2.0, params_.reliable_rate);
  const std::uint32_t support = std::max<std::uint32_t>(2, (study.successes + 3) / 4);
  const Candidate* best = nullptr;
  double best_rate = 0.0;
  // Ranked by (a pair?, temporal features, −p_f, the longest lag, −successes, tokens): the
  // smallest wins; a pair only where no single feature qualifies.
  const auto key = [](const Candidate& c, double rate) {
    const bool pair = c.token2 != kNone;
    const int temporal = (c.lag > 0 ? 1 : 0) + (pair && c.lag2 > 0 ? 1 : 0);
    return std::make_tuple(pair, temporal, -rate, std::max(c.lag, pair ? c.lag2 : 0u),
                           -static_cast<std::int64_t>(c.successes), c.token, c.token2);
  };
  for (const Candidate& c : study.candidates) {
    if (c.successes < support) continue;
    const double rate = static_cast<double>(c.successes) / (c.successes + c.failures);
    if (rate < need) continue;
    if (best == nullptr || key(c, rate) < key(*best, best_rate)) {
      best = &c;
      best_rate = rate;
    }
  }
  if (best == nullptr) return;
  const auto feature = [&](TokenId t, std::uint32_t lag) {
    return lag == 0 ? t : signs_.temporal_token(t, lag);
  };
  std::array<TokenId, 2> tokens{feature(best->token, best->lag), kNone};
  if (best->token2 != kNone) tokens[1] = feature(best->token2, best->lag2);
  signs_.cover_perceived();
  manager_.differentiate(study.hypothesis, tokens);
}

// The end of a perception that made decisions (or with a cap): the competitors are made, the
// hypotheses judged at chance removed, and the cap enforced.
void Agent::manage(Step n) {
  for (const auto& [parent, tokens] : manager_.to_differentiate()) {
    const Hypothesis p = store_[parent];
    std::vector<TokenId> items = signs_.items(p.s1);
    for (TokenId token : tokens)
      if (token != kNone) items.push_back(token);
    const SignId s1 = make_sign(std::move(items));
    grow_per_sign();
    const HypothesisId h = add_hypothesis(s1, p.r1, p.s2, p.delay, params_.cm_initial, n, parent);
    if (h == kNone) continue;  // that competitor exists already
    manager_.made_competitor(h);
  }
  manager_.clear_competitors_to_make();
  remove_hypotheses(manager_.to_discard(), false);
  enforce_cap();
}

// Removes the hypotheses `ids` (any order) and every trace of them in the step
// loop: pending predictions, studies, the DPM (rebuilt afresh at the next decision).
void Agent::remove_hypotheses(std::vector<HypothesisId>& ids, bool evicted) {
  if (ids.empty()) return;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const auto gone = [&](HypothesisId h) { return std::binary_search(ids.begin(), ids.end(), h); };
  for (HypothesisId h : ids) {
    manager_.removed(h, store_[h], evicted);
    store_.remove(h);
  }
  for (auto& bucket : due_) std::erase_if(bucket, [&](const Due& d) { return gone(d.id); });
  // This step's events name live hypotheses only (removed() keeps what the removed were).
  std::erase_if(corroborations_, [&](const Corroboration& c) { return gone(c.hypothesis); });
  std::erase_if(created_, gone);
  manager_.forget(ids, evicted);
  fallback_.forget(gone);
  dpm_.forget_graph();
  dpm_dirty_ = true;
  ids.clear();
}

// The arcs of the valenced paths from the signs active at this decision, in the map it was made
// in, ascending: what the cap keeps at the next perception.
void Agent::note_valenced_arcs() {
  std::vector<HypothesisId>& kept = manager_.kept_arcs();
  kept.clear();
  if (!dpm_.built()) return;
  std::vector<SignId> nodes;
  active_nodes(dpm_, nodes);
  for (SignId s : nodes)
    // At most one link per settled node (a built map holds no cycle; see valenced_path).
    for (std::size_t links = 0, at = s;
         dpm_.best_arc(static_cast<SignId>(at)) != kNone && links < dpm_.settled().size(); ++links) {
      const HypothesisId arc = dpm_.best_arc(static_cast<SignId>(at));
      if (!store_.alive(arc)) break;
      kept.push_back(arc);
      at = dpm_.next(static_cast<SignId>(at));
    }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
}

void Agent::enforce_cap() {
  const std::uint64_t cap = params_.max_hypotheses;
  if (cap == 0 || store_.size() <= cap) return;
  const std::vector<HypothesisId>& kept = manager_.kept_arcs();
  struct Rank {
    bool judged_fit;
    double cm;
    HypothesisId id;
  };
  std::vector<Rank> ranks;
  ranks.reserve(store_.size());
  for (SignId s = 0; s < signs_.size(); ++s)
    for (const OutArc& a : store_.from(s))
      if (!std::binary_search(kept.begin(), kept.end(), a.id))
        ranks.push_back(Rank{classify_counts(a.id, a.activations, a.successes, a.s2, a.r1, a.delay) != HypothesisClass::kAtChance,
                             a.cm, a.id});
  const std::uint64_t target = cap - cap / 32;
  const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(store_.size() - target, ranks.size()));
  const auto before = [](const Rank& x, const Rank& y) {
    return std::tie(x.judged_fit, x.cm, x.id) < std::tie(y.judged_fit, y.cm, y.id);
  };
  std::nth_element(ranks.begin(), ranks.begin() + static_cast<std::ptrdiff_t>(k), ranks.end(), before);
  std::vector<HypothesisId> victims;
  for (std::size_t i = 0; i < k; ++i) victims.push_back(ranks[i].id);
  remove_hypotheses(victims, true);
}

}  // namespace srse
