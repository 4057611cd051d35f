// core/agent.hpp — the SRS/E animat: the Dynamic Expectancy Model's step loop (paper §2).
//
// A step n is two calls, so that the observation which ends a trial is processed in full:
//   perceive(tokens)  — new tokens make novel signs; active signs are found; the predictions due
//                       at n are validated (eqns 2a/2b); satisfied goals are removed; new
//                       μ-hypotheses are created for novel and unexpected signs (probability λ,
//                       or λ' under VLPB).
//   decide(command, available)
//                     — the response: operator command > behaviour rule > valenced (from the
//                       DPM, or keeping a delayed arc's course until its prediction is due) >
//                       default exploration (uniform random among the available responses,
//                       the world's mask); then every hypothesis made active by an active sign
//                       and the response predicts its s2 for n + t.
// start_trial() clears the traces and pending predictions (the animat is picked up and placed);
// hypotheses, signs and goals are kept.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "core/dynamic_policy_map.hpp"
#include "core/fallback.hpp"
#include "core/goal_list.hpp"
#include "core/hypothesis.hpp"
#include "core/hypothesis_manager.hpp"
#include "core/params.hpp"
#include "core/sign_table.hpp"
#include "core/trace.hpp"
#include "srse/rng.hpp"
#include "srse/types.hpp"
#include "core/fields.hpp"

namespace srse {

/// How a response was selected.
enum class Mode : std::uint8_t { kExploring, kRule, kValenced, kOperator };
inline constexpr std::size_t kModeCount = 4;  ///< the number of Modes
static_assert(static_cast<std::size_t>(Mode::kOperator) + 1 == kModeCount,
              "kModeCount must follow the last Mode");
const char* mode_name(Mode m);

struct Decision {
  ResponseId response = kNone;
  Mode mode = Mode::kExploring;
  SignId via_sign = kNone;          ///< valenced: the active sign whose path was followed
  HypothesisId via_arc = kNone;     ///< valenced: the arc taken
};

/// One link of a valenced path: a sign, its best arc (kNone at the goal), its Pv and its
/// valence level, in the DPM the next valenced choice is made in.
/// For a course in progress (a pending delayed prediction kept, srse-model(7)), the first link
/// is the arc's s1 (no longer active), pv is what is left of the course plus Pv(s2), and
/// `response` is the one that keeps the course.
struct ValencedArc {
  SignId sign = kNone;
  HypothesisId arc = kNone;
  double pv = 0.0;
  std::uint32_t level = 0;
  ResponseId response = kNone;  ///< the valenced response (kNone at the goal)
  bool course = false;          ///< a course in progress, not an active sign's own path
  /// The map's node the link is at: `sign` itself, or a planning node whose current items are
  /// `sign` (srse-model(7), THE DYNAMIC POLICY MAP, "Conjunctive and temporal signs").
  SignId node = kNone;
};

/// A behaviour rule: when `sign` is active, take `response` (paper §2.1).
struct BehaviourRule {
  SignId sign = kNone;
  ResponseId response = kNone;
};
SRSE_FIELDS(BehaviourRule, "rule") { v("sign", s.sign), v("response", s.response); }

/// The outcome of one validated prediction (for the viewer and tests).
struct Corroboration {
  HypothesisId hypothesis = kNone;
  bool success = false;
  double cm_before = 0.0;
  double cm_after = 0.0;
};
SRSE_FIELDS(Corroboration, "corroboration") {
  v("hypothesis", s.hypothesis), v("success", s.success), v("cm_before", s.cm_before);
  v("cm_after", s.cm_after);
}

/// How a judged hypothesis predicts (paper §2.3; srse-model(7), HYPOTHESIS MANAGEMENT): from
/// its success rate p = successes / activations once it has made min_evidence predictions,
/// against the rate at which its s2 appears when it does not predict it (its chance rate).
enum class HypothesisClass : std::uint8_t {
  kUnjudged,   ///< fewer than min_evidence predictions
  kReliable,   ///< p >= reliable_rate: "(nearly) always correctly"
  kPartial,    ///< between: "only partially" — an underspecified s1, to be differentiated
  kAtChance,   ///< p <= chance rate + chance_margin: "at or below the rate of chance"
};
inline constexpr std::size_t kHypothesisClassCount = 4;
const char* class_name(HypothesisClass c);

/// The live hypotheses by class.
struct Census {
  std::array<std::size_t, kHypothesisClassCount> count{};
  std::size_t operator[](HypothesisClass c) const { return count[static_cast<std::size_t>(c)]; }
};

class Agent {
 public:
  /// `response_cost[r]` is response_cost(r) of eqn 4 (all > 0); the RNG is pcg32 seeded from
  /// `seed` on the agent's own stream.
  Agent(Params params, std::vector<double> response_cost, std::uint64_t seed);
  /// An agent of default parameters and one response: what a saved state is loaded into (its
  /// field list, below; io/state_archive.hpp), which then checks and rebuilds it (loaded()).
  Agent() : Agent(Params{}, {1.0}, 0) {}

