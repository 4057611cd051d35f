// io/state_archive.hpp — Cereal serialisation of the model's and the run's state.
//
// Payloads are Cereal portable-binary archives, little-endian, of versioned classes
// (CEREAL_CLASS_VERSION; a version newer than this build knows is rejected). Every container
// is written as a u64 count followed by its elements and read back through load_count(), which
// caps the count against the bytes still unread: a hostile count inside a payload with a valid
// checksum cannot make the loader allocate more than a small multiple of the file's size.
#pragma once

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <cereal/archives/portable_binary.hpp>
#include <cereal/cereal.hpp>

#include "core/agent_state.hpp"
#include "run/animat.hpp"

namespace srse {

/// Bad content in a file; what() is "<what failed>: <why>" (the caller adds the file name).
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input archive for payloads: knows how many bytes are left, so counts can be capped.
class CheckedInputArchive : public cereal::PortableBinaryInputArchive {
 public:
  CheckedInputArchive(std::istream& in, std::uint64_t size)
      : cereal::PortableBinaryInputArchive(in, Options::LittleEndian()), in_(&in), size_(size) {}
  std::uint64_t bytes_left() const {
    const auto pos = in_->tellg();
    return pos < 0 || std::uint64_t(pos) > size_ ? 0 : size_ - std::uint64_t(pos);
  }

 private:
  std::istream* in_;
  std::uint64_t size_;
};

namespace state_archive {

constexpr std::uint32_t kVersion = 1;

template <class A>
void check_version(std::uint32_t version, const char* what) {
  if (version > kVersion)
    throw FormatError(std::string("payload: ") + what + " state version " +
                      std::to_string(version) + " is newer than this srse (reads " +
                      std::to_string(kVersion) + ")");
  if (version == 0) throw FormatError(std::string("payload: ") + what + " state version 0");
}

/// Reads a count and checks that `min_bytes_each` bytes per element are still unread.
template <class A>
std::uint64_t load_count(A& ar, std::uint64_t min_bytes_each) {
  std::uint64_t n = 0;
  ar(n);
  if (const auto* c = dynamic_cast<const CheckedInputArchive*>(&ar)) {
    const std::uint64_t left = c->bytes_left();
    if (min_bytes_each == 0) min_bytes_each = 1;
    if (n > left / min_bytes_each)
      throw FormatError("payload: a size field claims " + std::to_string(n) +
                        " elements but only " + std::to_string(left) + " bytes are left");
  }
  return n;
}

/// Booleans travel as one byte that must be 0 or 1: reading any other byte into a bool would be
/// undefined behaviour, so a corrupted flag is a FormatError instead.
struct Flag {
  bool* b;
  template <class A>
  void save(A& ar) const {
    const std::uint8_t v = *b ? 1 : 0;
    ar(v);
  }
  template <class A>
  void load(A& ar) {
    std::uint8_t v = 0;
    ar(v);
    if (v > 1) throw FormatError("payload: a flag byte is " + std::to_string(v) + ", not 0 or 1");
    *b = v == 1;
  }
};
inline Flag flag(bool& b) { return Flag{&b}; }
inline Flag flag(const bool& b) { return Flag{const_cast<bool*>(&b)}; }

template <class A, class T>
void save_vector(A& ar, const std::vector<T>& v) {
  ar(std::uint64_t(v.size()));
  for (const T& x : v) ar(x);
}
template <class A, class T>
void load_vector(A& ar, std::vector<T>& v, std::uint64_t min_bytes_each) {
  const std::uint64_t n = load_count(ar, min_bytes_each);
  v.clear();
  v.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    T x{};
    ar(x);
    v.push_back(std::move(x));
  }
}
// std::vector<bool>-free byte vectors and strings are read in one go.
template <class A>
void save_bytes(A& ar, const std::string& s) {
  ar(std::uint64_t(s.size()));
  ar(cereal::binary_data(s.data(), s.size()));
}
template <class A>
void load_bytes(A& ar, std::string& s) {
  const std::uint64_t n = load_count(ar, 1);
  s.resize(n);
  ar(cereal::binary_data(s.data(), n));
}
template <class A>
void save_bytes(A& ar, const std::vector<std::uint8_t>& s) {
  ar(std::uint64_t(s.size()));
  ar(cereal::binary_data(s.data(), s.size()));
}
template <class A>
void load_bytes(A& ar, std::vector<std::uint8_t>& s) {
  const std::uint64_t n = load_count(ar, 1);
  s.resize(n);
  ar(cereal::binary_data(s.data(), n));
}

}  // namespace state_archive

// --- the state structs ---------------------------------------------------------------------
// Each has save and load (split, so that loading goes through the capped counts).

