// io/replay.hpp — replay files (.srr, srse-files(5)) and the replay library API.
//
// A replay is a recording (Box2D's split): the animat's state when recording began, then every
// input that is not a function of the state — trial boundaries with their protocol settings,
// operator commands, goal assertions and removals — each with two cheap marks of the run after
// it (the generator's state and the response taken), plus the animat's whole state at seek
// points. Re-executing the inputs from the initial state must reproduce every mark and every
// stored state; the first event whose mark differs, or the first seek point whose state
// differs, is where the runs were found to diverge (Doom demos, Factorio's checksums).
//
// Recording costs about what running does: hashing or copying the whole state after every event
// would cost O(state) per step. Seek points are placed by a byte budget instead: after a seek
// point whose encoded state has B bytes, the next one comes max(kMinSeekInterval,
// ceil(B / budget)) events later (budget: kSeekBytesPerEvent bytes of stored state per event).
// So the stored states add at most `budget` bytes per event to the file (it grows linearly in
// the events), storing them costs O(budget) per event, and a seek re-executes fewer events
// than that interval from the nearest seek point at or before its target.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"

namespace srse {

enum class EventKind : std::uint8_t { kBeginTrial = 0, kStep = 1, kEndTrial = 2, kAssertGoal = 3, kRemoveGoal = 4 };
const char* event_name(EventKind k);

/// Bytes of stored state per event that seek points may take (the budget above). Storing a
/// state costs about 10 ns per encoded byte (copy, encode, checksum, write) against a step of
/// 0.2-5 us, so 2 bytes per event keep it to a tenth of a step or less (scripts/bench-record).
inline constexpr std::uint64_t kSeekBytesPerEvent = 2;
/// The fewest events between two seek points.
inline constexpr std::uint64_t kMinSeekInterval = 16;

struct ReplayEvent {
  EventKind kind = EventKind::kStep;
  TrialSpec spec;                           ///< kBeginTrial
  std::uint32_t operator_command = kNone;   ///< kStep: kNone means the model chose
  std::string sign;                         ///< goal events: the sign's text ("end" or "a&b")
  double priority = 1.0;                    ///< kAssertGoal
  // The run's marks after the event (cheap to take at every event).
  std::uint32_t response = kNone;           ///< kStep: the response taken
  std::uint16_t rng_mark = 0;               ///< the agent's generator: rng_mark(raw pcg32 state)
};

/// The generator's mark after an event: its 64-bit raw state folded to 16 bits (xor of the four
/// 16-bit words). Two bytes an event instead of eight: a divergence changes the state, and
/// misses the mark with odds of 1 in 65536 at that event; the next seek point compares the
/// whole state anyway (srse-files(5), "Replay payload").
constexpr std::uint16_t rng_mark(std::uint64_t raw) {
  return static_cast<std::uint16_t>(raw ^ (raw >> 16) ^ (raw >> 32) ^ (raw >> 48));
}

/// A stored state: the animat after `at` events, and its encoding (a Cereal archive of its
/// own), which is what the file holds; it is made once, when the state is stored.
struct SeekPoint {
  std::uint64_t at = 0;
  AnimatState state;
  std::string bytes;
  SeekPoint() = default;
  SeekPoint(std::uint64_t at, AnimatState state);  ///< encodes `state`
};

struct ReplayData {
  RunConfig run;
  AnimatState initial;
  std::string initial_bytes;  ///< its encoding; empty: made when the replay is encoded
  std::uint64_t seek_budget = kSeekBytesPerEvent;  ///< bytes of stored state per event
  std::vector<ReplayEvent> events;
  /// Seek points after 1 or more events, ascending. A completed recording ends with one after
  /// its last event.
  std::vector<SeekPoint> checkpoints;
};

/// The stored state nearest at or before `position` (events applied): the initial state or a
/// seek point, with the number of events it stands after.
std::pair<const AnimatState*, std::size_t> nearest_state(const ReplayData& data, std::size_t position);

/// Places the seek points of a growing recording by the byte budget (see the top).
class SeekSchedule {
 public:
  SeekSchedule() = default;
  /// For `data` as it is (its last seek point, or its initial state, sets the next one).
  explicit SeekSchedule(const ReplayData& data);
  /// For a recording that starts from a state of `initial_bytes` encoded bytes.
  SeekSchedule(std::uint64_t budget, std::uint64_t initial_bytes);
  /// Call after applying the `events`th event of `data`'s recording to `animat`: stores a seek
  /// point when one is due.
  void after_event(ReplayData& data, std::uint64_t events, const Animat& animat);
  /// After `data`'s events beyond its position were cut (the viewer acting in the past): the
  /// seek points beyond were dropped, and the next event gets one.
  void restart(std::size_t position) { next_ = position + 1; }
  /// The number of events after which the next seek point is due.
  std::uint64_t next() const { return next_; }
  /// Whether one is due after `events` events; if so, stored() says that it was, and its size.
  bool due(std::uint64_t events) const { return events >= next_; }
  void stored(std::uint64_t events, std::uint64_t bytes) { schedule(events, bytes); }

