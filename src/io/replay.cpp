#include "io/replay.hpp"

#include <algorithm>
#include <bit>
#include <iterator>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/payload_codec.hpp"
#include "srse/types.hpp"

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

namespace {

// The events are one byte string, packed by hand (srse-files(5)): a step is 5 bytes, and
// packing it costs a few nanoseconds, where an archive value by value cost ten times more.
// Operator command and response are LEB128 varints of the value plus one (kNone is 0).
void put(std::string& out, std::uint64_t v, int n) {
  char b[8];
  for (int i = 0; i < n; ++i) b[i] = static_cast<char>(v >> (8 * i));
  out.append(b, std::size_t(n));
}
void put_text(std::string& out, const std::string& s) {
  put(out, s.size(), 4);
  out += s;
}

}  // namespace

namespace {

// A step event, the common case, in one append: 5 bytes, at most 13.
void pack_step(std::string& out, std::uint32_t operator_command, std::uint32_t response,
               std::uint16_t mark) {
  char b[13];
  std::size_t n = 0;
  b[n++] = static_cast<char>(EventKind::kStep);
  for (std::uint32_t v : {operator_command, response}) {
    std::uint32_t x = v + 1;
    while (x >= 0x80) b[n++] = static_cast<char>((x & 0x7f) | 0x80), x >>= 7;
    b[n++] = static_cast<char>(x);
  }
  for (int i = 0; i < 2; ++i) b[n++] = static_cast<char>(mark >> (8 * i));
  out.append(b, n);
}

}  // namespace

void pack_event(std::string& out, const ReplayEvent& e) {
  if (e.kind == EventKind::kStep) return pack_step(out, e.operator_command, e.response, e.rng_mark);
  put(out, static_cast<std::uint8_t>(e.kind), 1);
  switch (e.kind) {
    case EventKind::kBeginTrial:
      put(out, e.spec.rewarded ? 1 : 0, 1);
      put_text(out, e.spec.goal);
      put(out, e.spec.max_steps, 8);
      break;
    case EventKind::kStep: break;  // above
    case EventKind::kEndTrial: break;
    case EventKind::kAssertGoal:
      put_text(out, e.sign);
      put(out, std::bit_cast<std::uint64_t>(e.priority), 8);
      break;
    case EventKind::kRemoveGoal: put_text(out, e.sign); break;
  }
  put(out, e.rng_mark, 2);
}

namespace {

struct EventReader {
  std::string_view bytes;
  std::size_t pos = 0;
  std::uint64_t get(int n) {
    if (bytes.size() - pos < std::size_t(n)) throw FormatError("payload: replay events are truncated");
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(static_cast<unsigned char>(bytes[pos + i])) << (8 * i);
    pos += n;
    return v;
  }
  std::uint32_t small() {
    std::uint64_t x = 0;
    for (int shift = 0;; shift += 7) {
      const std::uint64_t b = get(1);
      if (shift == 28 && b > 0x0f) throw FormatError("payload: a replay event's number is too large");
      x |= (b & 0x7f) << shift;
      if ((b & 0x80) == 0) break;
    }
    return static_cast<std::uint32_t>(x - 1);
  }
  std::string text() {
    const std::uint64_t n = get(4);
    if (bytes.size() - pos < n) throw FormatError("payload: replay events are truncated");
    std::string s(bytes.substr(pos, n));
    pos += n;
    return s;
  }
};

std::vector<ReplayEvent> unpack_events(std::string_view bytes, std::uint64_t count) {
  if (count > bytes.size() / 3)
    throw FormatError("payload: " + std::to_string(count) + " replay events cannot fit in " +
                      std::to_string(bytes.size()) + " bytes");
  std::vector<ReplayEvent> events(count);
  EventReader r{bytes};
  for (ReplayEvent& e : events) {
    const std::uint64_t kind = r.get(1);
    if (kind > static_cast<std::uint8_t>(EventKind::kRemoveGoal))
      throw FormatError("payload: unknown replay event kind " + std::to_string(kind));
    e.kind = static_cast<EventKind>(kind);
    switch (e.kind) {
      case EventKind::kBeginTrial: {
        const std::uint64_t rewarded = r.get(1);
        if (rewarded > 1) throw FormatError("payload: a flag byte is " + std::to_string(rewarded) + ", not 0 or 1");
        e.spec.rewarded = rewarded == 1;
        e.spec.goal = r.text();
        e.spec.max_steps = r.get(8);
        break;
      }
      case EventKind::kStep:
        e.operator_command = r.small();
        e.response = r.small();
        break;
      case EventKind::kEndTrial: break;
      case EventKind::kAssertGoal:
        e.sign = r.text();
        e.priority = std::bit_cast<double>(r.get(8));
        break;
      case EventKind::kRemoveGoal: e.sign = r.text(); break;
    }
    e.rng_mark = static_cast<std::uint16_t>(r.get(2));
  }
  if (r.pos != bytes.size())
    throw FormatError("payload: " + std::to_string(bytes.size() - r.pos) + " bytes after the replay events");
  return events;
}

// A stored state is kept whole or as a delta against the initial state's encoding, whichever
// is shorter (srse-files(5)): runs of (bytes copied from the same offset of the initial state,
// bytes given), each length a LEB128 varint. States share most of their bytes with the
// initial one at the same offsets when the fields before them keep their sizes: on a large
// maze the token names, which are most of the state, and are never written again.
constexpr std::size_t kDeltaBlock = 64;

void put_varint(std::string& out, std::uint64_t x) {
  while (x >= 0x80) out += static_cast<char>((x & 0x7f) | 0x80), x >>= 7;
  out += static_cast<char>(x);
}

}  // namespace

