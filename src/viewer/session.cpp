#include "viewer/session.hpp"

#include <algorithm>

#include "io/atomic_file.hpp"
#include "run/plugin_loader.hpp"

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
}  // namespace

std::unique_ptr<Session> Session::live(const RunConfig& run, const Params& params) {
  auto s = std::unique_ptr<Session>(new Session());
  auto world = WorldSource::open(run.world_file, run.plugin)->create(run.seed, run.world_params);
  s->animat_ = std::make_unique<Animat>(world, params, run.seed);
  s->data_.run = run;
  s->data_.run.plugin = world->info().name;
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
    const auto [from, at] = nearest_state(data_, position_);
    const std::size_t target = position_;
    animat_->restore(*from);
    for (position_ = at; position_ < target; ++position_) apply(data_.events[position_]);
    message_ = "the run cannot go on: " + failure_;
    return false;
  }
}

void Session::restore_to(std::size_t position) {
  const auto [from, at] = nearest_state(data_, position);
  if (!(position >= position_ && position_ >= at)) {
    animat_->restore(*from);
    position_ = at;
  }
  satisfied_.clear();
  while (position_ < position) {
    apply(data_.events[position_]);
    ++position_;
  }
}

void Session::seek(std::size_t position) {
  restore_to(std::min(position, data_.events.size()));
  message_.clear();
}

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
  if (position_ < data_.events.size()) {  // acting in the past discards the recorded future
    data_.events.resize(position_);
    while (!data_.checkpoints.empty() && data_.checkpoints.back().at > position_)
      data_.checkpoints.pop_back();
    seeks_.restart(position_);
  }
  if (!apply_or_stop(e)) return false;
  stamp_event(e, *animat_, last_);
  data_.events.push_back(std::move(e));
  position_ = data_.events.size();
  seeks_.after_event(data_, data_.events.size(), *animat_);
  return true;
}

std::string Session::blocked() const {
  if (position_ < data_.events.size()) return "";
  if (!failure_.empty()) return "the run cannot go on: " + failure_;
  if (!live_) return "the end of the recording (" + std::to_string(data_.events.size()) + " events)";
  if (!animat_->in_trial())
    return animat_->trials_done() < data_.run.trials
               ? ""
               : "the run is over: trial " + std::to_string(data_.run.trials) + " of " +
                     std::to_string(data_.run.trials) + " has ended";
  if (!animat_->trial_over() && control_ == Control::kOperator)
    return "the operator has control: choose a response (1-9), or o to hand it back";
  return "";
}

bool Session::forward() {
  message_ = blocked();
  if (!message_.empty()) return false;
  if (position_ < data_.events.size()) {
    if (!apply_or_stop(data_.events[position_])) return false;
    ++position_;
    if (!live_ && !check_event(data_, position_ - 1, *animat_, last_).empty())
      message_ = "this step differs from the recording";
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
    if (data_.events[position_ - 1].kind == EventKind::kEndTrial) break;
}

bool Session::seek_step(Step step, std::size_t max_events) {
  if (animat_->agent().step() > step) {  // back: to the last stored state before the step
    std::size_t at = 0;
    for (const SeekPoint& c : data_.checkpoints)
      if (c.state.agent.step < step) at = c.at;
    seek(at);
  }
  for (std::size_t i = 0; i < max_events && animat_->agent().step() < step; ++i)
    if (!forward()) return true;  // message() says why
  return animat_->agent().step() >= step;
}

bool Session::operator_step(ResponseId r) {
  const std::size_t n = animat_->world().info().responses.size();
  if (r >= n) {
    message_ = "no response " + std::to_string(r + 1) + ": this world has " + std::to_string(n) +
               " (1-" + std::to_string(n) + ")";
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
  if (position_ == data_.events.size()) close_recording(data_, data_.events.size(), *animat_);
  write_file_atomically(path, encode_replay(data_, header_for(data_.run, *animat_)));
}

void Session::write_checkpoint(const std::filesystem::path& path) const {
  check_output(path);
  write_file_atomically(path, encode_checkpoint(data_.run, *animat_));
}

}  // namespace srse::viewer