 private:
  void schedule(std::uint64_t at, std::uint64_t bytes);
  std::uint64_t budget_ = kSeekBytesPerEvent;
  std::uint64_t next_ = 0;
};

/// Starts a recording at `animat`'s state: its initial state (and that state's encoding).
void begin_recording(ReplayData& data, const Animat& animat);
/// Completes a recording whose animat stands after its last event: adds the final seek point
/// (so that verifying it checks the final state) unless one is there already.
void close_recording(ReplayData& data, std::uint64_t events, const Animat& animat);

/// The framed image of `data` (header fields as given; length and checksums are computed).
std::string encode_replay(const ReplayData& data, FrameHeader header);
/// The same with the events given packed (pack_event), as a recorder keeps them: `data.events`
/// is not used.
std::string encode_replay(const ReplayData& data, FrameHeader header, std::string_view packed_events,
                          std::uint64_t event_count);
/// Appends `e` as the file stores it (srse-files(5)).
void pack_event(std::string& out, const ReplayEvent& e);
/// A stored state's encoding as a delta against `base` (the initial state's): runs of bytes
/// copied from the same offset of `base` and bytes given; a file keeps whichever is shorter.
std::string state_delta(std::string_view base, std::string_view state);
/// The state's encoding back; throws FormatError for a delta that reads past `base` or is cut.
std::string apply_state_delta(std::string_view base, std::string_view delta);
/// Fills the marks of `e` from the animat after it and the decision it made.
void stamp_event(ReplayEvent& e, const Animat& animat, const Decision& decision);

/// What differs between the recording and `animat` after re-executing event `index` (which
/// made `decision`): "" if nothing, else "the RNG" or "the response" (the event's marks), or
/// at a seek point "the agent", "the world" or "the trial protocol" (its stored state).
std::string check_event(const ReplayData& data, std::size_t index, const Animat& animat,
                        const Decision& decision);
/// The same for `event`, event `index` of a recording whose events are kept elsewhere (the
/// viewer's compact timeline): `data` gives its seek points.
std::string check_event(const ReplayData& data, const ReplayEvent& event, std::size_t index,
                        const Animat& animat, const Decision& decision);

/// Decodes a replay image; throws FormatError naming what failed. `header` receives the frame.
ReplayData decode_replay(std::string_view image, FrameHeader* header = nullptr);

/// Records a run as it happens: construct it with the animat's state at the start, call
/// apply() for every input instead of calling the animat directly, then image() or write().
///
/// Recording to a file streams it: the events go to the file's temporary as they come (through
/// a buffer of kStreamChunk bytes), the seek points, which the file stores after every event, to
/// a scratch file beside it; write() appends those, fills in the counts, lengths and checksums
/// (reading the events back once to checksum them) and renames the file into place. So the
/// memory a recording takes does not grow with its events, and the file is byte for byte the
/// one encode_replay() makes of the same recording.
class ReplayRecorder {
 public:
  /// Bytes buffered before they are written.
  static constexpr std::size_t kStreamChunk = 64 * 1024;
  /// In memory, for image(). `seek_budget`: bytes of stored state per event (the tests give
  /// more for denser seek points).
  ReplayRecorder(RunConfig run, const Animat& animat,
                 std::uint64_t seek_budget = kSeekBytesPerEvent);
  /// Streamed to `path` (written and renamed into place by write(); removed if never written).
  /// Throws std::runtime_error "<path>: <what>: <why>" when it cannot be written, here or later.
  ReplayRecorder(RunConfig run, const Animat& animat, const std::filesystem::path& path,
                 std::uint64_t seek_budget = kSeekBytesPerEvent);
  ~ReplayRecorder();
  /// Applies `event` to `animat` (as a replay would) and records it with its marks.
  Decision apply(Animat& animat, const ReplayEvent& event);
  std::size_t size() const { return count_; }
  /// Bytes recorded and not yet written: streamed, below about two kStreamChunk whatever the
  /// length of the recording; in memory, everything.
  std::size_t buffered() const { return events_.size() + seeks_.size(); }
  /// Closes the recording at `animat`, which must stand after the last event, and returns the
  /// framed file image (in memory) or completes the file (streamed). Either, once.
  std::string image(const Animat& animat);
  void write(const Animat& animat);

