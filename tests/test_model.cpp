// The model's equations and rules, each with hand-computed values (paper §2, srse-model(7)).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "core/agent.hpp"

using namespace srse;

namespace {

// A hand-driven agent: tokens "A".."H", responses r0 (cost 1) and r1 (cost 2).
struct Fixture {
  explicit Fixture(Params p = quiet()) : agent(p, {1.0, 2.0}, 7) {
    for (const char* name : {"A", "B", "C", "D", "E", "F", "G", "H"}) {
      const TokenId t = agent.intern_token(name);
      sign[static_cast<unsigned char>(name[0])] = agent.make_sign({t});
    }
  }
  static Params quiet() {
    Params p;
    p.lambda = 0.0;  // no creation unless a test asks for it
    return p;
  }
  void see(char c) { agent.perceive({agent.signs().find_token(std::string(1, c))}); }
  SignId sign[128] = {};
  Agent agent;
};

}  // namespace

TEST_CASE("Cm follows eqns 2a and 2b over a success/failure sequence") {
  Fixture f;
  const HypothesisId h = f.agent.create_hypothesis(f.sign['A'], 0, f.sign['B'], 1, 0.5);
  // Hand-computed with α = 0.5, β = 0.2 from Cm = 0.5:
  //   S: 0.5 + 0.5(1 − 0.5) = 0.75     S: 0.75 + 0.5·0.25 = 0.875
  //   F: 0.875 − 0.2·0.875 = 0.7       F: 0.7 − 0.14 = 0.56     S: 0.56 + 0.5·0.44 = 0.78
  const struct { char next; double cm; } seq[] = {
      {'B', 0.75}, {'B', 0.875}, {'C', 0.7}, {'C', 0.56}, {'B', 0.78}};
  for (const auto& s : seq) {
    f.agent.start_trial();
    f.see('A');
    f.agent.decide(0);
    f.see(s.next);
    REQUIRE(f.agent.corroborations().size() == 1);
    CHECK(f.agent.corroborations()[0].success == (s.next == 'B'));
    CHECK(f.agent.hypotheses()[h].cm == Approx(s.cm).epsilon(1e-12));
  }
  CHECK(f.agent.hypotheses()[h].activations == 5);
  CHECK(f.agent.hypotheses()[h].successes == 3);
}

TEST_CASE("a hypothesis predicts only when s1 is active and r1 is performed; t delays it") {
  Fixture f;
  const HypothesisId h1 = f.agent.create_hypothesis(f.sign['A'], 0, f.sign['B'], 1, 0.5);
  const HypothesisId h2 = f.agent.create_hypothesis(f.sign['A'], 0, f.sign['C'], 2, 0.5);
  f.see('A');
  f.agent.decide(1);  // the other response: nothing is predicted
  CHECK(f.agent.predictions().empty());
  f.see('A');
  f.agent.decide(0);
  CHECK(f.agent.predictions().size() == 2);
  f.see('B');  // h1 due now, h2 one step later
  REQUIRE(f.agent.corroborations().size() == 1);
  CHECK(f.agent.corroborations()[0].hypothesis == h1);
  f.agent.decide(1);
  f.see('C');
  REQUIRE(f.agent.corroborations().size() == 1);
  CHECK(f.agent.corroborations()[0].hypothesis == h2);
  CHECK(f.agent.corroborations()[0].success);
  CHECK(f.agent.pending().empty());
}

TEST_CASE("start_trial clears traces and pending predictions but keeps hypotheses") {
  Fixture f;
  f.agent.create_hypothesis(f.sign['A'], 0, f.sign['B'], 1, 0.5);
  f.see('A');
  f.agent.decide(0);
  CHECK(f.agent.pending().size() == 1);
  f.agent.start_trial();
  CHECK(f.agent.pending().empty());
  CHECK(f.agent.trace().size() == 0);
  CHECK(f.agent.hypotheses().size() == 1);
  f.see('B');
  CHECK(f.agent.corroborations().empty());
}