  // --- the step loop -------------------------------------------------------------------------
  void start_trial();
  /// `tokens`: the active tokens (interned ids), any order, duplicates allowed.
  void perceive(const std::vector<TokenId>& tokens);
  /// The response for the perception just made (srse-model(7), RESPONSE SELECTION).
  /// `available`: the responses the world says are available now (its legal_responses()), each
  /// < response_count(); empty means all. Default exploration draws among them:
  /// available[uniform_below(rng, size)], which for the full list is the draw of no mask. A
  /// valenced choice passes over an active sign whose arc (or a course whose next response)
  /// is not available (valenced_choice(available)). Operator commands and behaviour rules are
  /// not restricted. Throws
  /// std::out_of_range, before anything changes, for an entry or an operator command out of
  /// range.
  Decision decide(std::optional<ResponseId> operator_command = std::nullopt,
                  std::span<const ResponseId> available = {});
  /// The decision decide(operator_command, available) would return now, without taking it:
  /// nothing changes (an exploration draw is made on a copy of the generator, so the run's
  /// draws are the same whether this is asked or not). Between perceive() and decide() it is
  /// exactly what decide() will choose and why; the viewer shows it.
  Decision next_decision(std::optional<ResponseId> operator_command = std::nullopt,
                         std::span<const ResponseId> available = {}) const;

  /// Replaces the model's parameters, the state carrying on (a protocol's phase,
  /// srse-protocol(5)). Throws std::invalid_argument, changing nothing, for parameters that
  /// Params::validate or Params::change_problem refuses.
  void set_params(Params params);

  // --- goals and rules -----------------------------------------------------------------------
  void assert_goal(SignId sign, double priority, bool rewarded = false);
  bool remove_goal(SignId sign);
  void add_behaviour_rule(BehaviourRule rule) { rules_.push_back(rule); }

  // --- building by hand (tests, benchmarks, differentiation later) ---------------------------
  TokenId intern_token(std::string_view name) { return signs_.intern_token(name); }
  /// The temporal token of world token `base` as it was `lag` steps before, made if it is new
  /// (as differentiation makes it).
  TokenId temporal_token(TokenId base, std::uint32_t lag) {
    const TokenId t = signs_.temporal_token(base, lag);
    signs_.cover_perceived();
    return t;
  }
  /// The sign of these tokens (sorted, unique), made if it is new (a goal may name a sign the
  /// agent has not seen active yet).
  /// Throws std::invalid_argument for no items or a token the agent does not know.
  SignId make_sign(std::vector<TokenId> items);
  /// Creates s1 + r1 ->t s2 with Cm = cm (kNone if it exists already).
  HypothesisId create_hypothesis(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay,
                                 double cm);
  /// Sets Cm of a hypothesis (tests and hand-built graphs); marks the DPM for rebuild.
  void set_cm(HypothesisId h, double cm);

