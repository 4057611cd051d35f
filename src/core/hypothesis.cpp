#include "core/hypothesis.hpp"

#include <algorithm>
#include <tuple>

namespace srse {

namespace {
auto key_of(const OutArc& a) { return std::make_tuple(a.r1, a.s2, a.delay); }
}  // namespace

void HypothesisStore::ensure_sign(SignId s) {
  if (s >= by_s1_.size()) {
    by_s1_.resize(s + 1);
    by_s2_.resize(s + 1);
  }
}

std::pair<std::size_t, bool> HypothesisStore::slot(SignId s1, ResponseId r1, SignId s2,
                                                   std::uint32_t delay) const {
  const auto& out = by_s1_[s1];
  const auto key = std::make_tuple(r1, s2, delay);
  auto pos = std::lower_bound(out.begin(), out.end(), key,
                              [](const OutArc& a, const auto& k) { return key_of(a) < k; });
  const bool found = pos != out.end() && key_of(*pos) == key;
  return {static_cast<std::size_t>(pos - out.begin()), found};
}

HypothesisId HypothesisStore::add(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay,
                                  double cm, Step created, HypothesisId parent) {
  ensure_sign(std::max(s1, s2));
  const auto [pos, found] = slot(s1, r1, s2, delay);
  if (found) return kNone;
  const auto id = static_cast<HypothesisId>(hyps_.size());
  hyps_.push_back(Hypothesis{s1, r1, s2, delay, cm, 0, 0, created, parent});
  auto& out = by_s1_[s1];
  out.insert(out.begin() + static_cast<std::ptrdiff_t>(pos), OutArc{r1, s2, delay, id});
  by_s2_[s2].push_back(InArc{s1, r1, id});
  return id;
}

bool HypothesisStore::contains(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay) const {
  return s1 < by_s1_.size() && slot(s1, r1, s2, delay).second;
}

std::span<const OutArc> HypothesisStore::activated_by(SignId s1, ResponseId r1) const {
  if (s1 >= by_s1_.size()) return {};
  const auto& out = by_s1_[s1];
  // Sorted by r1 first, so the hypotheses of (s1, r1) are one contiguous run.
  auto lo = std::partition_point(out.begin(), out.end(), [&](const OutArc& a) { return a.r1 < r1; });
  auto hi = std::partition_point(lo, out.end(), [&](const OutArc& a) { return a.r1 == r1; });
  return {out.data() + (lo - out.begin()), static_cast<std::size_t>(hi - lo)};
}

std::span<const InArc> HypothesisStore::predicting(SignId s2) const {
  if (s2 >= by_s2_.size()) return {};
  return by_s2_[s2];
}

std::span<const OutArc> HypothesisStore::from(SignId s1) const {
  if (s1 >= by_s1_.size()) return {};
  return by_s1_[s1];
}

std::size_t HypothesisStore::memory_bytes() const {
  std::size_t bytes = hyps_.capacity() * sizeof(Hypothesis);
  for (const auto& v : by_s1_) bytes += sizeof v + v.capacity() * sizeof(OutArc);
  for (const auto& v : by_s2_) bytes += sizeof v + v.capacity() * sizeof(InArc);
  return bytes;
}

}  // namespace srse
