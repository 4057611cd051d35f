// Protocol files (srse-protocol(5)): the shipped experiments state the designs srse compiled
// before them, phase by phase; a phase's model parameters reach the agent at its first trial;
// and a bad protocol is refused with its FILE:LINE.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "io/checkpoint.hpp"
#include "io/results.hpp"
#include "run/animat.hpp"
#include "run/experiment.hpp"
#include "run/plugin_loader.hpp"
#include "run/protocol.hpp"
#include "run/world_calls.hpp"
#include "srse/rng.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

ProtocolSpec shipped(const std::string& name) {
  const auto file = test::source_dir() / "experiments" / (name + ".protocol");
  return parse_protocol_file(read(file), file.string());
}

// The config srse experiment makes of a protocol with no options given.
ExperimentConfig config_of(const ProtocolSpec& spec, std::optional<std::uint32_t> trials = {}) {
  ExperimentConfig c;
  c.name = spec.name;
  c.trials = trials.value_or(spec.trials.value_or(20));
  c.errors_per_day = spec.errors_per_day;
  c.groups = protocol_groups(spec, c.trials, c.animats, spec.reward_trial);
  return c;
}

void same_design(const ExperimentConfig& file, const std::vector<Group>& compiled) {
  REQUIRE(file.groups.size() == compiled.size());
  ExperimentConfig c = file;
  c.groups = compiled;
  for (std::size_t g = 0; g < compiled.size(); ++g) {
    CAPTURE(g);
    CHECK(file.groups[g].name == compiled[g].name);
    CHECK(file.groups[g].label == compiled[g].label);
    const std::vector<Phase> a = resolve_phases(file, file.groups[g]);
    const std::vector<Phase> b = resolve_phases(c, compiled[g]);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      CHECK(a[i].first == b[i].first);
      CHECK(a[i].last == b[i].last);
      CHECK(a[i].goal == b[i].goal);
      CHECK(a[i].reward == b[i].reward);
      CHECK(a[i].world_params == b[i].world_params);
      CHECK(a[i].params == b[i].params);
    }
  }
}

std::string refusal(const std::string& text, std::uint32_t trials = 20) {
  try {
    const ProtocolSpec spec = parse_protocol_file(text, "p.protocol");
    (void)protocol_groups(spec, spec.trials.value_or(trials), spec.animats.value_or(100), spec.reward_trial);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::string kHead = "[experiment]\nworld = w.maze\ntrials = 20\n";

}  // namespace

TEST_CASE("protocol: the shipped experiments are the designs srse compiled") {
  const ProtocolSpec latent = shipped("latent-learning");
  CHECK(latent.name == "latent-learning");
  CHECK(latent.world == "../worlds/latent-33.maze");
  CHECK(latent.trials == 20u);
  CHECK(latent.reward_trial == 11u);
  same_design(config_of(latent), latent_learning_groups(11));
  // --reward-trial moves group 2's reward, and its label says so.
  ExperimentConfig moved = config_of(latent);
  moved.groups = protocol_groups(latent, 20, 100, 4);
  same_design(moved, latent_learning_groups(4));
  CHECK(moved.groups[1].label == "no reward until trial 4");

  const ProtocolSpec th = shipped("tolman-honzik");
  CHECK(th.trials == 17u);
  CHECK(th.errors_per_day);
  CHECK(th.world == "../worlds/tolman-honzik-14.tmaze");
  same_design(config_of(th), tolman_honzik_groups(11));

  const ProtocolSpec vlpb = shipped("vlpb");
  CHECK_FALSE(vlpb.reward_trial.has_value());
  same_design(config_of(vlpb), vlpb_groups());
  CHECK(resolve_phases(config_of(vlpb), config_of(vlpb).groups[1]).front().params.vlpb);
}

TEST_CASE("protocol: the goal of a phase, asserted or found") {
  const ProtocolSpec spec = parse_protocol_file(kHead + R"([group g]
[phase 1..3]
[phase 4..6]
goal = end
[phase 7..9]
goal = end
reward = asserted
[phase 10..last]
)",
                                                "p.protocol");
  ExperimentConfig c = config_of(spec);
  const std::vector<Phase> phases = resolve_phases(c, c.groups[0]);
  REQUIRE(phases.size() == 4);
  CHECK(phases[3].last == 20);
  for (std::uint64_t t = 1; t <= 20; ++t) {
    CAPTURE(t);
    const TrialPlan plan = trial_plan(phases, t);
    CHECK(plan.rewarded == (t >= 4 && t <= 9));
    // found: from the trial after the first reward; asserted: in its own trials; and the
    // reward found at the end of trial 6 is asserted at trial 7, found at 9 not at 10.
    CHECK(plan.asserted == (t >= 5 && t <= 9));
  }
}

