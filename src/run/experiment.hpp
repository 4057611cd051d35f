// run/experiment.hpp — the paper's experiments (§3 latent learning, §3.1 Tolman and Honzik's
// errors per day, §4 VLPB) as protocols over many animats, for the SRS/E animat and the
// Q-learning and Dyna-Q baselines alike.
//
// An experiment is a set of groups, stated in a protocol file (run/protocol.hpp,
// srse-protocol(5)); a group's schedule of phases by trial range says which trials are
// rewarded, the goal, and the world's and the model's parameters (run/phase.hpp). Animat i
// uses the seed mix_seed(seed, i) in every group, so the groups are clones of one another
// until their conditions differ (paper §3.2). Every (agent,
// group, animat) run is independent; runs are spread over `jobs` threads and their results
// written into fixed slots, so the results are bit-identical for any number of jobs.
//
// Besides steps, every run records the world's counters (World::counters()) at the end of each
// trial, read through WorldCalls for every agent: every one the world declares but "steps" (the
// host's own measure of that name), summarised like steps (ExperimentResult::counters). Two
// have their own places: "errors", which an experiment of errors per day (tolman-honzik)
// needs and refuses a world without (ExperimentResult::has_errors), and "time_ms" (simulated
// milliseconds since the trial's reset, which a robot world such as ir-robot reports),
// summarised in simulated seconds (ExperimentResult::has_seconds).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "run/phase.hpp"
#include "run/plugin_loader.hpp"
#include "run/q_agent.hpp"

