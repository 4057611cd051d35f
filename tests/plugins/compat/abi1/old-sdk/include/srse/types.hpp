// srse/types.hpp — identifiers and the canonical state hash shared by the model, the host and
// world plugins.
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>

namespace srse {

using TokenId = std::uint32_t;       ///< an interned token name (agent side)
using SignId = std::uint32_t;        ///< a sign: a conjunction of tokens
using ResponseId = std::uint32_t;    ///< index into the world's response table
using HypothesisId = std::uint32_t;  ///< index into the agent's hypothesis store
using Step = std::uint64_t;          ///< the agent's step counter (one per perception)

inline constexpr std::uint32_t kNone = 0xffffffffu;

/// FNV-1a 64 over canonical content. Every stateful object that matters feeds its fields into
/// one of these, in a fixed order, so that a run's per-step hash sequence is its identity.
class StateHasher {
 public:
  static constexpr std::uint64_t kOffset = 0xcbf29ce484222325ull;
  static constexpr std::uint64_t kPrime = 0x100000001b3ull;

  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= kPrime;
    }
  }
  /// Integers are fed little-endian whatever the host, so hashes agree across machines.
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h_ ^= static_cast<unsigned char>(v >> (8 * i));
      h_ *= kPrime;
    }
  }
  void u32(std::uint32_t v) { u64(v); }
  /// Doubles are hashed by bit pattern: exact, not approximately equal.
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void str(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = kOffset;
};

}  // namespace srse