TEST_CASE("protocol: a phase's model parameters reach the agent at its first trial, its state carrying on") {
  const ProtocolSpec spec = parse_protocol_file(kHead + R"([group g]
model.lambda = 0.5
[phase 1..2]
goal = end
[phase 3..4]
goal = end
model.beta = 0.05
model.vlpb = on
)",
                                                "p.protocol");
  const ExperimentConfig c = config_of(spec, 4);  // --trials 4
  const std::vector<Phase> phases = resolve_phases(c, c.groups[0]);
  CHECK(phases[0].params.lambda == 0.5);  // the group's, under each phase
  CHECK(phases[1].params.lambda == 0.5);
  CHECK(phases[0].params.beta == Params{}.beta);
  CHECK(phases[1].params.beta == 0.05);
  CHECK(phases[1].params.vlpb);

  const auto source = WorldSource::open(test::latent_maze());
  auto schedule = std::make_shared<PhasedWorlds>(PhasedWorlds{source, 3, phases});
  Animat animat(schedule, phases[0].params);
  std::size_t hypotheses = 0;
  for (std::uint64_t t = 1; t <= 4; ++t) {
    CAPTURE(t);
    const TrialPlan plan = trial_plan(phases, t);
    TrialSpec spec_t;
    spec_t.rewarded = plan.asserted;
    spec_t.max_steps = 2000;
    animat.begin_trial(spec_t);
    CHECK(animat.agent().params().beta == (t >= 3 ? 0.05 : Params{}.beta));
    CHECK(animat.agent().params().vlpb == (t >= 3));
    // What it learnt before the phase is still there.
    CHECK(animat.agent().hypotheses().size() >= hypotheses);
    while (!animat.trial_over()) animat.step();
    animat.end_trial();
    hypotheses = animat.agent().hypotheses().size();
  }
  CHECK(hypotheses > 0);
}

TEST_CASE("protocol: a bad protocol is refused with FILE:LINE") {
  CHECK(refusal(kHead + "[group g]\n[phase 1..last]\ncolour = red\n") ==
        "p.protocol:6: unknown key 'colour' in [phase] (goal, reward, measure, world.KEY, model.KEY)");
  CHECK(refusal(kHead + "frobs = 3\n[group g]\n[phase 1..last]\n").rfind("p.protocol:4: unknown key 'frobs' in [experiment]", 0) == 0);
  CHECK(refusal(kHead + "[group g]\n[phase 1..10]\n[phase 8..last]\n") ==
        "p.protocol:6: [phase 8..20]: overlaps the phase before it (trials to 10)");
  CHECK(refusal(kHead + "[group g]\n[phase 1..10]\n[phase 11..25]\n") ==
        "p.protocol:6: [phase 11..25]: past the last trial, 20");
  CHECK(refusal(kHead + "[group g]\n[phase 1..10]\n[phase 12..last]\n") ==
        "p.protocol:6: [phase 12..20]: trial 11 is in no phase");
  CHECK(refusal(kHead + "[group g]\n[phase 1..10]\n") == "p.protocol:5: group 'g': trials 11..20 are in no phase");
  CHECK(refusal(kHead + "[group g]\n[phase 1..last]\nmodel.gamma = 2\n") ==
        "p.protocol:6: gamma: not a model parameter (srse-model(7), PARAMETERS)");
  CHECK(refusal(kHead + "[group g]\n[phase 1..last]\nmodel.beta = lots\n") ==
        "p.protocol:6: beta: expected a number, got 'lots'");
  CHECK(refusal(kHead + "[phase 1..last]\n") == "p.protocol:4: [phase 1..last] before any [group NAME]");
  CHECK(refusal(kHead + "[group g]\n[group h]\n[phase 1..last]\n") ==
        "p.protocol:5: group 'g' (line 4) has no [phase]");
  CHECK(refusal(kHead + "[group g]\n[phase 1..reward-trial]\n") ==
        "p.protocol:5: 'reward-trial': the experiment names no reward-trial");
  CHECK(refusal(kHead + "[group g]\n[phase 1..last]\ngoal = end\ngoal = end\n") == "p.protocol:7: goal given twice in this section");
  CHECK(refusal("[group g]\n[phase 1..last]\n") == "p.protocol:2: no [experiment] section");
}

