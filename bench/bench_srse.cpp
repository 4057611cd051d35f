// bench/bench_srse.cpp — srse-bench: what an SRS/E step and a DPM build cost.
//
// Four families, each printing its figures as Google Benchmark counters:
//   BM_SrseStep_Exploring / BM_SrseStep_Valenced
//       one Animat::step() on worlds/latent-33.maze through the real grid-maze plugin, in
//       exploratory trials (no goal) or in rewarded trials after 10 exploratory ones;
//   BM_QStep (and BM_DynaQStep)
//       one tabular Q-learning step in the same world and harness: the floor, what a step costs
//       when learning is one table update (Dyna-Q: plus its planning updates);
//   BM_StepVsHypotheses/H (and _Clustered, BM_StepSubnormalCm)
//       perceive + decide + move for an Agent prefilled with H hypotheses on a synthetic open
//       grid (no plugin), λ = 0 and no goal, so H stays fixed. The step loop touches only the
//       hypotheses of the active sign (predictions_per_step shows it), so its work does not
//       depend on H; whatever growth remains in the time is the memory hierarchy's;
//   BM_DpmBuild/H, BM_BoostDijkstra/H, BM_DpmIncremental/H
//       one DPM build towards a corner of the same kind of grid, every hypothesis reachable;
//       Boost.Graph's dijkstra_shortest_paths on the same reversed graph (CSR) beside it; and
//       the incremental update after kPerPair arcs' Cm changed, with a full build's time.
// After the runs, a summary prints issue 15's ratios side by side (the step at 10^6 over 10^3
// hypotheses, scattered and clustered; the DPM build over Boost's Dijkstra at 10^6 arcs, when
// both ran), issue 25's (the exploring SRS/E step over the Q-learning step) and the bytes per
// hypothesis.
// Fixtures are built once per argument and cached, so that setup is never timed. Every random
// choice comes from srse::Rng through srse::uniform_below / uniform_unit, so each run of the
// program does exactly the same work. Not part of the test suite: `meson test --benchmark`.
#include <benchmark/benchmark.h>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/agent.hpp"
#include "run/animat.hpp"
#include "run/plugin_loader.hpp"
#include "run/q_agent.hpp"
#include "srse/rng.hpp"
#include "summary_reporter.hpp"

