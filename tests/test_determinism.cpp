// A run is a function of its inputs and seed (srse-model(7), DETERMINISM): the same seed twice gives the same
// per-step hash sequence of the animat (agent + world); another seed gives another sequence.
#include <catch2/catch.hpp>

#include "run/animat.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

std::vector<std::uint64_t> hash_sequence(std::uint64_t seed, Params params = {}) {
  Animat animat(test::open_latent(seed), params, seed);
  std::vector<std::uint64_t> hashes;
  auto record = [&](const Animat& a, const Decision&) { hashes.push_back(a.state_hash()); };
  for (int trial = 1; trial <= 6; ++trial) {
    TrialSpec spec;
    spec.rewarded = trial >= 4;  // explore, then pursue the end location
    spec.max_steps = 3000;
    animat.run_trial(spec, record);
    hashes.push_back(animat.state_hash());
  }
  return hashes;
}

}  // namespace

TEST_CASE("the same seed twice gives the same per-step hash sequence") {
  const auto a = hash_sequence(42);
  const auto b = hash_sequence(42);
  REQUIRE(a.size() > 200);
  CHECK(a == b);
  const auto c = hash_sequence(43);
  CHECK(a != c);
  CHECK(a.front() != c.front());  // the seed matters from the first step
}

TEST_CASE("the same seed twice is identical also with VLPB and reward-boosted alpha") {
  Params p;
  p.vlpb = true;
  p.reward_boost = true;
  CHECK(hash_sequence(7, p) == hash_sequence(7, p));
  CHECK(hash_sequence(7, p) != hash_sequence(7));
}
