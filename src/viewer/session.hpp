// viewer/session.hpp — what the viewer steps through: a timeline of replay events over one
// animat, live or recorded (no curses here; the headless tests drive it directly).
//
// A live session generates the next event when it steps past the end (the trial protocol's
// begin/step/end, or the operator's command) and records it; a recorded session (.srr) only
// replays. Stepping back is a seek: restore the nearest stored state at or before the target
// and re-apply the events — so back works the same for live and recorded runs. Taking an
// operator action while not at the end discards the events after the current position.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "io/replay.hpp"

namespace srse::viewer {

enum class Control { kModel, kOperator };

/// Why an operator action on a recorded session does nothing.
inline constexpr const char* kRecordedIsFixed =
    "a recorded run cannot be changed (view it live from a checkpoint instead)";

class Session {
 public:
  /// A live session: a new animat in `run.world_file` (seed, goal, trials from `run`).
  static std::unique_ptr<Session> live(const RunConfig& run, const Params& params);
  /// A recorded session from a replay file; `world`, if given, replaces the world file it names
  /// (which must still have the same hash).
  static std::unique_ptr<Session> recorded(const std::filesystem::path& srr,
                                           const std::filesystem::path& world = {});
  /// A live session continuing from a checkpoint file (`world` as for recorded()).
  static std::unique_ptr<Session> from_checkpoint(const std::filesystem::path& srck,
                                                  const std::filesystem::path& world = {});

  bool is_live() const { return live_; }
  const Animat& animat() const { return *animat_; }
  std::size_t position() const { return position_; }
  std::size_t size() const { return data_.events.size(); }
  const ReplayEvent* last_event() const {
    return position_ == 0 ? nullptr : &data_.events[position_ - 1];
  }
  const Decision& last_decision() const { return last_; }
  /// Goals the last event satisfied: a step or the start of a trial perceived their sign, so
  /// they left the goal list (a goal removed by x was not satisfied).
  const std::vector<SignId>& satisfied_now() const { return satisfied_; }
  /// Why forward() cannot go on now ("" when it can): the end of the recording or of the run,
  /// or the operator holding control.
  std::string blocked() const;

  /// One event forward (live: generating it at the end). False if nothing more can happen,
  /// and message() says why (the end of the recording or of the run, operator control).
  bool forward();
  /// One event back (a seek). False at the start (and message() says so).
  bool back();
  void seek(std::size_t position);
  /// Forward to the end of the current trial (or as far as the run goes).
  void next_trial();
  /// Towards the first event after which the agent's step counter is at least `step` (live
  /// runs go on running the model to get there; recorded runs stop at their end), at most
  /// `max_events` events forward a call, so that a long seek can show progress and be
  /// cancelled. True when done: there, or stopped (message() says why).
  bool seek_step(Step step, std::size_t max_events);

  Control control() const { return control_; }
  void set_control(Control c) { control_ = c; }
  /// Operator: take response r now (live only; discards any events after the position).
  bool operator_step(ResponseId r);
  /// Operator: assert or remove a goal (sign text as in goal_sign) — recorded as events.
  bool assert_goal(const std::string& sign, double priority);
  bool remove_goal(const std::string& sign);

  /// Writes the session so far as a replay (.srr), or the current state as a checkpoint.
  void write_replay(const std::filesystem::path& path);
  void write_checkpoint(const std::filesystem::path& path) const;
  const RunConfig& run() const { return data_.run; }
  /// A file the viewer's w and c must never write over (besides the viewed file and its world):
  /// the key script, the screen dump, a plugin given by path.
  void protect(std::string label, std::filesystem::path path) {
    if (!path.empty()) protected_.emplace_back(std::move(label), std::move(path));
  }
  const std::string& message() const { return message_; }
  void set_message(std::string m) { message_ = std::move(m); }

 private:
  Session() = default;
  void start_live();  // the timeline starts at the animat as it is, and grows as it runs
  bool apply_new(ReplayEvent e);  // live: truncate, apply, record
  void apply(const ReplayEvent& e);  // applies one event, noting decisions and satisfied goals
  void restore_to(std::size_t position);
  // apply(), or, when the event throws (a plugin error), the state before it restored, the
  // failure noted (nothing goes past this event again) and false.
  bool apply_or_stop(const ReplayEvent& e);
  void check_output(const std::filesystem::path& path) const;  // never onto what is viewed

  bool live_ = false;
  std::filesystem::path viewed_;  // the .srr or .srck opened, empty for a live world
  ReplayData data_;
  SeekSchedule seeks_;  // live: where the timeline's next stored state goes
  FrameHeader header_;
  std::unique_ptr<Animat> animat_;
  std::size_t position_ = 0;
  Decision last_;
  std::vector<SignId> satisfied_;
  Control control_ = Control::kModel;
  std::string message_;
  std::string failure_;
  std::vector<std::pair<std::string, std::filesystem::path>> protected_;  // why the run cannot go past its newest event (a plugin failed there)
};

}  // namespace srse::viewer