namespace {

using namespace srse;
using bench::counter;
using bench::Figure;
using bench::SummaryReporter;

constexpr std::uint64_t kSeed = 1;

std::filesystem::path latent_maze() {
  return std::filesystem::path(SRSE_SOURCE_DIR) / "worlds" / "latent-33.maze";
}

/// Resident set size of this process in bytes (Linux /proc/self/statm, second field).
std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t total_pages = 0, resident_pages = 0;
  statm >> total_pages >> resident_pages;
  return resident_pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

/// Heap bytes in use (glibc >= 2.33 mallinfo2: arena blocks in use plus mmapped blocks). Exact
/// where the RSS is not: freed pages are reused by later allocations without growing the RSS.
std::size_t heap_bytes() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --- 1. SRS/E steps through the plugin ------------------------------------------------------

/// Runs Animat steps in the timed loop, starting the next trial whenever one ends. The trial
/// change (world reset through the plugin, start_trial, goal assertion, first perception) is
/// timed too: it is part of what an experiment pays per step, and in rewarded trials of 9–15
/// steps it is a visible share.
void run_animat_steps(benchmark::State& state, Animat& animat, const TrialSpec& spec) {
  std::uint64_t by_mode[4] = {0, 0, 0, 0};
  std::uint64_t trials_ended = 0;
  const std::size_t builds_before = animat.agent().dpm().builds();
  animat.begin_trial(spec);
  for (auto _ : state) {
    if (animat.trial_over()) {
      animat.end_trial();
      ++trials_ended;
      animat.begin_trial(spec);
    }
    const Decision d = animat.step();
    ++by_mode[static_cast<int>(d.mode)];
  }
  const auto steps = static_cast<double>(state.iterations());
  const std::size_t builds = animat.agent().dpm().builds() - builds_before;
  state.SetItemsProcessed(state.iterations());
  state.counters["hypotheses"] = static_cast<double>(animat.agent().hypotheses().size());
  state.counters["signs"] = static_cast<double>(animat.agent().signs().size());
  state.counters["trials"] = static_cast<double>(trials_ended);
  state.counters["steps_per_trial"] =
      trials_ended > 0 ? steps / static_cast<double>(trials_ended) : steps;
  state.counters["valenced_share"] = static_cast<double>(by_mode[int(Mode::kValenced)]) / steps;
  // With dpm_rebuild_epsilon = 0 every corroboration of an arc in the map rebuilds it.
  state.counters["dpm_builds_per_step"] = static_cast<double>(builds) / steps;
}

// The model without hypothesis management (Params' default is on; bench_management.cpp
// measures what management costs), as these figures have always been.
Params unmanaged() {
  Params p;
  p.differentiation = false;
  return p;
}

void BM_SrseStep_Exploring(benchmark::State& state) {
  Animat animat(WorldSource::open(latent_maze()), {}, unmanaged(), kSeed);
  TrialSpec spec;
  spec.max_steps = 5000;
  run_animat_steps(state, animat, spec);
}
BENCHMARK(BM_SrseStep_Exploring);

void BM_SrseStep_Valenced(benchmark::State& state) {
  // The latent-learning protocol: 10 exploratory trials (not timed) teach the maze, then every
  // trial is rewarded and mostly valenced.
  Animat animat(WorldSource::open(latent_maze()), {}, unmanaged(), kSeed);
  TrialSpec spec;
  spec.max_steps = 5000;
  for (int t = 0; t < 10; ++t) animat.run_trial(spec);
  spec.rewarded = true;
  run_animat_steps(state, animat, spec);
}
BENCHMARK(BM_SrseStep_Valenced);

// --- 2. Q-learning, the floor ---------------------------------------------------------------

/// One real step per iteration: choose, act through the plugin, observe, look the state up,
/// learn; a trial ends at the end location (reward 1) or at the step cap, as in the SRS/E runs.
void run_q_steps(benchmark::State& state, bool planning) {
  const std::shared_ptr<World> world = WorldSource::open(latent_maze())->create(kSeed);
  QAgent q(QParams{}, static_cast<std::uint32_t>(world->info().responses.size()), kSeed,
           planning);
  constexpr std::uint64_t kMaxSteps = 5000;  // the same cap as the SRS/E trials
  std::vector<std::uint32_t> obs;
  std::uint64_t trial = 1, trial_steps = 0, trials_ended = 0;
  world->reset(mix_seed(kSeed, trial));
  world->observe(obs);
  std::uint32_t s = q.state_of(obs);
  for (auto _ : state) {
    const std::uint32_t a = q.choose(s);
    world->act(a);
    world->observe(obs);
    const std::uint32_t s2 = q.state_of(obs);
    const bool done = world->done();
    q.learn(s, a, done ? 1.0 : 0.0, s2, done);  // every trial is rewarded at the end location
    s = s2;
    if (done || ++trial_steps >= kMaxSteps) {
      ++trials_ended;
      trial_steps = 0;
      world->reset(mix_seed(kSeed, ++trial));
      world->observe(obs);
      s = q.state_of(obs);
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["states"] = static_cast<double>(q.state_count());
  state.counters["trials"] = static_cast<double>(trials_ended);
  state.counters["steps_per_trial"] = static_cast<double>(state.iterations()) /
                                      static_cast<double>(std::max<std::uint64_t>(1, trials_ended));
}

void BM_QStep(benchmark::State& state) { run_q_steps(state, /*planning=*/false); }
BENCHMARK(BM_QStep);

// Dyna-Q for scale: the same step plus QParams::planning_steps model updates.
void BM_DynaQStep(benchmark::State& state) { run_q_steps(state, /*planning=*/true); }
BENCHMARK(BM_DynaQStep);

// --- 3 and 4. A synthetic open grid with a fixed number of hypotheses ------------------------

// Every (s1, r) pair gets exactly kPerPair hypotheses: the true transition plus kPerPair - 1
// with a random s2. Keeping this constant across sizes keeps the work of one step constant (one
// active sign: kPerPair predictions made, kPerPair validated), so any growth of the time per
// step with H is a cost the model should not have (or the memory hierarchy).
constexpr std::uint32_t kResponses = 4;  // N, E, S, W
constexpr std::uint32_t kPerPair = 10;

// Extinction rate of the grid agents. A hypothesis that keeps failing loses Cm geometrically
// (eqn 2b); with the paper's β = 0.2 its Cm is subnormal after ~3200 failures, and subnormal
// arithmetic is slow. On 25 cells every pair is tried every ~100 steps, so the small grids would
// get there within one benchmark run and look slower than the large ones for a reason that has
// nothing to do with H. β = 0.001 keeps every Cm normal for ~700,000 failures (the
// subnormal_cm_share counter checks it); BM_StepSubnormalCm measures the effect on its own.
constexpr double kGridBeta = 0.001;

/// Where one sign's hypotheses sit in the store. kScattered is what an agent that learnt them
/// over time has (ids are creation order, so a sign's hypotheses are spread through the store);
/// kClustered gives each sign's hypotheses neighbouring ids. The algorithmic work is the same;
/// the difference between the two is the memory hierarchy's share of the step cost.
enum class Layout { kScattered, kClustered };

struct GridSpec {
  std::uint64_t hypotheses = 0;
  Layout layout = Layout::kScattered;
  double random_cm_floor = 0.05;  ///< the random hypotheses' Cm is in [floor, floor + span)
  double random_cm_span = 0.45;
};

struct GridFixture {
  std::uint32_t width = 0, height = 0;
  std::unique_ptr<Agent> agent;
  std::vector<TokenId> token;        // per cell: its token "c<i>"
  std::vector<SignId> sign;          // per cell: its one-token sign
  std::vector<TokenId> observation;  // scratch: the one token active now
  std::uint32_t pos = 0;
  double setup_seconds = 0.0;
  std::size_t heap_growth = 0;  // heap bytes added by building the fixture (all of it)
  std::size_t hyp_heap_growth = 0;  // heap bytes added while adding the hypotheses alone
  std::size_t rss_growth = 0;   // resident bytes added (rough: see heap_bytes)
  std::size_t dpm_heap_growth = 0;  // heap bytes added by the first DPM build (DPM fixtures)
  bool dpm_built = false;

  std::uint32_t cells() const { return width * height; }
  /// The grid dynamics: a move off the grid leaves the robot where it is.
  std::uint32_t move(std::uint32_t cell, ResponseId r) const {
    const std::uint32_t row = cell / width, col = cell % width;
    switch (r) {
      case 0: return row > 0 ? cell - width : cell;
      case 1: return col + 1 < width ? cell + 1 : cell;
      case 2: return row + 1 < height ? cell + width : cell;
      default: return col > 0 ? cell - 1 : cell;
    }
  }
};

/// Cells for H hypotheses, and a near-square width × height with exactly that many cells (the
/// largest divisor of the cell count not above its square root), so that every pair has exactly
/// kPerPair hypotheses: 10^3 → 5×5, 10^4 → 10×25, 10^5 → 50×50, 10^6 → 125×200.
std::pair<std::uint32_t, std::uint32_t> grid_shape(std::uint64_t hypotheses) {
  const auto cells = static_cast<std::uint32_t>(
      std::max<std::uint64_t>(kPerPair, hypotheses / (kResponses * kPerPair)));
  std::uint32_t width = 1;
  for (std::uint32_t w = 1; std::uint64_t{w} * w <= cells; ++w)
    if (cells % w == 0) width = w;
  return {width, cells / width};
}

std::unique_ptr<GridFixture> make_grid_fixture(const GridSpec& spec) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t rss_before = resident_bytes();
  const std::size_t heap_before = heap_bytes();
  auto f = std::make_unique<GridFixture>();
  std::tie(f->width, f->height) = grid_shape(spec.hypotheses);
  const std::uint32_t cells = f->cells();

  // λ = 0: no hypothesis is created while stepping, so H stays what the argument says.
  Params params = unmanaged();
  params.lambda = 0.0;
  params.beta = kGridBeta;
  f->agent = std::make_unique<Agent>(params, std::vector<double>(kResponses, 1.0), kSeed);
  Agent& agent = *f->agent;
  f->token.reserve(cells);
  f->sign.reserve(cells);
  for (std::uint32_t c = 0; c < cells; ++c) {
    f->token.push_back(agent.intern_token("c" + std::to_string(c)));
    f->sign.push_back(agent.make_sign({f->token.back()}));
  }

  const std::size_t heap_before_hyps = heap_bytes();
  // The order in which (s1, r) pairs receive their hypotheses: pair by pair (clustered), or the
  // true transitions of every pair first and then the random ones in a shuffled order of pairs
  // (scattered).
  Rng rng(kSeed, 0x6772'6964);  // a stream of its own, apart from the agent's
  std::vector<std::uint32_t> pairs;
  pairs.reserve(std::size_t{cells} * kResponses * (kPerPair - 1));
  for (std::uint32_t p = 0; p < cells * kResponses; ++p)
    for (std::uint32_t k = 1; k < kPerPair; ++k) pairs.push_back(p);
  if (spec.layout == Layout::kScattered)
    for (std::size_t i = pairs.size(); i > 1; --i)  // Fisher–Yates with the project's draws
      std::swap(pairs[i - 1], pairs[uniform_below(rng, static_cast<std::uint32_t>(i))]);

  // True transitions are corroborated (Cm 0.9: cost 1.11 per grid move); random ones have Cm in
  // [0.05, 0.5) (costs 2–20), so the DPM has real choices to make.
  auto add_true = [&](std::uint32_t p) {
    const std::uint32_t c = p / kResponses;
    const ResponseId r = p % kResponses;
    agent.create_hypothesis(f->sign[c], r, f->sign[f->move(c, r)], 1, 0.9);
  };
  auto add_random = [&](std::uint32_t p) {
    const SignId s1 = f->sign[p / kResponses];
    const ResponseId r = p % kResponses;
    const double cm = spec.random_cm_floor + spec.random_cm_span * uniform_unit(rng);
    // Redraw on a duplicate (the true transition included); cells >= kPerPair, so it ends.
    while (agent.create_hypothesis(s1, r, f->sign[uniform_below(rng, cells)], 1, cm) == kNone) {
    }
  };
  if (spec.layout == Layout::kClustered) {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (i % (kPerPair - 1) == 0) add_true(pairs[i]);
      add_random(pairs[i]);
    }
  } else {
    for (std::uint32_t p = 0; p < cells * kResponses; ++p) add_true(p);
    for (std::uint32_t p : pairs) add_random(p);
  }
  pairs = {};  // released before measuring, so the figures are the fixture's own
  f->hyp_heap_growth = heap_bytes() - std::min(heap_before_hyps, heap_bytes());

  f->pos = cells / 2;
  agent.start_trial();
  f->observation = {f->token[f->pos]};
  agent.perceive(f->observation);
  f->heap_growth = heap_bytes() - std::min(heap_before, heap_bytes());
  f->rss_growth = resident_bytes() - std::min(rss_before, resident_bytes());
  f->setup_seconds = seconds_since(start);
  return f;
}

/// One fixture per (family, H), built on first use and kept: the step benchmarks' agents keep
/// stepping from where the previous run stopped, and the DPM benchmark's agent is never stepped.
using FixtureCache = std::map<std::int64_t, std::unique_ptr<GridFixture>>;

GridFixture& cached_fixture(FixtureCache& cache, std::int64_t hypotheses, GridSpec spec) {
  auto& slot = cache[hypotheses];
  spec.hypotheses = static_cast<std::uint64_t>(hypotheses);
  if (!slot) slot = make_grid_fixture(spec);
  return *slot;
}

void set_grid_counters(benchmark::State& state, const GridFixture& f) {
  const Agent& agent = *f.agent;
  const auto h = static_cast<double>(agent.hypotheses().size());
  state.counters["hypotheses"] = h;
  state.counters["signs"] = static_cast<double>(agent.signs().size());
  // The store and its two indices only (HypothesisStore::memory_bytes)...
  state.counters["bytes_per_hyp"] = static_cast<double>(agent.hypotheses().memory_bytes()) / h;
  // ...and everything building the fixture added to the heap: store, indices, the sign table
  // (token names, its two maps, per-token and per-sign vectors), the agent's per-sign arrays.
  state.counters["heap_bytes_per_hyp"] = static_cast<double>(f.heap_growth) / h;
  // ...and what adding the hypotheses alone added to the heap (the store as the allocator
  // sees it, its per-block overhead included; the signs were made before).
  state.counters["hyp_heap_bytes_per_hyp"] = static_cast<double>(f.hyp_heap_growth) / h;
  state.counters["rss_MiB"] = static_cast<double>(f.rss_growth) / (1024.0 * 1024.0);
  state.counters["setup_s"] = f.setup_seconds;
}

void run_grid_steps(benchmark::State& state, GridFixture& f) {
  Agent& agent = *f.agent;
  std::uint64_t predictions = 0;
  for (auto _ : state) {
    const Decision d = agent.decide();  // no goal: exploration, then kPerPair predictions
    predictions += agent.predictions().size();
    f.pos = f.move(f.pos, d.response);
    f.observation[0] = f.token[f.pos];
    agent.perceive(f.observation);  // validates the kPerPair predictions due now
  }
  state.SetItemsProcessed(state.iterations());
  set_grid_counters(state, f);
  state.counters["predictions_per_step"] =
      static_cast<double>(predictions) / static_cast<double>(state.iterations());
  // Should be 0 except in BM_StepSubnormalCm (see kGridBeta).
  std::size_t subnormal = 0;
  // Through the by-s1 entries, where Cm lives (all() would copy every hypothesis).
  for (SignId s = 0; s < agent.signs().size(); ++s)
    for (const OutArc& arc : agent.hypotheses().from(s))
      if (arc.cm > 0.0 && arc.cm < DBL_MIN) ++subnormal;
  state.counters["subnormal_cm_share"] =
      static_cast<double>(subnormal) / static_cast<double>(agent.hypotheses().size());
}

FixtureCache g_scattered_steps, g_clustered_steps, g_subnormal_steps, g_dpm_fixtures;

void BM_StepVsHypotheses(benchmark::State& state) {
  run_grid_steps(state, cached_fixture(g_scattered_steps, state.range(0), GridSpec{}));
}
BENCHMARK(BM_StepVsHypotheses)->RangeMultiplier(10)->Range(1000, 1000000);

void BM_StepVsHypotheses_Clustered(benchmark::State& state) {
  GridSpec spec;
  spec.layout = Layout::kClustered;
  run_grid_steps(state, cached_fixture(g_clustered_steps, state.range(0), spec));
}
BENCHMARK(BM_StepVsHypotheses_Clustered)->RangeMultiplier(10)->Range(1000, 1000000);

// The smallest grid again, with every random hypothesis's Cm already subnormal: where a
// long-running agent's always-failing hypotheses end up under eqn 2b with β = 0.2 (subnormal
// after 3172 failures; Cm never reaches 0: from 3329 failures on, β·Cm rounds to zero and Cm
// stays at 2 ulps). Compare with BM_StepVsHypotheses/1000.
void BM_StepSubnormalCm(benchmark::State& state) {
  GridSpec spec;
  spec.random_cm_floor = 1e-320;
  spec.random_cm_span = 0.0;
  run_grid_steps(state, cached_fixture(g_subnormal_steps, state.range(0), spec));
}
BENCHMARK(BM_StepSubnormalCm)->Arg(1000);

/// The DPM benchmarks' graph: the fixture's agent with its goal, and a map of its own built on
/// the agent's hypotheses (so that the benchmarks time the map alone, not the step loop).
struct DpmBench {
  GridFixture* f = nullptr;
  SignId goal = kNone;
  HypothesisId into_goal = kNone;  // the arc into the goal from its east neighbour (move W)
  std::vector<double> costs = std::vector<double>(kResponses, 1.0);
  DynamicPolicyMap map;
};
std::map<std::int64_t, std::unique_ptr<DpmBench>> g_dpm_benches;

DpmBench* dpm_bench(benchmark::State& state) {
  auto& slot = g_dpm_benches[state.range(0)];
  if (slot) return slot.get();
  auto b = std::make_unique<DpmBench>();
  b->f = &cached_fixture(g_dpm_fixtures, state.range(0), GridSpec{});
  GridFixture& f = *b->f;
  b->goal = f.sign[0];  // the top-left corner
  for (const OutArc& arc : f.agent->hypotheses().activated_by(f.sign[1], 3))
    if (arc.s2 == b->goal) b->into_goal = arc.id;
  if (b->into_goal == kNone) {
    state.SkipWithError("no arc into the goal");
    return nullptr;
  }
  // The first build copies the graph and sizes the map's arrays (not timed).
  const std::size_t heap_before = heap_bytes();
  b->map.build(b->goal, f.agent->hypotheses(), b->costs, f.agent->signs().size());
  f.dpm_heap_growth = heap_bytes() - std::min(heap_before, heap_bytes());
  slot = std::move(b);
  return slot.get();
}

void set_dpm_counters(benchmark::State& state, const DpmBench& b) {
  const DynamicPolicyMap& map = b.map;
  set_grid_counters(state, *b.f);
  state.counters["dpm_bytes_per_hyp"] = static_cast<double>(b.f->dpm_heap_growth) /
                                        static_cast<double>(b.f->agent->hypotheses().size());
  state.counters["settled"] = static_cast<double>(map.settled().size());
  state.counters["arcs_examined"] = static_cast<double>(map.arcs_examined());
  state.counters["max_level"] = static_cast<double>(map.max_level());
}

// One full build towards the corner. Toggling the Cm of the arc into the goal changes one arc
// every iteration, as a corroboration would; build() reads it again and builds from scratch.
void BM_DpmBuild(benchmark::State& state) {
  DpmBench* b = dpm_bench(state);
  if (b == nullptr) return;
  Agent& agent = *b->f->agent;
  bool toggle = false;
  for (auto _ : state) {
    toggle = !toggle;
    agent.set_cm(b->into_goal, toggle ? 0.85 : 0.9);
    b->map.note_cost_change(b->into_goal);
    b->map.build(b->goal, agent.hypotheses(), b->costs, agent.signs().size());
    benchmark::DoNotOptimize(b->map.settled().data());
  }
  agent.set_cm(b->into_goal, 0.9);
  b->map.note_cost_change(b->into_goal);
  b->map.build(b->goal, agent.hypotheses(), b->costs, agent.signs().size());
  set_dpm_counters(state, *b);
  // Time per examined arc: the build is O(H log S), so this should grow only slowly with H.
  state.counters["time_per_arc"] = benchmark::Counter(
      static_cast<double>(b->map.arcs_examined()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DpmBuild)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);

// The same reversed hypothesis graph (an edge s2 -> s1 of weight Ce per hypothesis of finite
// Ce) as a Boost.Graph compressed_sparse_row_graph, and Boost's Dijkstra from the goal on it:
// a plain shortest-path search with no levels, no tie rule and no per-arc record, over a graph
// whose weights are precomputed, as the DPM's copy of the graph is. The graph is built once
// per argument (not timed); each iteration is one dijkstra_shortest_paths call.
struct BoostWeight {
  double w;
};
using BoostCsr = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, BoostWeight>;
std::map<std::int64_t, std::unique_ptr<BoostCsr>> g_boost_graphs;

void BM_BoostDijkstra(benchmark::State& state) {
  DpmBench* b = dpm_bench(state);
  if (b == nullptr) return;
  const HypothesisStore& store = b->f->agent->hypotheses();
  const auto signs = b->f->agent->signs().size();
  auto& graph = g_boost_graphs[state.range(0)];
  if (!graph) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    std::vector<BoostWeight> weights;
    for (std::size_t h = 0; h < store.size(); ++h) {
      const Hypothesis& hyp = store[static_cast<HypothesisId>(h)];
      const double ce = cost_estimate(hyp, b->costs);
      if (!std::isfinite(ce)) continue;
      edges.emplace_back(hyp.s2, hyp.s1);
      weights.push_back(BoostWeight{ce});
    }
    graph = std::make_unique<BoostCsr>(boost::edges_are_unsorted_multi_pass, edges.begin(),
                                       edges.end(), weights.begin(), signs);
  }
  std::vector<double> distance(signs);
  std::vector<std::uint32_t> predecessor(signs);
  for (auto _ : state) {
    boost::dijkstra_shortest_paths(
        *graph, static_cast<std::uint32_t>(b->goal),
        boost::weight_map(boost::get(&BoostWeight::w, *graph))
            .distance_map(boost::make_iterator_property_map(distance.begin(),
                                                            boost::get(boost::vertex_index, *graph)))
            .predecessor_map(boost::make_iterator_property_map(
                predecessor.begin(), boost::get(boost::vertex_index, *graph))));
    benchmark::DoNotOptimize(distance.data());
  }
  // The same distances as the DPM's Pv (a check that both searched the same graph).
  std::size_t differ = 0;
  for (std::size_t s = 0; s < signs; ++s)
    if (distance[s] != b->map.pv(static_cast<SignId>(s))) ++differ;
  state.counters["pv_mismatches"] = static_cast<double>(differ);
  state.counters["edges"] = static_cast<double>(boost::num_edges(*graph));
  state.counters["time_per_arc"] = benchmark::Counter(
      static_cast<double>(boost::num_edges(*graph)) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BoostDijkstra)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);

// The incremental DPM (paper §2.2's first economy): per iteration, kPerPair random arcs' Cm
// change (one step's corroborations in this fixture) and update() repairs the map; the next
// iteration changes the same arcs back, so the graph does not drift. The repaired share says
// how often the repair applied (the rest were full builds), and build_ms is a full build of
// the same map timed beside it, for the ratio.
void BM_DpmIncremental(benchmark::State& state) {
  DpmBench* b = dpm_bench(state);
  if (b == nullptr) return;
  Agent& agent = *b->f->agent;
  const HypothesisStore& store = agent.hypotheses();
  const auto signs = agent.signs().size();
  Rng rng(kSeed, 0x696e'6372);
  std::vector<std::pair<HypothesisId, double>> changed;  // the arcs changed, with their old Cm
  const std::size_t repairs_before = b->map.repairs();
  for (auto _ : state) {
    if (changed.empty()) {
      for (std::uint32_t k = 0; k < kPerPair; ++k) {
        const auto h = uniform_below(rng, static_cast<std::uint32_t>(store.size()));
        const double cm = store[h].cm;
        changed.emplace_back(h, cm);
        // A failure (eqn 2b, β 0.1) or a success (eqn 2a, α 0.1), half and half.
        agent.set_cm(h, uniform_unit(rng) < 0.5 ? cm - 0.1 * cm : cm + 0.1 * (1.0 - cm));
        b->map.note_cost_change(h);
      }
    } else {
      for (auto it = changed.rbegin(); it != changed.rend(); ++it) {
        agent.set_cm(it->first, it->second);
        b->map.note_cost_change(it->first);
      }
      changed.clear();
    }
    b->map.update(b->goal, store, b->costs, signs);
    benchmark::DoNotOptimize(b->map.settled().data());
  }
  for (auto it = changed.rbegin(); it != changed.rend(); ++it) {
    agent.set_cm(it->first, it->second);
    b->map.note_cost_change(it->first);
  }
  state.counters["repaired_share"] =
      static_cast<double>(b->map.repairs() - repairs_before) / static_cast<double>(state.iterations());
  const auto start = std::chrono::steady_clock::now();
  constexpr int kBuilds = 10;
  for (int i = 0; i < kBuilds; ++i) b->map.build(b->goal, store, b->costs, signs);
  state.counters["build_ms"] = seconds_since(start) * 1000.0 / kBuilds;
  set_dpm_counters(state, *b);
}
BENCHMARK(BM_DpmIncremental)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond);

// --- The summary: issue 15's and 25's ratios, side by side, from this run ------------------

/// "a / b = r×", or why it cannot be said (one of the two did not run).
void print_ratio(const SummaryReporter& r, const char* what, const std::string& top,
                 const std::string& bottom, double divisor, const char* unit, const char* target) {
  const Figure* a = r.find(top);
  const Figure* b = r.find(bottom);
  if (a == nullptr || b == nullptr) {
    std::printf("  %-46s not in this run (needs %s and %s)\n", what, top.c_str(), bottom.c_str());
    return;
  }
  std::printf("  %-46s %10.1f / %-10.1f %s = %5.2fx   (%s)\n", what, a->cpu_ns / divisor,
              b->cpu_ns / divisor, unit, a->cpu_ns / b->cpu_ns, target);
}

void print_summary(const SummaryReporter& r) {
  std::printf("\nSummary (CPU time per iteration, this run; see bench/bench_srse.cpp):\n");
  print_ratio(r, "step, 10^6 / 10^3 hypotheses, scattered", "BM_StepVsHypotheses/1000000",
              "BM_StepVsHypotheses/1000", 1.0, "ns", "issue 15: <= 1.5x");
  print_ratio(r, "step, 10^6 / 10^3 hypotheses, clustered", "BM_StepVsHypotheses_Clustered/1000000",
              "BM_StepVsHypotheses_Clustered/1000", 1.0, "ns", "issue 15: <= 1.5x");
  print_ratio(r, "DPM build / Boost Dijkstra, 10^6 arcs", "BM_DpmBuild/1000000",
              "BM_BoostDijkstra/1000000", 1e6, "ms", "issue 15: <= 1.5x");
  print_ratio(r, "exploring SRS/E step / Q-learning step", "BM_SrseStep_Exploring", "BM_QStep", 1.0,
              "ns", "issue 25: <= 2x");
  for (const char* name : {"BM_StepVsHypotheses/1000000", "BM_StepVsHypotheses_Clustered/1000000"}) {
    const Figure* f = r.find(name);
    if (f == nullptr) continue;
    std::printf("  %-46s store %.1f, heap added by the hypotheses %.1f, whole fixture's heap %.1f"
                "   (issue 15: <= 64 with indices)\n",
                (std::string("bytes per hypothesis, ") + name).c_str(), counter(*f, "bytes_per_hyp"),
                counter(*f, "hyp_heap_bytes_per_hyp"), counter(*f, "heap_bytes_per_hyp"));
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // The library's own display reporter (it honours --benchmark_format; the library keeps it).
  SummaryReporter summary(benchmark::CreateDefaultDisplayReporter());
  benchmark::RunSpecifiedBenchmarks(&summary);
  print_summary(summary);
  benchmark::Shutdown();
  return 0;
}
