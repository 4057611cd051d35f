// viewer/session.hpp — what the viewer steps through: a timeline of replay events over one
// animat, live or recorded (no curses here; the headless tests drive it directly).
//
// A live session generates the next event when it steps past the end (the trial protocol's
// begin/step/end, or the operator's command) and records it; a recorded session (.srr) only
// replays. Stepping back is a seek: restore the nearest stored state at or before the target
// (a state kept near the cursor, a seek point of the recording, or the initial state) and
// re-apply the events — so back works the same for live and recorded runs. Taking an
// operator action while not at the end discards the events after the current position (the
// viewer asks first).
//
// Steps are numbered as the agent numbers them (its traces, the due steps of predictions, the
// creation step of hypotheses): step n is the n-th perception and the response that follows
// it, and the start of each trial perceives too. So a trial of 274 steps (responses) spans
// 275 step numbers, and step() is the number of the newest trace row.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "io/replay.hpp"
#include "viewer/timeline.hpp"

namespace srse::viewer {

enum class Control { kModel, kOperator };

/// Why an operator action on a recorded session does nothing.
inline constexpr const char* kRecordedIsFixed =
    "a recorded run cannot be changed (view it live from a checkpoint instead)";

/// What the next event is: for a step, the response the animat takes and why, with the
/// predictions it makes.
struct Next {
  enum class What { kNothing, kBeginTrial, kStep, kEndTrial, kGoalEvent };
  What what = What::kNothing;
  /// kStep: the response and how it is chosen (Agent::next_decision, or the recorded event);
  /// response kNone with mode kOperator while the operator has yet to choose.
  Decision decision;
  bool recorded = false;  ///< the event is the timeline's (ahead of the position), not new
  ReplayEvent event;      ///< recorded: the event itself
  std::vector<ResponseId> available;      ///< kStep: the world's available responses now
  std::vector<HypothesisId> predictions;  ///< kStep with a response: those that will predict
  std::string error;                      ///< the world could not say (a plugin error)
};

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
  std::size_t size() const { return events_.size(); }
  /// The step the animat is at (see the top): its newest perception's number, whose response
  /// comes next; nullopt before its first perception.
  std::optional<Step> step() const;
  /// The event that led to the position (nullopt at the start).
  std::optional<ReplayEvent> last_event() const;
  const Decision& last_decision() const { return last_; }
  /// Goals the last event satisfied: a step or the start of a trial perceived their sign, so
  /// they left the goal list (a goal removed by x was not satisfied).
  const std::vector<SignId>& satisfied_now() const { return satisfied_; }
  /// Why forward() cannot go on now ("" when it can): the end of the recording or of the run,
  /// or the operator holding control.
  std::string blocked() const;
  /// What the next event is and, for a step, which response follows and why. Asking changes
  /// nothing (Agent::next_decision draws on a copy of the generator).
  Next next() const;
  /// The world's available responses now (its mask); empty when no step is next.
  std::vector<ResponseId> available() const;

  /// One event forward (live: generating it at the end). False if nothing more can happen,
  /// and message() says why (the end of the recording or of the run, operator control).
  bool forward();
  /// One event back (a seek, done at once). False at the start (and message() says so).
  bool back();
  /// Moves to `position` (events applied) at once.
  void seek(std::size_t position);
  /// Towards `position`, re-applying at most `max_events` events a call (those that remake a
  /// kept state included), so that a long seek can show progress and be cancelled: the
  /// position is then wherever the work has got to. True when there.
  bool seek_to(std::size_t position, std::size_t max_events);
  /// Forward to the end of the current trial (or as far as the run goes).
  void next_trial();
  /// Towards the first event after which the animat is at step `step` or later (live runs go
  /// on running the model to get there; recorded runs stop at their end), at most
  /// `max_events` events a call. True when done: there, or stopped (message() says why).
  bool seek_step(Step step, std::size_t max_events);

  Control control() const { return control_; }
  void set_control(Control c) { control_ = c; }
  /// The events an operator action now would discard: those after the position (live).
  std::size_t future() const { return live_ ? size() - position_ : 0; }
  /// Operator: take response r now (live only; discards any events after the position).
  bool operator_step(ResponseId r);
  /// Operator: assert or remove a goal (sign text as in goal_sign) — recorded as events.
  bool assert_goal(const std::string& sign, double priority);
  bool remove_goal(const std::string& sign);

  /// The file viewed (a .srr or .srck), empty for a live world.
  const std::filesystem::path& viewed() const { return viewed_; }
  /// Where the viewed run comes from, in a line: what the file is, where its timeline begins
  /// and why there; "" for a new live run.
  std::string origin() const;
  /// The animat's state where the timeline begins.
  const AnimatState& initial() const { return data_.initial; }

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
  /// The states kept near the cursor (for tests).
  const RecentStates& recent_states() const { return recent_; }

 private:
  Session() = default;
  void start_live();  // the timeline starts at the animat as it is, and grows as it runs
  bool apply_new(ReplayEvent e);  // live: truncate, apply, record
  void apply(const ReplayEvent& e);  // applies one event, noting decisions and satisfied goals
  // Applies the event at the position and moves past it, keeping its state if the cache wants
  // it with the cursor at `cursor`.
  void apply_next(std::size_t cursor);
  void keep_state(std::size_t cursor);
  // The stored state nearest at or before `position`: kept, a seek point or the initial one.
  std::pair<const AnimatState*, std::size_t> nearest(std::size_t position) const;
  // Makes the animat's state the one after `position` events, at most `budget` events applied
  // (`spent` counts them); false if the budget ran out first.
  bool advance_to(std::size_t position, std::size_t cursor, std::size_t budget, std::size_t& spent);
  std::string trial_ended() const;  // the message after an end-of-trial event
  // apply(), or, when the event throws (a plugin error), the state before it restored, the
  // failure noted (nothing goes past this event again) and false.
  bool apply_or_stop(const ReplayEvent& e);
  void check_output(const std::filesystem::path& path) const;  // never onto what is viewed

  bool live_ = false;
  std::filesystem::path viewed_;  // the .srr or .srck opened, empty for a live world
  ReplayData data_;  // the run, initial state and seek points; its events are in events_
  Timeline events_;
  RecentStates recent_;
  SeekSchedule seeks_;  // live: where the timeline's next stored state goes
  FrameHeader header_;
  std::unique_ptr<Animat> animat_;
  std::size_t position_ = 0;
  Decision last_;
  std::vector<SignId> satisfied_;
  Control control_ = Control::kModel;
  std::string message_;
  std::string failure_;  // why the run cannot go past its newest event (a plugin failed there)
  std::vector<std::pair<std::string, std::filesystem::path>> protected_;
};

}  // namespace srse::viewer
