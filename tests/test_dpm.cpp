// The Dynamic Policy Map at scale (srse-model(7), THE DYNAMIC POLICY MAP): the contiguous
// build against the straightforward one it replaced, the incremental update against a full
// rebuild, and the anytime map against the complete one; then the budgeted agent's
// determinism and checkpoints. Graphs are random (seeded pcg32), with Ce drawn from a few
// values so that equal Pv, and with them the tie rules, are common.
#include <catch2/catch.hpp>

#include <cmath>
#include <queue>

#include "core/agent.hpp"
#include "io/checkpoint.hpp"
#include "run/animat.hpp"
#include "srse/rng.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

struct RandomGraph {
  std::size_t signs = 0;
  HypothesisStore store;
  std::vector<double> costs;
  SignId goal = 0;
};

// Cm from {0, 0.25, 0.5, 1} (0: not an arc) and response costs {1, 2}: Ce in {1, 2, 4, 8}.
double random_cm(Rng& rng) {
  static constexpr double kCm[] = {0.0, 0.25, 0.5, 1.0, 1.0, 0.5};
  return kCm[uniform_below(rng, 6)];
}

void add_random_hypotheses(RandomGraph& g, Rng& rng, std::size_t count) {
  for (std::size_t i = 0; i < count;) {
    const auto s1 = uniform_below(rng, static_cast<std::uint32_t>(g.signs));
    const auto s2 = uniform_below(rng, static_cast<std::uint32_t>(g.signs));
    const auto r1 = uniform_below(rng, static_cast<std::uint32_t>(g.costs.size()));
    const std::uint32_t t = 1 + uniform_below(rng, 2);
    if (g.store.add(s1, r1, s2, t, random_cm(rng), 0) != kNone) ++i;
  }
}

RandomGraph random_graph(Rng& rng) {
  RandomGraph g;
  g.signs = 5 + uniform_below(rng, 120);
  g.costs = {1.0, 2.0, 1.0};
  add_random_hypotheses(g, rng, g.signs * (1 + uniform_below(rng, 6)));
  g.goal = uniform_below(rng, static_cast<std::uint32_t>(g.signs));
  return g;
}

// The build as it was before the contiguous layout (a lazy binary heap over the store's own
// by-s2 index, reading each Hypothesis): what every faster build must reproduce.
struct Reference {
  std::vector<SignId> settled;
  std::vector<double> pv;
  std::vector<std::uint32_t> level;
  std::vector<HypothesisId> arc;
  std::vector<std::pair<HypothesisId, double>> arcs;
  std::uint64_t examined = 0;
};
Reference reference_build(const RandomGraph& g) {
  Reference r;
  r.pv.assign(g.signs, DynamicPolicyMap::kUnreached);
  r.level.assign(g.signs, kNone);
  r.arc.assign(g.signs, kNone);
  std::vector<std::uint8_t> done(g.signs, 0), touched(g.signs, 0);
  using Item = std::pair<double, SignId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> frontier;
  r.pv[g.goal] = 0.0;
  r.level[g.goal] = 0;
  touched[g.goal] = 1;
  frontier.emplace(0.0, g.goal);
  while (!frontier.empty()) {
    const auto [pv, s2] = frontier.top();
    frontier.pop();
    if (done[s2] || pv != r.pv[s2]) continue;
    done[s2] = 1;
    r.settled.push_back(s2);
    for (const InArc& in : g.store.predicting(s2)) {
      ++r.examined;
      const double ce = cost_estimate(g.store[in.id], g.costs);
      if (!std::isfinite(ce)) continue;
      r.arcs.emplace_back(in.id, ce);
      const double candidate = pv + ce;
      if (!touched[in.s1]) {
        touched[in.s1] = 1;
        r.pv[in.s1] = candidate;
        r.level[in.s1] = r.level[s2] + 1;
        r.arc[in.s1] = in.id;
        frontier.emplace(candidate, in.s1);
      } else if (!done[in.s1] &&
                 (candidate < r.pv[in.s1] || (candidate == r.pv[in.s1] && in.id < r.arc[in.s1]))) {
        const bool cheaper = candidate < r.pv[in.s1];
        r.pv[in.s1] = candidate;
        r.level[in.s1] = r.level[s2] + 1;
        r.arc[in.s1] = in.id;
        if (cheaper) frontier.emplace(candidate, in.s1);
      }
    }
  }
  std::sort(r.arcs.begin(), r.arcs.end());
  return r;
}

