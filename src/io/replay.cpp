#include "io/replay.hpp"

#include "io/atomic_file.hpp"
#include "io/payload_codec.hpp"

namespace srse {

const char* event_name(EventKind k) {
  switch (k) {
    case EventKind::kBeginTrial: return "begin-trial";
    case EventKind::kStep: return "step";
    case EventKind::kEndTrial: return "end-trial";
    case EventKind::kAssertGoal: return "assert-goal";
    case EventKind::kRemoveGoal: return "remove-goal";
  }
  return "?";
}

template <class A>
void save(A& ar, const ReplayEvent& e, std::uint32_t) {
  ar(static_cast<std::uint8_t>(e.kind), e.spec, e.operator_command);
  state_archive::save_bytes(ar, e.sign);
  ar(e.priority, e.agent_hash, e.rng_state, e.world_hash, e.animat_hash);
}
template <class A>
void load(A& ar, ReplayEvent& e, std::uint32_t version) {
  state_archive::check_version<A>(version, "replay event");
  std::uint8_t kind = 0;
  ar(kind, e.spec, e.operator_command);
  if (kind > static_cast<std::uint8_t>(EventKind::kRemoveGoal))
    throw FormatError("payload: unknown replay event kind " + std::to_string(kind));
  e.kind = static_cast<EventKind>(kind);
  state_archive::load_bytes(ar, e.sign);
  ar(e.priority, e.agent_hash, e.rng_state, e.world_hash, e.animat_hash);
}
template <class A>
void save(A& ar, const ReplayData& d, std::uint32_t) {
  ar(d.run, d.initial, d.checkpoint_every);
  state_archive::save_vector(ar, d.events);
  ar(std::uint64_t(d.checkpoints.size()));
  for (const auto& [at, state] : d.checkpoints) ar(at, state);
}
template <class A>
void load(A& ar, ReplayData& d, std::uint32_t version) {
  state_archive::check_version<A>(version, "replay");
  ar(d.run, d.initial, d.checkpoint_every);
  state_archive::load_vector(ar, d.events, 60);
  const std::uint64_t n = state_archive::load_count(ar, 64);
  d.checkpoints.clear();
  for (std::uint64_t i = 0; i < n; ++i) {
    std::pair<std::uint64_t, AnimatState> c;
    ar(c.first, c.second);
    if (c.first > d.events.size() || (!d.checkpoints.empty() && c.first <= d.checkpoints.back().first))
      throw FormatError("payload: replay checkpoints out of order");
    d.checkpoints.push_back(std::move(c));
  }
}

}  // namespace srse

CEREAL_CLASS_VERSION(srse::ReplayEvent, 1)
CEREAL_CLASS_VERSION(srse::ReplayData, 1)