template <class A>
void save(A& ar, const Params& p, std::uint32_t) {
  ar(p.alpha, p.beta, p.lambda, p.cm_initial, p.trace_length);
  state_archive::save_vector(ar, p.creation_delays);
  ar(p.dpm_rebuild_epsilon, state_archive::flag(p.vlpb), p.vlpb_gain, state_archive::flag(p.reward_boost), p.reward_alpha,
     p.goal_priority);
}
template <class A>
void load(A& ar, Params& p, std::uint32_t version) {
  state_archive::check_version<A>(version, "parameter");
  ar(p.alpha, p.beta, p.lambda, p.cm_initial, p.trace_length);
  state_archive::load_vector(ar, p.creation_delays, 4);
  ar(p.dpm_rebuild_epsilon, state_archive::flag(p.vlpb), p.vlpb_gain, state_archive::flag(p.reward_boost), p.reward_alpha,
     p.goal_priority);
}

template <class A>
void serialize(A& ar, Hypothesis& h, std::uint32_t version) {
  state_archive::check_version<A>(version, "hypothesis");
  ar(h.s1, h.r1, h.s2, h.delay, h.cm, h.activations, h.successes, h.created, h.parent);
}
template <class A>
void serialize(A& ar, Goal& g, std::uint32_t version) {
  state_archive::check_version<A>(version, "goal");
  ar(g.sign, g.priority, g.asserted, state_archive::flag(g.rewarded));
}
template <class A>
void serialize(A& ar, BehaviourRule& r, std::uint32_t version) {
  state_archive::check_version<A>(version, "rule");
  ar(r.sign, r.response);
}
template <class A>
void serialize(A& ar, Corroboration& c, std::uint32_t version) {
  state_archive::check_version<A>(version, "corroboration");
  ar(c.hypothesis, state_archive::flag(c.success), c.cm_before, c.cm_after);
}
template <class A>
void serialize(A& ar, DynamicPolicyMap::Node& n, std::uint32_t version) {
  state_archive::check_version<A>(version, "DPM node");
  ar(n.sign, n.pv, n.level, n.arc);
}

template <class A>
void save(A& ar, const TraceEntry& e, std::uint32_t) {
  ar(e.step);
  state_archive::save_vector(ar, e.tokens);
  state_archive::save_vector(ar, e.signs);
  ar(e.response);
}
template <class A>
void load(A& ar, TraceEntry& e, std::uint32_t version) {
  state_archive::check_version<A>(version, "trace");
  ar(e.step);
  state_archive::load_vector(ar, e.tokens, 4);
  state_archive::load_vector(ar, e.signs, 4);
  ar(e.response);
}

template <class A>
void save(A& ar, const DynamicPolicyMap::Snapshot& s, std::uint32_t) {
  ar(s.goal);
  state_archive::save_vector(ar, s.settled);
  ar(std::uint64_t(s.arcs.size()));
  for (const auto& [h, c] : s.arcs) ar(h, c);
  ar(s.max_level, s.arcs_examined, s.builds);
}
template <class A>
void load(A& ar, DynamicPolicyMap::Snapshot& s, std::uint32_t version) {
  state_archive::check_version<A>(version, "DPM");
  ar(s.goal);
  state_archive::load_vector(ar, s.settled, 20);
  const std::uint64_t n = state_archive::load_count(ar, 12);
  s.arcs.clear();
  for (std::uint64_t i = 0; i < n; ++i) {
    std::pair<HypothesisId, double> arc;
    ar(arc.first, arc.second);
    s.arcs.push_back(arc);
  }
  ar(s.max_level, s.arcs_examined, s.builds);
}

