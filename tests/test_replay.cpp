// Replays (srse-files(5)): recordings re-execute exactly, a divergence is found at its event
// (the RNG, the response) or at the seek point after it (agent, world, protocol) and named,
// seek points keep to their byte budget, seeking lands on the same state as stepping, and the
// shipped replays verify with their pinned final hashes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <string>

#include "io/replay.hpp"
#include "srse/rng.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

// Records `trials` trials of seed `seed` (goal from trial `goal_from`), in memory or, given a
// `file`, streamed to it; returns the image.
std::string record(std::uint64_t seed, std::uint64_t trials, std::uint64_t goal_from,
                   std::uint64_t seek_budget = kSeekBytesPerEvent, const std::string& file = "") {
  RunConfig run;
  run.world_file = test::latent_maze().string();
  run.plugin = "grid-maze";
  run.seed = seed;
  run.trials = trials;
  run.goal = "end";
  run.goal_from_trial = goal_from;
  Animat animat(test::latent_source(), {}, Params{}, seed);
  ReplayRecorder rec = file.empty() ? ReplayRecorder(run, animat, seek_budget)
                                     : ReplayRecorder(run, animat, file, seek_budget);
  for (std::uint64_t t = 1; t <= trials; ++t) {
    ReplayEvent begin;
    begin.kind = EventKind::kBeginTrial;
    begin.spec.rewarded = t >= goal_from;
    begin.spec.max_steps = 2000;
    rec.apply(animat, begin);
    int k = 0;
    while (!animat.trial_over()) {
      ReplayEvent step;
      if (++k % 7 == 0) step.operator_command = 1;  // an operator takes over now and then
      rec.apply(animat, step);
    }
    ReplayEvent end;
    end.kind = EventKind::kEndTrial;
    rec.apply(animat, end);
  }
  ReplayEvent goal;
  goal.kind = EventKind::kAssertGoal;
  goal.sign = "loc:10,1";
  goal.priority = 2.0;
  rec.apply(animat, goal);
  if (file.empty()) return rec.image(animat);
  rec.write(animat);
  return read_file(file);
}

// The "final state hash: H" that srse run prints last.
std::uint64_t final_hash(const std::string& out) {
  const std::string key = "final state hash: ";
  const auto at = out.rfind(key);
  REQUIRE(at != std::string::npos);
  return std::stoull(out.substr(at + key.size(), 16), nullptr, 16);
}

std::optional<Divergence> verify_image(const std::string& image) {
  FrameHeader h;
  ReplayData d = decode_replay(image, &h);
  ReplayPlayer player(std::move(d), h);
  return player.verify();
}

}  // namespace

// The events after which a seek point is due, following the one after `at` events whose state
// encodes to `bytes` bytes (the rule of replay.hpp).
std::uint64_t next_seek(std::uint64_t at, std::uint64_t bytes, std::uint64_t budget) {
  return at + std::max(kMinSeekInterval, (bytes + budget - 1) / budget);
}

TEST_CASE("a recorded run re-executes with every mark and stored state matching") {
  const std::string image = record(4, 3, 3);
  CHECK_FALSE(verify_image(image).has_value());
  // It ends with a seek point: verifying checks the final state.
  const ReplayData d = decode_replay(image);
  REQUIRE_FALSE(d.checkpoints.empty());
  CHECK(d.checkpoints.back().at == d.events.size());
}

