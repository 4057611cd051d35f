// run/animat.hpp — an SRS/E agent in a world, and the trial protocol (srse-model(7), TRIALS).
//
// A trial: the world is reset (the robot picked up and placed at the start), the agent's traces
// and pending predictions are cleared, and in a rewarded trial the end location's sign is
// asserted as the goal. Then, until the world is done or the step cap is reached:
//   observe → perceive → (done? stop) → legal_responses → decide → act.
// Default exploration draws among the world's legal responses (its mask); nothing else is
// restricted by it (srse-model(7)). The mask is not part of the state: the world gives it anew.
// The observation that reaches the end location is perceived in full before the trial ends; the
// trial's step count is the number of responses. A protocol goal still held when the trial ends
// (the cap was reached) is withdrawn.
//
// An animat given a schedule of phases (PhasedWorlds, srse-protocol(5)) begins each trial in its
// phase: at the first trial of a phase whose world parameters differ from those of the world it
// has, it makes its world anew from the source with the phase's (the agent's state carrying
// on; the new world is reset as every trial's is), and it takes the phase's model parameters
// (Agent::set_params). A world therefore never learns which trial it is in: it is made with
// the parameters of its phase.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/agent.hpp"
#include "run/phase.hpp"
#include "srse/world.hpp"

namespace srse {

struct TrialSpec {
  bool rewarded = false;         ///< assert the goal at trial start
  std::string goal = "end";      ///< "end" (the world's end location) or a sign "tok&tok"
  std::uint64_t max_steps = 100000;
};

struct TrialResult {
  std::uint64_t trial = 0;       ///< 1-based
  std::uint64_t steps = 0;       ///< responses taken
  bool reached_end = false;
  std::array<std::uint64_t, kModeCount> steps_by_mode{};  ///< indexed by Mode
  std::size_t hypotheses = 0;    ///< at trial end
  std::size_t signs = 0;
  // Hypothesis management (srse-model(7), HYPOTHESIS MANAGEMENT), at the trial's end: the live
  // hypotheses by class, and the competitors made, hypotheses discarded and evicted in it.
  std::size_t reliable = 0, partial = 0, at_chance = 0;
  std::uint64_t differentiated = 0, discarded = 0, evicted = 0;
  /// The agent's running totals of those three when the trial began.
  std::array<std::uint64_t, 3> management_base{};
  /// "exploring", "valenced", "operator", "rule", or "mixed" when more than one mode was used.
  std::string mode_summary() const;
};

SRSE_FIELDS(TrialSpec, "trial") {
  v("rewarded", s.rewarded), v("goal", s.goal), v("max_steps", s.max_steps);
}
SRSE_FIELDS(TrialResult, "trial result") {
  v("trial", s.trial), v("steps", s.steps), v("reached_end", s.reached_end);
  v("steps_by_mode", s.steps_by_mode), v("hypotheses", s.hypotheses), v("signs", s.signs);
  v("reliable", s.reliable, 2), v("partial", s.partial, 2), v("at_chance", s.at_chance, 2);
  v("differentiated", s.differentiated, 2), v("discarded", s.discarded, 2);
  v("evicted", s.evicted, 2), v("management_base", s.management_base, 2);
}

/// The complete state of an Animat: its agent, its world's saved bytes and the protocol's.
/// AnimatState holds its agent (a state read back, or a stored copy); AnimatView refers to a
/// running animat's (Animat::snapshot(), which copies nothing of the agent).
template <class AgentField>
struct BasicAnimatState {
  AgentField agent;
  std::vector<std::uint8_t> world;
  std::uint64_t seed = 0;
  std::uint64_t trials_done = 0;
  bool in_trial = false;
  TrialSpec spec;
  SignId protocol_goal = kNone;
  TrialResult current;
};
using AnimatState = BasicAnimatState<Agent>;
using AnimatView = BasicAnimatState<const Agent&>;

template <class T>
struct IsAnimatState : std::false_type {};
template <class A>
struct IsAnimatState<BasicAnimatState<A>> : std::true_type {};

/// The animat's field list (core/fields.hpp): Animat::state_hash hashes it and checkpoints save
/// it; the world is its saved bytes.
template <class A>
constexpr const char* field_list_label(const BasicAnimatState<A>*) { return "animat"; }
template <class S, class V>
  requires IsAnimatState<std::remove_const_t<S>>::value
void for_each_field(S& s, V&& v) {
  v("agent", s.agent), v("world", s.world), v("seed", s.seed), v("trials_done", s.trials_done);
  v("in_trial", s.in_trial), v("spec", s.spec), v("protocol_goal", s.protocol_goal);
  v("current", s.current);
}

class WorldSource;

/// The worlds of a schedule: the phases (covering every trial), the source their worlds are
/// made from and the seed they are made with (the animat's).
struct PhasedWorlds {
  std::shared_ptr<const WorldSource> source;
  std::uint64_t seed = 0;
  std::vector<Phase> phases;
  /// A world with the parameters of trial `trial`'s phase (WorldSource::create).
  std::shared_ptr<World> make(std::uint64_t trial) const;
  /// The world parameters of trial `trial`'s phase.
  const WorldParams& world_params(std::uint64_t trial) const;
  /// The world for trial `trial` of an animat whose world `current` was made for trial
  /// `current_trial`: `current` when the two trials' phases have the same world parameters,
  /// else a new one, checked against it (world_change_problem; std::invalid_argument). What
  /// the SRS/E animat and the baselines alike go through.
  std::shared_ptr<World> world_for(const std::shared_ptr<World>& current, std::uint64_t current_trial,
                                   std::uint64_t trial) const;
};

/// The trial whose world an animat in this state has: the one in progress, else the last one
/// done (trial 1's before any).
inline std::uint64_t world_trial(const AnimatState& s) {
  return s.in_trial ? s.trials_done + 1 : (s.trials_done == 0 ? 1 : s.trials_done);
}

/// Why world `next` cannot take the place of `current` in an animat (another plugin, other
/// tokens, responses or end token: the agent's tokens and response costs are the first
/// world's), or "".
std::string world_change_problem(const WorldInfo& current, const WorldInfo& next);

class WorldCalls;

class Animat {
 public:
  /// An animat whose world is made from `source` with `world_params` and `seed` (the run's
  /// seed, which the agent gets too); the animat keeps the three (srse-files(5): a checkpoint's
  /// world hash is its source's).
  Animat(std::shared_ptr<const WorldSource> source, WorldParams world_params, Params params,
         std::uint64_t seed);
  /// An animat that follows the schedule `phases` (see the top): its source and seed are the
  /// schedule's, its world that of trial 1 (or, before restore(), of the state's world_trial()).
  Animat(std::shared_ptr<const PhasedWorlds> phases, Params params);

