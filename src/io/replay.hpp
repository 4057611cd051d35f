// io/replay.hpp — replay files (.srr, srse-files(5)) and the replay library API.
//
// A replay is a recording (Box2D's split): the animat's state when recording began, then every
// input that is not a function of the state — trial boundaries with their protocol settings,
// operator commands, goal assertions and removals — each followed by the hashes the run had
// after it (agent, RNG, world, whole animat), plus a full checkpoint every K events for
// seeking. Re-executing the inputs from the initial state must reproduce every hash; the first
// event whose hashes differ is where the runs diverged (Doom demos, Factorio's checksums).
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

struct ReplayEvent {
  EventKind kind = EventKind::kStep;
  TrialSpec spec;                           ///< kBeginTrial
  std::uint32_t operator_command = kNone;   ///< kStep: kNone means the model chose
  std::string sign;                         ///< goal events: the sign's text ("end" or "a&b")
  double priority = 1.0;                    ///< kAssertGoal
  // The run's identity after the event.
  std::uint64_t agent_hash = 0, rng_state = 0, world_hash = 0, animat_hash = 0;
};

struct ReplayData {
  RunConfig run;
  AnimatState initial;
  std::uint64_t checkpoint_every = 100;  ///< events between the seeking checkpoints
  std::vector<ReplayEvent> events;
  /// (number of events applied, the state then), ascending.
  std::vector<std::pair<std::uint64_t, AnimatState>> checkpoints;
};

/// The stored state nearest at or before `position` (events applied): the initial state or a
/// seeking checkpoint, with the number of events it stands after.
std::pair<const AnimatState*, std::size_t> nearest_state(const ReplayData& data, std::size_t position);

/// The framed image of `data` (header fields as given; length and checksums are computed).
std::string encode_replay(const ReplayData& data, FrameHeader header);
/// Fills the four hashes of `e` from the animat's state after it.
void stamp_event(ReplayEvent& e, const Animat& animat);

/// Decodes a replay image; throws FormatError naming what failed. `header` receives the frame.
ReplayData decode_replay(std::string_view image, FrameHeader* header = nullptr);

/// Records a run as it happens: construct it with the animat's state at the start, call
/// apply() for every input instead of calling the animat directly, then write().
class ReplayRecorder {
 public:
  ReplayRecorder(RunConfig run, const Animat& animat, std::uint64_t checkpoint_every = 100);
  /// Applies `event` to `animat` (as a replay would) and records it with the hashes after it.
  Decision apply(Animat& animat, ReplayEvent event);
  std::size_t size() const { return data_.events.size(); }
  /// The framed file image, and the same written atomically.
  std::string image(const Animat& animat) const;
  void write(const std::filesystem::path& path, const Animat& animat) const;

 private:
  ReplayData data_;
};

/// Applies one replay input to an animat (the one place that knows what each input means).
Decision apply_event(Animat& animat, const ReplayEvent& event);

/// Where a re-execution first differed from the recording.
struct Divergence {
  std::size_t event = 0;      ///< 0-based index of the event
  std::uint64_t step = 0;     ///< the agent's step number after it
  std::string what;           ///< "the RNG", "the agent", "the world", "the trial protocol"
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
  /// Moves to `position` (events applied): from the nearest checkpoint at or before it.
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