namespace srse {

void stamp_event(ReplayEvent& e, const Animat& a) {
  e.agent_hash = a.agent().state_hash();
  e.rng_state = a.agent().rng().raw_state();
  e.world_hash = a.world().state_hash();
  e.animat_hash = a.state_hash();
}

std::string encode_replay(const ReplayData& data, FrameHeader header) {
  header.magic = std::string(kReplayMagic);
  return encode_frame(header, payload::encode(data));
}

Decision apply_event(Animat& animat, const ReplayEvent& e) {
  switch (e.kind) {
    case EventKind::kBeginTrial: animat.begin_trial(e.spec); return {};
    case EventKind::kStep:
      return animat.step(e.operator_command == kNone ? std::nullopt
                                                     : std::optional<ResponseId>(e.operator_command));
    case EventKind::kEndTrial: animat.end_trial(); return {};
    case EventKind::kAssertGoal:
      animat.agent().assert_goal(animat.goal_sign(e.sign), e.priority);
      return {};
    case EventKind::kRemoveGoal: animat.agent().remove_goal(animat.goal_sign(e.sign)); return {};
  }
  return {};
}

ReplayData decode_replay(std::string_view image, FrameHeader* header) {
  std::string_view body;
  FrameHeader h = decode_frame(image, kReplayMagic, body);
  ReplayData d = payload::decode<ReplayData>(body, "replay");
  if (header) *header = std::move(h);
  return d;
}

ReplayRecorder::ReplayRecorder(RunConfig run, const Animat& animat, std::uint64_t checkpoint_every) {
  data_.run = std::move(run);
  data_.initial = animat.snapshot();
  data_.checkpoint_every = checkpoint_every == 0 ? 100 : checkpoint_every;
}

Decision ReplayRecorder::apply(Animat& animat, ReplayEvent event) {
  const Decision d = apply_event(animat, event);
  stamp_event(event, animat);
  data_.events.push_back(std::move(event));
  if (data_.events.size() % data_.checkpoint_every == 0)
    data_.checkpoints.emplace_back(data_.events.size(), animat.snapshot());
  return d;
}

std::string ReplayRecorder::image(const Animat& animat) const {
  return encode_replay(data_, header_for(data_.run, animat));
}

void ReplayRecorder::write(const std::filesystem::path& path, const Animat& animat) const {
  write_file_atomically(path, image(animat));
}

std::unique_ptr<ReplayPlayer> ReplayPlayer::open(const std::filesystem::path& path,
                                                 const std::filesystem::path& world_override) {
  try {
    FrameHeader h;
    ReplayData d = decode_replay(read_file(path), &h);
    return std::make_unique<ReplayPlayer>(std::move(d), std::move(h), world_override);
  } catch (const FormatError& e) {
    throw FormatError(path.string() + ": " + e.what());
  }
}

ReplayPlayer::ReplayPlayer(ReplayData data, FrameHeader header,
                           const std::filesystem::path& world_override)
    : data_(std::move(data)), header_(std::move(header)) {
  if (!world_override.empty()) data_.run.world_file = world_override.string();
  Checkpoint c{header_, data_.run, data_.initial};
  animat_ = restore_animat(c, world_override);
}

void ReplayPlayer::restore(const AnimatState& state, std::size_t position) {
  try {
    animat_->restore(state);
  } catch (const std::exception& e) {
    throw FormatError(std::string("payload: replay checkpoint: ") + e.what());
  }
  position_ = position;
}

std::optional<Divergence> ReplayPlayer::step_forward() {
  if (position_ >= data_.events.size()) return std::nullopt;
  const ReplayEvent& e = data_.events[position_];
  try {
    apply_event(*animat_, e);
  } catch (const std::exception& ex) {
    ++position_;
    return Divergence{position_ - 1, animat_->agent().step(),
                      std::string("the re-executed run failed (") + ex.what() + "), so the run"};
  }
  ++position_;
  Divergence d{position_ - 1, animat_->agent().step(), {}};
  if (animat_->agent().rng().raw_state() != e.rng_state) d.what = "the RNG";
  else if (animat_->agent().state_hash() != e.agent_hash) d.what = "the agent";
  else if (animat_->world().state_hash() != e.world_hash) d.what = "the world";
  else if (animat_->state_hash() != e.animat_hash) d.what = "the trial protocol";
  if (d.what.empty()) return std::nullopt;
  return d;
}

std::pair<const AnimatState*, std::size_t> nearest_state(const ReplayData& data, std::size_t position) {
  const AnimatState* from = &data.initial;
  std::size_t at = 0;
  for (const auto& [k, state] : data.checkpoints) {
    if (k > position) break;
    from = &state;
    at = k;
  }
  return {from, at};
}

void ReplayPlayer::seek(std::size_t position) {
  if (position > data_.events.size()) position = data_.events.size();
  const auto [from, at] = nearest_state(data_, position);
  // Going forward within reach of the current position is cheaper than a restore.
  if (!(position >= position_ && position_ >= at)) restore(*from, at);
  while (position_ < position) step_forward();
}

std::optional<Divergence> ReplayPlayer::verify() {
  restore(data_.initial, 0);
  while (position_ < data_.events.size())
    if (auto d = step_forward()) return d;
  return std::nullopt;
}

}  // namespace srse
