// Replays (srse-files(5)): recordings re-execute exactly, divergence is found at the event it
// happens and named (RNG, agent, world), seeking lands on the same state as stepping, and the
// shipped replays verify with their pinned final hashes.
#include <catch2/catch.hpp>

#include "io/replay.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

// Records `trials` trials of seed `seed` (goal from trial `goal_from`), in memory.
std::string record(std::uint64_t seed, std::uint64_t trials, std::uint64_t goal_from,
                   std::uint64_t every = 50) {
  RunConfig run;
  run.world_file = test::latent_maze().string();
  run.plugin = "grid-maze";
  run.seed = seed;
  run.trials = trials;
  run.goal = "end";
  run.goal_from_trial = goal_from;
  Animat animat(test::open_latent(seed), Params{}, seed);
  ReplayRecorder rec(run, animat, every);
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
  return rec.image(animat);
}

std::optional<Divergence> verify_image(const std::string& image) {
  FrameHeader h;
  ReplayData d = decode_replay(image, &h);
  ReplayPlayer player(std::move(d), h);
  return player.verify();
}

}  // namespace

TEST_CASE("a recorded run re-executes with every hash matching") {
  const std::string image = record(4, 3, 3);
  CHECK_FALSE(verify_image(image).has_value());
}

TEST_CASE("a divergence is reported at its event, naming what differs") {
  const std::string image = record(4, 2, 2);
  FrameHeader h;
  const ReplayData clean = decode_replay(image, &h);
  REQUIRE(clean.events.size() > 100);
  const struct {
    int field;
    const char* what;
  } cases[] = {{0, "the RNG"}, {1, "the agent"}, {2, "the world"}, {3, "the trial protocol"}};
  for (const auto& c : cases) {
    for (std::size_t at : {std::size_t(0), std::size_t(37), clean.events.size() - 1}) {
      ReplayData d = clean;
      ReplayEvent& e = d.events[at];
      (c.field == 0 ? e.rng_state : c.field == 1 ? e.agent_hash : c.field == 2 ? e.world_hash
                                                                              : e.animat_hash) ^= 1;
      ReplayPlayer player(std::move(d), h);
      const auto div = player.verify();
      REQUIRE(div.has_value());
      CHECK(div->event == at);
      CHECK(div->what == c.what);
    }
  }
  // A changed input (an operator command that was never given) diverges at that step.
  ReplayData d = clean;
  std::size_t at = 0;
  while (d.events[at].kind != EventKind::kStep || d.events[at].operator_command != kNone) ++at;
  d.events[at].operator_command = (d.events[at].operator_command + 1) % 4;
  ReplayPlayer player(std::move(d), h);
  const auto div = player.verify();
  REQUIRE(div.has_value());
  CHECK(div->event == at);
}

TEST_CASE("seeking to any event gives the state stepping there gives") {
  const std::string image = record(6, 4, 4, 40);
  FrameHeader h;
  const ReplayData d = decode_replay(image, &h);
  const std::size_t n = d.events.size();
  REQUIRE(n > 200);  // several seek points (every 40 events) to choose from
  ReplayPlayer stepper(d, h);
  std::vector<std::uint64_t> hashes{stepper.animat().state_hash()};
  while (stepper.position() < stepper.size()) {
    REQUIRE_FALSE(stepper.step_forward().has_value());
    hashes.push_back(stepper.animat().state_hash());
  }
  ReplayPlayer seeker(d, h);
  for (std::size_t k : {std::size_t(5), std::size_t(200), std::size_t(0), std::size_t(41),
                        std::size_t(40), n, std::size_t(120), std::size_t(119), n - 1}) {
    seeker.seek(k);
    INFO("seek to " << k);
    CHECK(seeker.position() == k);
    CHECK(seeker.animat().state_hash() == hashes[k]);
  }
}

TEST_CASE("the replay image is stable: decode, encode gives the same bytes") {
  const std::string image = record(2, 1, 1);
  std::string_view payload;
  const FrameHeader h = decode_frame(image, kReplayMagic, payload);
  CHECK(encode_frame(h, payload) == image);
  CHECK_THROWS_WITH(decode_replay(image.substr(0, image.size() - 1)),
                    Catch::Matchers::StartsWith("size:"));
  std::string flipped = image;
  flipped[flipped.size() / 2] ^= 4;
  CHECK_THROWS_WITH(decode_replay(flipped), Catch::Matchers::StartsWith("checksum:"));
}

TEST_CASE("a format 1 replay is refused by name: its hashes cover fewer fields") {
  std::string_view payload;
  const std::string image = read_file(test::source_dir() / "replays" / "valenced.srr");
  FrameHeader h = decode_frame(image, kReplayMagic, payload);
  h.format_version = 1;
  CHECK_THROWS_WITH(decode_replay(encode_frame(h, payload)),
                    Catch::Matchers::StartsWith("version: format version 1 replay: its recorded "
                                                "state hashes cover fewer fields"));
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
      {"replays/explore.srr", 0x9156f15428f6efabull, 275},
      {"replays/valenced.srr", 0x67d4e0b3ce4a800full, 11},
  };
  for (const auto& s : shipped) {
    INFO(s.file);
    auto player = ReplayPlayer::open(test::source_dir() / s.file);
    CHECK(player->size() == s.events);
    CHECK_FALSE(player->verify().has_value());
    CHECK(player->animat().state_hash() == s.final_hash);
  }
}