// Everything a map holds but its build count (a fresh map has counted one build).
void check_same_map(const DynamicPolicyMap& a, const DynamicPolicyMap& b) {
  DynamicPolicyMap::Snapshot sa = a.snapshot(), sb = b.snapshot();
  sa.builds = sb.builds = 0;
  CHECK(sa.goal == sb.goal);
  CHECK(sa.settled == sb.settled);
  CHECK(sa.arcs == sb.arcs);
  CHECK(sa.frontier == sb.frontier);
  CHECK(sa.max_level == sb.max_level);
  CHECK(sa.arcs_examined == sb.arcs_examined);
}

void change_cm(RandomGraph& g, DynamicPolicyMap& map, HypothesisId h, double cm) {
  g.store.set_cm(h, cm);
  map.note_cost_change(h);
}

}  // namespace

TEST_CASE("DPM: the contiguous build reproduces the straightforward one on random graphs") {
  Rng rng(11, 1);
  for (int round = 0; round < 200; ++round) {
    INFO("round " << round);
    const RandomGraph g = random_graph(rng);
    DynamicPolicyMap map;
    map.build(g.goal, g.store, g.costs, g.signs);
    const Reference r = reference_build(g);
    CHECK(map.settled() == r.settled);
    for (SignId s = 0; s < g.signs; ++s) {
      CHECK(map.pv(s) == r.pv[s]);
      CHECK(map.level(s) == r.level[s]);
      CHECK(map.best_arc(s) == r.arc[s]);
    }
    CHECK(map.snapshot().arcs == r.arcs);
    CHECK(map.arcs_examined() == r.examined);
  }
}

TEST_CASE("DPM: the incremental update gives the map a full rebuild gives") {
  Rng rng(12, 2);
  std::size_t repairs = 0, updates = 0;
  for (int graph = 0; graph < 60; ++graph) {
    RandomGraph g = random_graph(rng);
    DynamicPolicyMap map;
    map.build(g.goal, g.store, g.costs, g.signs);
    for (int round = 0; round < 25; ++round) {
      INFO("graph " << graph << ", round " << round);
      // A few arcs' Cm change (now and then many), and now and then hypotheses are added.
      const std::uint32_t changes = uniform_below(rng, 8) == 0 ? 40 : 1 + uniform_below(rng, 3);
      for (std::uint32_t k = 0; k < changes; ++k) {
        const auto h = uniform_below(rng, static_cast<std::uint32_t>(g.store.size()));
        change_cm(g, map, h, random_cm(rng));
      }
      if (uniform_below(rng, 5) == 0) add_random_hypotheses(g, rng, 1 + uniform_below(rng, 3));
      const std::size_t before = map.repairs();
      map.update(g.goal, g.store, g.costs, g.signs);
      repairs += map.repairs() - before;
      ++updates;
      DynamicPolicyMap full;
      full.build(g.goal, g.store, g.costs, g.signs);
      check_same_map(map, full);
      for (HypothesisId h = 0; h < g.store.size(); ++h) {
        const double a = map.built_cost(h), b = full.built_cost(h);
        CHECK((a == b || (std::isnan(a) && std::isnan(b))));
      }
    }
  }
  // The repair itself was exercised (not only its fall-back to a full build).
  CHECK(repairs > updates / 2);
}