TEST_CASE("a divergence is reported at its event or seek point, naming what differs") {
  const std::string image = record(4, 2, 2, 256);  // dense seek points: several to tamper with
  FrameHeader h;
  const ReplayData clean = decode_replay(image, &h);
  REQUIRE(clean.events.size() > 100);
  REQUIRE(clean.checkpoints.size() >= 3);
  // The marks of every event: the generator's state, and the response a step took.
  for (std::size_t at : {std::size_t(0), std::size_t(37), clean.events.size() - 1}) {
    ReplayData d = clean;
    d.events[at].rng_mark ^= 1;
    ReplayPlayer player(std::move(d), h);
    const auto div = player.verify();
    REQUIRE(div.has_value());
    CHECK(div->event == at);
    CHECK(div->what == "the RNG");
  }
  std::size_t step_at = 40;
  while (clean.events[step_at].kind != EventKind::kStep) ++step_at;
  {
    ReplayData d = clean;
    d.events[step_at].response = (d.events[step_at].response + 1) % 4;
    ReplayPlayer player(std::move(d), h);
    const auto div = player.verify();
    REQUIRE(div.has_value());
    CHECK(div->event == step_at);
    CHECK(div->what == "the response");
  }
  // The stored states: a seek point that differs from the re-executed run is found at its
  // event, naming the part, whether it is the first, a middle or the final one.
  const struct {
    int part;
    const char* what;
  } cases[] = {{0, "the agent"}, {1, "the world"}, {2, "the trial protocol"}};
  for (const auto& c : cases) {
    for (std::size_t k : {std::size_t(0), clean.checkpoints.size() / 2, clean.checkpoints.size() - 1}) {
      ReplayData d = clean;
      AnimatState& s = d.checkpoints[k].state;
      if (c.part == 0) s.agent.set_cm(0, s.agent.hypotheses()[0].cm + 1e-9);
      else if (c.part == 1) s.world.at(0) ^= 1;
      else s.current.steps += 1;
      ReplayPlayer player(std::move(d), h);
      const auto div = player.verify();
      INFO(c.what << " at seek point " << k);
      REQUIRE(div.has_value());
      CHECK(div->event == clean.checkpoints[k].at - 1);
      CHECK(div->what == c.what);
    }
  }
  // A changed input (an operator command that was never given) diverges at that step.
  ReplayData d = clean;
  std::size_t at = 0;
  while (d.events[at].kind != EventKind::kStep || d.events[at].operator_command != kNone) ++at;
  d.events[at].operator_command = (d.events[at].response + 1) % 4;
  ReplayPlayer player(std::move(d), h);
  const auto div = player.verify();
  REQUIRE(div.has_value());
  CHECK(div->event == at);
}

TEST_CASE("seek points keep to their byte budget: the file grows linearly in the events") {
  for (const std::uint64_t budget : {kSeekBytesPerEvent, std::uint64_t(64), std::uint64_t(1024)}) {
    INFO("budget " << budget);
    // Long enough for seek points besides the final one at the smallest budget (about 3000
    // events apart on latent-33).
    const std::uint64_t trials = budget == kSeekBytesPerEvent ? 40 : 4;
    const ReplayData d = decode_replay(record(6, trials, trials, budget));
    REQUIRE(d.seek_budget == budget);
    REQUIRE(d.checkpoints.size() >= 2);
    // Each seek point comes exactly where the one before it (or the initial state) put the
    // next, but the final one, which closes the recording at its end.
    std::uint64_t at = 0, bytes = d.initial_bytes.size(), stored = 0;
    for (std::size_t i = 0; i + 1 < d.checkpoints.size(); ++i) {
      const SeekPoint& c = d.checkpoints[i];
      CHECK(c.at == next_seek(at, bytes, budget));
      stored += bytes;  // the state before this gap
      at = c.at;
      bytes = c.bytes.size();
    }
    CHECK(d.checkpoints.back().at == d.events.size());
    CHECK(d.checkpoints.back().at <= next_seek(at, bytes, budget));
    // So each stored state takes at most `budget` bytes per event of the gap after it (the
    // minimum interval only makes gaps longer); only the last gap, cut short by the end, and
    // the final state are outside the budget.
    CHECK(stored <= budget * at);
  }
}

