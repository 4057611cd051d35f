#include "core/hypothesis.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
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
                                  double cm, Step created, HypothesisId parent, HypothesisId id) {
  ensure_sign(std::max(s1, s2));
  const auto [pos, found] = slot(s1, r1, s2, delay);
  if (found) return kNone;
  if (id != kNone) {
    // A restored state names each id: the ones skipped on the way to it are free.
    while (loc_.size() < id) {
      removed_.push_back(static_cast<HypothesisId>(loc_.size()));  // free after release_removed()
      loc_.push_back(Location{kNone, 0});
      created_low_.push_back(0);
    }
  } else if (!free_.empty()) {
    id = free_.back();
    free_.pop_back();
  }
  const bool reused = id != kNone && id < loc_.size();
  if (id == kNone) id = static_cast<HypothesisId>(loc_.size());
  auto& out = by_s1_[s1];
  make_room(out);
  out.insert(out.begin() + static_cast<std::ptrdiff_t>(pos), OutArc{r1, s2, delay, id, 0, 0, cm});
  if (!reused) {
    make_room(loc_);
    loc_.emplace_back();
    make_room(created_low_);
    created_low_.emplace_back();
  }
  loc_[id] = Location{s1, static_cast<std::uint32_t>(pos)};
  // The entries after the new one moved up by one.
  for (std::size_t i = pos + 1; i < out.size(); ++i) loc_[out[i].id].pos = static_cast<std::uint32_t>(i);
  // The sparse lists stay in id order (a reused id may sit anywhere in them).
  if (created < kNone) {
    created_low_[id] = static_cast<std::uint32_t>(created);
  } else {
    created_low_[id] = kNone;
    created_high_.insert(std::lower_bound(created_high_.begin(), created_high_.end(),
                                          std::make_pair(id, Step{0})),
                         std::make_pair(id, created));
  }
  if (parent != kNone)
    parents_.insert(std::lower_bound(parents_.begin(), parents_.end(), std::make_pair(id, HypothesisId{0})),
                    std::make_pair(id, parent));
  auto& in = by_s2_[s2];
  make_room(in);
  in.insert(std::lower_bound(in.begin(), in.end(), id,
                             [](const InArc& a, HypothesisId h) { return a.id < h; }),
            InArc{s1, r1, id});
  return id;
}

void HypothesisStore::remove(HypothesisId h) {
  const Location l = loc_[h];
  auto& out = by_s1_[l.s1];
  const SignId s2 = out[l.pos].s2;
  out.erase(out.begin() + l.pos);
  for (std::size_t i = l.pos; i < out.size(); ++i) loc_[out[i].id].pos = static_cast<std::uint32_t>(i);
  auto& in = by_s2_[s2];
  in.erase(std::lower_bound(in.begin(), in.end(), h,
                            [](const InArc& a, HypothesisId id) { return a.id < id; }));
  loc_[h] = Location{kNone, 0};
  if (created_low_[h] == kNone) {
    created_high_.erase(std::lower_bound(created_high_.begin(), created_high_.end(),
                                         std::make_pair(h, Step{0})));
  }
  created_low_[h] = 0;
  // Its own parent link, and the links of hypotheses differentiated from it.
  std::erase_if(parents_, [h](const auto& p) { return p.first == h || p.second == h; });
  removed_.push_back(h);
}

void HypothesisStore::add_free(HypothesisId h) {
  removed_.push_back(h);
  loc_.push_back(Location{kNone, 0});
  created_low_.push_back(0);
}

void HypothesisStore::release_removed_now() {
  free_.insert(free_.end(), removed_.begin(), removed_.end());
  std::sort(free_.begin(), free_.end(), std::greater<>());
  removed_.clear();
}

std::vector<HypothesisId> HypothesisStore::free_ids() const {
  std::vector<HypothesisId> ids;
  ids.reserve(loc_.size() - size());
  gaps().each([&ids](HypothesisId h) { ids.push_back(h); });
  return ids;
}

