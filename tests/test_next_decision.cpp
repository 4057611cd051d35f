// Agent::next_decision(): the decision decide() is about to take, and why, asked without
// changing the run (the viewer shows it between steps).
#include <catch2/catch.hpp>

#include <array>
#include <optional>
#include <vector>

#include "run/animat.hpp"
#include "run/plugin_loader.hpp"
#include "run/world_calls.hpp"
#include "test_support.hpp"

namespace srse {
namespace {

struct Setup {
  const char* world;
  bool differentiation;
  bool rule;  // a behaviour rule at the start location
};

// Two animats of one seed: `asked` is asked next_decision() before every step (with an
// operator command at every seventh), `plain` never is. Each step's decision must be the one
// announced, and the two runs the same state after every step.
void run_twins(const Setup& s, std::array<std::size_t, kModeCount>& seen) {
  Params params;
  params.differentiation = s.differentiation;
  const auto source = WorldSource::open(test::source_dir() / "worlds" / s.world);
  Animat asked(source, {}, params, 5), plain(source, {}, params, 5);
  std::vector<ResponseId> available;
  std::uint64_t n = 0;
  for (std::uint64_t trial = 1; trial <= 6; ++trial) {
    TrialSpec spec;
    spec.rewarded = trial >= 3;  // exploration, then the end as the goal
    spec.max_steps = 400;
    asked.begin_trial(spec);
    plain.begin_trial(spec);
    if (s.rule && trial == 1)
      for (Animat* a : {&asked, &plain})
        a->agent().add_behaviour_rule({a->agent().active_signs().front(), 0});
    while (!asked.trial_over()) {
      const std::optional<ResponseId> command =
          ++n % 7 == 0 ? std::optional<ResponseId>(n % asked.world().info().responses.size()) : std::nullopt;
      asked.calls().legal_responses(available, asked.agent().step());
      const Decision next = asked.agent().next_decision(command, available);
      const Decision a = asked.step(command), p = plain.step(command);
      REQUIRE(next.response == a.response);
      REQUIRE(next.mode == a.mode);
      REQUIRE(next.via_sign == a.via_sign);
      REQUIRE(next.via_arc == a.via_arc);
      REQUIRE(a.response == p.response);
      REQUIRE(asked.state_hash() == plain.state_hash());
      ++seen[static_cast<std::size_t>(a.mode)];
    }
    asked.end_trial();
    plain.end_trial();
    REQUIRE(asked.state_hash() == plain.state_hash());
  }
}

TEST_CASE("next_decision() announces decide()'s choice and its reason, and changes nothing") {
  std::array<std::size_t, kModeCount> seen{};
  for (const Setup& s : {Setup{"latent-33.maze", false, true}, Setup{"tolman-honzik-14-aliased.tmaze", true, false},
                         Setup{"aliased-corridors.maze", true, false}}) {
    INFO(s.world);
    run_twins(s, seen);
  }
  // Every reason was met at least once, so each was compared.
  for (Mode m : {Mode::kExploring, Mode::kRule, Mode::kValenced, Mode::kOperator}) {
    INFO(mode_name(m));
    CHECK(seen[static_cast<std::size_t>(m)] > 0);
  }
}

TEST_CASE("next_decision() refuses what decide() refuses, before a perception and out of range") {
  Agent a(Params{}, {1.0, 1.0}, 1);
  CHECK_THROWS_AS(a.next_decision(), std::logic_error);
  a.perceive({a.intern_token("x")});
  CHECK_THROWS_AS(a.next_decision(ResponseId{2}), std::out_of_range);
  const std::vector<ResponseId> bad = {5};
  CHECK_THROWS_AS(a.next_decision(std::nullopt, bad), std::out_of_range);
  const std::uint64_t before = a.state_hash();
  const Decision d = a.next_decision();
  CHECK(d.mode == Mode::kExploring);
  CHECK(a.state_hash() == before);
  CHECK(a.decide().response == d.response);
}

}  // namespace
}  // namespace srse