namespace {
// The hand-built graph of the DPM tests (response costs r0 = 1, r1 = 2; Ce = cost / Cm):
//   h0  A +r0-> G  Cm 0.5   Ce 2        Pv(A) = 2     level 1
//   h1  B +r1-> A  Cm 1.0   Ce 2        Pv(B) = 4     level 2 (via A)
//   h2  B +r0-> G  Cm 0.2   Ce 5        (worse than via A)
//   h3  C +r0-> B  Cm 0.8   Ce 1.25     (C via B would be 5.25)
//   h4  C +r1-> G  Cm 0.4   Ce 5        Pv(C) = 5     level 1
//   h5  D +r0-> C  Cm 0.5   Ce 2        Pv(D) = 7     level 2
//   h6  E +r0-> F  Cm 1.0               E, F unreachable
void build_graph(Fixture& f) {
  auto& a = f.agent;
  a.create_hypothesis(f.sign['A'], 0, f.sign['G'], 1, 0.5);
  a.create_hypothesis(f.sign['B'], 1, f.sign['A'], 1, 1.0);
  a.create_hypothesis(f.sign['B'], 0, f.sign['G'], 1, 0.2);
  a.create_hypothesis(f.sign['C'], 0, f.sign['B'], 1, 0.8);
  a.create_hypothesis(f.sign['C'], 1, f.sign['G'], 1, 0.4);
  a.create_hypothesis(f.sign['D'], 0, f.sign['C'], 1, 0.5);
  a.create_hypothesis(f.sign['E'], 0, f.sign['F'], 1, 1.0);
  a.assert_goal(f.sign['G'], 1.0);
}
}  // namespace

TEST_CASE("DPM: Pv (eqn 3), Ce (eqn 4) and valence levels on a hand-built graph") {
  Fixture f;
  build_graph(f);
  const DynamicPolicyMap& dpm = f.agent.plan();
  REQUIRE(dpm.built());
  CHECK(dpm.pv(f.sign['G']) == 0.0);
  CHECK(dpm.level(f.sign['G']) == 0);
  CHECK(dpm.pv(f.sign['A']) == Approx(2.0));
  CHECK(dpm.level(f.sign['A']) == 1);
  CHECK(dpm.best_arc(f.sign['A']) == 0);
  CHECK(dpm.pv(f.sign['B']) == Approx(4.0));
  CHECK(dpm.level(f.sign['B']) == 2);
  CHECK(dpm.best_arc(f.sign['B']) == 1);
  CHECK(dpm.pv(f.sign['C']) == Approx(5.0));
  CHECK(dpm.level(f.sign['C']) == 1);
  CHECK(dpm.best_arc(f.sign['C']) == 4);
  CHECK(dpm.pv(f.sign['D']) == Approx(7.0));
  CHECK(dpm.level(f.sign['D']) == 2);
  CHECK_FALSE(dpm.reached(f.sign['E']));
  CHECK_FALSE(dpm.reached(f.sign['F']));
  CHECK(std::isinf(dpm.pv(f.sign['E'])));
  CHECK(dpm.max_level() == 2);
}

TEST_CASE("DPM: equal-cost paths are broken by the lower hypothesis id") {
  Fixture f;
  auto& a = f.agent;
  a.create_hypothesis(f.sign['B'], 0, f.sign['G'], 1, 0.5);  // h0: Ce 2
  a.create_hypothesis(f.sign['A'], 1, f.sign['G'], 1, 1.0);  // h1: Ce 2
  a.create_hypothesis(f.sign['A'], 0, f.sign['B'], 1, 1.0);  // h2: A→B→G, Ce 1 + 2 = 3
  a.create_hypothesis(f.sign['C'], 0, f.sign['G'], 1, 1.0);  // h3: C→G Ce 1
  a.create_hypothesis(f.sign['C'], 1, f.sign['G'], 1, 1.0);  // h4: not a duplicate (r1), Ce 2
  a.assert_goal(f.sign['G'], 1.0);
  CHECK(a.plan().best_arc(f.sign['A']) == 1);
  CHECK(a.plan().best_arc(f.sign['C']) == 3);
  // Make h2's path cost exactly 2 too: the tie now goes to the lower id, still h1.
  a.set_cm(2, 0.5);  // Ce(h2) = 2 → A→B→G = 4
  a.set_cm(0, 1.0);  // Ce(h0) = 1 → A→B→G = 3
  a.set_cm(2, 1.0);  // Ce(h2) = 1 → A→B→G = 2 = A→G
  CHECK(a.plan().pv(f.sign['A']) == Approx(2.0));
  CHECK(a.plan().best_arc(f.sign['A']) == 1);
}