  // --- read-only views -----------------------------------------------------------------------
  const Params& params() const { return params_; }
  const SignTable& signs() const { return signs_; }
  const HypothesisStore& hypotheses() const { return store_; }
  const GoalList& goals() const { return goals_; }
  const Trace& trace() const { return trace_; }
  /// The DPM as decide() last built it (the map behind the last valenced choice); with a
  /// dpm_budget, as far as its construction has got (a partial map answers for its settled
  /// signs only). Reading it never changes the agent: only the step loop builds the map.
  const DynamicPolicyMap& dpm() const { return dpm_; }
  /// Brings the DPM up to date for the current top goal, exactly as decide() does first (and
  /// records VLPB levels): rebuilt or repaired, or with a budget begun again or advanced. Part of the step loop; exposed for hand-built graphs in tests and
  /// benchmarks. Calling it where decide() would not changes the run.
  const DynamicPolicyMap& plan();
  /// The valenced choice (srse-model(7), RESPONSE SELECTION): among the active signs that
  /// have a best arc, the one of least Pv (equal Pv: the lower sign id), with that arc — unless
  /// a course in progress (a pending prediction of a delayed arc of the map) costs strictly
  /// less to keep, and then that arc with the response that keeps it;
  /// arc == kNone when there is no top goal or no active sign is on the map. The map is the one
  /// decide() chooses in: dpm() if decide() would keep it, else the map it would build (built
  /// here aside), so between perceive() and decide() this is the choice decide() will take
  /// unless the operator or a rule chooses. decide() takes its valenced responses from here.
  /// Reading it never changes the agent.
  /// `available` as for decide(): an active sign whose best arc's response (a course whose
  /// next response) is not in it is passed over; empty: every response is available.
  ValencedArc valenced_choice(std::span<const ResponseId> available = {}) const;
  /// The valenced path from valenced_choice() in the same map: the chosen link first, then
  /// each arc's s2 with its own best arc, down to the goal (arc kNone). Empty when there is no
  /// choice. At most one link per settled sign: a cycle, which a built map cannot hold (every
  /// Ce > 0), ends it.
  std::vector<ValencedArc> valenced_path() const;
  const std::vector<double>& response_cost() const { return response_cost_; }
  std::size_t response_count() const { return response_cost_.size(); }
  Step step() const { return step_; }               ///< perceptions so far (next step's number)
  const std::vector<SignId>& active_signs() const { return active_; }
  const std::vector<SignId>& novel_signs() const { return novel_; }
  const std::vector<Corroboration>& corroborations() const { return corroborations_; }
  const std::vector<HypothesisId>& created() const { return created_; }
  const std::vector<HypothesisId>& predictions() const { return predicted_now_; }
  /// The predictions awaiting validation, in due order.
  std::vector<std::pair<Step, HypothesisId>> pending() const;
  /// VLPB: the best (lowest) valence level sign s has had in any DPM, kNone if never in one.
  std::uint32_t best_level(SignId s) const {
    return s < best_level_.size() ? best_level_[s] : kNone;
  }
  /// The learning probability for a hypothesis predicting s2: λ, or λ' under VLPB.
  double learning_probability(SignId s2) const;
  const Rng& rng() const { return rng_; }

