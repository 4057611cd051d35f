// core/hypothesis_manager.hpp — the state of hypothesis management (paper §2.3): the statistics
// behind the chance rate, the studies of partial hypotheses, the marks that space them, the
// running totals, this step's competitors and removals, and the arcs the cap keeps.
//
// The rules that read the rest of the agent (judging, studying, differentiating, the cap) are
// the Agent's, in core/management.cpp (srse-model(7), HYPOTHESIS MANAGEMENT); this component
// keeps what they remember between steps, and its field list is that part of the saved state.
// All of it is empty or zero while differentiation is off and no cap is set.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/fields.hpp"
#include "core/hypothesis.hpp"
#include "srse/types.hpp"

namespace srse {

class SignTable;

/// A feature a partial hypothesis's successes are tested against: token `token` (a world
/// token) active `lag` steps before the activation (0: at the activation, with s1), and with
/// it, for a pair of features, `token2` at `lag2` (kNone: a single feature); counted in the
/// studied predictions it was present at.
struct Candidate {
  TokenId token = 0;
  std::uint32_t lag = 0;
  std::uint32_t successes = 0;
  std::uint32_t failures = 0;
  TokenId token2 = kNone;
  std::uint32_t lag2 = 0;
  friend bool operator==(const Candidate&, const Candidate&) = default;
};
SRSE_FIELDS(Candidate, "candidate") {
  v("token", s.token), v("lag", s.lag), v("successes", s.successes), v("failures", s.failures);
  v("token2", s.token2, 2, kNone), v("lag2", s.lag2, 2);
}

/// A partial hypothesis under study for differentiation: its next min_evidence validated
/// predictions, and the features present at them (taken from the first corroborated one;
/// failures before it count against every feature).
struct Study {
  HypothesisId hypothesis = 0;
  std::uint32_t successes = 0;
  std::uint32_t failures = 0;
  std::vector<Candidate> candidates;
  friend bool operator==(const Study&, const Study&) = default;
};
SRSE_FIELDS(Study, "study") {
  v("hypothesis", s.hypothesis), v("successes", s.successes), v("failures", s.failures);
  v("candidates", s.candidates);
}

/// A hypothesis removed at this step: as it was, and why.
struct Removal {
  HypothesisId id = 0;
  Hypothesis hypothesis;
  bool evicted = false;  ///< by the cap; else discarded as at chance
  friend bool operator==(const Removal&, const Removal&) = default;
};
SRSE_FIELDS(Removal, "removal") {
  v("id", s.id), v("hypothesis", s.hypothesis), v("evicted", s.evicted);
}

class HypothesisManager {
 public:
  // --- statistics ----------------------------------------------------------------------------
  /// Perceptions at which sign s was active (counted while statistics are kept).
  std::uint64_t activity(SignId s) const { return s < active_count_.size() ? active_count_[s] : 0; }
  /// Counts a perception's active signs, of `sign_count` known.
  void count_activity(std::span<const SignId> active, std::size_t sign_count) {
    if (active_count_.size() < sign_count) active_count_.resize(sign_count, 0);
    for (SignId s : active) ++active_count_[s];
  }

  // --- the response-conditioned chance rate (Params::keeps_response_statistics) -------------
  // All empty without it. The Agent counts them (core/management.cpp, count_response_statistics).
  /// Per (response, delay index): the perceptions t steps after the response.
  std::vector<std::uint64_t>& response_taken() { return response_taken_; }
  const std::vector<std::uint64_t>& response_taken() const { return response_taken_; }
  /// Per (sign, response, delay index): those at which the sign was active.
  std::vector<std::uint64_t>& response_followed() { return response_followed_; }
  const std::vector<std::uint64_t>& response_followed() const { return response_followed_; }
  /// Per hypothesis id: those two counts for its (r1, s2, t) when it was made, so that its
  /// chance rate counts only what followed since (before, its own context was not told apart).
  std::vector<std::pair<std::uint64_t, std::uint64_t>>& chance_base() { return chance_base_; }
  const std::vector<std::pair<std::uint64_t, std::uint64_t>>& chance_base() const { return chance_base_; }

  // --- studies ------------------------------------------------------------------------------
  /// Ascending hypothesis id.
  const std::vector<Study>& studies() const { return studies_; }
  /// The study of h, or nullptr.
  Study* study(HypothesisId h) {
    auto it = std::lower_bound(studies_.begin(), studies_.end(), h,
                               [](const Study& s, HypothesisId id) { return s.hypothesis < id; });
    return it != studies_.end() && it->hypothesis == h ? &*it : nullptr;
  }
  /// Begins a study of h, which has made `activations` predictions, unless its last study
  /// ended at more than half of them (the next waits until they have doubled); nullptr then.
  Study* begin_study(HypothesisId h, std::uint32_t activations);
  /// Ends the study of h at `activations` predictions.
  void end_study(HypothesisId h, std::uint32_t activations);