TEST_CASE("response selection: operator > behaviour rule > valenced > exploration") {
  Fixture f;
  build_graph(f);
  auto& a = f.agent;
  f.see('C');
  Decision d = a.decide();
  CHECK(d.mode == Mode::kValenced);
  CHECK(d.response == 1);  // C's best arc is h4 = C +r1-> G
  CHECK(d.via_arc == 4);

  f.see('D');
  CHECK(a.decide().response == 0);  // D +r0-> C

  // Two active signs: the one of least Pv (B: 4 < D: 7) is followed.
  a.perceive({a.signs().find_token("B"), a.signs().find_token("D")});
  d = a.decide();
  CHECK(d.via_sign == f.sign['B']);
  CHECK(d.response == 1);

  a.add_behaviour_rule({f.sign['C'], 0});
  f.see('C');
  d = a.decide();
  CHECK(d.mode == Mode::kRule);
  CHECK(d.response == 0);

  f.see('C');
  d = a.decide(1);
  CHECK(d.mode == Mode::kOperator);
  CHECK(d.response == 1);

  // A sign with no valenced path: default exploration, uniform over both responses.
  int counts[2] = {0, 0};
  for (int i = 0; i < 400; ++i) {
    f.see('E');
    d = a.decide();
    REQUIRE(d.mode == Mode::kExploring);
    ++counts[d.response];
  }
  CHECK(counts[0] > 150);
  CHECK(counts[1] > 150);
}

TEST_CASE("a goal is satisfied and removed when its sign becomes active; the DPM is discarded") {
  Fixture f;
  build_graph(f);
  auto& a = f.agent;
  a.assert_goal(f.sign['H'], 0.5);
  REQUIRE(a.goals().top()->sign == f.sign['G']);
  f.see('A');
  CHECK(a.decide().mode == Mode::kValenced);
  f.see('G');
  REQUIRE(a.goals().top() != nullptr);
  CHECK(a.goals().top()->sign == f.sign['H']);  // the remaining goal becomes top goal
  CHECK(a.goals().goals().size() == 1);
  CHECK(a.plan().goal() == f.sign['H']);
  a.remove_goal(f.sign['H']);
  f.see('A');
  CHECK(a.decide().mode == Mode::kExploring);
  CHECK_FALSE(a.plan().built());
}

TEST_CASE("goal list: top goal is the highest priority, earliest asserted on ties") {
  GoalList goals;
  goals.assert_goal(3, 1.0, false);
  goals.assert_goal(5, 2.0, false);
  goals.assert_goal(7, 2.0, false);
  CHECK(goals.top()->sign == 5);
  goals.assert_goal(7, 3.0, false);  // re-assertion updates the priority
  CHECK(goals.top()->sign == 7);
  CHECK(goals.satisfy({5, 7}) == std::vector<SignId>{5, 7});
  CHECK(goals.top()->sign == 3);
}

TEST_CASE("the DPM is rebuilt when the hypothesis set changes materially") {
  Fixture f;
  build_graph(f);
  auto& a = f.agent;
  const std::size_t builds = a.plan().builds();
  (void)a.plan();
  CHECK(a.plan().builds() == builds);  // nothing changed: no rebuild
  a.create_hypothesis(f.sign['E'], 1, f.sign['H'], 1, 1.0);  // into an unreached sign
  CHECK(a.plan().builds() == builds);
  a.create_hypothesis(f.sign['E'], 1, f.sign['G'], 1, 1.0);  // into the goal
  CHECK(a.plan().builds() == builds + 1);
  CHECK(a.plan().pv(f.sign['E']) == Approx(2.0));
  a.set_cm(6, 0.5);  // E→F: F is not in the DPM
  CHECK(a.plan().builds() == builds + 1);
  a.set_cm(0, 1.0);  // A→G: Ce 2 → 1
  CHECK(a.plan().builds() == builds + 2);
  CHECK(a.plan().pv(f.sign['A']) == Approx(1.0));
}