TEST_CASE("DPM: a zero-cost step makes the update build in full, with the same map") {
  Rng rng(13, 3);
  RandomGraph g = random_graph(rng);
  g.costs = {0.0, 1.0, 2.0};  // response 0 costs nothing: Pv + Ce == Pv along it
  DynamicPolicyMap map;
  map.build(g.goal, g.store, g.costs, g.signs);
  for (int round = 0; round < 20; ++round) {
    INFO("round " << round);
    change_cm(g, map, uniform_below(rng, static_cast<std::uint32_t>(g.store.size())), random_cm(rng));
    // Pv is not strictly increasing along a zero-cost arc, so no repair is exact: update()
    // says it built the map anew, and counts a construction, not a repair.
    const std::size_t builds = map.builds(), repairs = map.repairs();
    CHECK_FALSE(map.update(g.goal, g.store, g.costs, g.signs));
    CHECK(map.builds() == builds + 1);
    CHECK(map.repairs() == repairs);
    DynamicPolicyMap full;
    full.build(g.goal, g.store, g.costs, g.signs);
    check_same_map(map, full);
  }
}

TEST_CASE("DPM: the anytime map converges to the full one, settled signs final at each call") {
  Rng rng(14, 4);
  for (int graph = 0; graph < 60; ++graph) {
    const RandomGraph g = random_graph(rng);
    DynamicPolicyMap full;
    full.build(g.goal, g.store, g.costs, g.signs);
    const std::uint64_t budget = 1 + uniform_below(rng, 30);
    INFO("graph " << graph << ", budget " << budget);
    DynamicPolicyMap map;
    map.start(g.goal, g.store, g.costs, g.signs);
    std::size_t calls = 0;
    for (;;) {
      const std::size_t examined = map.arcs_examined();
      const bool complete = map.advance(g.store, g.costs, g.signs, budget);
      ++calls;
      // Each call examines at least the budget unless it completes the map.
      if (!complete) CHECK(map.arcs_examined() - examined >= budget);
      for (SignId s : map.settled()) {
        CHECK(map.pv(s) == full.pv(s));
        CHECK(map.level(s) == full.level(s));
        CHECK(map.best_arc(s) == full.best_arc(s));
      }
      if (complete) break;
      // Halfway through, the partial map goes through a snapshot and carries on from it.
      if (calls == 2) {
        DynamicPolicyMap restored;
        restored.restore(map.snapshot(), g.store, g.costs, g.signs);
        check_same_map(restored, map);
        map = restored;
      }
    }
    CHECK(map.complete());
    check_same_map(map, full);
    // A call examines fewer than budget + one sign's in-degree arcs.
    std::size_t most_in = 0;
    for (SignId s = 0; s < g.signs; ++s) most_in = std::max(most_in, g.store.predicting(s).size());
    CHECK(calls * (budget + most_in) >= full.arcs_examined());
  }
}

TEST_CASE("DPM: a snapshot that does not fit is refused and changes nothing") {
  Rng rng(15, 5);
  const RandomGraph g = random_graph(rng);
  DynamicPolicyMap map;
  map.start(g.goal, g.store, g.costs, g.signs);
  map.advance(g.store, g.costs, g.signs, 3);
  const DynamicPolicyMap::Snapshot good = map.snapshot();
  auto refused = [&](DynamicPolicyMap::Snapshot s) {
    DynamicPolicyMap m = map;
    CHECK_THROWS_AS(m.restore(s, g.store, g.costs, g.signs), std::invalid_argument);
    check_same_map(m, map);
  };
  if (!good.frontier.empty()) {
    DynamicPolicyMap::Snapshot s = good;
    s.frontier.push_back(s.frontier.front());  // out of order, and twice
    refused(s);
    s = good;
    s.frontier.front().sign = s.goal;  // settled and on the frontier
    refused(s);
    s = good;
    s.frontier.front().arc = static_cast<HypothesisId>(g.store.size());
    refused(s);
  }
  DynamicPolicyMap::Snapshot s = good;
  s.goal = kNone;
  refused(s);
}

TEST_CASE("DPM: the budget is checked with the other parameters") {
  Params p;
  p.dpm_budget = kMaxDpmBudget;
  CHECK(p.validate().empty());
  p.dpm_budget = kMaxDpmBudget + 1;  // where a negative --dpm-budget would wrap to
  CHECK(p.validate() == "dpm-budget: must be in 0..1000000000000");
}