  // --- hypothesis management (paper §2.3) ----------------------------------------------------
  /// The chance rate of h: how often its s2 has been active at the steps h did not predict it,
  /// (A(s2) − successes) / (steps − activations), with A(s2) the perceptions at which s2 was
  /// active; 0 when the agent keeps no statistics (Params::keeps_statistics).
  double chance_rate(HypothesisId h) const;
  HypothesisClass classify(HypothesisId h) const;
  Census census() const;
  /// The tokens h's s1 adds to its parent's s1 (empty without a live parent).
  std::vector<TokenId> extra_tokens(HypothesisId h) const;
  std::uint64_t differentiated_count() const { return manager_.differentiated_count(); }
  std::uint64_t discarded_count() const { return manager_.discarded_count(); }
  std::uint64_t evicted_count() const { return manager_.evicted_count(); }
  const std::vector<Study>& studies() const { return manager_.studies(); }
  /// This step's hypothesis management: competitors made, hypotheses removed.
  const std::vector<HypothesisId>& differentiated() const { return manager_.differentiated(); }
  const std::vector<Removal>& removed() const { return manager_.removed(); }
  /// With a cap: the arcs of the valenced paths of the last decision, which the cap keeps at
  /// the next perception (ascending ids).
  const std::vector<HypothesisId>& kept_arcs() const { return manager_.kept_arcs(); }
  /// The valenced choices suspended in this goal episode (ascending).
  const std::vector<Suspension>& suspended() const { return fallback_.suspended(); }
  /// Perceptions at which sign s was active (kept when Params::keeps_statistics()).
  std::uint64_t activity(SignId s) const { return manager_.activity(s); }
  /// FNV-1a 64 over the whole canonical state (signs, hypotheses, pending predictions, traces,
  /// goals, rules, VLPB levels, DPM, RNG and counters): its field list, below.
  std::uint64_t state_hash() const;

  // --- checkpoints ---------------------------------------------------------------------------
  /// Checks an agent whose fields a saved state gave and builds its indices: afterwards it is
  /// identical to the agent the state was saved from (the same state_hash, a bit-identical
  /// continuation). Throws std::invalid_argument, naming what is inconsistent, for a state no
  /// agent could have had, and std::logic_error for an agent whose fields no loader read.
  /// Called by the loader (core/fields.hpp).
  friend void loaded(Agent& agent) { agent.restore_loaded(); }