TEST_CASE("dpm_rebuild_epsilon: changes within epsilon keep the built DPM") {
  Params p = Fixture::quiet();
  p.dpm_rebuild_epsilon = 0.5;
  Fixture f(p);
  build_graph(f);
  auto& a = f.agent;
  const std::size_t builds = a.plan().builds();
  a.set_cm(0, 0.6);  // Ce 2 → 1.667: within 0.5
  CHECK(a.plan().builds() == builds);
  CHECK(a.plan().pv(f.sign['A']) == Approx(2.0));  // stale by design
  a.set_cm(0, 1.0);  // Ce 2 → 1 (relative to the built Ce): beyond 0.5
  CHECK(a.plan().builds() == builds + 1);
}

namespace {
Params creating(double lambda) {
  Params p;
  p.lambda = lambda;
  return p;
}
}  // namespace

TEST_CASE("creation by novelty: a sign seen for the first time is predicted from the trace") {
  Fixture f(creating(1.0));
  auto& a = f.agent;
  f.see('A');
  CHECK(a.novel_signs() == std::vector<SignId>{f.sign['A']});
  CHECK(a.created().empty());  // no trace yet: no s1 to draw
  a.decide(1);
  f.see('B');
  CHECK(a.novel_signs() == std::vector<SignId>{f.sign['B']});
  REQUIRE(a.created().size() == 1);
  const Hypothesis& h = a.hypotheses()[a.created()[0]];
  CHECK(h.s1 == f.sign['A']);
  CHECK(h.r1 == 1);
  CHECK(h.s2 == f.sign['B']);
  CHECK(h.delay == 1);
  CHECK(h.cm == 0.5);
}

TEST_CASE("creation by unexpected event; no creation for a predicted sign; no duplicates") {
  Fixture f(creating(1.0));
  auto& a = f.agent;
  f.see('A');
  a.decide(0);
  f.see('B');  // novel: A +r0-> B
  a.decide(0);
  f.see('A');  // novel? no, A was seen: unexpected (nothing predicted A): B +r0-> A
  REQUIRE(a.created().size() == 1);
  CHECK(a.hypotheses()[a.created()[0]].s1 == f.sign['B']);
  CHECK(a.novel_signs().empty());
  a.decide(0);
  f.see('B');  // predicted by A +r0-> B (and corroborated): no creation
  CHECK(a.created().empty());
  CHECK(a.corroborations().size() == 1);
  a.decide(0);
  f.see('C');  // B +r0 predicted A, C came: C is novel → B +r0-> C
  CHECK(a.created().size() == 1);
  a.decide(1);
  f.see('A');  // unexpected → C +r1-> A
  CHECK(a.created().size() == 1);
  const std::size_t n = a.hypotheses().size();
  // Replay the same transitions: everything that exists is never created twice.
  for (int i = 0; i < 5; ++i) {
    a.start_trial();
    f.see('C');
    a.decide(1);
    f.see('A');
  }
  CHECK(a.hypotheses().size() == n);
}

TEST_CASE("lambda = 0 creates nothing; lambda = 1 creates at every opportunity") {
  // A ring of 8 locations driven by random responses: r0 moves on, r1 stays.
  for (double lambda : {0.0, 1.0}) {
    Fixture f(creating(lambda));
    auto& a = f.agent;
    const char* ring = "ABCDEFGH";
    int at = 0;
    f.see(ring[at]);
    std::size_t opportunities = 0;
    for (int step = 0; step < 500; ++step) {
      const Decision d = a.decide();
      const int from = at;
      if (d.response == 0) at = (at + 1) % 8;
      const SignId s1 = f.sign[int(ring[from])];
      const SignId s2 = f.sign[int(ring[at])];
      const bool existed = a.hypotheses().size() > 0 && [&] {
        for (const Hypothesis& h : a.hypotheses().all())
          if (h.s1 == s1 && h.r1 == d.response && h.s2 == s2) return true;
        return false;
      }();
      f.see(ring[at]);
      // An opportunity: s2 was not predicted (no hypothesis s1 + r -> s2 existed).
      if (!existed) {
        ++opportunities;
        CHECK(a.created().size() == (lambda == 1.0 ? 1u : 0u));
      } else {
        CHECK(a.created().empty());
      }
    }
    if (lambda == 0.0) CHECK(a.hypotheses().size() == 0);
    if (lambda == 1.0) CHECK(a.hypotheses().size() == opportunities);
    CHECK(opportunities > 0);
  }
}