 private:
  struct File;
  void close(const Animat& animat);
  void store_seek_point(const Animat& animat);
  void spill();

  FrameHeader header_;
  std::string initial_bytes_;  // the initial state's encoding, which seek points are deltas to
  std::string head_;           // the payload's bytes before the event count
  std::string events_;         // packed events not yet written (in memory: all of them)
  std::string seeks_;          // seek point records not yet written, likewise
  std::uint64_t count_ = 0, event_bytes_ = 0, seek_count_ = 0, last_seek_ = 0;
  SeekSchedule schedule_;
  std::unique_ptr<File> file_;  // streamed: the file's temporary and the seek points' scratch
  bool closed_ = false;
};

/// Applies one replay input to an animat (the one place that knows what each input means).
Decision apply_event(Animat& animat, const ReplayEvent& event);

/// Where a re-execution first differed from the recording.
struct Divergence {
  std::size_t event = 0;      ///< 0-based index of the event
  std::uint64_t step = 0;     ///< the agent's step number after it
  std::string what;           ///< as check_event() names it, or the re-executed run failing
};

/// Opens a replay, steps through it, seeks, and reads the state at any event.
class ReplayPlayer {
 public:
  /// Reads and checks the file, loads the plugin and world (checking name, version and world
  /// hash), and restores the initial state. Errors are FormatError "<path>: <what>: <why>".
  /// `world_override`, if not empty, is the world file to use instead of the stored path.
  static std::unique_ptr<ReplayPlayer> open(const std::filesystem::path& path,
                                            const std::filesystem::path& world_override = {});
  ReplayPlayer(ReplayData data, FrameHeader header,
               const std::filesystem::path& world_override = {});

  std::size_t size() const { return data_.events.size(); }   ///< events recorded
  std::size_t position() const { return position_; }         ///< events applied so far
  const ReplayEvent& event(std::size_t i) const { return data_.events.at(i); }
  /// Applies the next event; returns what differs from the recording, if anything.
  std::optional<Divergence> step_forward();
  /// Moves to `position` (events applied): from the nearest seek point at or before it.
  void seek(std::size_t position);
  /// Re-executes from the start; the first divergence, or none.
  std::optional<Divergence> verify();
  const Animat& animat() const { return *animat_; }
  Animat& animat() { return *animat_; }
  const ReplayData& data() const { return data_; }
  const FrameHeader& header() const { return header_; }

 private:
  void restore(const AnimatState& state, std::size_t position);
  ReplayData data_;
  FrameHeader header_;
  std::unique_ptr<Animat> animat_;
  std::size_t position_ = 0;
};

}  // namespace srse
