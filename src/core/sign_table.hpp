// core/sign_table.hpp — tokens and signs (paper §2).
//
// Tokens are what a world reports each step, interned to dense ids. Signs are conjunctions of
// tokens (a sorted set of items); a sign is active when all its items hold now. Active signs are
// found from the active tokens through a token → signs index, never by testing every sign, so
// the cost of activation depends on the active tokens, not on how many signs exist.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/fields.hpp"
#include "srse/types.hpp"

namespace srse {

/// The token names of a sign's text "a&b&c", in order; empty parts are kept (as ""), so a
/// caller can reject "a&&b".
std::vector<std::string> split_sign_text(std::string_view text);

/// A temporal token (paper §2.3, differentiation from the token trace): `base` was active `lag`
/// steps before the current one. It is never reported by a world; the agent derives it from its
/// token trace, and its name, "base@-lag", is not one a world token can take from it (a world
/// token of that name is another token).
struct TemporalToken {
  TokenId token = 0;
  TokenId base = 0;
  std::uint32_t lag = 0;
  friend bool operator==(const TemporalToken&, const TemporalToken&) = default;
};
SRSE_FIELDS(TemporalToken, "temporal token") {
  v("token", s.token), v("base", s.base), v("lag", s.lag);
}

class SignTable {
 public:
  /// The id of a token name, interning it if new. Interning does not mean the token was seen.
  TokenId intern_token(std::string_view name);
  /// kNone if the name was never interned.
  TokenId find_token(std::string_view name) const;
  const std::string& token_name(TokenId t) const { return token_names_[t]; }
  /// The temporal token "base was active `lag` steps ago", made if new (lag >= 1, base a world
  /// token).
  TokenId temporal_token(TokenId base, std::uint32_t lag);
  /// The temporal token t, or nullptr for a world token.
  const TemporalToken* temporal(TokenId t) const;
  /// Every temporal token, in id order.
  const std::vector<TemporalToken>& temporal_tokens() const { return temporal_; }
  /// Appends the temporal tokens of `base` at `lag` (none, or one) to `out`.
  void temporal_of(TokenId base, std::uint32_t lag, std::vector<TokenId>& out) const {
    if (base >= temporal_by_base_.size()) return;
    for (const auto& [l, t] : temporal_by_base_[base])
      if (l == lag) out.push_back(t);
  }
  std::size_t token_count() const { return token_names_.size(); }
  /// Gives every interned token its perceived flag (not set yet): the flags cover the tokens
  /// interned so far, and no more, so that the saved state says which were interned since.
  void cover_perceived() {
    if (perceived_.size() < token_names_.size()) perceived_.resize(token_names_.size(), 0);
  }
  /// Notes that token t (covered by cover_perceived()) is perceived; true the first time.
  bool first_perceived(TokenId t) {
    if (perceived_[t]) return false;
    perceived_[t] = 1;
    return true;
  }

  /// The sign with exactly these items (sorted, unique, each an interned token), created if new.
  SignId make_sign(std::vector<TokenId> items);
  /// kNone if no sign has exactly these items.
  SignId find_sign(const std::vector<TokenId>& items) const;
  /// The one-token sign of t, or kNone.
  SignId token_sign(TokenId t) const { return t < token_sign_.size() ? token_sign_[t] : kNone; }
  /// The signs of two or more items that contain token t (ascending).
  const std::vector<SignId>& conjunctions_with(TokenId t) const { return conjunctions_with_token_[t]; }
  /// Whether any sign has two or more items (a conjunction, or a sign with a temporal token).
  bool has_conjunctions() const { return conjunctions_ > 0; }
  const std::vector<TokenId>& items(SignId s) const { return items_[s]; }
  std::size_t size() const { return items_.size(); }
  /// "loc:1,4" for a one-token sign, "a&b" for a conjunction.
  std::string sign_name(SignId s) const;
  /// Parses "a&b&c" into a sign of known tokens; kNone if a token is unknown or the text empty.
  SignId parse_sign(std::string_view text) const;

  /// Fills `active` (ascending) with every sign whose items all hold in `tokens` (ascending,
  /// unique). Cost: the sum over active tokens of the number of conjunctions containing each.
  void activate(const std::vector<TokenId>& tokens, std::vector<SignId>& active);

  /// Checks the fields a saved state gave (tokens, their flags, signs, temporal tokens of lag
  /// 1..max_lag) and builds the indices from them; throws std::invalid_argument naming what
  /// is inconsistent.
  void restore_loaded(std::uint32_t max_lag);

 private:
  SRSE_FIELDS_ACCESS(SignTable);
  TokenId new_token(std::string_view name);
  void restore_tokens(const SignTable& loaded, std::uint32_t max_lag);
  std::vector<std::string> token_names_;
  std::vector<std::uint8_t> perceived_;                      // per token covered: perceived yet
  std::vector<TemporalToken> temporal_;                      // by id of the temporal token
  std::vector<std::vector<std::pair<std::uint32_t, TokenId>>> temporal_by_base_;  // (lag, token)
  std::map<std::string, TokenId, std::less<>> token_ids_;
  std::vector<std::vector<TokenId>> items_;                 // per sign
  std::map<std::vector<TokenId>, SignId> sign_ids_;         // items → sign
  std::vector<SignId> token_sign_;                          // per token: its one-token sign
  // Per token: the signs of two or more items containing it (a one-token sign is active with
  // its token and needs no count, so a step of one-token signs reads no per-sign record).
  std::vector<std::vector<SignId>> conjunctions_with_token_;
  std::size_t conjunctions_ = 0;  // signs of two or more items
  // Activation scratch, one record per sign so that counting a sign touches one cache line:
  // hits is valid only where stamp == epoch_; items is the sign's item count.
  struct Tally {
    std::uint64_t stamp = 0;
    std::uint32_t hits = 0;
    std::uint32_t items = 0;
  };
  std::vector<Tally> tally_;
  std::uint64_t epoch_ = 0;
};

/// Part of the agent's saved state (class versions are the agent's: temporal tokens came in 2).
SRSE_FIELDS(SignTable, "signs") {
  v("tokens", s.token_names_), v("token_seen", s.perceived_), v("signs", s.items_);
  v("temporal_tokens", s.temporal_, 2);
}

}  // namespace srse
