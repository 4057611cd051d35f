// core/hypothesis.hpp — μ-hypotheses `s1 + r1 ->t s2` (eqn 1) and their indices.
//
// The store keeps hypotheses in one dense array (ids are creation order) and two indices the
// step loop and the DPM need:
//   by (s1, r1): per sign s1, entries sorted by (r1, s2, t) — activation looks up the
//                hypotheses an active sign and the response taken make active, and the same
//                order answers "does (s1, r1, s2, t) exist?" by binary search;
//   by s2:       per sign s2, entries by ascending id — DPM construction spreads backwards.
// Neither index is ever scanned whole in the step loop. Index entries carry the immutable
// fields their users need (r1, s2, t; or s1, r1) next to the id, so that searching an index
// reads one contiguous run of memory instead of one scattered Hypothesis record per probe:
// with 10^6 hypotheses the records no longer fit in cache, and every probe would be a miss.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "srse/types.hpp"
#include "core/fields.hpp"

namespace srse {

struct Hypothesis {
  SignId s1 = kNone;
  ResponseId r1 = kNone;
  SignId s2 = kNone;
  std::uint32_t delay = 1;           ///< t of eqn 1, in steps
  double cm = 0.5;                   ///< corroboration measure Cm
  std::uint32_t activations = 0;     ///< predictions made
  std::uint32_t successes = 0;       ///< predictions corroborated
  Step created = 0;                  ///< agent step at creation
  HypothesisId parent = kNone;       ///< the hypothesis this one was differentiated from
};

SRSE_FIELDS(Hypothesis, "hypothesis") {
  v("s1", s.s1), v("r1", s.r1), v("s2", s.s2), v("delay", s.delay), v("cm", s.cm);
  v("activations", s.activations), v("successes", s.successes), v("created", s.created);
  v("parent", s.parent);
}

/// An entry of the by-(s1, r1) index.
struct OutArc {
  ResponseId r1;
  SignId s2;
  std::uint32_t delay;
  HypothesisId id;
};

/// An entry of the by-s2 index (an arc of the DPM into s2).
struct InArc {
  SignId s1;
  ResponseId r1;
  HypothesisId id;
};

class HypothesisStore {
 public:
  /// Adds s1 + r1 ->t s2 unless that exact hypothesis exists (then returns kNone).
  HypothesisId add(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay, double cm,
                   Step created, HypothesisId parent = kNone);
  bool contains(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay) const;
  /// The hypotheses made active when s1 is active and r1 is taken.
  std::span<const OutArc> activated_by(SignId s1, ResponseId r1) const;
  /// The hypotheses predicting s2 (the DPM's arcs into s2), ids ascending.
  std::span<const InArc> predicting(SignId s2) const;
  /// All hypotheses with context s1, sorted by (r1, s2, t).
  std::span<const OutArc> from(SignId s1) const;

  /// Read-only: s1, r1, s2 and t are copied into the indices and must never change.
  const Hypothesis& operator[](HypothesisId h) const { return hyps_[h]; }
  /// What corroboration changes (eqns 2a/2b), and nothing else.
  void set_cm(HypothesisId h, double cm) { hyps_[h].cm = cm; }
  void count_activation(HypothesisId h) { ++hyps_[h].activations; }
  void count_success(HypothesisId h) { ++hyps_[h].successes; }
  /// For a restored state: the counters a saved hypothesis had.
  void restore_counts(HypothesisId h, std::uint32_t activations, std::uint32_t successes) {
    hyps_[h].activations = activations;
    hyps_[h].successes = successes;
  }
  std::size_t size() const { return hyps_.size(); }
  const std::vector<Hypothesis>& all() const { return hyps_; }
  /// Bytes held by the store and its indices (for the benchmark's bytes per hypothesis).
  std::size_t memory_bytes() const;

 private:
  void ensure_sign(SignId s);
  /// Where (r1, s2, t) sits in by_s1_[s1], and whether it is already there.
  std::pair<std::size_t, bool> slot(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay) const;

  std::vector<Hypothesis> hyps_;
  std::vector<std::vector<OutArc>> by_s1_;
  std::vector<std::vector<InArc>> by_s2_;
};

}  // namespace srse