TEST_CASE("lambda 0.25: about a quarter of opportunities are taken") {
  Fixture f(creating(0.25));
  auto& a = f.agent;
  // Alternate between two fresh token pairs so every step is an opportunity with one candidate.
  std::size_t created = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    a.start_trial();
    const TokenId x = a.intern_token("x" + std::to_string(i));
    a.perceive({x});
    a.decide(0);
    a.perceive({a.intern_token("y" + std::to_string(i))});
    created += a.created().size();
  }
  CHECK(created > n * 0.25 * 0.9);
  CHECK(created < n * 0.25 * 1.1);
}

TEST_CASE("VLPB: lambda' = lambda + (1 - lambda) * gain / (1 + level)") {
  Params p = Fixture::quiet();
  p.lambda = 0.25;
  p.vlpb = true;
  p.vlpb_gain = 0.5;
  Fixture f(p);
  build_graph(f);
  (void)f.agent.plan();
  CHECK(f.agent.best_level(f.sign['G']) == 0);
  CHECK(f.agent.best_level(f.sign['B']) == 2);
  CHECK(f.agent.learning_probability(f.sign['B']) == Approx(0.25 + 0.75 * 0.5 / 3.0));
  CHECK(f.agent.learning_probability(f.sign['G']) == Approx(0.25 + 0.75 * 0.5));
  CHECK(f.agent.learning_probability(f.sign['E']) == 0.25);  // never in a DPM
  // A DPM where B is nearer lowers its recorded level (B +r0-> G becomes B's best arc) ...
  f.agent.set_cm(1, 0.01);
  CHECK(f.agent.plan().level(f.sign['B']) == 1);
  CHECK(f.agent.best_level(f.sign['B']) == 1);
  // ... and a later DPM where B is further away again does not raise it: the best is kept.
  f.agent.set_cm(1, 1.0);
  CHECK(f.agent.plan().level(f.sign['B']) == 2);
  CHECK(f.agent.best_level(f.sign['B']) == 1);
}

TEST_CASE("reward-boosted alpha applies to corroborations reaching a rewarded goal") {
  Params p = Fixture::quiet();
  p.reward_boost = true;
  p.reward_alpha = 0.9;
  Fixture f(p);
  auto& a = f.agent;
  const HypothesisId h = a.create_hypothesis(f.sign['A'], 0, f.sign['B'], 1, 0.5);
  const HypothesisId k = a.create_hypothesis(f.sign['A'], 1, f.sign['C'], 1, 0.5);
  a.assert_goal(f.sign['B'], 1.0, /*rewarded=*/true);
  f.see('A');
  a.decide(0);
  f.see('B');
  CHECK(a.hypotheses()[h].cm == Approx(0.5 + 0.9 * 0.5));
  f.see('A');
  a.decide(1);
  f.see('C');
  CHECK(a.hypotheses()[k].cm == Approx(0.5 + 0.5 * 0.5));  // not a goal: plain α
}

TEST_CASE("conjunction signs are active only when all their tokens are") {
  Fixture f;
  auto& a = f.agent;
  const TokenId ta = a.signs().find_token("A"), tb = a.signs().find_token("B");
  const SignId ab = a.make_sign({tb, ta});
  a.perceive({ta});
  CHECK(a.active_signs() == std::vector<SignId>{f.sign['A']});
  a.decide(0);
  a.perceive({tb, ta});
  CHECK(a.active_signs() == std::vector<SignId>{f.sign['A'], f.sign['B'], ab});
  CHECK(a.signs().sign_name(ab) == "A&B");
  CHECK(a.signs().parse_sign("B&A") == ab);
}

TEST_CASE("Params::validate rejects out-of-range values") {
  Params p;
  CHECK(p.validate().empty());
  p.alpha = 1.5;
  CHECK(p.validate().rfind("alpha", 0) == 0);
  p = Params{};
  p.lambda = -0.1;
  CHECK(p.validate().rfind("lambda", 0) == 0);
  p = Params{};
  p.creation_delays = {9};
  CHECK(p.validate().rfind("creation-delays", 0) == 0);
  p = Params{};
  p.cm_initial = 0.0;
  CHECK_THROWS_AS(Agent(p, {1.0}, 1), std::invalid_argument);
  CHECK_THROWS_AS(Agent(Params{}, {}, 1), std::invalid_argument);
  CHECK_THROWS_AS(Agent(Params{}, {0.0}, 1), std::invalid_argument);
}