TEST_CASE("seeking to any event gives the state stepping there gives, within the seek bound") {
  const std::string image = record(6, 4, 4, 256);
  FrameHeader h;
  const ReplayData d = decode_replay(image, &h);
  const std::size_t n = d.events.size();
  REQUIRE(d.checkpoints.size() >= 4);  // several seek points to choose from
  ReplayPlayer stepper(d, h);
  std::vector<std::uint64_t> hashes{stepper.animat().state_hash()};
  while (stepper.position() < stepper.size()) {
    REQUIRE_FALSE(stepper.step_forward().has_value());
    hashes.push_back(stepper.animat().state_hash());
  }
  // Targets: both sides of every seek point, the ends, and random ones in a random order.
  std::vector<std::size_t> targets{0, 1, n - 1, n};
  for (const SeekPoint& c : d.checkpoints)
    for (std::size_t k : {c.at - 1, c.at, c.at + 1})
      if (k <= n) targets.push_back(k);
  Rng rng(2026, 1);
  for (int i = 0; i < 60; ++i) targets.push_back(uniform_below(rng, std::uint32_t(n + 1)));
  ReplayPlayer seeker(d, h);
  for (std::size_t k : targets) {
    seeker.seek(k);
    INFO("seek to " << k);
    CHECK(seeker.position() == k);
    CHECK(seeker.animat().state_hash() == hashes[k]);
    // The bound: the stored state it starts from is fewer events back than the interval that
    // state's size gave (the minimum interval, or bytes / budget).
    const auto [state, from] = nearest_state(d, k);
    const std::uint64_t bytes = from == 0 ? d.initial_bytes.size()
        : std::find_if(d.checkpoints.begin(), d.checkpoints.end(),
                       [at = from](const SeekPoint& c) { return c.at == at; })->bytes.size();
    CHECK(k - from < next_seek(from, bytes, d.seek_budget) - from);
  }
}

TEST_CASE("a stored state is kept as a delta against the initial state where that pays") {
  Rng rng(15, 1);
  auto random_bytes = [&](std::size_t n) {
    std::string b(n, '\0');
    for (char& c : b) c = static_cast<char>(uniform_below(rng, 256));
    return b;
  };
  for (int i = 0; i < 200; ++i) {
    const std::string base = random_bytes(uniform_below(rng, 3000));
    std::string state = base;
    // Edits in place, a cut or a tail, as states after the initial one differ from it.
    for (int k = uniform_below(rng, 6); k > 0 && !state.empty(); --k)
      state[uniform_below(rng, std::uint32_t(state.size()))] ^= 1 + uniform_below(rng, 255);
    if (uniform_below(rng, 3) == 0) state.resize(uniform_below(rng, std::uint32_t(state.size() + 1)));
    if (uniform_below(rng, 3) == 0) state += random_bytes(uniform_below(rng, 500));
    const std::string delta = state_delta(base, state);
    REQUIRE(apply_state_delta(base, delta) == state);
    // Few edits: most 64-byte blocks are copied, so the delta is much shorter.
    if (state.size() == base.size() && state.size() >= 2048) CHECK(delta.size() < state.size() / 2);
    CHECK(apply_state_delta(base, state_delta(base, random_bytes(100))).size() == 100);
  }
  // A hostile delta: copying past the base, or giving more bytes than it holds.
  CHECK_THROWS_WITH(apply_state_delta("abc", std::string("\x04\x00", 2)),
                    "payload: a seek point's delta reads past the initial state");
  CHECK_THROWS_WITH(apply_state_delta("abc", std::string("\x01\x05xy", 4)),
                    "payload: a seek point's delta is truncated");
  // Given bytes past the base's end, then a run that copies nothing: legal (the encoder never
  // writes it, but it is well formed), where it once threw std::out_of_range (a fuzz finding,
  // tests/fuzz/regressions/replay_payload).
  CHECK(apply_state_delta("ab", std::string("\x00\x04wxyz\x00\x01!", 9)) == "wxyz!");
  // In a recording the seek points come back whole (the verify, seek and stable-image tests
  // read them through their deltas); scripts/bench-record shows what the deltas save.
}

TEST_CASE("the replay image is stable: decode, encode gives the same bytes") {
  const std::string image = record(2, 1, 1);
  std::string_view payload;
  const FrameHeader h = decode_frame(image, kReplayMagic, payload);
  CHECK(encode_frame(h, payload) == image);
  // Decoding and encoding again packs the same events and stores the same states.
  CHECK(encode_replay(decode_replay(image), h) == image);
  CHECK_THROWS_WITH(decode_replay(image.substr(0, image.size() - 1)),
                    Catch::Matchers::StartsWith("size:"));
  std::string flipped = image;
  flipped[flipped.size() / 2] ^= 4;
  CHECK_THROWS_WITH(decode_replay(flipped), Catch::Matchers::StartsWith("checksum:"));
}

