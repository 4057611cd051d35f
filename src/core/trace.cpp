#include "core/trace.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/sign_table.hpp"

namespace srse {

void Trace::restore_loaded(std::size_t capacity, Step now, const SignTable& signs,
                           std::size_t responses) {
  const auto bad = [](const char* what) { throw std::invalid_argument(what); };
  if (size_ > capacity) bad("trace longer than trace-length");
  for (std::size_t i = 0; i < size_; ++i) {
    const TraceEntry& e = ring_[i];
    if (i > 0 && e.step <= ring_[i - 1].step) bad("trace steps are not increasing");
    if (e.step >= now) bad("trace step is not in the past");
    for (TokenId t : e.tokens)
      if (t >= signs.token_count()) bad("trace token out of range");
    // The trace holds what the world reported, sorted (studies search it).
    if (!std::is_sorted(e.tokens.begin(), e.tokens.end()) ||
        std::adjacent_find(e.tokens.begin(), e.tokens.end()) != e.tokens.end())
      bad("trace tokens are not sorted and unique");
    for (TokenId t : e.tokens)
      if (signs.temporal(t) != nullptr) bad("trace token is a temporal token");
    for (SignId s : e.signs)
      if (s >= signs.size()) bad("trace sign out of range");
    if (e.response != kNone && e.response >= responses) bad("trace response out of range");
  }
  // Oldest first from slot 0, the newest at head_: the ring as push() would leave it.
  ring_.resize(capacity);
}

}  // namespace srse
