// core/hypothesis.hpp — μ-hypotheses `s1 + r1 ->t s2` (eqn 1) and their indices.
//
// The store is laid out for the step loop, whose cost must not grow with the number of
// hypotheses H. Each step reads the hypotheses of the active signs and the response taken
// (prediction, in decide()) and, t steps later, the same ones again (validation: Cm, s2, t and
// the counters). So the record a step reads and writes *is* the entry of the by-(s1, r1) index:
//   by (s1, r1): per sign s1, OutArc entries sorted by (r1, s2, t), each holding the whole
//                mutable state of its hypothesis (Cm, activations, successes) next to its key.
//                Activation is one contiguous run; the same order answers "does (s1, r1, s2,
//                t) exist?" by binary search; validation finds each record where prediction
//                left it (a position the caller keeps), in lines prediction has just read.
//   by s2:       per sign s2, InArc entries by ascending id — DPM construction spreads backwards.
//   by id:       where each hypothesis's OutArc is (s1 and position, kept up to date when an
//                insertion shifts a sign's entries), its creation step (32 bits, the rare
//                larger step aside), and its parent (sparse: only differentiated hypotheses
//                have one).
// A scattered Hypothesis array would cost one cache miss per prediction once H is large (10^6
// records do not fit in cache); here a step touches the one or two short blocks of its active
// signs. Each Cm is stored once, so there is no copy to keep in step; reading a hypothesis by
// id (operator[], the DPM) goes through its location.
// Every vector grows by an eighth (at least 4 entries), not by doubling, so that memory stays
// close to 56 bytes per hypothesis with all indices (32 + 12 + 8 + 4).
// Hypotheses can be removed (discarded or evicted, srse-model(7) HYPOTHESIS MANAGEMENT); their
// ids are reused, lowest first, from the step after, so that every id-indexed array is bounded
// by the most hypotheses ever live at once, and which id a hypothesis gets is a function of the
// run (checkpoints save the free ids).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "srse/types.hpp"
#include "core/fields.hpp"

namespace srse {

/// One μ-hypothesis with everything known about it (the saved form; the store holds the same
/// fields in its indices).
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
  friend bool operator==(const Hypothesis&, const Hypothesis&) = default;
};

SRSE_FIELDS(Hypothesis, "hypothesis") {
  v("s1", s.s1), v("r1", s.r1), v("s2", s.s2), v("delay", s.delay), v("cm", s.cm);
  v("activations", s.activations), v("successes", s.successes), v("created", s.created);
  v("parent", s.parent);
}

/// An entry of the by-(s1, r1) index: the key (r1, s2, t), the id, and the hypothesis's
/// mutable state, which lives here and nowhere else (32 bytes, no padding).
struct OutArc {
  ResponseId r1;
  SignId s2;
  std::uint32_t delay;
  HypothesisId id;
  std::uint32_t activations;    ///< predictions made
  std::uint32_t successes;      ///< predictions corroborated
  double cm;                    ///< Cm
};

/// An entry of the by-s2 index (an arc of the DPM into s2).
struct InArc {
  SignId s1;
  ResponseId r1;
  HypothesisId id;
};

class HypothesisStore {
 public:
  /// Where a hypothesis's OutArc sits: from(s1)[pos]. Positions move when add() inserts before
  /// them in the same sign; s1 never changes.
  struct Location {
    SignId s1;
    std::uint32_t pos;
  };

  /// Adds s1 + r1 ->t s2 unless that exact hypothesis exists (then returns kNone). Its id is
  /// the lowest free one (an id given up by remove() before the last release_removed()), else
  /// the next new one; `id`, for a restored state, asks for that new id exactly (the ids
  /// skipped on the way become free at the next release_removed()).
  HypothesisId add(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay, double cm,
                   Step created, HypothesisId parent = kNone, HypothesisId id = kNone);
  /// Removes a live hypothesis from every index. Its id is not reused before the next
  /// release_removed(), so that this step's events still name what they named; a hypothesis
  /// differentiated from it loses its parent (the id will name another hypothesis).
  void remove(HypothesisId h);
  /// For a restored state: the next new id is free (from the next release_removed()).
  void add_free(HypothesisId h);
  /// Makes the ids removed since the last call free for add(). Called at every perception,
  /// and mostly nothing has been removed: that test is inline.
  void release_removed() {
    if (!removed_.empty()) release_removed_now();
  }
  bool alive(HypothesisId h) const { return h < loc_.size() && loc_[h].s1 != kNone; }
  /// One past the largest id in use or free: ids are below it.
  std::size_t id_end() const { return loc_.size(); }
  /// The ids below id_end() that name no hypothesis, ascending.
  std::vector<HypothesisId> free_ids() const;
  bool contains(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay) const;
  /// The hypotheses made active when s1 is active and r1 is taken (a run of from(s1)).
  std::span<const OutArc> activated_by(SignId s1, ResponseId r1) const;
  /// The hypotheses predicting s2 (the DPM's arcs into s2), ids ascending.
  std::span<const InArc> predicting(SignId s2) const;
  /// All hypotheses with context s1, sorted by (r1, s2, t).
  std::span<const OutArc> from(SignId s1) const {
    return s1 < by_s1_.size() ? std::span<const OutArc>(by_s1_[s1]) : std::span<const OutArc>();
  }