 private:
  SRSE_FIELDS_ACCESS(Agent);
  static Params checked(Params p);
  static void check_costs(const std::vector<double>& response_cost);
  void restore_loaded();
  void restore_pending();
  void check_per_sign() const;
  void check_events() const;
  /// The predictions awaiting validation, in due order, without a copy (the saved form).
  auto pending_predictions() const {
    std::size_t n = 0;
    for (const auto& bucket : due_) n += bucket.size();
    return sequence(n, [this](auto&& f) {
      for (std::size_t k = 0; k < due_.size(); ++k) {
        const Step due = step_ + k;
        for (const Due& d : due_[due % due_.size()]) f(std::pair<Step, HypothesisId>(due, d.id));
      }
    });
  }
  void manage(Step n);
  /// Grows the per-sign arrays to the sign count (at every perception; mostly nothing to do).
  void grow_per_sign() {
    if (best_level_.size() < signs_.size()) grow_per_sign_now();
  }
  void grow_per_sign_now();
  /// decide()'s checks of its arguments (`who` names the caller in the exception).
  void check_choice(const char* who, std::optional<ResponseId> operator_command,
                    std::span<const ResponseId> available) const;
  /// decide()'s choice of the response (operator > rule > valenced > exploration, drawing
  /// from `rng`); changes nothing else.
  // What a decision's valenced choice leaves for the fallback's records (core/fallback.cpp).
  struct FallbackNote {
    bool setback = false;      // the choice that led here made no progress
    ValencedAttempt attempt;   // the valenced choice made (arc kNone: none)
  };
  /// The response decide() takes; `note` (nullptr in a preview) receives the fallback's records.
  Decision select_response(std::optional<ResponseId> operator_command,
                           std::span<const ResponseId> available, Rng& rng, FallbackNote* note) const;
  void note_fallback(const FallbackNote& note);
  /// select_response's valenced choice (there is a goal): sets `d` if the map gives one.
  [[gnu::noinline]] void select_valenced(std::span<const ResponseId> available, FallbackNote* note,
                                         Decision& d) const;
  void validate_predictions(Step n);
  void create_hypotheses(Step n);
  void rebuild_dpm_if_needed();
  void bring_up_to_date(DynamicPolicyMap& map, SignId goal, bool up_to_date) const;
  bool dpm_up_to_date(const Goal& top) const;
  /// The map decide() would choose in now: &dpm_, or `aside` built as decide() would build
  /// dpm_; nullptr with no top goal.
  const DynamicPolicyMap* next_dpm(DynamicPolicyMap& aside) const;
  /// The valenced choice in `map`: the active sign of least Pv, or a course in progress that
  /// is cheaper still.
  ValencedArc least_cost(const DynamicPolicyMap& map, std::span<const ResponseId> available = {},
                         HypothesisId also_barred = kNone) const;
  // The fallback from failed valenced choices (core/fallback.cpp).
  ValencedArc choose(const DynamicPolicyMap& map, std::span<const ResponseId> available,
                     bool& setback) const;
  bool in_episode() const;
  void begin_episode();
  void review_attempts(Step n);
  void suspend(Step at, HypothesisId arc);
  /// The suspended arcs of the current perception (a range of suspended_).
  std::span<const Suspension> suspended_here() const;
  ResponseId course_response(const Hypothesis& course, std::uint32_t d) const;
  /// The map's nodes active now, ascending: the active signs, then (chaining through
  /// conjunctive signs) the planning nodes whose items hold now and in the trace.
  void active_nodes(const DynamicPolicyMap& map, std::vector<SignId>& out) const;
  /// The signs the DPM chains through (with differentiation and the response-conditioned
  /// management), else nullptr: the map of one-token arcs alone.
  const SignTable* dpm_signs() const {
    return params_.differentiation && params_.conditioned() ? &signs_ : nullptr;
  }
  /// h's Cm changed: the DPM reads its Ce again, and is marked for rebuild if that Ce moved
  /// by more than dpm_rebuild_epsilon. At every validated prediction: with no map (exploring)
  /// or one already marked, that is inline.
  void note_cost_change(HypothesisId h) {
    dpm_.note_cost_change(h);  // the map reads this arc's Ce again at its next construction
    if (!dpm_dirty_ && dpm_.built()) check_built_cost(h);
  }
  void check_built_cost(HypothesisId h);
  /// store_.add, keeping the DPM consistent (marked for rebuild, its copy dropped for a reused id).
  HypothesisId add_hypothesis(SignId s1, ResponseId r1, SignId s2, std::uint32_t delay, double cm,
                              Step created, HypothesisId parent = kNone);
  HypothesisClass classify_counts(HypothesisId h, std::uint32_t activations, std::uint32_t successes,
                                  SignId s2, ResponseId r1, std::uint32_t delay) const;
  double chance_of(HypothesisId h, std::uint32_t activations, std::uint32_t successes, SignId s2,
                   ResponseId r1, std::uint32_t delay) const;
  std::array<std::uint64_t, 2> response_counts(SignId s2, ResponseId r1, std::uint32_t delay) const;
  std::uint32_t delay_index(std::uint32_t t) const;
  void count_response_statistics(Step n);
  void note_chance_base(HypothesisId h);
  double perceptions_counted() const;
  const std::vector<TokenId>& derive_temporal_tokens(Step n);
  void judge(HypothesisId h, HypothesisStore::Location at, bool success, Step activated);
  void observe_study(Study& study, SignId s1, bool success, Step activated);
  void conclude_study(const Study& study, Step n);
  void remove_hypotheses(std::vector<HypothesisId>& ids, bool evicted);
  void enforce_cap();
  void note_valenced_arcs();
  std::uint32_t still_pending(SignId s1, ResponseId r1, Step activated) const;
  /// A pending prediction: the hypothesis, and where its OutArc was when it was made, so that
  /// validation reads the block prediction read (relocated only if an add() has moved it
  /// since). It reads as its hypothesis id wherever only the id matters (least_cost, pending).
  struct Due {
    HypothesisId id;
    HypothesisStore::Location where;
    operator HypothesisId() const { return id; }
  };
  std::vector<Due>& due_bucket(Step n) { return due_[n % due_.size()]; }

