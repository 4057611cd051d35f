// srse/rng.hpp — the one random number generator of srse and its bounded draws.
//
// Exact reproducibility (srse-model(7), DETERMINISM) rests on this file: pcg32 from Debian's libpcg-cpp-dev,
// and our own bounded integer and real draws, because the standard library's distributions are
// allowed to differ between implementations. The draws below are locked by golden-value tests
// (tests/test_rng.cpp); changing them changes every recorded run.
#pragma once

#include <cstdint>
#include <span>

#include <pcg_random.hpp>

namespace srse {

/// pcg32 (XSH-RR 64/32 with a selectable stream) with access to its raw state, so that the state
/// can be hashed and checkpointed exactly.
class Rng : public pcg32 {
 public:
  Rng() : pcg32(0u, 0u) {}
  Rng(std::uint64_t seed, std::uint64_t stream) : pcg32(seed, stream) {}

  std::uint64_t raw_state() const { return state_; }
  std::uint64_t raw_increment() const { return increment(); }
  /// Restores a state read by raw_state()/raw_increment(). The increment of a pcg32 stream is
  /// always odd; an even one is forced odd, so no caller can put the engine in an invalid state.
  void set_raw(std::uint64_t state, std::uint64_t increment) {
    state_ = state;
    inc_ = increment | 1u;
  }
};

/// Stream numbers keep the agent's and the world's draws independent for the same seed.
inline constexpr std::uint64_t kAgentStream = 0x5352'5345'4147'4e54ull;  // "SRSEAGNT"
inline constexpr std::uint64_t kWorldStream = 0x5352'5345'574f'524cull;  // "SRSEWORL"

/// A uniform integer in [0, n), n >= 1, without modulo bias (Lemire's multiply-and-reject,
/// 32-bit). Consumes one or more draws; n == 1 consumes none.
inline std::uint32_t uniform_below(Rng& rng, std::uint32_t n) {
  if (n <= 1) return 0;
  std::uint64_t m = std::uint64_t{rng()} * n;
  auto low = static_cast<std::uint32_t>(m);
  if (low < n) {
    const std::uint32_t threshold = (0u - n) % n;
    while (low < threshold) {
      m = std::uint64_t{rng()} * n;
      low = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::uint32_t>(m >> 32);
}

/// One of `available` drawn uniformly, available[uniform_below(rng, size)], or, when it is empty,
/// uniform_below(rng, n): the mask of srse-plugin(7), legal_responses(). With the full list
/// 0 .. n-1 it is exactly the draw uniform_below(rng, n), so a world that lists every response
/// gives the same run as no mask; a list of one consumes no draw. The caller checks the entries.
inline std::uint32_t uniform_among(Rng& rng, std::span<const std::uint32_t> available,
                                   std::uint32_t n) {
  if (available.empty()) return uniform_below(rng, n);
  return available[uniform_below(rng, static_cast<std::uint32_t>(available.size()))];
}

/// A uniform real in [0, 1) with 53 random bits (two draws).
inline double uniform_unit(Rng& rng) {
  const std::uint64_t hi = rng() >> 6;  // 26 bits
  const std::uint64_t lo = rng() >> 5;  // 27 bits
  return static_cast<double>((hi << 27) | lo) * 0x1.0p-53;
}

/// True with probability p. p <= 0 is always false and p >= 1 always true, and neither consumes
/// a draw: λ = 0 and λ = 1 are exact, and do not shift the stream.
inline bool bernoulli(Rng& rng, double p) {
  if (!(p > 0.0)) return false;
  if (p >= 1.0) return true;
  return uniform_unit(rng) < p;
}

}  // namespace srse

namespace srse {

/// Derives an independent 64-bit seed from a run's seed and an index (splitmix64 finaliser):
/// trial k of a run reseeds its world with mix_seed(seed, k).
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace srse