TEST_CASE("a recording streamed to a file is the image recorded in memory, byte for byte") {
  const test::PrivateDir dir;
  const std::string file = dir.path + "/streamed.srr";
  // 40 trials: about 10,000 events, so the events and the seek points cross the stream's
  // chunks several times; and a short one, within the first chunk.
  for (const auto& [trials, goal_from] : {std::pair<std::uint64_t, std::uint64_t>{40, 30}, {1, 1}}) {
    INFO(trials << " trials");
    const std::string streamed = record(9, trials, goal_from, 64, file);
    // (record() in memory holds them all: its image is the check that they are the same bytes)
    CHECK(streamed == record(9, trials, goal_from, 64));
    CHECK_FALSE(verify_image(streamed).has_value());
  }
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path), {}) == 1);  // no temporaries
  {
    // A recording never written leaves the file as it was, and nothing beside it.
    RunConfig run;
    run.world_file = test::latent_maze().string();
    run.plugin = "grid-maze";
    Animat animat(test::latent_source(), {}, Params{}, 1);
    const std::string before = read_file(file);
    ReplayRecorder rec(run, animat, file);
    ReplayEvent begin;
    begin.kind = EventKind::kBeginTrial;
    rec.apply(animat, begin);
    for (int i = 0; i < 40000; ++i) rec.apply(animat, ReplayEvent{});
    // 40,000 steps are 200,000 bytes of events; what is held stays within two chunks.
    CHECK(rec.buffered() < 2 * ReplayRecorder::kStreamChunk);
    CHECK(read_file(file) == before);
  }
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path), {}) == 1);
}

TEST_CASE("a replay of an older format is refused by name: re-record it") {
  std::string_view payload;
  const std::string image = read_file(test::source_dir() / "replays" / "valenced.srr");
  FrameHeader h = decode_frame(image, kReplayMagic, payload);
  for (std::uint32_t old = 1; old < kFormatVersion; ++old) {
    h.format_version = old;
    CHECK_THROWS_WITH(decode_replay(encode_frame(h, payload)),
                      "version: replay format version " + std::to_string(old) + ", this srse reads " +
                          std::to_string(kFormatVersion) +
                          ": re-record it (srse-files(5), format version: the same run)");
  }
}

TEST_CASE("--differentiation off reproduces the runs of before hypothesis management bit for bit") {
  // The final state hashes the shipped replays had in format 3, before hypothesis management
  // (and pinned since format 2): with differentiation off and no cap the model, and so the
  // state, is unchanged. The same commands they were recorded with, recording as they did.
  const test::PrivateDir dir;
  const std::string out = "'" + dir.path + "/off.srr'";
  const struct {
    const char* args;
    std::uint64_t final_hash;
  } runs[] = {
      {"--trials 1 --seed 1", 0x9156f15428f6efabull},
      {"--trials 11 --seed 2 --goal end --goal-from-trial 11 --record-from-trial 11",
       0x67d4e0b3ce4a800full},
  };
  for (const auto& r : runs) {
    INFO(r.args);
    const std::string args = "run '" + test::latent_maze().string() + "' -q " + r.args;
    CHECK(final_hash(test::srse_output(args + " --differentiation off --record " + out)) ==
          r.final_hash);
    auto player = ReplayPlayer::open(dir.path + "/off.srr");
    CHECK_FALSE(player->verify().has_value());
    CHECK(player->animat().state_hash() == r.final_hash);
    // The default (on) keeps statistics even where nothing is differentiated: another state.
    CHECK(final_hash(test::srse_output(args)) != r.final_hash);
  }
}

TEST_CASE("the shipped replays verify and end on their pinned hashes") {
  // Pinned when the replays were recorded (srse run ... --record, README "Reproducibility").
  // A change to the model, the RNG or the maze that alters a run changes these: re-record the
  // replays on purpose, never to make this pass.
  const struct {
    const char* file;
    std::uint64_t final_hash;
    std::size_t events;
  } shipped[] = {
      {"replays/explore.srr", 0x2631154558a5c485ull, 275},
      {"replays/valenced.srr", 0xae95d6aaccd67210ull, 11},
  };
  for (const auto& s : shipped) {
    INFO(s.file);
    auto player = ReplayPlayer::open(test::source_dir() / s.file);
    CHECK(player->size() == s.events);
    CHECK_FALSE(player->verify().has_value());
    CHECK(player->animat().state_hash() == s.final_hash);
    // Recorded with srse run's default, hypothesis management on.
    CHECK(player->animat().agent().params().differentiation);
  }
}