TEST_CASE("protocol: a phase's model parameter out of range is refused naming its phase") {
  const ProtocolSpec spec = parse_protocol_file(kHead + "[group g]\n[phase 1..last]\nmodel.beta = 2\n", "p.protocol");
  ExperimentConfig c = config_of(spec);
  try {
    (void)resolve_phases(c, c.groups[0]);
    FAIL("accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).rfind("p.protocol:5: g, phase 1: beta", 0) == 0);
  }
}

namespace {

// Where the robot is after seven moves north from the start of latent-33-detour.maze: up path 1,
// through 5,5-4,5 (block A) and 4,5-3,5 (block B). The world is left as it was.
std::string after_seven_north(WorldCalls world, const WorldInfo& info) {
  const std::vector<std::uint8_t> saved = world.save(0);
  world.reset(0, 0);
  for (int i = 0; i < 7; ++i) world.act(0, 0);  // N
  std::vector<std::uint32_t> obs;
  world.observe(obs, 0);
  world.load(saved, 0);
  std::string where;
  for (const std::uint32_t t : obs) where += (where.empty() ? "" : " ") + info.tokens[t];
  return where;
}

ExperimentConfig detour_config(unsigned animats, unsigned jobs) {
  const ProtocolSpec spec = shipped("tolman-honzik-detour");
  ExperimentConfig c = config_of(spec);
  c.world_file = (test::source_dir() / "worlds" / "latent-33-detour.maze").string();
  c.agents = {AgentKind::kSrse, AgentKind::kQ, AgentKind::kDynaQ};
  c.variants = {"block"};
  c.animats = animats;
  c.jobs = jobs;
  return c;
}

}  // namespace

TEST_CASE("protocol: the detour's block is in the world from trial 15 exactly, for every animat") {
  const ExperimentConfig c = detour_config(100, 1);
  REQUIRE(c.groups.size() == 6);  // three groups, once with block A and once with block B
  const auto source = WorldSource::open(c.world_file);
  for (const Group& g : c.groups) {
    CAPTURE(g.shown_name(c.variants));
    REQUIRE(g.variant.size() == 1);
    const std::string blocked = g.variant[0] == "A" ? "loc:5,5" : "loc:4,5";
    const std::vector<Phase> phases = resolve_phases(c, g);
    for (std::uint32_t i = 0; i < c.animats; ++i) {
      const std::uint64_t seed = mix_seed(c.seed, i);
      auto schedule = std::make_shared<PhasedWorlds>(PhasedWorlds{source, seed, phases});
      // The SRS/E animat's world, trial by trial ...
      Animat animat(schedule, phases.front().params);
      // ... and the baselines' (run_q's path through the same schedule).
      std::shared_ptr<World> q_world = schedule->make(1);
      for (std::uint32_t t = 1; t <= c.trials; ++t) {
        CAPTURE(i, t);
        TrialSpec spec;
        spec.max_steps = 1;
        animat.begin_trial(spec);
        const std::string expected = t >= 15 ? blocked : "loc:3,5";
        REQUIRE(after_seven_north(animat.calls(), animat.world().info()) == expected);
        animat.step();
        animat.end_trial();
        q_world = schedule->world_for(q_world, t == 1 ? 1 : t - 1, t);
        REQUIRE(after_seven_north(WorldCalls(*q_world), q_world->info()) == expected);
      }
    }
  }
}

TEST_CASE("protocol: the detour's runs are the same for --jobs 1 and 2; the blocks' clones part at trial 15") {
  const ExperimentResult one = run_experiment(detour_config(4, 1));
  const ExperimentResult two = run_experiment(detour_config(4, 2));
  CHECK(results_csv(one) == results_csv(two));
  for (std::size_t a = 0; a < 3; ++a) {
    bool parted = false;
    for (std::size_t g = 0; g < 3; ++g)
      for (std::size_t i = 0; i < 4; ++i) {
        const AnimatRun& block_a = one.runs[a][g][i];
        const AnimatRun& block_b = one.runs[a][g + 3][i];
        for (std::size_t t = 0; t < 14; ++t) REQUIRE(block_a.steps[t] == block_b.steps[t]);
        parted |= block_a.steps[14] != block_b.steps[14];
      }
    CHECK(parted);
  }
  // Routes: the maze's three; with a block on, no animat arrives by path 1, and with block B
  // every animat that arrives does so by path 3, the only route left.
  REQUIRE(one.routes == std::vector<std::string>{"path1", "path2", "path3"});
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t g = 0; g < 6; ++g)
      for (std::size_t t = 0; t < 20; ++t) {
        CAPTURE(a, g, t);
        const TrialStats& s = one.stats[a][g][t];
        REQUIRE(s.choice.size() == 3);
        CHECK(s.choice[0] + s.choice[1] + s.choice[2] <= 1 + 1e-9);
        CHECK(s.arrival[0] + s.arrival[1] + s.arrival[2] == Approx(s.reached));
        if (t >= 14) CHECK(s.arrival[0] == 0);
        if (t >= 14 && g >= 3) CHECK(s.arrival[2] == Approx(s.reached));
      }
  const std::string header = results_csv(one).substr(0, results_csv(one).find('\n'));
  CHECK(header.substr(header.find(",choice_path1")) ==
        ",choice_path1,choice_path2,choice_path3,arrival_path1,arrival_path2,arrival_path3,block");
  // Each phase's shortest route on its own world: 9 steps open, 13 round block A, 17 round B.
  CHECK(one.shortest[0][13] == 9);
  CHECK(one.shortest[0][14] == 13);
  CHECK(one.shortest[3][14] == 17);
  CHECK(one.phase_routes_differ);
}