TEST_CASE("a Cm that decays below the smallest normal double is zero, and zero Cm is no arc") {
  Fixture f;
  auto& a = f.agent;
  const HypothesisId h = a.create_hypothesis(f.sign['A'], 0, f.sign['B'], 1, 0.5);
  a.set_cm(h, 1.1 * std::numeric_limits<double>::min());
  f.see('A');
  a.decide(0);
  f.see('C');  // failure: Cm · 0.8 would be subnormal
  CHECK(a.hypotheses()[h].cm == 0.0);
  // An arc whose Ce is not finite reaches nothing, also for a Cm that is merely subnormal.
  const HypothesisId k = a.create_hypothesis(f.sign['D'], 0, f.sign['G'], 1, 0.5);
  a.set_cm(k, 1e-320);
  a.assert_goal(f.sign['G'], 1.0);
  CHECK_FALSE(a.plan().reached(f.sign['D']));
  CHECK(a.best_level(f.sign['D']) == kNone);
  a.set_cm(k, 0.5);
  CHECK(a.plan().reached(f.sign['D']));
}

// Delayed hypotheses (eqn 1's t, srse-model(7)): a corridor A - B - G, r0 moves east, r1 west;
// walking west from A stays at A. The animat starts at B.
namespace {
struct Corridor {
  explicit Corridor(std::uint64_t seed, Params p = Fixture::quiet()) : agent(p, {1.0, 1.0}, seed) {
    for (const char* name : {"A", "B", "G"}) sign.push_back(agent.make_sign({agent.intern_token(name)}));
  }
  void see() { agent.perceive({agent.signs().items(sign[at])[0]}); }
  /// The shuttle case: A +r0 ->2 G (Cm 0.5) and B +r1 -> A (Cm 1), G the goal; returns the
  /// delayed arc.
  HypothesisId shuttle_arcs() {
    const HypothesisId a_to_g = agent.create_hypothesis(sign[0], 0, sign[2], 2, 0.5);
    agent.create_hypothesis(sign[1], 1, sign[0], 1, 1.0);
    agent.assert_goal(sign[2], 1.0);
    return a_to_g;
  }
  /// Places the animat at A and takes the valenced response there (the delayed arc).
  Decision start_at_a() {
    at = 0;
    see();
    const Decision d = agent.decide();
    act(d.response);
    see();
    return d;
  }
  void act(ResponseId r) { at = r == 0 ? std::min(at + 1, 2) : std::max(at - 1, 0); }
  /// Steps until G is reached from B, or `cap` if it is not.
  int run_to_goal(int cap) {
    agent.assert_goal(sign[2], 1.0);
    agent.start_trial();
    at = 1;
    see();
    for (int step = 1; step <= cap; ++step) {
      act(agent.decide().response);
      see();
      if (at == 2) return step;
    }
    return cap;
  }
  Agent agent;
  std::vector<SignId> sign;
  int at = 1;
};
}  // namespace

TEST_CASE("delayed arc: Ce counts its t responses, and the animat keeps its course to G") {
  // A +r0 ->2 G beside B +r1 -> A. Re-planning at B after A +r0 sends the animat back to A (B's
  // own path is B -> A -> G), so a planner that re-plans at every sign shuttles A <-> B forever
  // although G is two steps from A. Keeping the course, B's step is explored (no hypothesis
  // says how to go on), and G is reached as soon as it takes r0.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Corridor c(seed);
    const HypothesisId a_to_g = c.shuttle_arcs();
    const DynamicPolicyMap& dpm = c.agent.plan();
    CHECK(dpm.built_cost(a_to_g) == Approx(2 * 1.0 / 0.5));  // Ce = t · cost / Cm
    CHECK(dpm.pv(c.sign[1]) == Approx(1.0 + 4.0));
    CHECK(dpm.level(c.sign[1]) == 2);  // a valence level is an arc, whatever its t
    INFO("seed " << seed);
    CHECK(c.run_to_goal(200) < 200);
  }
  // The step in between: the course (1 step left, 1/Cm = 2) is cheaper than Pv(B) = 5.
  Corridor c(1);
  const HypothesisId a_to_g = c.shuttle_arcs();
  REQUIRE(c.start_at_a().via_arc == a_to_g);  // now at B, G due next step
  const ValencedArc course = c.agent.valenced_choice();
  CHECK(course.arc == a_to_g);
  CHECK(course.pv == Approx(2.0));
  CHECK(course.response == kNone);  // nothing names B's step: it is explored
  CHECK(c.agent.decide().mode == Mode::kExploring);
}