  // --- this perception's decisions, carried out at its end ------------------------------------
  /// h is judged at chance: its study ends, and it is removed at the end of the perception.
  void discard(HypothesisId h);
  std::vector<HypothesisId>& to_discard() { return to_discard_; }
  /// A competitor to make: (the studied hypothesis, the tokens its s1 gains; the second kNone
  /// for a single feature).
  void differentiate(HypothesisId parent, std::array<TokenId, 2> tokens) {
    to_differentiate_.emplace_back(parent, tokens);
  }
  const std::vector<std::pair<HypothesisId, std::array<TokenId, 2>>>& to_differentiate() const {
    return to_differentiate_;
  }
  bool has_decisions() const { return !to_differentiate_.empty() || !to_discard_.empty(); }

  // --- this step's events and the totals -------------------------------------------------------
  /// A new perception: the last one's competitors and removals are forgotten.
  void begin_perception();
  /// The competitors to make were made (`made`: their ids).
  void made_competitor(HypothesisId made);
  void clear_competitors_to_make() { to_differentiate_.clear(); }
  /// Hypothesis h, as it was, is removed (evicted by the cap, or discarded).
  void removed(HypothesisId h, const Hypothesis& was, bool evicted) {
    removed_now_.push_back(Removal{h, was, evicted});
  }
  /// Forgets every study, mark and event of the hypotheses `gone` (ascending, unique), just
  /// removed, and counts them as evicted or discarded.
  void forget(std::span<const HypothesisId> gone, bool evicted);
  std::uint64_t differentiated_count() const { return differentiated_count_; }
  std::uint64_t discarded_count() const { return discarded_count_; }
  std::uint64_t evicted_count() const { return evicted_count_; }
  const std::vector<HypothesisId>& differentiated() const { return differentiated_now_; }
  const std::vector<Removal>& removed() const { return removed_now_; }

  // --- the cap ------------------------------------------------------------------------------
  /// The arcs of the last decision's valenced paths, ascending: the cap keeps them.
  const std::vector<HypothesisId>& kept_arcs() const { return kept_; }
  std::vector<HypothesisId>& kept_arcs() { return kept_; }

  /// What a loaded state must satisfy: the studies, marks and kept arcs name live hypotheses in
  /// ascending order, candidates name world tokens within `max_lag` and counts within their
  /// study's, the removed are not live and name known signs and responses, the response
  /// statistics are sized by `responses` and `delays` (the creation delays) and the chance
  /// bases by the hypothesis ids. Throws std::invalid_argument naming the first that does not.
  void check_loaded(const HypothesisStore& store, const SignTable& signs, std::size_t responses,
                    std::size_t delays, std::uint32_t max_lag) const;

 private:
  SRSE_FIELDS_ACCESS(HypothesisManager);
  std::vector<std::uint64_t> active_count_;  // per sign, when keeping statistics
  std::vector<std::uint64_t> response_taken_;     // per (response, delay index)
  std::vector<std::uint64_t> response_followed_;  // per (sign, response, delay index)
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chance_base_;  // per hypothesis id
  std::vector<Study> studies_;               // ascending hypothesis id
  // (id, activations when its last study ended), ascending id: the next study waits until
  // activations have doubled.
  std::vector<std::pair<HypothesisId, std::uint32_t>> study_marks_;
  std::uint64_t differentiated_count_ = 0, discarded_count_ = 0, evicted_count_ = 0;
  std::vector<HypothesisId> differentiated_now_;
  std::vector<Removal> removed_now_;
  std::vector<HypothesisId> kept_;  // the valenced arcs the cap keeps at the next perception
  // Scratch of one perception: the hypotheses judged at chance, the competitors to make
  // ((parent, tokens of the feature; the second kNone for one token)).
  std::vector<HypothesisId> to_discard_;
  std::vector<std::pair<HypothesisId, std::array<TokenId, 2>>> to_differentiate_;
};

/// Part of the agent's saved state (class versions are the agent's: management came in 2, the
/// response-conditioned statistics in 4).
SRSE_FIELDS(HypothesisManager, "management") {
  v("active_count", s.active_count_, 2), v("studies", s.studies_, 2);
  v("study_marks", s.study_marks_, 2), v("differentiated_count", s.differentiated_count_, 2);
  v("discarded_count", s.discarded_count_, 2), v("evicted_count", s.evicted_count_, 2);
  v("differentiated_now", s.differentiated_now_, 2), v("removed_now", s.removed_now_, 2);
  v("kept_arcs", s.kept_, 3);
  v("response_taken", s.response_taken_, 4), v("response_followed", s.response_followed_, 4);
  v("chance_base", s.chance_base_, 4);
}

}  // namespace srse