bool HypothesisStore::contains(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay) const {
  return s1 < by_s1_.size() && slot(s1, r1, s2, delay).second;
}

std::span<const OutArc> HypothesisStore::activated_by(SignId s1, ResponseId r1) const {
  if (s1 >= by_s1_.size()) return {};
  const auto& out = by_s1_[s1];
  // Sorted by r1 first, so the hypotheses of (s1, r1) are one contiguous run. A sign has a few
  // hypotheses in most worlds, and a scan of a few entries is cheaper than two binary searches.
  constexpr std::size_t kScanned = 16;
  const OutArc* const begin = out.data();
  const OutArc* const end = begin + out.size();
  const OutArc* lo = begin;
  if (out.size() <= kScanned) {
    while (lo != end && lo->r1 < r1) ++lo;
  } else {
    lo = std::partition_point(begin, end, [r1](const OutArc& a) { return a.r1 < r1; });
  }
  const OutArc* hi = lo;
  if (static_cast<std::size_t>(end - lo) <= kScanned) {
    while (hi != end && hi->r1 == r1) ++hi;
  } else {
    hi = std::partition_point(lo, end, [r1](const OutArc& a) { return a.r1 == r1; });
  }
  return {lo, static_cast<std::size_t>(hi - lo)};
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
  live().each([&out](const Hypothesis& h) { out.push_back(h); });
  return out;
}

void HypothesisStore::restore_loaded(const Limits& limits) {
  const Loading loaded = loading_.take();
  *this = HypothesisStore{};
  const auto bad = [](const char* what) { throw std::invalid_argument(what); };
  const std::vector<HypothesisId>& free = loaded.free;
  const std::size_t n_hyps = loaded.live.size() + free.size();
  if (n_hyps >= kNone) bad("too many hypotheses");
  for (std::size_t i = 0; i < free.size(); ++i)
    if (free[i] >= n_hyps || (i > 0 && free[i] <= free[i - 1])) bad("free hypothesis id out of range or order");
  const auto is_free = [&](HypothesisId h) { return std::binary_search(free.begin(), free.end(), h); };
  HypothesisId id = 0;
  for (std::size_t i = 0; i < loaded.live.size(); ++i, ++id) {
    while (is_free(id)) ++id;
    const Hypothesis& h = loaded.live[i];
    if (h.s1 >= limits.signs || h.s2 >= limits.signs) bad("hypothesis sign out of range");
    if (h.r1 >= limits.responses) bad("hypothesis response out of range");
    if (h.delay < 1 || h.delay > limits.max_delay) bad("hypothesis delay out of range");
    if (!(h.cm >= 0.0 && h.cm <= 1.0)) bad("hypothesis Cm outside [0, 1]");
    if (h.successes > h.activations) bad("hypothesis has more successes than predictions");
    if (h.parent != kNone && (h.parent >= n_hyps || h.parent == id || is_free(h.parent)))
      bad("hypothesis parent out of range");
    if (add(h.s1, h.r1, h.s2, h.delay, h.cm, h.created, h.parent, id) != id) bad("a hypothesis appears twice");
    restore_counts(id, h.activations, h.successes);
  }
  // Free ids after the last live one.
  while (id_end() < n_hyps) add_free(static_cast<HypothesisId>(id_end()));
  release_removed();  // puts the free ids in the order add() takes them
}

std::size_t HypothesisStore::memory_bytes() const {
  // Capacities, not sizes: what the allocator holds (its own per-block overhead aside).
  std::size_t bytes = held_bytes(loc_) + held_bytes(created_low_) + held_bytes(created_high_) +
                      held_bytes(parents_) + held_bytes(free_) + held_bytes(removed_) +
                      held_bytes(by_s1_) + held_bytes(by_s2_);
  for (const auto& v : by_s1_) bytes += v.capacity() * sizeof(OutArc);
  for (const auto& v : by_s2_) bytes += v.capacity() * sizeof(InArc);
  return bytes;
}

}  // namespace srse