TEST_CASE("delayed arc: the step in between follows a hypothesis that predicts s2 in time") {
  Corridor c(1);
  const HypothesisId a_to_g = c.shuttle_arcs();
  c.agent.create_hypothesis(c.sign[1], 0, c.sign[2], 1, 0.1);  // Ce 10: Pv(B) = 5 via A
  // B -> A (valenced), A +r0 (the course), then B +r0 -> G keeps it: G in exactly 3 steps.
  CHECK(c.run_to_goal(50) == 3);
  CHECK(c.agent.hypotheses()[a_to_g].successes == 1);
}

TEST_CASE("delayed arc: a failed prediction lowers Cm and ends the course") {
  Corridor c(3);
  const HypothesisId a_to_g = c.shuttle_arcs();
  REQUIRE(c.start_at_a().via_arc == a_to_g);  // A +r0: the course
  c.agent.decide(1);  // an operator sends it back west: G will not come
  c.act(1);
  c.see();  // at A: the prediction of G fails (and B +r1 -> A's succeeds)
  bool failed = false;
  for (const Corroboration& k : c.agent.corroborations())
    if (k.hypothesis == a_to_g) failed = !k.success;
  CHECK(failed);
  CHECK(c.agent.hypotheses()[a_to_g].cm == Approx(0.4));
  CHECK(c.agent.pending().empty());
  // Re-planned from A with the new Cm: the arc again, now Ce = 2 / 0.4.
  const ValencedArc again = c.agent.valenced_choice();
  CHECK(again.sign == c.sign[0]);
  CHECK(again.pv == Approx(5.0));
}

// The X +E ->2 G and Y +E ->1 G, with X = C, Y = D and E = r0: the walk C, D, G taking
// r0 throughout, with one hypothesis into G known; returns (s1, t) of what was created into G.
namespace {
std::vector<std::pair<SignId, std::uint32_t>> created_into_g(char known_s1, std::uint32_t known_t,
                                                             SignId* c, SignId* d) {
  Params p = creating(1.0);
  p.creation_delays = {1, 2};
  Fixture f(p);
  auto& a = f.agent;
  for (char x : {'C', 'D', 'G'}) {  // seen once, so that none is novel below
    f.see(x);
    a.decide(1);
  }
  const HypothesisId known = a.create_hypothesis(f.sign[int(known_s1)], 0, f.sign['G'], known_t, 0.5);
  a.start_trial();
  for (char x : {'C', 'D'}) {
    f.see(x);
    a.decide(0);
  }
  f.see('G');  // the known hypothesis was due (and is corroborated)
  CHECK(a.corroborations().size() == 1);
  CHECK(a.corroborations()[0].hypothesis == known);
  std::vector<std::pair<SignId, std::uint32_t>> out;
  for (HypothesisId h : a.created())
    if (a.hypotheses()[h].s2 == f.sign['G']) out.emplace_back(a.hypotheses()[h].s1, a.hypotheses()[h].delay);
  *c = f.sign['C'];
  *d = f.sign['D'];
  return out;
}
}  // namespace

TEST_CASE("unexpected is judged per delay: a prediction at delay 2 leaves the delay-1 opportunity") {
  SignId c = kNone, d = kNone;
  using Made = std::vector<std::pair<SignId, std::uint32_t>>;
  // C +r0 ->2 G predicted G; nothing predicted it at delay 1: D +r0 ->1 G is made, and there is
  // no opportunity at delay 2.
  const Made after_delay_2 = created_into_g('C', 2, &c, &d);
  CHECK(after_delay_2 == Made{{d, 1}});
  // And the other way round: D +r0 ->1 G predicted it, the delay-2 opportunity remains.
  const Made after_delay_1 = created_into_g('D', 1, &c, &d);
  CHECK(after_delay_1 == Made{{c, 2}});
}

// --- the availability mask (decide's `available`, the world's legal_responses) ---------------