  /// Starts trial `trials_done()+1`: enters its phase (see the top), resets world and agent,
  /// asserts the goal if rewarded and perceives the first observation.
  void begin_trial(const TrialSpec& spec);
  /// True when the world is done or the step cap is reached.
  bool trial_over() const;
  /// One step: the world's legal responses, decide (with an optional operator command; default
  /// exploration draws among the legal responses), act, observe, perceive.
  Decision step(std::optional<ResponseId> operator_command = std::nullopt);
  /// Ends the trial and returns its result.
  TrialResult end_trial();
  /// A whole trial; `on_step`, if given, is called after each step.
  TrialResult run_trial(const TrialSpec& spec,
                        const std::function<void(const Animat&, const Decision&)>& on_step = {});

  /// The agent's sign for "end" or a "tok&tok" text, created if its tokens are the world's but
  /// the sign is new. Throws std::invalid_argument for a token the world does not have.
  SignId goal_sign(const std::string& text);

  Agent& agent() { return agent_; }
  const Agent& agent() const { return agent_; }
  /// The world it has now, to read its info(); every call into the plugin goes through calls().
  const World& world() const { return *world_; }
  /// The world's calls, with the host's checks (run/world_calls.hpp).
  WorldCalls calls() const;
  /// What its worlds are made from: the world file, its hash and its plugin.
  const WorldSource& source() const { return *source_; }
  /// The schedule the animat follows, or nullptr.
  const PhasedWorlds* phases() const { return phases_.get(); }
  /// The parameters of the world it has now (with phases, its phase's).
  const WorldParams& world_params() const {
    return phases_ ? phases_->world_params(world_trial_) : world_params_;
  }
  std::uint64_t seed() const { return seed_; }
  std::uint64_t trials_done() const { return trials_done_; }
  bool in_trial() const { return in_trial_; }
  /// The current trial's result so far (complete after end_trial()).
  const TrialResult& trial_result() const { return current_; }
  const TrialSpec& trial_spec() const { return spec_; }
  /// The world token of an agent token, kNone if it is not one of the world's.
  std::uint32_t world_token(TokenId t) const {
    return t < world_token_of_.size() ? world_token_of_[t] : kNone;
  }
  /// Combined FNV-1a of the agent, the world and the protocol's counters.
  std::uint64_t state_hash() const;

  /// The animat's state as it stands (its agent referred to, not copied): what state_hash()
  /// hashes and a checkpoint saves.
  AnimatView snapshot() const;
  /// A copy of the state (a replay's stored states).
  AnimatState copy_state() const;
  /// Replaces this animat's whole state (agent, world, protocol) with `state`; with phases, the
  /// world is first made anew for the state's world_trial() when its parameters are another
  /// phase's. Everything is checked first: on any error (std::invalid_argument, or the world's
  /// WorldError) nothing changes.
  void restore(const AnimatState& state);

 private:
  /// Interns every world token in the agent, in the world's order (the constructors).
  void intern_world_tokens();
  void observe_and_perceive();
  /// Before trial `trial` begins: its phase's world and model parameters.
  void enter_phase(std::uint64_t trial);
  /// The world for trial `trial`: the one it has when its phase's parameters are the same, else
  /// a new one, checked against it.
  std::shared_ptr<World> world_for(std::uint64_t trial) const;

  std::shared_ptr<const WorldSource> source_;
  WorldParams world_params_;  // without phases
  std::shared_ptr<const PhasedWorlds> phases_;
  std::shared_ptr<World> world_;
  std::uint64_t world_trial_ = 1;  // with phases: the trial whose phase's parameters world_ has
  Agent agent_;
  std::uint64_t seed_;
  std::vector<TokenId> agent_token_of_;        // world token → agent token
  std::vector<std::uint32_t> world_token_of_;  // agent token → world token
  std::vector<std::uint32_t> world_tokens_;    // scratch
  std::vector<TokenId> tokens_;                // scratch
  std::vector<ResponseId> available_;          // scratch: the world's legal responses
  std::uint64_t trials_done_ = 0;
  bool in_trial_ = false;
  TrialSpec spec_;
  SignId protocol_goal_ = kNone;
  TrialResult current_;
};

/// Response costs of a world, in response order.
std::vector<double> response_costs(const WorldInfo& info);

}  // namespace srse
