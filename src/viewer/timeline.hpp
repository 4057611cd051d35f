// viewer/timeline.hpp — what a session keeps of its run: the events, compactly, and animat
// states near the cursor, so that stepping back re-applies few events.
//
// A live session records every event it runs; a long seek runs a million events a second. A
// vector of whole ReplayEvents (112 bytes each) grew by doubling, so passing 2^21 events meant
// allocating half a gigabyte and moving every event while the seek stood still. The Timeline
// keeps a step the model chose in 4 bytes, anything else whole aside (a few per trial), both
// in std::deque blocks: growing never moves what is stored.
//
// RecentStates keeps snapshots at positions that thin out with the distance from the cursor:
// every kStride events within kBand events of it, then twice as far apart for each doubling of
// the distance. About kBand / kStride + log2(events / kBand) * kBand / (2 kStride) states, so
// a step back re-applies fewer than kStride events (plus, when the cursor crosses into a
// thinner band, one state made again from its neighbour there).
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "io/replay.hpp"

namespace srse::viewer {

class Timeline {
 public:
  Timeline() = default;
  explicit Timeline(const std::vector<ReplayEvent>& events);

  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }
  /// Event i as recorded (0-based).
  ReplayEvent operator[](std::size_t i) const;
  EventKind kind(std::size_t i) const;
  void push_back(const ReplayEvent& e);
  /// Keeps the first n events.
  void truncate(std::size_t n);
  /// The events as a replay file stores them (pack_event), for encode_replay.
  std::string packed() const;

 private:
  // A record is a plain step — the model's choice, response < 2^15 — when bit 0 is set: the
  // response in bits 1-15, the generator's mark in bits 16-31. Otherwise it is twice the index
  // of the event in others_.
  static constexpr std::uint32_t kPlain = 1, kMaxPlainResponse = 0x7fff;
  std::deque<std::uint32_t> records_;
  std::deque<ReplayEvent> others_;
  std::deque<std::size_t> others_at_;  // the position of each of others_ in records_
};

class RecentStates {
 public:
  static constexpr std::size_t kStride = 128;  ///< events between states next to the cursor
  static constexpr std::size_t kBand = 2048;   ///< how far from the cursor they are that close

  /// The spacing of the states kept at `at` with the cursor at `cursor`.
  static std::size_t stride(std::size_t at, std::size_t cursor);
  /// Whether the state after `at` events is one to keep with the cursor at `cursor`.
  static bool wanted(std::size_t at, std::size_t cursor);
  bool holds(std::size_t at) const { return states_.count(at) != 0; }
  /// The kept state nearest at or before `position`, or {nullptr, 0}.
  std::pair<const AnimatState*, std::size_t> nearest(std::size_t position) const;
  void keep(std::size_t at, AnimatState state) { states_[at] = std::move(state); }
  /// Drops the states not wanted with the cursor at `cursor`.
  void prune(std::size_t cursor);
  /// Drops the states after `events` events (the timeline was cut there).
  void truncate(std::size_t events);
  /// The wanted positions in (0, cursor] that are not kept, ascending.
  std::vector<std::size_t> missing(std::size_t cursor) const;
  std::size_t size() const { return states_.size(); }
  const std::map<std::size_t, AnimatState>& states() const { return states_; }

 private:
  std::map<std::size_t, AnimatState> states_;
};

}  // namespace srse::viewer