  Params params_;
  std::vector<double> response_cost_;
  Rng rng_;
  SignTable signs_;  // and which tokens have been perceived
  HypothesisStore store_;
  GoalList goals_;
  std::vector<BehaviourRule> rules_;
  Trace trace_;
  DynamicPolicyMap dpm_;
  bool dpm_dirty_ = true;
  SignId dpm_goal_ = kNone;            // the top goal the DPM was built for
  std::vector<std::vector<Due>> due_;  // pending predictions, ring by due step
  LoadingSlot<std::vector<std::pair<Step, HypothesisId>>> loading_pending_;  // a saved state's
  std::vector<std::uint32_t> best_level_;       // per sign (VLPB)
  // per sign: last step it was predicted for + 1 (a record for inspection; whether s2 was
  // expected is judged per delay, from due_now_)
  std::vector<Step> predicted_at_;
  std::vector<Step> active_at_;                 // per sign: last step it was active + 1
  Step step_ = 0;
  bool in_step_ = false;  // perceive() done, decide() not yet
  // This step's events, for the viewer and tests.
  std::vector<TokenId> tokens_;
  std::vector<SignId> active_;
  std::vector<SignId> novel_;
  std::vector<Corroboration> corroborations_;
  std::vector<HypothesisId> created_;
  std::vector<HypothesisId> predicted_now_;
  std::vector<SignId> candidates_;  // scratch for creation
  // Scratch: (s2, t) of every prediction due at this perception, sorted. Filled by validation
  // and read by creation in the same perceive(), so it is never part of the saved state.
  std::vector<std::pair<SignId, std::uint32_t>> due_now_;

  // Hypothesis management (paper §2.3): what it keeps between steps (core/management.cpp).
  HypothesisManager manager_;
  // Scratch of one perception: the tokens that activate signs (world and temporal).
  std::vector<TokenId> sign_tokens_;
  bool perceiving_ = false;  // inside perceive() (never true in a saved state)
  // The fallback from failed valenced choices (Params::fallback; core/fallback.cpp).
  FallbackRecord fallback_;
};

/// The agent's saved state: its components and its own members. A component's list
/// (SignTable, HypothesisStore, GoalList, Trace, HypothesisManager, FallbackRecord) stands in
/// place, in its version order (core/fields.hpp: the saved order is version 1's fields, then
/// version 2's, ...); the DPM is a class of its own. What is listed is hashed, saved, loaded
/// and shown without more code; a member left out is neither hashed nor saved (and is scratch: it must
/// not affect what the agent does next). Its check goes in the component's restore_loaded or
/// check_loaded, called from Agent::restore_loaded (core/agent_restore.cpp).
SRSE_FIELDS(Agent, "agent") {
  v("params", s.params_), v("response_cost", s.response_cost_);
  v("rng_state", saved(s.rng_.raw_state(), setter<std::uint64_t>([&s](auto state) {
      s.rng_.set_raw(state, s.rng_.raw_increment());
    })));
  v("rng_increment", saved(s.rng_.raw_increment(), setter<std::uint64_t>([&s](auto increment) {
      if ((increment & 1u) == 0) throw std::invalid_argument("RNG increment is even (not a pcg32 stream)");
      s.rng_.set_raw(s.rng_.raw_state(), increment);
    })));
  v("signs", part(s.signs_)), v("hypotheses", part(s.store_)), v("goals", part(s.goals_));
  v("rules", s.rules_), v("trace", part(s.trace_)), v("dpm", s.dpm_);
  v("dpm_dirty", s.dpm_dirty_), v("dpm_goal", s.dpm_goal_);
  v("pending", saved(s.pending_predictions(), s.loading_pending_.get()));
  v("best_level", s.best_level_), v("predicted_at", s.predicted_at_), v("active_at", s.active_at_);
  v("step", s.step_), v("in_step", s.in_step_);
  v("tokens_now", s.tokens_), v("active", s.active_), v("novel", s.novel_);
  v("corroborations", s.corroborations_), v("created", s.created_);
  v("predicted_now", s.predicted_now_);
  v("management", part(s.manager_)), v("fallback", part(s.fallback_));
}

}  // namespace srse
