#include "core/sign_table.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace srse {

TokenId SignTable::new_token(std::string_view name) {
  const auto id = static_cast<TokenId>(token_names_.size());
  token_names_.emplace_back(name);
  token_sign_.push_back(kNone);
  conjunctions_with_token_.emplace_back();
  return id;
}

TokenId SignTable::intern_token(std::string_view name) {
  if (auto it = token_ids_.find(name); it != token_ids_.end()) return it->second;
  const TokenId id = new_token(name);
  token_ids_.emplace(std::string(name), id);
  return id;
}

TokenId SignTable::temporal_token(TokenId base, std::uint32_t lag) {
  std::vector<TokenId> found;
  temporal_of(base, lag, found);
  if (!found.empty()) return found.front();
  // Not in token_ids_: a world token of the same name stays a token of its own.
  const TokenId id = new_token(token_names_[base] + "@-" + std::to_string(lag));
  if (temporal_by_base_.size() <= base) temporal_by_base_.resize(base + 1);
  temporal_by_base_[base].emplace_back(lag, id);
  temporal_.push_back(TemporalToken{id, base, lag});
  return id;
}

const TemporalToken* SignTable::temporal(TokenId t) const {
  auto it = std::lower_bound(temporal_.begin(), temporal_.end(), t,
                             [](const TemporalToken& x, TokenId id) { return x.token < id; });
  return it != temporal_.end() && it->token == t ? &*it : nullptr;
}

TokenId SignTable::find_token(std::string_view name) const {
  auto it = token_ids_.find(name);
  return it == token_ids_.end() ? kNone : it->second;
}

SignId SignTable::make_sign(std::vector<TokenId> items) {
  std::sort(items.begin(), items.end());
  items.erase(std::unique(items.begin(), items.end()), items.end());
  if (auto it = sign_ids_.find(items); it != sign_ids_.end()) return it->second;
  const auto id = static_cast<SignId>(items_.size());
  if (items.size() == 1)
    token_sign_[items[0]] = id;
  else {
    for (TokenId t : items) conjunctions_with_token_[t].push_back(id);  // ids ascend: sorted
    ++conjunctions_;
  }
  sign_ids_.emplace(items, id);
  tally_.push_back(Tally{0, 0, static_cast<std::uint32_t>(items.size())});
  items_.push_back(std::move(items));
  return id;
}

SignId SignTable::find_sign(const std::vector<TokenId>& items) const {
  auto it = sign_ids_.find(items);
  return it == sign_ids_.end() ? kNone : it->second;
}

std::string SignTable::sign_name(SignId s) const {
  std::string name;
  for (TokenId t : items_[s]) {
    if (!name.empty()) name += '&';
    name += token_names_[t];
  }
  return name;
}

std::vector<std::string> split_sign_text(std::string_view text) {
  std::vector<std::string> parts;
  while (true) {
    const auto amp = text.find('&');
    parts.emplace_back(text.substr(0, amp));
    if (amp == std::string_view::npos) return parts;
    text.remove_prefix(amp + 1);
  }
}

SignId SignTable::parse_sign(std::string_view text) const {
  std::vector<TokenId> items;
  for (const std::string& part : split_sign_text(text)) {
    const TokenId t = find_token(part);
    if (t == kNone) return kNone;
    items.push_back(t);
  }
  std::sort(items.begin(), items.end());
  items.erase(std::unique(items.begin(), items.end()), items.end());
  return find_sign(items);
}

void SignTable::activate(const std::vector<TokenId>& tokens, std::vector<SignId>& active) {
  active.clear();
  ++epoch_;
  // One token in no conjunction (every step of a grid world without them): its sign alone.
  if (tokens.size() == 1 && conjunctions_with_token_[tokens[0]].empty()) {
    if (token_sign_[tokens[0]] != kNone) active.push_back(token_sign_[tokens[0]]);
    return;
  }
  for (TokenId t : tokens) {
    if (token_sign_[t] != kNone) active.push_back(token_sign_[t]);
    for (SignId s : conjunctions_with_token_[t]) {
      Tally& c = tally_[s];
      if (c.stamp != epoch_) {
        c.stamp = epoch_;
        c.hits = 0;
      }
      if (++c.hits == c.items) active.push_back(s);
    }
  }
  if (!std::is_sorted(active.begin(), active.end())) std::sort(active.begin(), active.end());
}

namespace {
[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }
}  // namespace

// Rebuilt through the table's own operations, in id order: each token, temporal token and sign
// must come out with the id it was saved under.
void SignTable::restore_loaded(std::uint32_t max_lag) {
  const SignTable loaded = std::move(*this);
  *this = SignTable{};
  restore_tokens(loaded, max_lag);
  if (loaded.perceived_.size() > loaded.token_names_.size()) bad("more token flags than tokens");
  for (auto f : loaded.perceived_)
    if (f > 1) bad("token flag is not 0 or 1");
  perceived_ = loaded.perceived_;
  for (std::size_t i = 0; i < loaded.items_.size(); ++i) {
    const auto& items = loaded.items_[i];
    if (items.empty()) bad("a sign has no items");
    for (TokenId t : items)
      if (t >= token_count()) bad("sign item out of range");
    if (!std::is_sorted(items.begin(), items.end()) ||
        std::adjacent_find(items.begin(), items.end()) != items.end())
      bad("sign items are not sorted and unique");
    if (make_sign(items) != i) bad("a sign appears twice");
  }
}

// Temporal tokens are made from their base (an earlier world token) where they stand.
void SignTable::restore_tokens(const SignTable& loaded, std::uint32_t max_lag) {
  const auto& names = loaded.token_names_;
  const auto& temporal = loaded.temporal_;
  for (std::size_t i = 0; i < temporal.size(); ++i) {
    const TemporalToken& t = temporal[i];
    if (t.token >= names.size() || (i > 0 && t.token <= temporal[i - 1].token))
      bad("temporal token out of range or order");
    if (t.base >= t.token || t.lag < 1 || t.lag > max_lag) bad("temporal token's base or lag out of range");
  }
  std::size_t next_temporal = 0;
  for (std::size_t t = 0; t < names.size(); ++t) {
    if (next_temporal < temporal.size() && temporal[next_temporal].token == t) {
      const TemporalToken& tt = temporal[next_temporal++];
      if (this->temporal(tt.base) != nullptr) bad("temporal token of a temporal token");
      if (temporal_token(tt.base, tt.lag) != t || token_name(static_cast<TokenId>(t)) != names[t])
        bad("temporal token '" + names[t] + "' does not match its base and lag");
      continue;
    }
    if (intern_token(names[t]) != t) bad("token '" + names[t] + "' appears twice");
  }
}

}  // namespace srse