template <class A>
void save(A& ar, const AgentState& s, std::uint32_t) {
  namespace sa = state_archive;
  ar(s.params);
  sa::save_vector(ar, s.response_cost);
  ar(s.rng_state, s.rng_increment);
  ar(std::uint64_t(s.tokens.size()));
  for (const auto& t : s.tokens) sa::save_bytes(ar, t);
  sa::save_bytes(ar, s.token_seen);
  ar(std::uint64_t(s.signs.size()));
  for (const auto& items : s.signs) sa::save_vector(ar, items);
  sa::save_vector(ar, s.hypotheses);
  sa::save_vector(ar, s.goals);
  ar(s.goal_sequence);
  sa::save_vector(ar, s.rules);
  sa::save_vector(ar, s.trace);
  ar(s.dpm, state_archive::flag(s.dpm_dirty), s.dpm_goal);
  ar(std::uint64_t(s.pending.size()));
  for (const auto& [due, h] : s.pending) ar(due, h);
  sa::save_vector(ar, s.best_level);
  sa::save_vector(ar, s.predicted_at);
  sa::save_vector(ar, s.active_at);
  ar(s.step, state_archive::flag(s.in_step));
  sa::save_vector(ar, s.tokens_now);
  sa::save_vector(ar, s.active);
  sa::save_vector(ar, s.novel);
  sa::save_vector(ar, s.corroborations);
  sa::save_vector(ar, s.created);
  sa::save_vector(ar, s.predicted_now);
}
template <class A>
void load(A& ar, AgentState& s, std::uint32_t version) {
  namespace sa = state_archive;
  sa::check_version<A>(version, "agent");
  ar(s.params);
  sa::load_vector(ar, s.response_cost, 8);
  ar(s.rng_state, s.rng_increment);
  const std::uint64_t n_tokens = sa::load_count(ar, 8);
  s.tokens.resize(n_tokens);
  for (auto& t : s.tokens) sa::load_bytes(ar, t);
  sa::load_bytes(ar, s.token_seen);
  const std::uint64_t n_signs = sa::load_count(ar, 8);
  s.signs.resize(n_signs);
  for (auto& items : s.signs) sa::load_vector(ar, items, 4);
  sa::load_vector(ar, s.hypotheses, 48);
  sa::load_vector(ar, s.goals, 21);
  ar(s.goal_sequence);
  sa::load_vector(ar, s.rules, 8);
  sa::load_vector(ar, s.trace, 28);
  ar(s.dpm, state_archive::flag(s.dpm_dirty), s.dpm_goal);
  const std::uint64_t n_pending = sa::load_count(ar, 12);
  s.pending.clear();
  for (std::uint64_t i = 0; i < n_pending; ++i) {
    std::pair<Step, HypothesisId> p;
    ar(p.first, p.second);
    s.pending.push_back(p);
  }
  sa::load_vector(ar, s.best_level, 4);
  sa::load_vector(ar, s.predicted_at, 8);
  sa::load_vector(ar, s.active_at, 8);
  ar(s.step, state_archive::flag(s.in_step));
  sa::load_vector(ar, s.tokens_now, 4);
  sa::load_vector(ar, s.active, 4);
  sa::load_vector(ar, s.novel, 4);
  sa::load_vector(ar, s.corroborations, 21);
  sa::load_vector(ar, s.created, 4);
  sa::load_vector(ar, s.predicted_now, 4);
}

template <class A>
void save(A& ar, const TrialSpec& s, std::uint32_t) {
  ar(state_archive::flag(s.rewarded));
  state_archive::save_bytes(ar, s.goal);
  ar(s.max_steps);
}
template <class A>
void load(A& ar, TrialSpec& s, std::uint32_t version) {
  state_archive::check_version<A>(version, "trial");
  ar(state_archive::flag(s.rewarded));
  state_archive::load_bytes(ar, s.goal);
  ar(s.max_steps);
}
template <class A>
void serialize(A& ar, TrialResult& r, std::uint32_t version) {
  state_archive::check_version<A>(version, "trial result");
  ar(r.trial, r.steps, state_archive::flag(r.reached_end), r.steps_by_mode[0], r.steps_by_mode[1], r.steps_by_mode[2],
     r.steps_by_mode[3], r.hypotheses, r.signs);
}

template <class A>
void save(A& ar, const AnimatState& s, std::uint32_t) {
  ar(s.agent);
  state_archive::save_bytes(ar, s.world);
  ar(s.seed, s.trials_done, state_archive::flag(s.in_trial), s.spec, s.protocol_goal, s.current);
}
template <class A>
void load(A& ar, AnimatState& s, std::uint32_t version) {
  state_archive::check_version<A>(version, "animat");
  ar(s.agent);
  state_archive::load_bytes(ar, s.world);
  ar(s.seed, s.trials_done, state_archive::flag(s.in_trial), s.spec, s.protocol_goal, s.current);
}

}  // namespace srse

CEREAL_CLASS_VERSION(srse::Params, 1)
CEREAL_CLASS_VERSION(srse::Hypothesis, 1)
CEREAL_CLASS_VERSION(srse::Goal, 1)
CEREAL_CLASS_VERSION(srse::BehaviourRule, 1)
CEREAL_CLASS_VERSION(srse::Corroboration, 1)
CEREAL_CLASS_VERSION(srse::DynamicPolicyMap::Node, 1)
CEREAL_CLASS_VERSION(srse::TraceEntry, 1)
CEREAL_CLASS_VERSION(srse::DynamicPolicyMap::Snapshot, 1)
CEREAL_CLASS_VERSION(srse::AgentState, 1)
CEREAL_CLASS_VERSION(srse::TrialSpec, 1)
CEREAL_CLASS_VERSION(srse::TrialResult, 1)
CEREAL_CLASS_VERSION(srse::AnimatState, 1)
