#include "run/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <deque>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "run/animat.hpp"
#include "run/knowledge.hpp"
#include "run/plugin_loader.hpp"
#include "core/sign_table.hpp"
#include "run/world_calls.hpp"
#include "srse/rng.hpp"

namespace srse {

const char* agent_name(AgentKind kind) {
  switch (kind) {
    case AgentKind::kSrse: return "srse";
    case AgentKind::kQ: return "q";
    case AgentKind::kDynaQ: return "dyna-q";
  }
  return "?";
}

AgentKind parse_agent(const std::string& name) {
  if (name == "srse") return AgentKind::kSrse;
  if (name == "q") return AgentKind::kQ;
  if (name == "dyna-q") return AgentKind::kDynaQ;
  throw std::invalid_argument("unknown agent '" + name + "' (srse, q, dyna-q or all)");
}

namespace {

// Rewarded (the end location the goal) from `first` on; never with 0.
std::vector<GroupPhase> rewarded_from(std::uint32_t first, Settings model = {}) {
  GroupPhase rewarded{.first = std::max(first, 1u), .goal = "end", .model = std::move(model)};
  if (first == 0) return {GroupPhase{.model = rewarded.model}};
  if (first <= 1) return {rewarded};
  return {GroupPhase{.first = 1, .last = first - 1, .model = rewarded.model}, rewarded};
}

}  // namespace

std::vector<Group> latent_learning_groups(std::uint32_t reward_trial) {
  return {
      Group{"group 1", "rewarded every trial", rewarded_from(1), {}},
      Group{"group 2", "no reward until trial " + std::to_string(reward_trial), rewarded_from(reward_trial), {}},
      Group{"group 3", "never rewarded", rewarded_from(0), {}},
  };
}

std::vector<Group> tolman_honzik_groups(std::uint32_t reward_day) {
  return {
      Group{"group 1", "rewarded every day", rewarded_from(1), {}},
      Group{"group 2", "no reward until day " + std::to_string(reward_day), rewarded_from(reward_day), {}},
      Group{"group 3", "never rewarded", rewarded_from(0), {}},
  };
}

std::vector<Group> vlpb_groups() {
  return {
      Group{"without VLPB", "rewarded every trial", rewarded_from(1), {}},
      Group{"with VLPB", "rewarded every trial, valence level pre-bias", rewarded_from(1, {{"vlpb", "on"}}), {}},
  };
}

std::uint64_t ExperimentConfig::animat_seed(std::size_t g, std::uint64_t animat) const {
  const std::uint64_t common = mix_seed(seed, animat);
  return groups[g].seeds == 0 ? common : mix_seed(common, groups[g].seeds);
}

std::string Group::shown_name(const std::vector<std::string>& variants) const {
  std::string shown;
  for (std::size_t i = 0; i < variants.size() && i < variant.size(); ++i)
    shown += (shown.empty() ? "" : ", ") + variants[i] + " " + variant[i];
  return shown.empty() ? name : name + " (" + shown + ")";
}

void set_model_param(Params& params, const std::string& name, const std::string& value) {
  std::string field = name;
  std::replace(field.begin(), field.end(), '-', '_');
  bool found = false;
  std::string why;
  const auto number = [](const std::string& text, auto& out) {
    const char* end = text.data() + text.size();
    const auto [stop, ec] = std::from_chars(text.data(), end, out);
    return !text.empty() && ec == std::errc() && stop == end;
  };
  for_each_field(params, [&](const char* field_name, auto& f, auto...) {
    if (found || field != field_name) return;
    found = true;
    using T = std::remove_reference_t<decltype(f)>;
    if constexpr (std::is_same_v<T, bool>) {
      if (value == "on" || value == "true" || value == "1") f = true;
      else if (value == "off" || value == "false" || value == "0") f = false;
      else why = "expected on or off, got '" + value + "'";
    } else if constexpr (std::is_arithmetic_v<T>) {
      if (!number(value, f)) why = "expected a number, got '" + value + "'";
    } else if constexpr (IsVector<T>::value) {
      T list;
      std::string text = value;
      std::replace(text.begin(), text.end(), ',', ' ');
      std::size_t at = 0;
      while (why.empty() && (at = text.find_first_not_of(' ', at)) != std::string::npos) {
        const std::size_t stop = std::min(text.find(' ', at), text.size());
        typename T::value_type item{};
        if (!number(text.substr(at, stop - at), item)) why = "expected numbers, got '" + value + "'";
        list.push_back(item);
        at = stop;
      }
      if (why.empty() && list.empty()) why = "expected numbers, got nothing";
      if (why.empty()) f = std::move(list);
    }
  });
  if (!found) throw std::invalid_argument(name + ": not a model parameter (srse-model(7), PARAMETERS)");
  if (!why.empty()) throw std::invalid_argument(name + ": " + why);
}

namespace {

// "FILE:LINE: GROUP, phase N: " for messages about phase i of g.
std::string phase_name(const Group& g, std::size_t i) {
  const std::string& where = g.phases[i].where;
  return (where.empty() ? "" : where + ": ") + g.name + ", phase " + std::to_string(i + 1) + ": ";
}

}  // namespace

Settings layered(Settings under, const Settings& over) {
  for (const auto& [key, value] : over) {
    auto at = std::find_if(under.begin(), under.end(), [&name = key](const auto& kv) { return kv.first == name; });
    if (at == under.end()) under.emplace_back(key, value);
    else at->second = value;
  }
  return under;
}

std::vector<Phase> resolve_phases(const ExperimentConfig& c, const Group& g) {
  std::vector<Phase> out;
  for (std::size_t i = 0; i < g.phases.size(); ++i) {
    const GroupPhase& gp = g.phases[i];
    Phase p;
    p.first = gp.first;
    p.last = gp.last == 0 ? c.trials : gp.last;
    p.goal = gp.goal;
    p.reward = gp.reward.value_or(c.protocol);
    p.world_params = layered(c.world_params, gp.world);
    p.params = c.params;
    try {
      for (const auto& [key, value] : gp.model) set_model_param(p.params, key, value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(phase_name(g, i) + e.what());
    }
    if (const std::string why = p.params.validate(); !why.empty())
      throw std::invalid_argument(phase_name(g, i) + why);
    out.push_back(std::move(p));
  }
  if (const std::string why = check_phases(out, c.trials); !why.empty())
    throw std::invalid_argument(g.name + ": " + why);
  return out;
}

namespace {

// Fewest responses from the start to the end, by breadth-first search over the world's
// dynamics (save/load to branch). States are told apart by the true state's key where the world
// offers one (srse::TrueState, analysis only), else by their observations (srse-plugin(7), The
// shortest-route search).
std::uint64_t shortest_route(World& world) {
  const WorldCalls calls(world);
  const bool by_key = calls.has_true_state();
  std::vector<std::uint32_t> obs;
  // A state's identity as bytes: its key, or its observation's tokens.
  const auto identity = [&] {
    std::vector<std::uint8_t> id;
    if (by_key) return calls.true_state_key(id, 0), id;
    world.observe(obs);
    for (const std::uint32_t t : obs)
      for (int b = 0; b < 4; ++b) id.push_back(static_cast<std::uint8_t>(t >> (8 * b)));
    return id;
  };
  world.reset(0);
  if (world.done()) return 0;
  std::set<std::vector<std::uint8_t>> seen{identity()};
  std::deque<std::pair<std::vector<std::uint8_t>, std::uint64_t>> frontier;
  frontier.emplace_back(world.save(), 0);
  const auto responses = static_cast<std::uint32_t>(world.info().responses.size());
  while (!frontier.empty() && seen.size() < 1000000) {
    auto [state, depth] = std::move(frontier.front());
    frontier.pop_front();
    for (std::uint32_t r = 0; r < responses; ++r) {
      world.load(state);
      world.act(r);
      if (world.done()) return depth + 1;
      if (seen.insert(identity()).second) frontier.emplace_back(world.save(), depth + 1);
    }
  }
  return 0;  // unreachable or too large to search
}

// What the runs record besides steps: the world's counters (ExperimentResult::counters), and
// the routes of each trial on a world with routes.
struct Counted {
  const std::vector<std::string>& counters;
  bool routes = false;
};

// The routes of one trial: the first one entered and the last one left for the end.
struct RouteTrack {
  std::uint32_t first = TrueState::kNoRoute, last = TrueState::kNoRoute;
  void at(const WorldCalls& calls, std::uint64_t step) {
    const std::uint32_t r = calls.true_state_route(step);
    if (r == TrueState::kNoRoute) return;
    if (first == TrueState::kNoRoute) first = r;
    last = r;
  }
  void record(AnimatRun& run) const {
    run.first_route.push_back(first);
    run.arrival_route.push_back(last);
  }
};

// At the end of every trial, for every agent: the world's counters, through the host's checks,
// each one the experiment records (the errors and time counters also on their own).
void record_counters(const WorldCalls& calls, std::uint64_t step, const Counted& counted, AnimatRun& run) {
  std::vector<std::pair<std::string, std::uint64_t>> all;
  calls.counters(all, step);
  std::vector<std::uint64_t>& values = run.counters.emplace_back();
  for (const std::string& name : counted.counters) {
    const auto at = std::find_if(all.begin(), all.end(), [&](const auto& kv) { return kv.first == name; });
    values.push_back(at != all.end() ? at->second : calls.required_counter(name, step));  // throws: gone
    if (name == kErrorsCounter) run.errors.push_back(values.back());
    if (name == kTimeCounter) run.time_ms.push_back(values.back());
  }
}

AnimatRun run_srse(const ExperimentConfig& c, std::shared_ptr<const PhasedWorlds> phases, const Counted& counted) {
  const std::vector<Phase>& schedule = phases->phases;
  Animat animat(phases, schedule.front().params);
  AnimatRun run;
  for (std::uint32_t t = 1; t <= c.trials; ++t) {
    const TrialPlan plan = trial_plan(schedule, t);
    TrialSpec spec;
    spec.rewarded = plan.asserted;
    if (plan.asserted) spec.goal = plan.goal;
    spec.max_steps = c.max_steps;
    RouteTrack routes;
    const TrialResult r = counted.routes
        ? animat.run_trial(spec, [&](const Animat&, const Decision&) {
            routes.at(animat.calls(), animat.agent().step());
          })
        : animat.run_trial(spec);
    if (counted.routes) routes.record(run);
    run.steps.push_back(r.steps);
    run.reached.push_back(r.reached_end);
    record_counters(animat.calls(), animat.agent().step(), counted, run);
    run.hashes.push_back(animat.state_hash());
    if (c.knowledge) {
      // On a world of its own, made for the trial's phase: the animat's is never touched.
      const auto copy = phases->make(t);
      const auto table = enumerate_transitions(*copy, phases->seed, animat.world().save());
      run.knowledge.push_back(table ? measure_knowledge(animat.agent(), copy->info().tokens, *table,
                                                        animat.agent().params().reliable_rate).share()
                                    : -1.0);
    }
  }
  return run;
}

// The baselines are paid on arrival at the end location in a trial whose phase has a goal (the
// end: a protocol with another goal runs the SRS/E animat only); their world is made anew at a
// phase whose world parameters differ, as the SRS/E animat's.
AnimatRun run_q(std::shared_ptr<World> world, const ExperimentConfig& c, const PhasedWorlds& phases,
                bool planning, const Counted& counted) {
  const std::uint64_t seed = phases.seed;
  QAgent agent(c.q, static_cast<std::uint32_t>(world->info().responses.size()), seed, planning);
  AnimatRun run;
  std::vector<std::uint32_t> obs, available;
  std::uint64_t step = 0;  // over all trials, as the SRS/E agent counts its steps
  std::uint32_t world_trial = 1;
  for (std::uint32_t t = 1; t <= c.trials; ++t) {
    world = phases.world_for(world, world_trial, t);
    world_trial = t;
    WorldCalls calls(*world);
    calls.reset(mix_seed(seed, t), step);  // the same world seeds as the SRS/E animat's trials
    calls.observe(obs, step);
    std::uint32_t s = agent.state_of(obs);
    std::uint64_t steps = 0;
    const bool rewarded = trial_plan(phases.phases, t).rewarded;
    RouteTrack routes;
    while (!calls.done(step) && steps < c.max_steps) {
      calls.legal_responses(available, step + 1);  // the step it is chosen for, as act()'s
      const std::uint32_t a = agent.choose(s, available);
      calls.act(a, ++step);
      ++steps;
      if (counted.routes) routes.at(calls, step);
      calls.observe(obs, step);
      const std::uint32_t s2 = agent.state_of(obs);
      const bool done = calls.done(step);
      agent.learn(s, a, rewarded && done ? 1.0 : 0.0, s2, done);
      s = s2;
    }
    if (counted.routes) routes.record(run);
    run.steps.push_back(steps);
    run.reached.push_back(calls.done(step));
    record_counters(calls, step, counted, run);
    run.hashes.push_back(0);
  }
  return run;
}

double percentile(const std::vector<std::uint64_t>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double pos = q * double(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - double(lo);
  return double(sorted[lo]) + frac * (double(sorted[hi]) - double(sorted[lo]));
}

}  // namespace

Spread spread(const std::vector<std::uint64_t>& sample) {
  Spread s;
  if (sample.empty()) return s;
  const double n = double(sample.size());
  double sum = 0;
  for (auto x : sample) sum += double(x);
  s.mean = sum / n;
  double ss = 0;
  for (auto x : sample) ss += (double(x) - s.mean) * (double(x) - s.mean);
  const double sd = sample.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  s.ci_low = s.mean - 1.96 * sd / std::sqrt(n);
  s.ci_high = s.mean + 1.96 * sd / std::sqrt(n);
  std::vector<std::uint64_t> sorted = sample;
  std::sort(sorted.begin(), sorted.end());
  s.median = percentile(sorted, 0.5);
  return s;
}

TrialStats summarise(std::vector<std::uint64_t> steps, std::uint64_t shortest,
                     const std::vector<std::uint8_t>& reached) {
  TrialStats s;
  s.animats = static_cast<std::uint32_t>(steps.size());
  if (steps.empty()) return s;
  const double n = double(steps.size());
  std::size_t optimal = 0, arrived = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    arrived += reached[i] != 0;
    optimal += reached[i] != 0 && shortest != 0 && steps[i] == shortest;
  }
  const Spread sp = spread(steps);
  s.mean = sp.mean, s.median = sp.median, s.ci_low = sp.ci_low, s.ci_high = sp.ci_high;
  std::sort(steps.begin(), steps.end());
  s.p025 = percentile(steps, 0.025);
  s.p975 = percentile(steps, 0.975);
  s.optimal = double(optimal) / n;
  s.reached = double(arrived) / n;
  return s;
}

namespace {

// One animat's trials: the agent of `agent`, in group `group`, on a world of its own.
// `counted`: the world's counters to record at the end of every trial.
AnimatRun run_animat(const ExperimentConfig& c, const std::shared_ptr<const WorldSource>& source,
                     std::size_t agent, const std::vector<Phase>& schedule, std::uint64_t seed,
                     const Counted& counted) {
  auto phases = std::make_shared<PhasedWorlds>(PhasedWorlds{source, seed, schedule});
  switch (c.agents[agent]) {
    case AgentKind::kSrse: return run_srse(c, phases, counted);
    case AgentKind::kQ: return run_q(phases->make(1), c, *phases, false, counted);
    case AgentKind::kDynaQ: return run_q(phases->make(1), c, *phases, true, counted);
  }
  return {};
}

// Per agent, group and trial, the statistics over the animats.
void summarise_runs(ExperimentResult& result) {
  const ExperimentConfig& c = result.config;
  result.stats.assign(c.agents.size(), std::vector<std::vector<TrialStats>>(c.groups.size()));
  for (std::size_t a = 0; a < c.agents.size(); ++a) {
    for (std::size_t g = 0; g < c.groups.size(); ++g) {
      for (std::uint32_t t = 0; t < c.trials; ++t) {
        std::vector<std::uint64_t> steps;
        std::vector<std::vector<std::uint64_t>> counters(result.counters.size());
        std::vector<std::uint8_t> reached;
        for (const AnimatRun& run : result.runs[a][g]) {
          steps.push_back(run.steps[t]);
          reached.push_back(run.reached[t]);
          for (std::size_t k = 0; k < counters.size(); ++k) counters[k].push_back(run.counters[t][k]);
        }
        TrialStats s = summarise(std::move(steps), result.shortest[g][t], reached);
        s.trial = t + 1;
        for (const auto& sample : counters) s.counters.push_back(spread(sample));
        const auto counter = [&](const char* name) -> const Spread& {
          return s.counters[std::find(result.counters.begin(), result.counters.end(), name) - result.counters.begin()];
        };
        if (result.has_errors) s.errors = counter(kErrorsCounter);
        if (!result.routes.empty()) {  // shares of the animats by route
          s.choice.assign(result.routes.size(), 0.0);
          s.arrival.assign(result.routes.size(), 0.0);
          const double n = double(result.runs[a][g].size());
          for (const AnimatRun& run : result.runs[a][g]) {
            if (run.first_route[t] < s.choice.size()) s.choice[run.first_route[t]] += 1 / n;
            if (run.reached[t] && run.arrival_route[t] < s.arrival.size()) s.arrival[run.arrival_route[t]] += 1 / n;
          }
        }
        if (c.knowledge) {
          double sum = 0;
          std::size_t n = 0;
          for (const AnimatRun& run : result.runs[a][g])
            if (t < run.knowledge.size() && run.knowledge[t] >= 0) sum += run.knowledge[t], ++n;
          if (n > 0) s.knowledge = sum / static_cast<double>(n);
        }
        if (result.has_seconds) {  // milliseconds to seconds
          const Spread& ms = counter(kTimeCounter);
          s.seconds = {ms.mean / 1000, ms.median / 1000, ms.ci_low / 1000, ms.ci_high / 1000};
        }
        result.stats[a][g].push_back(s);
      }
    }
  }
}

// The experiment's world opened and probed: a world made with the parameters and reset, the
// counters it reports (the same in every state), those the experiment needs checked.
struct ProbedWorld {
  std::shared_ptr<const WorldSource> source;
  std::shared_ptr<World> probe;
  bool has_errors = false, has_seconds = false;
  std::vector<std::string> counters;  // every one but "steps", in the world's order
  std::vector<std::string> routes;
};

ProbedWorld probe_world(const ExperimentConfig& c) {
  ProbedWorld w;
  w.source = WorldSource::open(c.world_file, c.plugin);
  w.probe = w.source->create(0, c.world_params);
  WorldCalls calls(*w.probe);
  calls.reset(0, 0);
  std::vector<std::pair<std::string, std::uint64_t>> all;
  calls.counters(all, 0);
  for (const auto& [name, value] : all)
    if (name != kStepsCounter) w.counters.push_back(name);
  const auto has = [&](const char* name) { return std::find(w.counters.begin(), w.counters.end(), name) != w.counters.end(); };
  w.has_errors = has(kErrorsCounter);
  w.has_seconds = has(kTimeCounter);
  w.routes = calls.true_state_route_names(0);
  if (!w.has_errors && c.errors_per_day)
    throw std::runtime_error("experiment: " + c.world_file + " reports no '" + kErrorsCounter +
                             "' counter (" + c.name + " needs it)");
  return w;
}


// Every group's schedule, resolved (resolve_phases), and the baselines' limit checked: they are
// paid at the end location only.
std::vector<std::vector<Phase>> check_schedules(const ExperimentConfig& c) {
  std::vector<std::vector<Phase>> schedules;
  for (const Group& g : c.groups) schedules.push_back(resolve_phases(c, g));
  const bool baselines = std::any_of(c.agents.begin(), c.agents.end(), [](AgentKind k) { return k != AgentKind::kSrse; });
  for (std::size_t g = 0; baselines && g < c.groups.size(); ++g)
    for (const Phase& p : schedules[g])
      if (!p.goal.empty() && p.goal != "end")
        throw std::invalid_argument(phase_name(c.groups[g], &p - schedules[g].data()) + "goal " + p.goal +
                                    ": the q and dyna-q agents are paid at the end location only (goal end)");
  return schedules;
}

// A world made with each phase's parameters that differ from the experiment's, and checked
// against the first (the same plugin, tokens and responses), and each phase's goal a sign of it.
void check_phase_worlds(const ExperimentConfig& c, const WorldSource& source,
                        const std::vector<std::vector<Phase>>& schedules) {
  const std::shared_ptr<World> first = source.create(0, c.world_params);
  const WorldInfo& info = first->info();
  for (std::size_t g = 0; g < schedules.size(); ++g) {
    for (std::size_t i = 0; i < schedules[g].size(); ++i) {
      const Phase& p = schedules[g][i];
      const std::string which = phase_name(c.groups[g], i);
      if (p.world_params != c.world_params) {
        std::shared_ptr<World> world;
        try {
          world = source.create(0, p.world_params);
        } catch (const std::exception& e) {
          throw std::runtime_error(which + e.what());
        }
        if (const std::string why = world_change_problem(info, world->info()); !why.empty())
          throw std::runtime_error(which + "its world cannot replace the experiment's: " + why);
      }
      if (p.goal.empty() || p.goal == "end") continue;
      for (const std::string& part : split_sign_text(p.goal))
        if (part.empty() || std::find(info.tokens.begin(), info.tokens.end(), part) == info.tokens.end())
          throw std::runtime_error(which + "goal: '" + part + "' is not a token of " + info.name);
    }
  }
}

// Each phase's measures, named by the world: "steps", one of its counters, or on a world with
// routes "choice" and "arrival".
void check_measures(const ExperimentConfig& c, const ProbedWorld& world) {
  std::vector<std::string> known = {kStepsCounter};
  known.insert(known.end(), world.counters.begin(), world.counters.end());
  if (!world.routes.empty()) known.insert(known.end(), {kChoiceMeasure, kArrivalMeasure});
  for (const Group& g : c.groups)
    for (std::size_t i = 0; i < g.phases.size(); ++i)
      for (const std::string& m : g.phases[i].measure)
        if (std::find(known.begin(), known.end(), m) == known.end()) {
          std::string names;
          for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
          throw std::runtime_error(phase_name(g, i) + "measure: '" + m + "' is not a measure of " + c.world_file +
                                   " (" + names + ")");
        }
}

}  // namespace

bool measured(const Group& group, std::uint32_t trial, const std::string& measure) {
  for (const GroupPhase& p : group.phases)
    if (p.first <= trial && (trial <= p.last || p.last == 0))
      return p.measure.empty() || std::find(p.measure.begin(), p.measure.end(), measure) != p.measure.end();
  return true;
}

CheckedWorld check_experiment_world(const ExperimentConfig& c) {
  const std::vector<std::vector<Phase>> schedules = check_schedules(c);
  ProbedWorld world = probe_world(c);
  check_phase_worlds(c, *world.source, schedules);
  check_measures(c, world);
  return {world.source, world.counters, world.routes};
}


ExperimentResult run_experiment(const ExperimentConfig& c,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  if (c.animats == 0 || c.trials == 0 || c.groups.empty() || c.agents.empty())
    throw std::invalid_argument("an experiment needs animats, trials, groups and agents");
  for (std::size_t g = 0; g < c.groups.size(); ++g)
    for (std::size_t h = 0; h < g; ++h)
      if (c.groups[g].seeds == c.groups[h].seeds && c.animats_of(g) != c.animats_of(h))
        throw std::invalid_argument(c.groups[g].name + ": its animats are clones of " + c.groups[h].name +
                                    "'s, but it has " + std::to_string(c.animats_of(g)) + " and " +
                                    c.groups[h].name + " " + std::to_string(c.animats_of(h)));
  // The world file is read once; every animat's world is made from those bytes.
  const std::vector<std::vector<Phase>> schedules = check_schedules(c);
  ProbedWorld world = probe_world(c);
  check_phase_worlds(c, *world.source, schedules);
  check_measures(c, world);
  const auto& source = world.source;
  ExperimentResult result;
  result.config = c;
  result.has_errors = world.has_errors;
  result.has_seconds = world.has_seconds;
  result.counters = world.counters;
  result.routes = world.routes;
  result.schedules = schedules;
  result.shortest_route = shortest_route(*world.probe);
  world.probe.reset();
  // Each phase's shortest route on its own world, searched once per distinct world parameters.
  std::vector<std::pair<WorldParams, std::uint64_t>> searched = {{c.world_params, result.shortest_route}};
  result.shortest.assign(c.groups.size(), std::vector<std::uint64_t>(c.trials, result.shortest_route));
  for (std::size_t g = 0; g < c.groups.size(); ++g) {
    for (const Phase& p : schedules[g]) {
      auto at = std::find_if(searched.begin(), searched.end(), [&](const auto& s) { return s.first == p.world_params; });
      if (at == searched.end()) {
        searched.emplace_back(p.world_params, shortest_route(*source->create(0, p.world_params)));
        at = searched.end() - 1;
      }
      for (std::uint64_t t = p.first; t <= p.last; ++t) result.shortest[g][t - 1] = at->second;
      result.phase_routes_differ |= at->second != result.shortest_route;
    }
  }
  const std::size_t n_agents = c.agents.size(), n_groups = c.groups.size();
  // The (group, animat) of each job of one agent, group-major; the agents' jobs follow in turn.
  std::vector<std::pair<std::size_t, std::size_t>> slots;
  result.runs.assign(n_agents, std::vector<std::vector<AnimatRun>>(n_groups));
  for (std::size_t g = 0; g < n_groups; ++g) {
    for (std::size_t i = 0; i < c.animats_of(g); ++i) slots.emplace_back(g, i);
    for (auto& agent_runs : result.runs) agent_runs[g].resize(c.animats_of(g));
  }
  const std::size_t total = n_agents * slots.size();

  // Jobs are handed out in order; each writes only its own slot, so the result does not depend
  // on the number of threads.
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex report;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t job = next++; job < total; job = next++) {
      const auto [group, animat] = slots[job % slots.size()];
      const std::size_t agent = job / slots.size();
      const std::uint64_t seed = c.animat_seed(group, animat);  // clones share their seeds
      try {
        result.runs[agent][group][animat] =
            run_animat(c, source, agent, schedules[group], seed,
                       Counted{result.counters, !result.routes.empty()});
      } catch (...) {
        std::lock_guard lock(report);
        if (!failure) failure = std::current_exception();
        next = total;  // stop handing out work
      }
      const std::size_t finished = ++done;
      if (progress) {
        std::lock_guard lock(report);
        progress(finished, total);
      }
    }
  };
  const unsigned jobs = std::max(1u, c.jobs);
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  summarise_runs(result);
  return result;
}

}  // namespace srse