TEST_CASE("protocol: a group's animats and whose clones they are") {
  const std::string groups = R"([group a]
[phase 1..last]
goal = end
[group b]
animats = 3
clones = none
[phase 1..last]
goal = end
[group c]
animats = 3
clones = b
[phase 1..last]
goal = end
[group d]
clones = a
[phase 1..last]
goal = end
)";
  const ProtocolSpec spec = parse_protocol_file("[experiment]\nworld = w.maze\ntrials = 3\nanimats = 2\n" + groups, "p.protocol");
  const std::vector<Group> g = protocol_groups(spec, 3, 2, {});
  REQUIRE(g.size() == 4);
  CHECK(g[0].animats == 0);  // the experiment's
  CHECK(g[0].seeds == 0);    // the experiment's animats, as every group's by default
  CHECK(g[1].animats == 3);
  CHECK(g[1].seeds == 2);    // a set of its own
  CHECK(g[2].animats == 3);
  CHECK(g[2].seeds == 2);    // b's
  CHECK(g[3].seeds == 0);    // a's, the experiment's

  // Run: clones of b are b's animats (the same runs under the same phases); b's are not a's.
  ExperimentConfig c;
  c.world_file = test::latent_maze();
  c.trials = 3;
  c.animats = 2;
  c.max_steps = 400;
  c.groups = g;
  const ExperimentResult r = run_experiment(c);
  REQUIRE(r.runs[0].size() == 4);
  CHECK(r.runs[0][0].size() == 2);
  CHECK(r.runs[0][1].size() == 3);
  CHECK(r.stats[0][1][0].animats == 3);
  for (std::size_t i = 0; i < 3; ++i) CHECK(r.runs[0][2][i].hashes == r.runs[0][1][i].hashes);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(r.runs[0][3][i].hashes == r.runs[0][0][i].hashes);
    CHECK(r.runs[0][1][i].hashes != r.runs[0][0][i].hashes);
  }
  CHECK(c.animat_seed(0, 1) == mix_seed(c.seed, 1));  // the seeds of every experiment so far

  // Inconsistent clones are refused at their line.
  const std::string head = "[experiment]\nworld = w.maze\ntrials = 20\nanimats = 2\n";
  CHECK(refusal(head + "[group a]\nanimats = 3\n[phase 1..last]\n") ==
        "p.protocol:6: group 'a': animats = 3, but its animats are clones of the experiment's 2 "
        "(say clones = none, or clones = GROUP of as many)");
  CHECK(refusal(head + "[group a]\nclones = none\nanimats = 3\n[phase 1..last]\n[group b]\nclones = a\n[phase 1..last]\n") ==
        "p.protocol:10: group 'b': clones of group 'a' are as many as its 3 animats, not 2");
  CHECK(refusal(head + "[group a]\nclones = z\n[phase 1..last]\n") == "p.protocol:6: clones: no group 'z' in the file");
  CHECK(refusal(head + "[group a]\nclones = b\n[phase 1..last]\n[group b]\nclones = a\n[phase 1..last]\n") ==
        "p.protocol:6: group 'a': clones: a cycle (group 'a' is, through its clones, a clone of it)");
  CHECK(refusal(head + "[group a]\nclones = a\n[phase 1..last]\n") ==
        "p.protocol:6: clones: group 'a' cannot be a clone of itself");
  CHECK(refusal(head + "[group a]\nanimats = 0\n[phase 1..last]\n") ==
        "p.protocol:6: animats: expected a whole number >= 1, got '0'");
}

