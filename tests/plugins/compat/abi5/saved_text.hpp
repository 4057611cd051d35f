// tests/plugins/saved_text.hpp — the saved state of the test plugins as text, "NAME V1 V2 ... Vn.":
// only the canonical form loads, and the final "." makes every cut-short save invalid.
#pragma once

#include <array>
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

namespace srse_test {

template <std::size_t N>
std::vector<std::uint8_t> saved_text(const std::string& name, const std::array<std::uint64_t, N>& fields) {
  std::string text = name;
  for (const std::uint64_t v : fields) text += " " + std::to_string(v);
  text += ".";
  return {text.begin(), text.end()};
}

/// The fields of `bytes` if they are exactly saved_text(name, fields); false otherwise.
template <std::size_t N>
bool load_saved_text(const std::string& name, const std::vector<std::uint8_t>& bytes,
                     std::array<std::uint64_t, N>& fields) {
  const std::string text(bytes.begin(), bytes.end());
  std::size_t at = name.size();
  if (text.compare(0, at, name) != 0) return false;
  for (std::uint64_t& v : fields) {
    if (at >= text.size() || text[at] != ' ') return false;
    const auto [end, ec] = std::from_chars(text.data() + at + 1, text.data() + text.size(), v);
    if (ec != std::errc{}) return false;
    at = static_cast<std::size_t>(end - text.data());
  }
  return saved_text(name, fields) == bytes;
}

}  // namespace srse_test
