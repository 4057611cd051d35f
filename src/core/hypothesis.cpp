#include "core/hypothesis.hpp"

#include <algorithm>
#include <tuple>

namespace srse {

namespace {
auto key_of(const OutArc& a) { return std::make_tuple(a.r1, a.s2, a.delay); }

// Room for one more entry, growing by an eighth (at least 4): a vector stays within 1/8 + 4
// entries of its size, where doubling would waste up to half of it. Each entry is still copied
// a bounded number of times (about 9), and a sign's insertion moves the entries after the new
// one anyway.
template <class T>
void make_room(std::vector<T>& v) {
  if (v.size() < v.capacity()) return;
  v.reserve(v.size() + std::max<std::size_t>(4, v.size() / 8));
}

template <class T>
std::size_t held_bytes(const std::vector<T>& v) {
  return sizeof v + v.capacity() * sizeof(T);
}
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
  const auto id = static_cast<HypothesisId>(loc_.size());
  auto& out = by_s1_[s1];
  make_room(out);
  out.insert(out.begin() + static_cast<std::ptrdiff_t>(pos), OutArc{r1, s2, delay, id, 0, 0, cm});
  make_room(loc_);
  loc_.push_back(Location{s1, static_cast<std::uint32_t>(pos)});
  // The entries after the new one moved up by one.
  for (std::size_t i = pos + 1; i < out.size(); ++i) loc_[out[i].id].pos = static_cast<std::uint32_t>(i);
  make_room(created_low_);
  if (created < kNone) {
    created_low_.push_back(static_cast<std::uint32_t>(created));
  } else {
    created_low_.push_back(kNone);
    created_high_.emplace_back(id, created);
  }
  if (parent != kNone) parents_.emplace_back(id, parent);
  auto& in = by_s2_[s2];
  make_room(in);
  in.push_back(InArc{s1, r1, id});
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

Step HypothesisStore::created_high(HypothesisId h) const {
  // Every id whose created_low_ is kNone has its entry here.
  return std::lower_bound(created_high_.begin(), created_high_.end(), std::make_pair(h, Step{0}))
      ->second;
}

HypothesisId HypothesisStore::parent_of(HypothesisId h) const {
  auto it = std::lower_bound(parents_.begin(), parents_.end(), std::make_pair(h, HypothesisId{0}));
  return it != parents_.end() && it->first == h ? it->second : kNone;
}

void HypothesisStore::restore_counts(HypothesisId h, std::uint32_t activations,
                                     std::uint32_t successes) {
  const Location l = loc_[h];
  by_s1_[l.s1][l.pos].activations = activations;
  by_s1_[l.s1][l.pos].successes = successes;
}

std::vector<Hypothesis> HypothesisStore::all() const {
  std::vector<Hypothesis> out;
  out.reserve(size());
  for (HypothesisId h = 0; h < size(); ++h) out.push_back((*this)[h]);
  return out;
}

std::size_t HypothesisStore::memory_bytes() const {
  // Capacities, not sizes: what the allocator holds (its own per-block overhead aside).
  std::size_t bytes = held_bytes(loc_) + held_bytes(created_low_) + held_bytes(created_high_) +
                      held_bytes(parents_) +
                      held_bytes(by_s1_) + held_bytes(by_s2_);
  for (const auto& v : by_s1_) bytes += v.capacity() * sizeof(OutArc);
  for (const auto& v : by_s2_) bytes += v.capacity() * sizeof(InArc);
  return bytes;
}

void HypothesisStore::prefetch(SignId s1) const {
  if (s1 >= by_s1_.size()) return;
  const auto& out = by_s1_[s1];
  const char* p = reinterpret_cast<const char*>(out.data());
  const std::size_t bytes = std::min<std::size_t>(out.size() * sizeof(OutArc), 2048);
  for (std::size_t off = 0; off < bytes; off += 64) __builtin_prefetch(p + off);
}

}  // namespace srse
