// run/knowledge.hpp — ACS2's knowledge measure: the share of the world's transitions that the
// agent's reliable hypotheses predict (srse-model(7), KNOWLEDGE).
//
// An analysis, not part of the model: it reads the agent through its const accessors and the
// world through a copy, never the running animat's world or its draws.
//
// The transitions. On a copy of the world (a world of the same source and parameters, made for
// the purpose), every state reachable from the copy's start and from the running world's state
// (given as its saved bytes) is visited breadth first, each state told by its true state's key
// (srse::TrueState). From each state that is not done, each listed response (legal_responses)
// is taken from that state (load, act): where the key changes, (what is observed before, the
// response, what is observed after) is a transition. A response that leaves the state as it was
// (a move into a wall) is not one, as in ACS2's maze measure (Butz and Stolzmann; pyalcs's
// maze_knowledge counts the moves between cells). A world without a true state, or with more
// than `max_states` states, has no table.
//
// The measure. A transition is known when every token observed after it is predicted by a
// reliable hypothesis activated before it: s1 + r1 ->1 s2 with r1 the transition's response,
// every item of s1 a world token observed before, every item of s2 a world token observed after
// (the token among them), and Cm above `threshold`. (A sign with a temporal token needs the
// trace, which a state does not give: such hypotheses do not count.) In a world that perceives
// one token a state, as grid-maze does, this is ACS2's rule: a reliable classifier whose
// condition matches and whose anticipation is the next perception.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/agent.hpp"
#include "srse/world.hpp"

namespace srse {

/// One transition of the world: the world tokens observed before and after (sorted, unique) and
/// the response between.
struct WorldTransition {
  std::vector<std::uint32_t> before;
  ResponseId response = kNone;
  std::vector<std::uint32_t> after;
};

/// Every transition of a world's reachable states, in the order of the breadth-first visit.
struct TransitionTable {
  std::size_t states = 0;  ///< true states visited (done ones included)
  std::vector<WorldTransition> transitions;
};

/// The most states enumerate_transitions visits by default.
inline constexpr std::size_t kMaxKnowledgeStates = 10000;

/// The transitions of `copy`'s world (see the top), reset with `seed` and from the state
/// `running` (the running world's save(); empty for none). `copy` is left in an unspecified
/// state. nullopt if the world offers no true state or has more than `max_states` states.
/// Throws what the world throws (WorldError).
std::optional<TransitionTable> enumerate_transitions(World& copy, std::uint64_t seed,
                                                     const std::vector<std::uint8_t>& running,
                                                     std::size_t max_states = kMaxKnowledgeStates);

/// How many of a table's transitions are known.
struct Knowledge {
  std::size_t known = 0;
  std::size_t total = 0;
  /// known / total, 0 for a table without transitions.
  double share() const { return total == 0 ? 0.0 : static_cast<double>(known) / static_cast<double>(total); }
};

/// The agent's knowledge of `table` (see the top). `world_tokens` are the world's token names
/// (info().tokens), which the agent interns by name. `threshold`: the Cm above which a
/// hypothesis is reliable (the agent's reliable_rate, srse-model(7) KNOWLEDGE).
Knowledge measure_knowledge(const Agent& agent, const std::vector<std::string>& world_tokens,
                            const TransitionTable& table, double threshold);

}  // namespace srse