TEST_CASE("protocol: a checkpoint taken in a phase resumes in it, in the phase's world") {
  const ExperimentConfig c = detour_config(1, 1);
  const std::size_t block_b = 3;  // group 1 (block B)
  REQUIRE(c.groups[block_b].variant == std::vector<std::string>{"B"});
  RunConfig run;
  run.world_file = c.world_file;
  run.trials = c.trials;
  run.max_steps = c.max_steps;
  run.seed = c.animat_seed(block_b, 0);
  run.protocol = "detour.protocol";
  run.phases = resolve_phases(c, c.groups[block_b]);
  const auto source = WorldSource::open(c.world_file);
  auto schedule = std::make_shared<PhasedWorlds>(PhasedWorlds{source, run.seed, run.phases});
  Animat whole(schedule, run.phases.front().params);
  std::string image;
  std::vector<std::uint64_t> hashes;
  for (std::uint64_t t = 1; t <= run.trials; ++t) {
    whole.begin_trial(trial_spec(run, t));
    for (int i = 0; t == 16 && i < 40 && !whole.trial_over(); ++i) whole.step();
    if (t == 16) image = encode_checkpoint(run, whole);  // 40 steps into trial 16
    while (!whole.trial_over()) whole.step();
    whole.end_trial();
    hashes.push_back(whole.state_hash());
  }
  const Checkpoint saved = decode_checkpoint(image);
  CHECK(saved.run.phases.size() == 2);
  const std::unique_ptr<Animat> resumed = restore_animat(saved);
  REQUIRE(resumed->in_trial());
  CHECK(resumed->trials_done() == 15);
  CHECK(resumed->world_params() == WorldParams{{"block", "B"}});
  CHECK(after_seven_north(resumed->calls(), resumed->world().info()) == "loc:4,5");  // the block is there
  while (!resumed->trial_over()) resumed->step();
  resumed->end_trial();
  CHECK(resumed->state_hash() == hashes[15]);
  for (std::uint64_t t = 17; t <= run.trials; ++t) {
    resumed->run_trial(trial_spec(run, t));
    CHECK(resumed->state_hash() == hashes[t - 1]);
  }
}