namespace srse {

enum class AgentKind { kSrse, kQ, kDynaQ };
const char* agent_name(AgentKind kind);
/// "srse", "q" or "dyna-q"; throws std::invalid_argument otherwise.
AgentKind parse_agent(const std::string& name);

/// Settings KEY=VALUE laid over others by key (a group's or a phase's, srse-protocol(5)).
using Settings = std::vector<std::pair<std::string, std::string>>;

/// `under` with `over` laid on it by key: a key of both takes `over`'s value in `under`'s
/// place, a key of `over` alone is added after (srse-protocol(5), PRECEDENCE).
Settings layered(Settings under, const Settings& over);

/// One phase of a group, as a protocol states it: trials first..last and what it changes over
/// the experiment's settings. Resolved against the experiment (resolve_phases) it is a Phase.
struct GroupPhase {
  std::uint32_t first = 1;
  std::uint32_t last = 0;  ///< 0: the experiment's last trial
  std::string goal;        ///< "" no goal (nothing rewarded), "end", or a sign "tok&tok"
  std::optional<RewardProtocol> reward;  ///< unset: the experiment's (--reward-protocol)
  Settings world;  ///< world parameters laid over the experiment's (and the group's)
  Settings model;  ///< model parameters by srse-model(7) name laid over the experiment's
  /// The summaries its trials report (srse-protocol(5), MEASURES): "steps", a counter's name,
  /// "choice" or "arrival"; empty: every one.
  std::vector<std::string> measure;
  std::string where;  ///< "FILE:LINE" of a phase read from a protocol file, for messages
};

struct Group {
  std::string name;   ///< e.g. "group 2"
  std::string label;  ///< e.g. "no reward until trial 11"
  /// The schedule by trial range, in order, covering every trial (check_phases).
  std::vector<GroupPhase> phases;
  /// The group's value of each of the experiment's variants (ExperimentConfig::variants), in
  /// their order; empty without variants.
  std::vector<std::string> variant;
  /// Its number of animats; 0: the experiment's (ExperimentConfig::animats).
  std::uint32_t animats = 0;
  /// Whose clones its animats are (srse-protocol(5), CLONES): 0, the experiment's animats,
  /// animat i seeded mix_seed(seed, i) as in every group that says 0; k > 0, a set of its own
  /// (and of the groups that are its clones), animat i seeded mix_seed(mix_seed(seed, i), k).
  std::uint32_t seeds = 0;
  /// The name shown in tables and plots: "group 1", or "group 1 (block A)" with a variant.
  std::string shown_name(const std::vector<std::string>& variants) const;
};

struct ExperimentConfig {
  std::string name;            ///< "latent-learning", "vlpb", "tolman-honzik"
  std::string world_file;
  std::string plugin;          ///< empty: from the world file
  WorldParams world_params;    ///< passed to every world (a phase may change some)
  std::vector<AgentKind> agents{AgentKind::kSrse};
  std::vector<Group> groups;
  std::uint32_t animats = 100;
  std::uint32_t trials = 20;
  std::uint64_t max_steps = 10000;
  std::uint64_t seed = 1;
  unsigned jobs = 1;
  RewardProtocol protocol = RewardProtocol::kFound;  ///< of the phases that do not say
  Params params;               ///< SRS/E parameters (a group or phase may change some)
  /// The table and the first plot show the world's kErrorsCounter per day (tolman-honzik,
  /// figure 1 of the paper); the world must report it.
  bool errors_per_day = false;
  /// --knowledge: the SRS/E animats' knowledge (run/knowledge.hpp) at each trial's end, summarised
  /// in a last CSV column; off, the CSV is as it was.
  bool knowledge = false;
  /// The names of the experiment's variants (a protocol's vary.NAME, srse-protocol(5)): each
  /// group runs once per value, and the CSV has a column of each after the others.
  std::vector<std::string> variants;
  QParams q;
  /// Group g's number of animats (its own, else `animats`).
  std::uint32_t animats_of(std::size_t g) const { return groups[g].animats != 0 ? groups[g].animats : animats; }
  /// The seed of animat `animat` of group g (Group::seeds).
  std::uint64_t animat_seed(std::size_t g, std::uint64_t animat) const;                   ///< Q-learning and Dyna-Q parameters
};

/// The counter an experiment summarises besides steps (World::counters()).
inline constexpr const char* kErrorsCounter = "errors";
/// The counter of simulated milliseconds since the trial's reset (World::counters()), summarised
/// in seconds besides steps when the world reports it.
inline constexpr const char* kTimeCounter = "time_ms";

/// A world's counter of this name is the host's own measure, the responses of the trial (the
/// steps columns): it is not recorded twice (srse-experiment(1), COUNTERS).
inline constexpr const char* kStepsCounter = "steps";
/// The measures a phase may name besides "steps" and the world's counters
/// (GroupPhase::measure): the routes' two, for a world with routes.
inline constexpr const char* kChoiceMeasure = "choice";
inline constexpr const char* kArrivalMeasure = "arrival";
/// Whether the summaries of trial `trial` of `group` include `measure` (GroupPhase::measure):
/// true unless the trial's phase names measures and not this one.
bool measured(const Group& group, std::uint32_t trial, const std::string& measure);

/// A group's schedule resolved against the experiment: each phase's goal and reward protocol,
/// every world parameter and every model parameter of its trials. Throws
/// std::invalid_argument naming the phase for a bad setting (an unknown model parameter, a
/// value out of range, phases that do not cover the trials).
std::vector<Phase> resolve_phases(const ExperimentConfig& config, const Group& group);
/// Sets the model parameter `name` (its field name in srse-model(7), PARAMETERS; '-' may stand
/// for '_') of `params` from text: a number, on/off for a switch, numbers separated by spaces
/// or commas for a list. Throws std::invalid_argument "NAME: why" for an unknown name or a
/// value that is not of its kind; the range is Params::validate's.
void set_model_param(Params& params, const std::string& name, const std::string& value);

/// One animat's run: steps per trial, whether each trial reached the end, the world's counters
/// at the end of each trial ("errors" and "time_ms" also on their own, each empty when the
/// world has none), and the animat's state hash after each trial (the SRS/E animat; the
/// baselines report 0).
struct AnimatRun {
  std::vector<std::uint64_t> steps;
  /// counters[trial - 1][k]: ExperimentResult::counters[k] at the trial's end.
  std::vector<std::vector<std::uint64_t>> counters;
  std::vector<std::uint64_t> errors;
  std::vector<std::uint64_t> time_ms;
  std::vector<std::uint8_t> reached;
  std::vector<std::uint64_t> hashes;
  /// On a world with routes (TrueState::route_names()), per trial: the first route the animat
  /// entered (its first choice at the start) and the last it was on before the end (the route
  /// by which it arrived); TrueState::kNoRoute for none. Empty on a world without routes.
  std::vector<std::uint32_t> first_route, arrival_route;
  /// With ExperimentConfig::knowledge, the SRS/E animat's knowledge share at each trial's end;
  /// empty otherwise (and for the baselines).
  std::vector<double> knowledge;
};

/// Mean, median and the 95% confidence interval of the mean (normal approximation) of a sample.
struct Spread {
  double mean = 0, median = 0;
  double ci_low = 0, ci_high = 0;
};
/// The Spread of a sample of counts (steps or errors alike); all 0 for an empty one.
Spread spread(const std::vector<std::uint64_t>& sample);

/// Summary of one (agent, group, trial) over the animats.
struct TrialStats {
  std::uint32_t trial = 0;
  std::uint32_t animats = 0;
  double mean = 0, median = 0;
  double ci_low = 0, ci_high = 0;  ///< 95% confidence interval of the mean (normal approx.)
  double p025 = 0, p975 = 0;       ///< 2.5th and 97.5th percentiles of the animats' steps
  double optimal = 0;              ///< fraction whose trial took the shortest route
  double reached = 0;              ///< fraction that reached the end within max_steps
  Spread errors;                   ///< of the "errors" counter at trial end (if has_errors)
  Spread seconds;                  ///< of "time_ms" at trial end, in seconds (if has_seconds)
  std::vector<Spread> counters;    ///< of each of ExperimentResult::counters at trial end
  /// Per route of the world (ExperimentResult::routes): the share of the animats whose first
  /// choice was it, and of those that arrived by it.
  std::vector<double> choice, arrival;
  /// With ExperimentConfig::knowledge, the mean knowledge share of the SRS/E animats (-1: not
  /// measured, the baselines or a world without a true state).
  double knowledge = -1;
};

struct ExperimentResult {
  ExperimentConfig config;
  std::uint64_t shortest_route = 0;  ///< fewest responses from start to end (breadth-first)
  /// Some phase's world has another shortest route than the experiment's (see `shortest`).
  bool phase_routes_differ = false;
  bool has_errors = false;           ///< the world reports an "errors" counter
  bool has_seconds = false;          ///< the world reports a "time_ms" counter
  /// The world's counters the runs record, in the world's order: every one it declares but
  /// "steps" (kStepsCounter).
  std::vector<std::string> counters;
  /// The world's routes (TrueState::route_names(), srse-maze(5) ROUTES); empty: none.
  std::vector<std::string> routes;
  /// runs[agent][group][animat]
  std::vector<std::vector<std::vector<AnimatRun>>> runs;
  /// stats[agent][group][trial - 1]
  std::vector<std::vector<std::vector<TrialStats>>> stats;
  /// schedules[group]: the group's phases resolved (resolve_phases).
  std::vector<std::vector<Phase>> schedules;
  /// shortest[group][trial - 1]: the shortest route of the trial's phase, on that phase's
  /// world (shortest_route is the experiment's world's, the phases' without world settings).
  std::vector<std::vector<std::uint64_t>> shortest;
};

/// Runs the experiment. `progress(done, total)` is called as runs finish, from whichever worker
/// thread finished one, one call at a time.
ExperimentResult run_experiment(const ExperimentConfig& config,
                                const std::function<void(std::size_t, std::size_t)>& progress = {});

/// What run_experiment checks of the world before any animat runs, alone: the world file
/// opened with its plugin, a world made with the parameters and reset, and the counters the
/// experiment needs (tolman-honzik: errors). Returns the world source (its hash and plugin) and
/// the counters and routes the runs will record (ExperimentResult::counters, ::routes), which
/// give the CSV's columns. Throws as run_experiment would (srse sweep checks every point with it
/// before any runs).
struct CheckedWorld {
  std::shared_ptr<const WorldSource> source;
  std::vector<std::string> counters, routes;
};
CheckedWorld check_experiment_world(const ExperimentConfig& config);

/// The groups of paper §3.2: 1 rewarded every trial, 2 from `reward_trial` on, 3 never (the
/// shipped experiments/latent-learning.protocol states the same).
std::vector<Group> latent_learning_groups(std::uint32_t reward_trial);
/// The groups of paper §3.1, fig. 1 (Tolman and Honzik): 1 rewarded every day, 2 from day
/// `reward_day` on, 3 never.
std::vector<Group> tolman_honzik_groups(std::uint32_t reward_day);
/// The groups of paper §4: continuously rewarded, without and with VLPB.
std::vector<Group> vlpb_groups();

/// Statistics of one sample of step counts (exposed for tests).
TrialStats summarise(std::vector<std::uint64_t> steps, std::uint64_t shortest,
                     const std::vector<std::uint8_t>& reached);

}  // namespace srse
