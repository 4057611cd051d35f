// run/knowledge.cpp — ACS2's knowledge measure (knowledge.hpp).
#include "run/knowledge.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <utility>

namespace srse {

namespace {

std::vector<std::uint8_t> key_of(const TrueState& truth) {
  std::vector<std::uint8_t> key;
  truth.key(key);
  return key;
}

std::vector<std::uint32_t> observed(const World& w) {
  std::vector<std::uint32_t> tokens;
  w.observe(tokens);
  std::sort(tokens.begin(), tokens.end());
  tokens.erase(std::unique(tokens.begin(), tokens.end()), tokens.end());
  return tokens;
}

}  // namespace

std::optional<TransitionTable> enumerate_transitions(World& copy, std::uint64_t seed,
                                                     const std::vector<std::uint8_t>& running,
                                                     std::size_t max_states) {
  const TrueState* truth = find_capability<TrueState>(std::as_const(copy));
  if (truth == nullptr) return std::nullopt;
  // Keys are ordered bytes: the visit, and so the table, is a function of the world alone.
  std::map<std::vector<std::uint8_t>, std::size_t> index;
  std::vector<std::vector<std::uint8_t>> saved;  // per state, its saved bytes
  std::vector<std::vector<std::uint8_t>> keys;
  const auto visit = [&](std::vector<std::uint8_t> key) {
    if (index.emplace(key, saved.size()).second) {
      saved.push_back(copy.save());
      keys.push_back(std::move(key));
    }
  };
  copy.reset(seed);
  visit(key_of(*truth));
  if (!running.empty()) {
    copy.load(running);
    visit(key_of(*truth));
  }
  TransitionTable table;
  std::vector<std::uint32_t> responses;
  for (std::size_t i = 0; i < saved.size(); ++i) {
    if (saved.size() > max_states) return std::nullopt;
    copy.load(saved[i]);
    if (copy.done()) continue;  // the trial is over there: no response is taken from it
    const std::vector<std::uint32_t> before = observed(copy);
    copy.legal_responses(responses);
    for (const std::uint32_t r : responses) {
      copy.load(saved[i]);
      copy.act(r);
      std::vector<std::uint8_t> key = key_of(*truth);
      if (key == keys[i]) continue;  // the response left the state as it was
      table.transitions.push_back(WorldTransition{before, r, observed(copy)});
      visit(std::move(key));
    }
  }
  table.states = saved.size();
  return table;
}

Knowledge measure_knowledge(const Agent& agent, const std::vector<std::string>& world_tokens,
                            const TransitionTable& table, double threshold) {
  const SignTable& signs = agent.signs();
  const HypothesisStore& store = agent.hypotheses();
  std::vector<TokenId> agent_token(world_tokens.size(), kNone);
  for (std::size_t i = 0; i < world_tokens.size(); ++i) agent_token[i] = signs.find_token(world_tokens[i]);
  const auto as_agent = [&](const std::vector<std::uint32_t>& tokens, std::vector<TokenId>& out) {
    out.clear();
    bool all = true;
    for (const std::uint32_t t : tokens) {
      const TokenId a = t < agent_token.size() ? agent_token[t] : kNone;
      if (a == kNone) all = false;
      else out.push_back(a);
    }
    std::sort(out.begin(), out.end());
    return all;
  };
  const auto holds = [&](SignId s, const std::vector<TokenId>& tokens) {
    const auto& items = signs.items(s);
    return std::includes(tokens.begin(), tokens.end(), items.begin(), items.end());
  };

  Knowledge k;
  k.total = table.transitions.size();
  std::vector<TokenId> before, after;
  std::vector<SignId> active;
  std::vector<bool> covered;
  for (const WorldTransition& t : table.transitions) {
    as_agent(t.before, before);
    // A token after that the agent has never interned is predicted by nothing.
    if (!as_agent(t.after, after) || after.empty()) continue;
    // The signs that hold before: each token's own, and every conjunction of tokens all there.
    active.clear();
    for (const TokenId tok : before) {
      if (const SignId s = signs.token_sign(tok); s != kNone) active.push_back(s);
      for (const SignId s : signs.conjunctions_with(tok))
        if (holds(s, before)) active.push_back(s);
    }
    std::sort(active.begin(), active.end());
    active.erase(std::unique(active.begin(), active.end()), active.end());
    covered.assign(after.size(), false);
    for (const SignId s1 : active) {
      for (const OutArc& a : store.activated_by(s1, t.response)) {
        if (a.delay != 1 || !(a.cm > threshold) || !holds(a.s2, after)) continue;
        for (const TokenId item : signs.items(a.s2))
          covered[static_cast<std::size_t>(std::lower_bound(after.begin(), after.end(), item) - after.begin())] = true;
      }
    }
    if (std::all_of(covered.begin(), covered.end(), [](bool c) { return c; })) ++k.known;
  }
  return k;
}

}  // namespace srse