namespace {
// An agent of four responses with no goal and no creation: every decision explores.
struct Explorer {
  explicit Explorer(std::uint64_t seed) : agent(Fixture::quiet(), {1.0, 1.0, 1.0, 1.0}, seed) {
    token = agent.intern_token("A");
  }
  Decision step(std::span<const ResponseId> available = {}) {
    agent.perceive({token});
    return agent.decide(std::nullopt, available);
  }
  Agent agent;
  TokenId token = kNone;
};
}  // namespace

TEST_CASE("mask: default exploration draws only available responses, uniformly among them") {
  Explorer e(3);
  const std::vector<ResponseId> two{1, 3};
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2000; ++i) {
    const Decision d = e.step(two);
    REQUIRE(d.mode == Mode::kExploring);
    REQUIRE(d.response < 4);
    ++counts[d.response];
  }
  CHECK(counts[0] == 0);
  CHECK(counts[2] == 0);
  CHECK(counts[1] > 850);
  CHECK(counts[3] > 850);

  // One response available: always that one, and the draw takes nothing from the stream.
  const std::vector<ResponseId> one{2};
  for (int i = 0; i < 200; ++i) {
    const std::uint64_t before = e.agent.rng().raw_state();
    REQUIRE(e.step(one).response == 2);
    REQUIRE(e.agent.rng().raw_state() == before);
  }
}

TEST_CASE("mask: the full list gives exactly the run of no mask (state hashes)") {
  const std::vector<ResponseId> all{0, 1, 2, 3};
  Explorer with(11), without(11);
  for (int i = 0; i < 500; ++i) {
    REQUIRE(with.step(all).response == without.step().response);
    REQUIRE(with.agent.state_hash() == without.agent.state_hash());
  }
  // On the latent-learning world, through the animat and the plugin: tests/test_latent.cpp.
}

TEST_CASE("mask: an entry out of range throws std::out_of_range and changes nothing") {
  Explorer e(5);
  e.agent.perceive({e.token});
  const std::uint64_t before = e.agent.state_hash();
  const std::vector<ResponseId> bad{1, 4};
  CHECK_THROWS_AS(e.agent.decide(std::nullopt, bad), std::out_of_range);
  CHECK_THROWS_AS(e.agent.decide(4), std::out_of_range);  // the operator's, as before
  CHECK(e.agent.state_hash() == before);
  const std::vector<ResponseId> ok{1};
  CHECK(e.agent.decide(std::nullopt, ok).response == 1);  // still in the step: it can go on
}

TEST_CASE("mask: a valenced choice passes over an unavailable response; operator and rules do not") {
  Fixture f;
  build_graph(f);
  auto& a = f.agent;
  const std::vector<ResponseId> only0{0}, both{0, 1};
  f.see('C');
  CHECK(a.valenced_choice(both).response == 1);  // C +r1-> G
  CHECK(a.valenced_choice().response == 1);      // no mask: every response is available
  Decision d = a.decide(std::nullopt, only0);
  CHECK(d.mode == Mode::kExploring);  // C is the only active sign, and its arc needs r1
  CHECK(d.response == 0);
  f.see('C');
  d = a.decide(std::nullopt, both);
  CHECK(d.mode == Mode::kValenced);
  CHECK(d.response == 1);
  f.see('E');
  d = a.decide(1, only0);
  CHECK(d.mode == Mode::kOperator);
  CHECK(d.response == 1);
  a.add_behaviour_rule({f.sign['E'], 1});
  f.see('E');
  d = a.decide(std::nullopt, only0);
  CHECK(d.mode == Mode::kRule);
  CHECK(d.response == 1);
}

TEST_CASE("mask: a course kept by exploring draws among the available responses") {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const ResponseId only : {0u, 1u}) {
      INFO("seed " << seed << ", only r" << only);
      Corridor c(seed);
      const HypothesisId a_to_g = c.shuttle_arcs();
      REQUIRE(c.start_at_a().via_arc == a_to_g);  // at B, the course's step that nothing names
      REQUIRE(c.agent.valenced_choice().response == kNone);
      const std::vector<ResponseId> available{only};
      const Decision d = c.agent.decide(std::nullopt, available);
      CHECK(d.mode == Mode::kExploring);
      CHECK(d.response == only);
    }
  }
}
