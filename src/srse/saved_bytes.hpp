// srse/saved_bytes.hpp — a world's saved state as bytes (srse-plugin(7), SAVED STATE): a writer
// of little-endian integers and exact doubles, and a reader that checks every read against the
// bytes there are. Header-only; it needs nothing but the C++ standard library and world.hpp.
//
//   std::vector<std::uint8_t> save() const override {
//     return srse::ByteWriter("GMZ1").u32(row_).u32(col_).u64(steps_).bytes();
//   }
//   void load(const std::vector<std::uint8_t>& bytes) override {
//     srse::ByteReader in(bytes, "grid-maze: saved state");
//     in.size(20);                     // "grid-maze: saved state has 19 bytes, expected 20"
//     in.magic("GMZ1");                // "... does not start with the magic 'GMZ1'"
//     const std::uint32_t row = in.u32(), col = in.u32();
//     const std::uint64_t steps = in.u64();
//     in.end();                        // every byte read
//     if (!open(row, col)) in.fail("puts the robot on a wall");
//     row_ = row, col_ = col, steps_ = steps;   // assigned only when all is checked
//   }
//
// Integers are little-endian whatever the host, doubles their IEEE-754 bit pattern, so a state
// saved on one machine loads on another and compares equal bit for bit.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <srse/world.hpp>

namespace srse {

class ByteWriter {
 public:
  /// Starts with `magic`, the layout's name and version (e.g. "GMZ1"), if any.
  explicit ByteWriter(std::string_view magic = {}) { bytes_.insert(bytes_.end(), magic.begin(), magic.end()); }

  ByteWriter& u8(std::uint8_t v) { return le(v, 1); }
  ByteWriter& u32(std::uint32_t v) { return le(v, 4); }
  ByteWriter& u64(std::uint64_t v) { return le(v, 8); }
  ByteWriter& boolean(bool v) { return le(v ? 1 : 0, 1); }
  /// The bit pattern: exact, and the same on every machine.
  ByteWriter& f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return le(bits, 8);
  }
  /// A u64 length, then the bytes.
  ByteWriter& str(std::string_view s) {
    u64(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    return *this;
  }

  const std::vector<std::uint8_t>& bytes() const& { return bytes_; }
  std::vector<std::uint8_t> bytes() && { return std::move(bytes_); }

 private:
  ByteWriter& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  std::vector<std::uint8_t> bytes_;
};

/// Reads what a ByteWriter wrote. Every failure throws WorldError "<what> <why>", `what` naming
/// the plugin and the state ("grid-maze: saved state"); nothing is read past the end.
class ByteReader {
 public:
  ByteReader(const std::vector<std::uint8_t>& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  /// Refuses bytes of another size: "has N bytes, expected M".
  void size(std::size_t expected) const {
    if (bytes_.size() != expected)
      fail("has " + std::to_string(bytes_.size()) + " bytes, expected " + std::to_string(expected));
  }
  /// Refuses bytes that do not continue with `magic`: "does not start with the magic 'GMZ1'".
  void magic(std::string_view magic) {
    if (left() < magic.size() || std::memcmp(bytes_.data() + at_, magic.data(), magic.size()) != 0)
      fail("does not start with the magic '" + std::string(magic) + "'");
    at_ += magic.size();
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  /// 0 or 1; anything else: "has a flag that is neither 0 nor 1".
  bool boolean() {
    const std::uint8_t v = u8();
    if (v > 1) fail("has a flag that is neither 0 nor 1");
    return v == 1;
  }
  double f64() {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// A u64 length, then that many bytes (at most what is left).
  std::string str() {
    const std::uint64_t n = u64();
    if (n > left()) fail("is cut short (a string of " + std::to_string(n) + " bytes, " + std::to_string(left()) + " left)");
    std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return s;
  }
  /// Refuses bytes left over: "has N bytes more than its layout".
  void end() const {
    if (left() != 0) fail("has " + std::to_string(left()) + " bytes more than its layout");
  }
  std::size_t left() const { return bytes_.size() - at_; }

  /// Throws WorldError "<what> <why>".
  [[noreturn]] void fail(const std::string& why) const { throw WorldError(what_ + " " + why); }

 private:
  std::uint64_t le(std::size_t n) {
    if (left() < n) fail("is cut short (" + std::to_string(bytes_.size()) + " bytes)");
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{bytes_[at_ + i]} << (8 * i);
    at_ += n;
    return v;
  }
  const std::vector<std::uint8_t>& bytes_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace srse
