#include "viewer/session.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "io/atomic_file.hpp"
#include "run/plugin_loader.hpp"
#include "run/world_calls.hpp"

namespace srse::viewer {

namespace {

// The animat of the session file `file` in `world` (or the world file it names); errors name
// the file (restore_animat says when a missing world file can be given with --world).
std::unique_ptr<Animat> open_animat(const Checkpoint& c, const std::filesystem::path& file,
                                    const std::filesystem::path& world) {
  try {
    return restore_animat(c, world);
  } catch (const FormatError& e) {
    throw FormatError(file.string() + ": " + e.what());
  }
}

std::string number(std::uint64_t n) { return std::to_string(n); }

// "step 1733" for an agent that has perceived `perceptions` times, "the start" before any.
std::string step_of(std::uint64_t perceptions) {
  return perceptions == 0 ? "the start" : "step " + number(perceptions - 1);
}

}  // namespace

std::unique_ptr<Session> Session::live(const RunConfig& run, const Params& params) {
  auto s = std::unique_ptr<Session>(new Session());
  s->animat_ = std::make_unique<Animat>(WorldSource::open(run.world_file, run.plugin), run.world_params,
                                        params, run.seed);
  s->data_.run = run;
  s->data_.run.plugin = s->animat_->world().info().name;
  s->start_live();
  return s;
}

std::unique_ptr<Session> Session::recorded(const std::filesystem::path& srr,
                                           const std::filesystem::path& world) {
  auto s = std::unique_ptr<Session>(new Session());
  try {
    s->viewed_ = srr;
    s->data_ = decode_replay(read_frame_file(srr, kReplayMagic), &s->header_);
  } catch (const FormatError& e) {
    throw FormatError(srr.string() + ": " + e.what());
  }
  s->events_ = Timeline(s->data_.events);
  s->data_.events = {};  // the timeline has them
  s->animat_ = open_animat(Checkpoint{s->header_, s->data_.run, s->data_.initial}, srr, world);
  if (!world.empty()) s->data_.run.world_file = world.string();  // what w writes and hashes
  return s;
}

std::unique_ptr<Session> Session::from_checkpoint(const std::filesystem::path& srck,
                                                  const std::filesystem::path& world) {
  auto s = std::unique_ptr<Session>(new Session());
  s->viewed_ = srck;
  const Checkpoint c = read_checkpoint(srck);
  s->animat_ = open_animat(c, srck, world);
  s->data_.run = c.run;
  if (!world.empty()) s->data_.run.world_file = world.string();
  s->start_live();
  return s;
}

void Session::start_live() {
  begin_recording(data_, *animat_);
  seeks_ = SeekSchedule(data_);  // the recorder's budget: recording costs what running does
  live_ = true;
}

std::optional<Step> Session::step() const {
  const Step perceptions = animat_->agent().step();
  if (perceptions == 0) return std::nullopt;
  return perceptions - 1;
}

std::optional<ReplayEvent> Session::last_event() const {
  if (position_ == 0) return std::nullopt;
  return events_[position_ - 1];
}

void Session::apply(const ReplayEvent& e) {
  std::vector<SignId> before;
  for (const Goal& g : animat_->agent().goals().goals()) before.push_back(g.sign);
  last_ = apply_event(*animat_, e);
  satisfied_.clear();
  // Only perceiving satisfies a goal (its sign became active), and only a step or the start of
  // a trial perceives: a goal that a remove-goal event (x) or the end of a trial withdrew left
  // the list unsatisfied, even when its sign happens to be active.
  if (e.kind != EventKind::kStep && e.kind != EventKind::kBeginTrial) return;
  const Agent& a = animat_->agent();
  for (SignId s : before) {
    bool still = false;
    for (const Goal& g : a.goals().goals()) still = still || g.sign == s;
    if (!still && std::binary_search(a.active_signs().begin(), a.active_signs().end(), s))
      satisfied_.push_back(s);
  }
}

bool Session::apply_or_stop(const ReplayEvent& e) {
  try {
    apply(e);
    return true;
  } catch (const std::exception& ex) {
    // The event may have stopped half way (the agent decided, the world threw): rebuild the
    // state before it from the nearest stored one, so the viewer shows a consistent animat.
    failure_ = ex.what();
    const auto [from, at] = nearest(position_);
    const std::size_t target = position_;
    animat_->restore(*from);
    for (position_ = at; position_ < target; ++position_) apply(events_[position_]);
    message_ = "the run cannot go on: " + failure_;
    return false;
  }
}

void Session::keep_state(std::size_t cursor) {
  if (!RecentStates::wanted(position_, cursor) || recent_.holds(position_)) return;
  recent_.keep(position_, animat_->copy_state());
  recent_.prune(cursor);
}

void Session::apply_next(std::size_t cursor) {
  apply(events_[position_]);
  ++position_;
  keep_state(cursor);
}

std::pair<const AnimatState*, std::size_t> Session::nearest(std::size_t position) const {
  const auto stored = nearest_state(data_, position);
  const auto kept = recent_.nearest(position);
  return kept.first != nullptr && kept.second > stored.second ? kept : stored;
}

bool Session::advance_to(std::size_t target, std::size_t cursor, std::size_t budget,
                         std::size_t& spent) {
  // Landing by applying the last event (not by restoring the state after it) notes what that
  // event decided and satisfied, which the viewer shows.
  const auto [from, at] = nearest(target == 0 ? 0 : target - 1);
  if (!(position_ <= target && position_ >= at)) {
    animat_->restore(*from);
    position_ = at;
    last_ = {};
    satisfied_.clear();
  }
  for (; position_ < target; ++spent) {
    if (spent >= budget) return false;
    apply_next(cursor);
  }
  keep_state(cursor);  // already there: kept, if wanted, all the same
  return true;
}

bool Session::seek_to(std::size_t position, std::size_t max_events) {
  const std::size_t target = std::min(position, size());
  std::size_t spent = 0;
  // First the states the cache wants with the cursor at the target and lacks, each made again
  // from the stored state before it when that is near (the cursor came nearer, into a denser
  // band); one whose neighbour is gone too is left for later, when the ones below it are there.
  for (std::size_t m : recent_.missing(target)) {
    const auto [from, at] = nearest(m);
    const std::size_t start = position_ <= m && position_ >= at ? position_ : at;
    if (m - start > 2 * RecentStates::stride(m, target)) continue;
    if (!advance_to(m, target, max_events, spent)) return false;
  }
  if (!advance_to(target, target, max_events, spent)) return false;
  recent_.prune(target);
  message_.clear();
  return true;
}

void Session::seek(std::size_t position) { seek_to(position, std::numeric_limits<std::size_t>::max()); }

bool Session::back() {
  if (position_ == 0) {
    message_ = "at the start: there is nothing to step back to";
    return false;
  }
  seek(position_ - 1);
  return true;
}

bool Session::apply_new(ReplayEvent e) {
  if (!live_) {
    message_ = kRecordedIsFixed;
    return false;
  }
  const std::size_t discarded = size() - position_;
  if (discarded > 0) {  // acting in the past discards the recorded future
    events_.truncate(position_);
    while (!data_.checkpoints.empty() && data_.checkpoints.back().at > position_)
      data_.checkpoints.pop_back();
    recent_.truncate(position_);
    seeks_.restart(position_);
  }
  if (!apply_or_stop(e)) return false;
  stamp_event(e, *animat_, last_);
  events_.push_back(e);
  position_ = size();
  seeks_.after_event(data_, size(), *animat_);
  keep_state(position_);
  if (discarded > 0)
    message_ = "discarded the " + number(discarded) + " event" + (discarded == 1 ? "" : "s") +
               " after event " + number(position_ - 1);
  else if (e.kind == EventKind::kEndTrial)
    message_ = trial_ended();
  return true;
}

std::string Session::trial_ended() const {
  const Animat& a = *animat_;
  const TrialResult& r = a.trial_result();
  const WorldInfo& info = a.world().info();
  const std::string end = info.end_token < info.tokens.size() ? info.tokens[info.end_token] : "";
  std::string m = "trial " + number(r.trial);
  if (r.reached_end) m += " ended at the end" + (end.empty() || end == "end" ? "" : " (" + end + ")");
  else m += " stopped at its step cap, short of the end";
  m += " after " + number(r.steps) + " step" + (r.steps == 1 ? "" : "s");
  // The world's own counts for the trial (the T-maze's errors, the robot's time and bumps).
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  try {
    animat_->calls().counters(counters, a.agent().step());
  } catch (const std::exception&) {
    counters.clear();  // the trial's end is said without them
  }
  std::string counts;
  for (const auto& [name, value] : counters) counts += (counts.empty() ? "" : ", ") + name + " " + number(value);
  return counts.empty() ? m : m + " (" + counts + ")";
}

std::string Session::blocked() const {
  if (position_ < size()) return "";
  if (!failure_.empty()) return "the run cannot go on: " + failure_;
  if (!live_) return "the end of the recording (" + number(size()) + " events)";
  if (!animat_->in_trial())
    return animat_->trials_done() < data_.run.trials
               ? ""
               : "the run is over: trial " + number(data_.run.trials) + " of " +
                     number(data_.run.trials) + " has ended";
  if (!animat_->trial_over() && control_ == Control::kOperator) {
    const std::size_t n = std::min<std::size_t>(animat_->world().info().responses.size(), 9);
    return "the operator has control: choose a response (1-" + number(n) + "), or o to hand it back";
  }
  return "";
}

std::vector<ResponseId> Session::available() const {
  std::vector<ResponseId> out;
  if (!animat_->in_trial() || animat_->trial_over()) return out;
  animat_->calls().legal_responses(out, animat_->agent().step());
  return out;
}

Next Session::next() const {
  Next n;
  const Animat& a = *animat_;
  std::optional<ResponseId> command;
  try {
    if (position_ < size()) {  // the timeline's own next event: a recording, or a live run's past
      const ReplayEvent e = n.event = events_[position_];
      n.recorded = true;
      n.what = e.kind == EventKind::kBeginTrial ? Next::What::kBeginTrial
               : e.kind == EventKind::kEndTrial ? Next::What::kEndTrial
               : e.kind == EventKind::kStep     ? Next::What::kStep
                                                : Next::What::kGoalEvent;
      if (e.operator_command != kNone) command = e.operator_command;
    } else if (!live_ || !failure_.empty()) {
      return n;
    } else if (!a.in_trial()) {
      if (a.trials_done() < data_.run.trials) n.what = Next::What::kBeginTrial;
      return n;
    } else {
      n.what = a.trial_over() ? Next::What::kEndTrial : Next::What::kStep;
    }
    if (n.what != Next::What::kStep) return n;
    n.available = available();
    if (!n.recorded && control_ == Control::kOperator) {
      n.decision.mode = Mode::kOperator;  // the operator has yet to choose
      return n;
    }
    n.decision = a.agent().next_decision(command, n.available);
  } catch (const std::exception& e) {
    n.error = e.what();
    return n;
  }
  const Agent& agent = a.agent();
  for (SignId s1 : agent.active_signs())
    for (const OutArc& arc : agent.hypotheses().activated_by(s1, n.decision.response))
      n.predictions.push_back(arc.id);
  return n;
}

bool Session::forward() {
  message_ = blocked();
  if (!message_.empty()) return false;
  if (position_ < size()) {
    const ReplayEvent e = events_[position_];
    if (!apply_or_stop(e)) return false;
    ++position_;
    keep_state(position_);
    if (!live_ && !check_event(data_, e, position_ - 1, *animat_, last_).empty())
      message_ = "this step differs from the recording";
    else if (e.kind == EventKind::kEndTrial)
      message_ = trial_ended();
    return true;
  }
  ReplayEvent e;  // live, at the newest event: the trial protocol's next event, or a step
  if (!animat_->in_trial()) {
    const std::uint64_t t = animat_->trials_done() + 1;
    e.kind = EventKind::kBeginTrial;
    e.spec = trial_spec(data_.run, t);
  } else if (animat_->trial_over()) {
    e.kind = EventKind::kEndTrial;
  }
  return apply_new(std::move(e));
}

void Session::next_trial() {
  while (forward())
    if (events_.kind(position_ - 1) == EventKind::kEndTrial) break;
}

bool Session::seek_step(Step step, std::size_t max_events) {
  const Step want = step + 1;  // perceptions the agent has made once it is at `step`
  if (animat_->agent().step() > want) {
    // Back: to the latest stored state before the step (kept, a seek point, or the start),
    // restored as it is; the events after it are applied below, a chunk a call.
    std::size_t at = 0;
    const AnimatState* from = &data_.initial;
    for (const SeekPoint& c : data_.checkpoints)
      if (c.state.agent.step() < want) at = c.at, from = &c.state;
    for (const auto& [kept, state] : recent_.states())
      if (kept > at && kept <= position_ && state.agent.step() < want) at = kept, from = &state;
    animat_->restore(*from);
    position_ = at;
    last_ = {};
    satisfied_.clear();
    if (at == 0 && data_.initial.agent.step() >= want) {
      message_ = "the timeline begins at " + step_of(data_.initial.agent.step());
      return true;
    }
  }
  for (std::size_t i = 0; i < max_events && animat_->agent().step() < want; ++i)
    if (!forward()) return true;  // message() says why
  return animat_->agent().step() >= want;
}

bool Session::operator_step(ResponseId r) {
  const std::size_t n = animat_->world().info().responses.size();
  if (r >= n) {
    message_ = "no response " + number(r + 1) + ": this world has " + number(n) + " (1-" +
               number(std::min<std::size_t>(n, 9)) + ")";
    return false;
  }
  if (!animat_->in_trial() || animat_->trial_over()) return forward();
  ReplayEvent e;
  e.operator_command = r;
  return apply_new(std::move(e));
}

bool Session::assert_goal(const std::string& sign, double priority) {
  ReplayEvent e;
  e.kind = EventKind::kAssertGoal;
  e.sign = sign;
  e.priority = priority;
  return apply_new(std::move(e));
}

bool Session::remove_goal(const std::string& sign) {
  ReplayEvent e;
  e.kind = EventKind::kRemoveGoal;
  e.sign = sign;
  return apply_new(std::move(e));
}

std::string Session::origin() const {
  if (viewed_.empty()) return "";
  const std::string file = viewed_.filename().string();
  const AnimatState& s = data_.initial;
  if (!live_) {
    // A recording begins where its run began recording: at the start, or after the trials run
    // before --record-from-trial, whose events it does not hold.
    const std::string events = " (" + number(size()) + " event" + (size() == 1 ? "" : "s") + ")";
    if (s.agent.step() == 0) return file + ": recorded from the start of its run" + events;
    if (s.in_trial)
      return file + ": recorded from " + step_of(s.agent.step()) + ", in trial " + number(s.trials_done + 1) + events;
    return file + ": recorded from " + step_of(s.agent.step()) + ", after " + number(s.trials_done) +
           " unrecorded trial" + (s.trials_done == 1 ? "" : "s") + events;
  }
  std::string where = s.in_trial ? "in trial " + number(s.trials_done + 1) : "after trial " + number(s.trials_done);
  if (s.agent.step() == 0) where = "at the start";
  return file + ": checkpoint of a run of seed " + number(s.seed) + ", " + where + " (" + step_of(s.agent.step()) +
         "); live from there";
}

void Session::check_output(const std::filesystem::path& path) const {
  FileRoles roles;
  roles.input("the viewed file", viewed_);
  roles.input("the world file", data_.run.world_file);
  for (const auto& [label, file] : protected_) roles.input(label, file);
  roles.output("the file to write", path);
  roles.check();
}

void Session::write_replay(const std::filesystem::path& path) {
  check_output(path);
  // At the newest event the recording ends with a seek point, so that verifying it checks the
  // final state; written from the past, it is checked up to its last seek point.
  if (position_ == size()) close_recording(data_, size(), *animat_);
  write_file_atomically(path, encode_replay(data_, header_for(*animat_), events_.packed(), size()));
}

void Session::write_checkpoint(const std::filesystem::path& path) const {
  check_output(path);
  write_file_atomically(path, encode_checkpoint(data_.run, *animat_));
}

}  // namespace srse::viewer