std::string state_delta(std::string_view base, std::string_view state) {
  std::string out;
  std::size_t at = 0;
  while (at < state.size()) {
    std::size_t copy = 0;  // whole blocks equal at the same offset
    while (at + copy + kDeltaBlock <= std::min(state.size(), base.size()) &&
           state.compare(at + copy, kDeltaBlock, base, at + copy, kDeltaBlock) == 0)
      copy += kDeltaBlock;
    std::size_t given = 0;  // then blocks that differ, up to the next equal one
    while (at + copy + given < state.size()) {
      const std::size_t o = at + copy + given;
      if (o + kDeltaBlock <= std::min(state.size(), base.size()) &&
          state.compare(o, kDeltaBlock, base, o, kDeltaBlock) == 0)
        break;
      given = std::min(given + kDeltaBlock, state.size() - at - copy);
    }
    put_varint(out, copy);
    put_varint(out, given);
    out.append(state.substr(at + copy, given));
    at += copy + given;
  }
  return out;
}

std::string apply_state_delta(std::string_view base, std::string_view delta) {
  EventReader r{delta};
  auto varint = [&] {
    std::uint64_t x = 0;
    for (int shift = 0;; shift += 7) {
      const std::uint64_t b = r.get(1);
      if (shift == 63 && b > 1) throw FormatError("payload: a seek point's delta is malformed");
      x |= (b & 0x7f) << shift;
      if ((b & 0x80) == 0) return x;
    }
  };
  std::string out;
  while (r.pos < delta.size()) {
    const std::uint64_t copy = varint(), given = varint();
    if (copy > 0) {  // (no substr at all for none: out may already be longer than the base)
      if (out.size() > base.size() || copy > base.size() - out.size())
        throw FormatError("payload: a seek point's delta reads past the initial state");
      out.append(base.substr(out.size(), copy));
    }
    if (given > delta.size() - r.pos) throw FormatError("payload: a seek point's delta is truncated");
    out.append(delta.substr(r.pos, given));
    r.pos += given;
  }
  return out;
}

namespace {

AnimatState decode_state(const std::string& bytes) {
  return payload::decode<AnimatState>(bytes, "replay stored");
}

}  // namespace

template <class A>
void load(A& ar, ReplayData& d, std::uint32_t version) {
  state_archive::check_version<A>(version, "replay");
  ar(d.run);
  state_archive::load_bytes(ar, d.initial_bytes);
  d.initial = decode_state(d.initial_bytes);
  std::uint64_t count = 0;
  ar(d.seek_budget, count);
  std::string packed;
  state_archive::load_bytes(ar, packed);
  d.events = unpack_events(packed, count);
  const std::uint64_t n = state_archive::load_count(ar, 17);
  d.checkpoints.clear();
  for (std::uint64_t i = 0; i < n; ++i) {
    SeekPoint c;
    ar(c.at);
    if (c.at == 0 || c.at > d.events.size() || (!d.checkpoints.empty() && c.at <= d.checkpoints.back().at))
      throw FormatError("payload: replay seek points out of order");
    std::uint8_t kind = 0;
    ar(kind);
    if (kind > 1) throw FormatError("payload: a seek point's kind is " + std::to_string(kind) + ", not 0 or 1");
    state_archive::load_bytes(ar, c.bytes);
    if (kind == 1) c.bytes = apply_state_delta(d.initial_bytes, c.bytes);
    c.state = decode_state(c.bytes);
    d.checkpoints.push_back(std::move(c));
  }
}

}  // namespace srse