namespace {

Params budgeted(std::uint64_t budget) {
  Params p;
  p.dpm_budget = budget;
  return p;
}

// Explore 3 trials, then pursue the end location; per-step hashes, and whether any decision
// was taken in a map still under construction.
struct Run {
  std::vector<std::uint64_t> hashes;
  std::vector<std::pair<ResponseId, Mode>> decisions;
  std::size_t partial_steps = 0;
};
Run run(std::uint64_t seed, const Params& params) {
  Animat animat(test::latent_source(), {}, params, seed);
  Run out;
  auto record = [&](const Animat& a, const Decision& d) {
    out.hashes.push_back(a.state_hash());
    out.decisions.emplace_back(d.response, d.mode);
    if (a.agent().dpm().built() && !a.agent().dpm().complete()) ++out.partial_steps;
  };
  for (int trial = 1; trial <= 7; ++trial) {
    TrialSpec spec;
    spec.rewarded = trial >= 4;
    spec.max_steps = 3000;
    animat.run_trial(spec, record);
  }
  return out;
}

}  // namespace

TEST_CASE("DPM: the budgeted agent is deterministic, and the budget is felt") {
  const Run a = run(31, budgeted(4)), b = run(31, budgeted(4));
  REQUIRE(a.hashes.size() > 100);
  CHECK(a.hashes == b.hashes);
  CHECK(a.partial_steps > 0);  // decisions were taken in partial maps
  const Run unlimited = run(31, Params{});
  CHECK(unlimited.partial_steps == 0);
  CHECK(unlimited.decisions != a.decisions);  // and they were other decisions
  // A budget no map here reaches completes every map in its first cycle: the run is the
  // unlimited one (only the parameter in the hash differs).
  const Run ample = run(31, budgeted(1'000'000));
  CHECK(ample.partial_steps == 0);
  CHECK(ample.decisions == unlimited.decisions);
}

TEST_CASE("DPM: a budgeted run checkpointed mid-construction continues exactly") {
  const Params params = budgeted(3);
  const std::uint64_t seed = 33;
  auto begin = [&](Animat& a, std::uint64_t trial) {
    TrialSpec spec;
    spec.rewarded = trial >= 2;
    spec.max_steps = 3000;
    a.begin_trial(spec);
  };
  // One protocol step; false when the run (4 trials) is over.
  auto advance = [&](Animat& a) {
    if (!a.in_trial()) {
      if (a.trials_done() >= 4) return false;
      begin(a, a.trials_done() + 1);
    } else if (a.trial_over()) {
      a.end_trial();
    } else {
      a.step();
    }
    return true;
  };
  std::vector<std::uint64_t> full;
  std::vector<std::size_t> partial_at;  // protocol steps after which the map was partial
  {
    Animat a(test::latent_source(), {}, params, seed);
    while (advance(a)) {
      full.push_back(a.state_hash());
      if (a.agent().dpm().built() && !a.agent().dpm().complete()) partial_at.push_back(full.size());
    }
  }
  REQUIRE(partial_at.size() >= 3);
  RunConfig config;
  config.world_file = test::latent_maze().string();
  config.plugin = "grid-maze";
  config.seed = seed;
  config.trials = 4;
  for (std::size_t k : {partial_at.front(), partial_at[partial_at.size() / 2], partial_at.back()}) {
    INFO("k = " << k);
    Animat a(test::latent_source(), {}, params, seed);
    std::vector<std::uint64_t> hashes;
    for (std::size_t i = 0; i < k && advance(a); ++i) hashes.push_back(a.state_hash());
    REQUIRE_FALSE(a.agent().dpm().complete());
    auto resumed = restore_animat(decode_checkpoint(encode_checkpoint(config, a)));
    CHECK(resumed->agent().params().dpm_budget == 3);
    CHECK(resumed->state_hash() == a.state_hash());
    while (advance(*resumed)) hashes.push_back(resumed->state_hash());
    CHECK(hashes == full);
  }
}