  /// Everything about hypothesis h, assembled from the indices. Inline, so that a caller
  /// reading only some fields (the DPM: r1, t, Cm) loads only those.
  Hypothesis operator[](HypothesisId h) const {
    const Location l = loc_[h];
    const OutArc& a = by_s1_[l.s1][l.pos];
    const std::uint32_t low = created_low_[h];
    return Hypothesis{l.s1, a.r1, a.s2, a.delay, a.cm, a.activations, a.successes,
                      low != kNone ? Step{low} : created_high(h),
                      parents_.empty() ? kNone : parent_of(h)};
  }
  Location location(HypothesisId h) const { return loc_[h]; }
  /// The location of h, given where it was (`hint`, e.g. when it was activated): the hint if h
  /// is still there, else its current location. s1 must be h's.
  Location relocate(HypothesisId h, Location hint) const {
    const auto& out = by_s1_[hint.s1];
    return hint.pos < out.size() && out[hint.pos].id == h ? hint : loc_[h];
  }
  const OutArc& at(Location l) const { return by_s1_[l.s1][l.pos]; }

  /// What corroboration changes (eqns 2a/2b), and nothing else.
  void set_cm(HypothesisId h, double cm) { set_cm(loc_[h], cm); }
  void set_cm(Location l, double cm) { by_s1_[l.s1][l.pos].cm = cm; }
  void count_activation(HypothesisId h) { count_activation(loc_[h]); }
  void count_activation(Location l) { ++by_s1_[l.s1][l.pos].activations; }
  void count_success(HypothesisId h) { count_success(loc_[h]); }
  void count_success(Location l) { ++by_s1_[l.s1][l.pos].successes; }
  /// A validated prediction: the new Cm, and one success more if it was corroborated.
  void corroborate(Location l, double cm, bool success) {
    OutArc& a = by_s1_[l.s1][l.pos];
    a.cm = cm;
    a.successes += success ? 1 : 0;
  }
  /// For a restored state: the counters a saved hypothesis had.
  void restore_counts(HypothesisId h, std::uint32_t activations, std::uint32_t successes);
  /// Live hypotheses.
  std::size_t size() const { return loc_.size() - free_.size() - removed_.size(); }
  /// Every live hypothesis in id order (assembled: a copy).
  std::vector<Hypothesis> all() const;
  /// The same without a copy: each(f) calls f(hypothesis) in id order (the saved form).
  auto live() const {
    return sequence(size(), [this](auto&& f) {
      for (HypothesisId h = 0; h < id_end(); ++h)
        if (alive(h)) f((*this)[h]);
    });
  }
  /// The ids below id_end() that name no hypothesis, ascending, without a copy.
  auto gaps() const {
    return sequence(loc_.size() - size(), [this](auto&& f) {
      for (HypothesisId h = 0; h < id_end(); ++h)
        if (!alive(h)) f(h);
    });
  }

  /// What a restored store must satisfy: the limits of the agent it belongs to.
  struct Limits {
    std::size_t signs;          ///< s1, s2 below this
    std::size_t responses;      ///< r1 below this
    std::uint32_t max_delay;    ///< t in 1..max_delay
  };
  /// Checks the saved hypotheses and free ids a state gave and builds the store from them:
  /// the saved hypotheses are the live ones in id order, the ids between them the free ones.
  /// Throws std::invalid_argument naming what is inconsistent.
  void restore_loaded(const Limits& limits);
  /// Bytes held by the store and its indices (for the benchmark's bytes per hypothesis).
  std::size_t memory_bytes() const;
  /// Asks the cache for the OutArc block of s1 (up to 2 KiB), which the step is about to read:
  /// a hint to the hardware, with no effect on any result.
  void prefetch(SignId s1) const {
    if (s1 >= by_s1_.size()) return;
    const auto& out = by_s1_[s1];
    const char* p = reinterpret_cast<const char*>(out.data());
    const std::size_t bytes = std::min<std::size_t>(out.size() * sizeof(OutArc), 2048);
    for (std::size_t off = 0; off < bytes; off += 64) __builtin_prefetch(p + off);
  }

 private:
  void release_removed_now();
  void ensure_sign(SignId s);
  // The sparse parts of operator[] (pure: a caller that ignores them does not call them).
  [[gnu::pure]] Step created_high(HypothesisId h) const;
  [[gnu::pure]] HypothesisId parent_of(HypothesisId h) const;
  /// Where (r1, s2, t) sits in by_s1_[s1], and whether it is already there.
  std::pair<std::size_t, bool> slot(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay) const;

  std::vector<std::vector<OutArc>> by_s1_;
  std::vector<std::vector<InArc>> by_s2_;
  std::vector<Location> loc_;  // by id
  // By id, the creation step: its low 32 bits here, and for the rare step of 2^32 or more the
  // whole step in created_high_ ((id, step), ids ascending), where created_low_ holds kNone.
  std::vector<std::uint32_t> created_low_;
  std::vector<std::pair<HypothesisId, Step>> created_high_;
  std::vector<std::pair<HypothesisId, HypothesisId>> parents_;  // (id, parent), ids ascending
  std::vector<HypothesisId> free_;     // free ids, descending (the lowest is taken first)
  std::vector<HypothesisId> removed_;  // removed since the last release_removed()
  // What a saved state gave, until restore_loaded() builds the store from it.
  struct Loading {
    std::vector<Hypothesis> live;
    std::vector<HypothesisId> free;
  };
  LoadingSlot<Loading> loading_;
  SRSE_FIELDS_ACCESS(HypothesisStore);
};

/// Part of the agent's saved state (class versions are the agent's: free ids came in 2).
SRSE_FIELDS(HypothesisStore, "hypotheses") {
  auto& loading = s.loading_.get();
  v("hypotheses", saved(s.live(), loading.live));
  v("free_hypotheses", saved(s.gaps(), loading.free), 2);
}

}  // namespace srse
