// The RNG and the project's bounded draws are locked by golden values (srse-model(7), DETERMINISM): changing
// any of them changes every recorded run, so a change must show up here first.
#include <catch2/catch.hpp>

#include <array>
#include <vector>

#include "srse/rng.hpp"

using namespace srse;

TEST_CASE("pcg32 matches the reference generator (pcg32-demo, seed 42, stream 54)") {
  // The first outputs of the PCG reference implementation's demo program.
  Rng rng(42u, 54u);
  const std::array<std::uint32_t, 6> expected = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                                                 0x83d2f293, 0xbfa4784b, 0xcbed606e};
  for (auto e : expected) CHECK(rng() == e);
}

TEST_CASE("raw state round trip continues the stream exactly") {
  Rng a(123, kAgentStream);
  for (int i = 0; i < 10; ++i) a();
  Rng b;
  b.set_raw(a.raw_state(), a.raw_increment());
  for (int i = 0; i < 100; ++i) REQUIRE(a() == b());
}

TEST_CASE("uniform_below golden values") {
  Rng rng(2026, kAgentStream);
  std::array<std::uint32_t, 12> got{};
  const std::uint32_t bounds[12] = {2, 3, 4, 5, 7, 10, 33, 100, 1000, 65537, 0x80000001u, 1};
  for (int i = 0; i < 12; ++i) got[i] = uniform_below(rng, bounds[i]);
  const std::array<std::uint32_t, 12> expected = {1, 0, 3, 4, 6, 6, 28, 77, 993, 32170, 2063497027, 0};
  CHECK(got == expected);
}

TEST_CASE("uniform_unit and bernoulli golden values") {
  Rng rng(7, kWorldStream);
  const double u0 = uniform_unit(rng), u1 = uniform_unit(rng);
  CHECK(u0 == 0x1.65756c79c2e4p-1);
  CHECK(u1 == 0x1.c501e82be361cp-1);
  Rng r2(99, kAgentStream);
  std::uint32_t bits = 0;
  for (int i = 0; i < 32; ++i) bits |= std::uint32_t{bernoulli(r2, 0.25)} << i;
  CHECK(bits == 0xe500ba84u);
}

TEST_CASE("mix_seed golden values") {
  CHECK(mix_seed(0, 0) == 0xe220a8397b1dcdafull);
  CHECK(mix_seed(1, 11) == 0x9afcd44d14cf8bfeull);
  CHECK(mix_seed(1, 11) != mix_seed(1, 12));
}

TEST_CASE("uniform_below stays in range and is unbiased") {
  Rng rng(5, kAgentStream);
  std::array<int, 7> counts{};
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto v = uniform_below(rng, 7);
    REQUIRE(v < 7);
    ++counts[v];
  }
  // chi-square with 6 degrees of freedom; 22.46 is the 0.999 quantile.
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  CHECK(chi2 < 22.46);
  CHECK(uniform_below(rng, 1) == 0);
  CHECK(uniform_below(rng, 0) == 0);
}

TEST_CASE("uniform_unit is in [0, 1); bernoulli's edges consume no draws") {
  Rng rng(11, kAgentStream);
  for (int i = 0; i < 10000; ++i) {
    const double u = uniform_unit(rng);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
  }
  Rng a(3, 3), b(3, 3);
  CHECK_FALSE(bernoulli(a, 0.0));
  CHECK(bernoulli(a, 1.0));
  CHECK_FALSE(bernoulli(a, -1.0));
  CHECK(a() == b());  // no draw was consumed
}

TEST_CASE("uniform_among: the full list is uniform_below's draw; one entry consumes nothing") {
  srse::Rng a(42, 54), b(42, 54);
  const std::vector<std::uint32_t> all{0, 1, 2, 3}, some{1, 3}, one{2};
  for (int i = 0; i < 1000; ++i) REQUIRE(srse::uniform_among(a, all, 4) == srse::uniform_below(b, 4));
  for (int i = 0; i < 1000; ++i) REQUIRE(srse::uniform_among(a, {}, 4) == srse::uniform_below(b, 4));
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t r = srse::uniform_among(a, some, 4);
    REQUIRE(r == some[srse::uniform_below(b, 2)]);
  }
  const std::uint64_t before = a.raw_state();
  CHECK(srse::uniform_among(a, one, 4) == 2);
  CHECK(a.raw_state() == before);
}