namespace {

// The arc "at FROM, response R, FROM's next cell TO" (delay 1) of `agent`, or kNone.
HypothesisId arc_of(const Agent& agent, const std::string& from, ResponseId r, const std::string& to) {
  const SignId s1 = agent.signs().token_sign(agent.signs().find_token(from));
  const SignId s2 = agent.signs().token_sign(agent.signs().find_token(to));
  const HypothesisStore& store = agent.hypotheses();
  for (HypothesisId h = 0; s1 != kNone && s2 != kNone && h < store.id_end(); ++h)
    if (store.alive(h) && store[h].s1 == s1 && store[h].r1 == r && store[h].s2 == s2 && store[h].delay == 1) return h;
  return kNone;
}

std::string loc(int row, int col) { return "loc:" + std::to_string(row) + "," + std::to_string(col); }

}  // namespace

// The model's reason for insight (paper §2, eqns 2b and 4; doc/reproduction.md, the detour test).
// In latent-33-detour.maze block B cuts the arc loc:4,5 --N--> loc:3,5 that paths 1 and 2 share.
// An animat of group 2 (ten unrewarded trials of exploring, then rewarded) has corroborated it
// on every trip, so its Cm is c0 (about 1). At trial 15 it follows its DPM up path 1 to loc:4,5
// and moves N into the block: the prediction loc:3,5 fails, and eqn 2b makes the arc's Cm
// c0(1-β) after one bump, c0(1-β)^n after n (the robot stays at loc:4,5, so the same arc is
// chosen again while it is the cheapest). By eqn 4 the arc costs cost(N)/Cm (delay 1). From
// loc:4,5 the DPM's path through the block costs cost(N)/Cm + C, C the cost from loc:3,5 to the
// goal; the detour, back down path 1 to the start (6 arcs S), along path 3 to loc:3,5 (4 W, 7 N,
// 4 E) and the same C, costs D + C, D the sum of those 21 arcs' cost(r)/Cm. The DPM (the least
// cost path, eqn 3) re-plans onto the detour at the first n with
//     cost(N) / (c0 (1-β)^n) > D,   n = floor(ln(c0 D / cost(N)) / ln(1/(1-β))) + 1.
// Each Cm is at most 1 and each response costs 1 in the maze, so D >= 21: with c0 = 1 and
// β = 0.2, n = floor(ln 21 / ln 1.25) + 1 = floor(13.64) + 1 = 14 bumps (Cm 0.8^13 = 0.055,
// cost 18.2 < 21; 0.8^14 = 0.044, cost 22.7 > 21); β = 0.1 gives 29, β = 0.4 gives 6. The DPM may know a cheaper detour than this
// one (D is the cost of one route, an upper bound on the least) but none under 21 arcs, so the
// bumps before the first step onto path 3 lie between n for D = 21 and n for this route's D;
// for a well-corroborated map the two are the same, 14.
TEST_CASE("protocol: with block B an animat that knows path 3 re-plans onto it after the bumps eqn 2b predicts") {
  // β as the paper's 0.2 and either side of it: the derivation's n is 29, 14 and 6 for c0 = 1.
  const std::pair<double, int> generated = GENERATE(std::pair{0.2, 14}, std::pair{0.1, 29}, std::pair{0.4, 6});
  const double beta = generated.first;
  const int expected = generated.second;
  CAPTURE(beta);
  ExperimentConfig c = detour_config(1, 1);
  c.params.beta = beta;
  const std::size_t group = 4;  // group 2 (block B)
  REQUIRE(c.groups[group].shown_name(c.variants) == "group 2 (block B)");
  const std::vector<Phase> phases = resolve_phases(c, c.groups[group]);
  REQUIRE(phases.back().params.beta == beta);
  const auto source = WorldSource::open(c.world_file);
  RunConfig run;
  run.phases = phases;
  run.max_steps = c.max_steps;
  const ResponseId N = 0, E = 1, S = 2, W = 3;  // grid-maze's responses
  // The 21 arcs of the detour from loc:4,5 to loc:3,5.
  std::vector<std::tuple<std::string, ResponseId, std::string>> detour;
  for (int row = 4; row < 10; ++row) detour.emplace_back(loc(row, 5), S, loc(row + 1, 5));
  for (int col = 5; col > 1; --col) detour.emplace_back(loc(10, col), W, loc(10, col - 1));
  for (int row = 10; row > 3; --row) detour.emplace_back(loc(row, 1), N, loc(row - 1, 1));
  for (int col = 1; col < 5; ++col) detour.emplace_back(loc(3, col), E, loc(3, col + 1));
  REQUIRE(detour.size() == 21);
  const auto bumps_for = [&](double c0, double d, double cost_n) {  // the derivation's n
    return static_cast<int>(std::floor(std::log(c0 * d / cost_n) / std::log(1 / (1 - beta)))) + 1;
  };
  int knowing = 0;
  for (std::uint64_t animat = 0; animat < 30; ++animat) {
    CAPTURE(animat);
    const std::uint64_t seed = c.animat_seed(group, animat);
    auto schedule = std::make_shared<PhasedWorlds>(PhasedWorlds{source, seed, phases});
    Animat a(schedule, phases.front().params);
    for (std::uint64_t t = 1; t < 15; ++t) a.run_trial(trial_spec(run, t));
    const Agent& agent = a.agent();
    const std::vector<double> cost = response_costs(a.world().info());
    const HypothesisId blocked = arc_of(agent, loc(4, 5), N, loc(3, 5));
    double d = 0;  // the detour's cost, eqn 4 summed; infinite if the animat lacks an arc of it
    for (const auto& [from, r, to] : detour) {
      const HypothesisId h = arc_of(agent, from, r, to);
      d += h == kNone || agent.hypotheses()[h].cm <= 0 ? HUGE_VAL : cost[r] / agent.hypotheses()[h].cm;
    }
    if (blocked == kNone || !std::isfinite(d)) continue;  // it does not know path 3 (or path 1)
    ++knowing;
    const double c0 = agent.hypotheses()[blocked].cm;
    const int low = bumps_for(c0, 21 * std::min(cost[S], std::min(cost[W], std::min(cost[N], cost[E]))), cost[N]);
    const int high = bumps_for(c0, d, cost[N]);
    // Trial 15 (block B on): count the failures of the blocked arc until the first step onto path 3.
    a.begin_trial(trial_spec(run, 15));
    int bumps = 0;
    bool on_path3 = false;
    while (!a.trial_over() && !on_path3) {
      a.step();
      for (const Corroboration& k : a.agent().corroborations()) bumps += k.hypothesis == blocked && !k.success;
      on_path3 = a.calls().true_state_route(a.agent().step()) == 2;  // path3
    }
    CAPTURE(c0, d, low, high, bumps);
    CHECK(on_path3);
    CHECK(bumps >= low);
    CHECK(bumps <= high);
    if (c0 == 1.0) {  // the numbers the comment derives
      CHECK(low == expected);
      CHECK(high == expected);
    }
  }
  CHECK(knowing > 0);
  WARN("beta " << beta << ": " << knowing << " of 30 animats of group 2 know paths 1 and 3 before the block");
}