CEREAL_CLASS_VERSION(srse::ReplayData, 1)

namespace srse {

void stamp_event(ReplayEvent& e, const Animat& a, const Decision& d) {
  e.rng_mark = rng_mark(a.agent().rng().raw_state());
  e.response = e.kind == EventKind::kStep ? d.response : kNone;
}

SeekPoint::SeekPoint(std::uint64_t at_, AnimatState state_)
    : at(at_), state(std::move(state_)), bytes(payload::encode(state)) {}

SeekSchedule::SeekSchedule(const ReplayData& data)
    : budget_(data.seek_budget == 0 ? kSeekBytesPerEvent : data.seek_budget) {
  if (!data.checkpoints.empty()) schedule(data.checkpoints.back().at, data.checkpoints.back().bytes.size());
  else schedule(0, data.initial_bytes.empty() ? payload::encode(data.initial).size() : data.initial_bytes.size());
}

SeekSchedule::SeekSchedule(std::uint64_t budget, std::uint64_t initial_bytes)
    : budget_(budget == 0 ? kSeekBytesPerEvent : budget) {
  schedule(0, initial_bytes);
}

void SeekSchedule::schedule(std::uint64_t at, std::uint64_t bytes) {
  // A seek point adds its encoded bytes to the file; the interval keeps that within the budget.
  next_ = at + std::max(kMinSeekInterval, (bytes + budget_ - 1) / budget_);
}

void SeekSchedule::after_event(ReplayData& data, std::uint64_t at, const Animat& animat) {
  if (!due(at)) return;
  data.checkpoints.emplace_back(at, animat.copy_state());
  schedule(at, data.checkpoints.back().bytes.size());
}

void begin_recording(ReplayData& data, const Animat& animat) {
  data.initial = animat.copy_state();
  data.initial_bytes = payload::encode(data.initial);
}

void close_recording(ReplayData& data, std::uint64_t at, const Animat& animat) {
  if (at == 0 || (!data.checkpoints.empty() && data.checkpoints.back().at == at)) return;
  data.checkpoints.emplace_back(at, animat.copy_state());
}

std::string check_event(const ReplayData& data, std::size_t index, const Animat& animat,
                        const Decision& decision) {
  return check_event(data, data.events.at(index), index, animat, decision);
}

std::string check_event(const ReplayData& data, const ReplayEvent& e, std::size_t index,
                        const Animat& animat, const Decision& decision) {
  if (rng_mark(animat.agent().rng().raw_state()) != e.rng_mark) return "the RNG";
  if (e.kind == EventKind::kStep && decision.response != e.response) return "the response";
  const std::uint64_t at = index + 1;
  const auto it = std::lower_bound(data.checkpoints.begin(), data.checkpoints.end(), at,
                                   [](const SeekPoint& c, std::uint64_t k) { return c.at < k; });
  if (it == data.checkpoints.end() || it->at != at) return "";
  const AnimatState& recorded = it->state;
  const AnimatView now = animat.snapshot();
  if (hash_fields(now.agent) != hash_fields(recorded.agent)) return "the agent";
  if (now.world != recorded.world) return "the world";
  if (hash_fields(now) != hash_fields(recorded)) return "the trial protocol";
  return "";
}

namespace {

// The payload is what load(ReplayData) reads: a Cereal portable-binary archive whose leading
// fields (its class version, the run, the initial state and the seek budget) Cereal writes, and
// whose rest (little-endian integers and raw bytes, which is all that archive writes for them)
// is written here, so that a recorder can stream it.
std::string payload_head(const RunConfig& run, std::string_view initial, std::uint64_t seek_budget) {
  std::ostringstream out(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(out, cereal::PortableBinaryOutputArchive::Options::LittleEndian());
    ar(std::uint32_t(state_archive::kVersion), run);
    ar(std::uint64_t(initial.size()), cereal::binary_data(initial.data(), initial.size()));
    ar(seek_budget);
  }
  return std::move(out).str();
}

// Then the event count and the packed events' length; the events; the seek point count; and
// per seek point its event count, its kind (1: a delta against the initial state, 0: whole)
// and its bytes, whichever of the two is shorter.
std::string event_counts(std::uint64_t count, std::uint64_t bytes) {
  std::string out;
  put(out, count, 8);
  put(out, bytes, 8);
  return out;
}

void put_seek_point(std::string& out, std::string_view initial, std::uint64_t at, std::string_view bytes) {
  const std::string delta = state_delta(initial, bytes);
  const bool shorter = delta.size() < bytes.size();
  put(out, at, 8);
  put(out, shorter ? 1 : 0, 1);
  const std::string_view stored = shorter ? std::string_view(delta) : bytes;
  put(out, stored.size(), 8);
  out.append(stored);
}

}  // namespace

std::string encode_replay(const ReplayData& data, FrameHeader header, std::string_view packed_events,
                          std::uint64_t event_count) {
  const std::string initial = data.initial_bytes.empty() ? payload::encode(data.initial) : data.initial_bytes;
  std::string payload = payload_head(data.run, initial, data.seek_budget);
  payload += event_counts(event_count, packed_events.size());
  payload.append(packed_events);
  put(payload, data.checkpoints.size(), 8);
  for (const SeekPoint& c : data.checkpoints) put_seek_point(payload, initial, c.at, c.bytes);
  header.magic = std::string(kReplayMagic);
  return encode_frame(header, payload);
}

std::string encode_replay(const ReplayData& data, FrameHeader header) {
  std::string packed;
  packed.reserve(data.events.size() * 11);
  for (const ReplayEvent& e : data.events) pack_event(packed, e);
  return encode_replay(data, std::move(header), packed, data.events.size());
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
  if (const std::string why = check_run_config(d.run); !why.empty())
    throw FormatError("payload: run settings: " + why);
  if (header) *header = std::move(h);
  return d;
}

struct ReplayRecorder::File {
  std::filesystem::path path;
  PendingFile out;      // the replay's temporary: header, head, counts and events so far
  ScratchFile seeks;    // the seek point records
  std::uint64_t counts_at = 0;  // where the counts go
  explicit File(const std::filesystem::path& p) : path(p), out(p), seeks(p) {}
  [[noreturn]] void short_read(const char* what) const {
    throw std::runtime_error(path.string() + ": cannot read back: the " + what +
                             " written are shorter than recorded");
  }
};

ReplayRecorder::ReplayRecorder(RunConfig run, const Animat& animat, std::uint64_t seek_budget) {
  header_ = header_for(animat);
  header_.magic = std::string(kReplayMagic);
  initial_bytes_ = payload::encode(animat.snapshot());
  if (seek_budget == 0) seek_budget = kSeekBytesPerEvent;
  head_ = payload_head(run, initial_bytes_, seek_budget);
  schedule_ = SeekSchedule(seek_budget, initial_bytes_.size());
}

ReplayRecorder::ReplayRecorder(RunConfig run, const Animat& animat, const std::filesystem::path& path,
                               std::uint64_t seek_budget)
    : ReplayRecorder(std::move(run), animat, seek_budget) {
  file_ = std::make_unique<File>(path);
  // The header and the counts are written again at the end; the header's size does not
  // depend on what it says.
  file_->out.append(encode_frame_header(header_, 0, 0));
  file_->out.append(head_);
  file_->counts_at = file_->out.size();
  file_->out.append(event_counts(0, 0));
  events_.reserve(kStreamChunk + 64);
}

ReplayRecorder::~ReplayRecorder() = default;

Decision ReplayRecorder::apply(Animat& animat, const ReplayEvent& event) {
  if (closed_) throw std::logic_error("ReplayRecorder::apply: the recording is closed");
  const Decision d = apply_event(animat, event);
  const std::size_t before = events_.size();
  if (event.kind == EventKind::kStep) {  // stamp_event() without a copy of the event
    pack_step(events_, event.operator_command, d.response, rng_mark(animat.agent().rng().raw_state()));
  } else {
    ReplayEvent e = event;
    stamp_event(e, animat, d);
    pack_event(events_, e);
  }
  event_bytes_ += events_.size() - before;
  ++count_;
  if (schedule_.due(count_)) store_seek_point(animat);
  if (file_ && events_.size() >= kStreamChunk) spill();
  return d;
}

void ReplayRecorder::store_seek_point(const Animat& animat) {
  const std::string bytes = payload::encode(animat.snapshot());
  put_seek_point(seeks_, initial_bytes_, count_, bytes);
  ++seek_count_;
  last_seek_ = count_;
  schedule_.stored(count_, bytes.size());
}

void ReplayRecorder::spill() {
  file_->out.append(events_);
  events_.clear();
  file_->seeks.append(seeks_);
  seeks_.clear();
}

void ReplayRecorder::close(const Animat& animat) {
  if (closed_) throw std::logic_error("ReplayRecorder: the recording was already written");
  closed_ = true;
  // A completed recording ends with a seek point after its last event (close_recording()).
  if (count_ > 0 && last_seek_ != count_) store_seek_point(animat);
}

std::string ReplayRecorder::image(const Animat& animat) {
  if (file_) throw std::logic_error("ReplayRecorder::image: the recording is streamed to a file");
  close(animat);
  std::string payload = head_ + event_counts(count_, event_bytes_) + events_;
  put(payload, seek_count_, 8);
  payload += seeks_;
  return encode_frame(header_, payload);
}

void ReplayRecorder::write(const Animat& animat) {
  if (!file_) throw std::logic_error("ReplayRecorder::write: the recording is in memory");
  close(animat);
  spill();
  File& f = *file_;
  // The payload's checksum runs over the counts, which are known only now, and on over every
  // event: the events are read back once (from the page cache, as they were just written).
  StateHasher hash;
  hash.bytes(head_.data(), head_.size());
  const std::string counts = event_counts(count_, event_bytes_);
  hash.bytes(counts.data(), counts.size());
  std::string chunk(kStreamChunk, '\0');
  const std::uint64_t events_at = f.counts_at + counts.size();
  for (std::uint64_t done = 0; done < event_bytes_;) {
    const std::size_t n = f.out.read(events_at + done, chunk.data(),
                                     std::size_t(std::min<std::uint64_t>(chunk.size(), event_bytes_ - done)));
    if (n == 0) f.short_read("events");
    hash.bytes(chunk.data(), n);
    done += n;
  }
  std::string tail;
  put(tail, seek_count_, 8);
  hash.bytes(tail.data(), tail.size());
  f.out.append(tail);
  for (std::uint64_t done = 0; done < f.seeks.size();) {
    const std::size_t n = f.seeks.read(done, chunk.data(), chunk.size());
    if (n == 0) f.short_read("seek points");
    hash.bytes(chunk.data(), n);
    f.out.append(std::string_view(chunk.data(), n));
    done += n;
  }
  const std::uint64_t payload_length = f.out.size() - (f.counts_at - head_.size());
  f.out.overwrite(f.counts_at, counts);
  f.out.overwrite(0, encode_frame_header(header_, payload_length, hash.value()));
  f.out.commit();
}

std::unique_ptr<ReplayPlayer> ReplayPlayer::open(const std::filesystem::path& path,
                                                 const std::filesystem::path& world_override) {
  try {
    FrameHeader h;
    ReplayData d = decode_replay(read_frame_file(path, kReplayMagic), &h);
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
  Decision decision;
  try {
    decision = apply_event(*animat_, e);
  } catch (const std::exception& ex) {
    ++position_;
    return Divergence{position_ - 1, animat_->agent().step(),
                      std::string("the re-executed run failed (") + ex.what() + "), so the run"};
  }
  ++position_;
  Divergence d{position_ - 1, animat_->agent().step(), check_event(data_, position_ - 1, *animat_, decision)};
  if (d.what.empty()) return std::nullopt;
  return d;
}

std::pair<const AnimatState*, std::size_t> nearest_state(const ReplayData& data, std::size_t position) {
  const auto it = std::upper_bound(data.checkpoints.begin(), data.checkpoints.end(), position,
                                   [](std::size_t k, const SeekPoint& c) { return k < c.at; });
  if (it == data.checkpoints.begin()) return {&data.initial, 0};
  return {&std::prev(it)->state, std::prev(it)->at};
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
