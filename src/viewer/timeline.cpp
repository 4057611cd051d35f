#include "viewer/timeline.hpp"

#include <algorithm>
#include <bit>

namespace srse::viewer {

Timeline::Timeline(const std::vector<ReplayEvent>& events) {
  for (const ReplayEvent& e : events) push_back(e);
}

void Timeline::push_back(const ReplayEvent& e) {
  if (e.kind == EventKind::kStep && e.operator_command == kNone && e.response <= kMaxPlainResponse) {
    records_.push_back(kPlain | e.response << 1 | std::uint32_t{e.rng_mark} << 16);
    return;
  }
  records_.push_back(static_cast<std::uint32_t>(others_.size() << 1));
  others_.push_back(e);
  others_at_.push_back(records_.size() - 1);
}

ReplayEvent Timeline::operator[](std::size_t i) const {
  const std::uint32_t r = records_[i];
  if ((r & kPlain) == 0) return others_[r >> 1];
  ReplayEvent e;
  e.kind = EventKind::kStep;
  e.response = (r >> 1) & kMaxPlainResponse;
  e.rng_mark = static_cast<std::uint16_t>(r >> 16);
  return e;
}

EventKind Timeline::kind(std::size_t i) const {
  const std::uint32_t r = records_[i];
  return (r & kPlain) != 0 ? EventKind::kStep : others_[r >> 1].kind;
}

void Timeline::truncate(std::size_t n) {
  if (n >= records_.size()) return;
  records_.resize(n);
  while (!others_at_.empty() && others_at_.back() >= n) {
    others_at_.pop_back();
    others_.pop_back();
  }
}

std::string Timeline::packed() const {
  std::string out;
  out.reserve(records_.size() * 5);
  for (std::size_t i = 0; i < records_.size(); ++i) pack_event(out, (*this)[i]);
  return out;
}

// The band of a distance from the cursor: 0 below kBand, then one more for each doubling.
std::size_t RecentStates::stride(std::size_t at, std::size_t cursor) {
  const std::size_t d = at > cursor ? at - cursor : cursor - at;
  return kStride << (d < kBand ? 0 : std::bit_width(d / kBand));
}

bool RecentStates::wanted(std::size_t at, std::size_t cursor) {
  return at != 0 && at % stride(at, cursor) == 0;  // the initial state is always at hand
}

std::pair<const AnimatState*, std::size_t> RecentStates::nearest(std::size_t position) const {
  auto it = states_.upper_bound(position);
  if (it == states_.begin()) return {nullptr, 0};
  --it;
  return {&it->second, it->first};
}

void RecentStates::prune(std::size_t cursor) {
  for (auto it = states_.begin(); it != states_.end();)
    it = wanted(it->first, cursor) ? std::next(it) : states_.erase(it);
}

void RecentStates::truncate(std::size_t events) {
  states_.erase(states_.upper_bound(events), states_.end());
}

std::vector<std::size_t> RecentStates::missing(std::size_t cursor) const {
  std::vector<std::size_t> out;
  // Band b holds the distances [lo, hi) at a stride of kStride << b.
  for (std::size_t band = 0;; ++band) {
    const std::size_t lo = band == 0 ? 0 : kBand << (band - 1), hi = kBand << band;
    if (lo > cursor) break;
    const std::size_t stride = kStride << band;
    const std::size_t first = cursor < hi ? 0 : cursor - hi;  // positions in (first, cursor - lo]
    for (std::size_t at = (first / stride + 1) * stride; at <= cursor - lo; at += stride)
      if (!holds(at)) out.push_back(at);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace srse::viewer
