// core/trace.hpp — the token, sign and response traces of paper §2.
//
// One ring of the last `capacity` steps. Each entry holds the step number, the active tokens,
// the active signs and the response taken at that step (kNone until it is chosen, and for the
// last step of a trial, which takes no response).
#pragma once

#include <utility>
#include <vector>

#include "srse/types.hpp"
#include "core/fields.hpp"

namespace srse {

class SignTable;

struct TraceEntry {
  Step step = 0;
  std::vector<TokenId> tokens;
  std::vector<SignId> signs;
  ResponseId response = kNone;
};
SRSE_FIELDS(TraceEntry, "trace") {
  v("step", s.step), v("tokens", s.tokens), v("signs", s.signs), v("response", s.response);
}

class Trace {
 public:
  explicit Trace(std::size_t capacity = 8) : ring_(capacity) {}
  /// Starts the entry for `step`, overwriting the oldest; returns it for filling.
  TraceEntry& push(Step step) {
    head_ = (head_ + 1) % ring_.size();
    if (size_ < ring_.size()) ++size_;
    TraceEntry& e = ring_[head_];
    e.step = step;
    e.tokens.clear();
    e.signs.clear();
    e.response = kNone;
    return e;
  }
  /// The entry `age` steps back (0 = the newest). Requires age < size().
  const TraceEntry& back(std::size_t age) const {
    return ring_[(head_ + ring_.size() - age) % ring_.size()];
  }
  TraceEntry& newest() { return ring_[head_]; }
  /// The entry for exactly `step`, or nullptr if it is not in the trace.
  const TraceEntry* at_step(Step step) const {
    for (std::size_t age = 0; age < size_; ++age)
      if (back(age).step == step) return &back(age);
    return nullptr;
  }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return ring_.size(); }
  void clear() { size_ = 0; }
  /// The entries, oldest first, without a copy (the saved form).
  auto oldest_first() const {
    return sequence(size_, [this](auto&& f) {
      for (std::size_t age = size_; age-- > 0;) f(back(age));
    });
  }

  /// What the entries a state gave must satisfy, and the ring they are put back in: at most
  /// `capacity` of them, at increasing steps before `now`, each with sorted unique world tokens
  /// of `signs`, its signs and a response (or none) below `responses`. Throws
  /// std::invalid_argument naming what is inconsistent.
  void restore_loaded(std::size_t capacity, Step now, const SignTable& signs, std::size_t responses);

 private:
  SRSE_FIELDS_ACCESS(Trace);
  /// The entries of a saved state, oldest first, until restore_loaded() rings them.
  void load(std::vector<TraceEntry> entries) {
    ring_ = std::move(entries);
    size_ = ring_.size();
    head_ = size_ == 0 ? 0 : size_ - 1;
  }
  std::vector<TraceEntry> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

/// Part of the agent's saved state.
SRSE_FIELDS(Trace, "trace") {
  v("trace", saved(s.oldest_first(),
                   setter<std::vector<TraceEntry>>([&s](auto entries) { s.load(std::move(entries)); })));
}

}  // namespace srse
