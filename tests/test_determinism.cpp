// A run is a function of its inputs and seed (srse-model(7), DETERMINISM): the same seed gives the
// same per-step hash sequence of the animat (agent + world) in another process, where addresses,
// allocation order and the heap's contents differ (address-space layout randomisation); another
// seed gives another sequence. The sequences of other processes come from this executable run
// again on its hidden test case "[.hash-sequence]".
#include <catch2/catch.hpp>

#include <stdio.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "run/animat.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

std::vector<std::uint64_t> hash_sequence(std::uint64_t seed, Params params = {}) {
  Animat animat(test::latent_source(), {}, params, seed);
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

Params vlpb_params(bool vlpb) {
  Params p;
  p.vlpb = vlpb;
  p.reward_boost = vlpb;
  return p;
}

// The hash sequence of `seed` (with VLPB and reward-boosted alpha if `vlpb`) computed by another
// process: this executable, run on "[.hash-sequence]".
std::vector<std::uint64_t> hash_sequence_in_child(std::uint64_t seed, bool vlpb) {
  const std::string cmd = "SRSE_DETERMINISM_SEED=" + std::to_string(seed) +
                          " SRSE_DETERMINISM_VLPB=" + (vlpb ? "1" : "0") + " '" +
                          std::filesystem::read_symlink("/proc/self/exe").string() +
                          "' '[.hash-sequence]' 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  INFO(cmd << ":\n" << out);
  REQUIRE(::pclose(p) == 0);
  std::vector<std::uint64_t> hashes;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("hash ", 0) == 0) hashes.push_back(std::stoull(line.substr(5), nullptr, 16));
  return hashes;
}

}  // namespace

TEST_CASE("the per-step hash sequence of one process", "[.hash-sequence]") {
  const char* seed = std::getenv("SRSE_DETERMINISM_SEED");
  const char* vlpb = std::getenv("SRSE_DETERMINISM_VLPB");
  REQUIRE(seed != nullptr);
  for (std::uint64_t h : hash_sequence(std::stoull(seed), vlpb_params(vlpb != nullptr && *vlpb == '1')))
    std::cout << "hash " << std::hex << h << std::dec << '\n';
}

TEST_CASE("the same seed in two processes gives the same per-step hash sequence") {
  const auto a = hash_sequence_in_child(42, false);
  const auto b = hash_sequence_in_child(42, false);
  REQUIRE(a.size() > 200);
  CHECK(a == b);
  CHECK(hash_sequence(42) == a);  // and in this one
  const auto c = hash_sequence_in_child(43, false);
  REQUIRE(c.size() > 200);
  CHECK(a != c);
  CHECK(a.front() != c.front());  // the seed matters from the first step
}

TEST_CASE("the same seed in two processes is identical also with VLPB and reward-boosted alpha") {
  const auto a = hash_sequence_in_child(7, true);
  REQUIRE(a.size() > 200);
  CHECK(a == hash_sequence_in_child(7, true));
  CHECK(a != hash_sequence_in_child(7, false));
}
