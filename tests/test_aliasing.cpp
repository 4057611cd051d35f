// Perceptual aliasing (srse-model(7)): the response-conditioned chance rate and the fallback
// from failed valenced choices. Each world here is a fixed script driven by hand (λ = 0, so
// the only hypotheses are those a test makes), so that every expected value follows from it.
#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <vector>

#include "core/agent.hpp"

using namespace srse;

namespace {

// A cycle of (tokens perceived, response taken then).
struct Script {
  Script(std::vector<std::pair<std::vector<std::string>, ResponseId>> steps, Params p)
      : agent(p, {1.0, 1.0}, 5), steps(std::move(steps)) {
    for (const auto& [names, r] : this->steps)
      for (const auto& name : names) agent.make_sign({agent.intern_token(name)});
  }
  SignId sign(const std::string& name) const {
    return agent.signs().token_sign(agent.signs().find_token(name));
  }
  void run(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i, ++at) {
      const auto& [names, r] = steps[at % steps.size()];
      std::vector<TokenId> tokens;
      for (const auto& name : names) tokens.push_back(agent.signs().find_token(name));
      agent.perceive(tokens);
      agent.decide(r);
    }
  }
  Agent agent;
  std::vector<std::pair<std::vector<std::string>, ResponseId>> steps;
  std::size_t at = 0;
};

// 45 perceptions: x + 0 is followed by z in four blocks of five; z fills most of the rest, but
// only after response 1: after response 0 anywhere else (from y) z never follows.
std::vector<std::pair<std::vector<std::string>, ResponseId>> mostly_z() {
  std::vector<std::pair<std::vector<std::string>, ResponseId>> s;
  for (int block = 0; block < 5; ++block) {
    s.push_back({{"x"}, 0});
    if (block < 4) {
      for (int i = 0; i < 8; ++i) s.push_back({{"z"}, 1});
    } else {
      s.push_back({{"y"}, 0});
      s.push_back({{"w"}, 1});
      for (int i = 0; i < 6; ++i) s.push_back({{"z"}, 1});
    }
  }
  return s;
}

Params managed(ChanceRate rate) {
  Params p;
  p.lambda = 0.0;
  p.differentiation = true;
  p.max_sign_items = 1;  // judged and discarded, never differentiated: the test is the judgment
  p.chance_rate = rate;
  return p;
}

}  // namespace

TEST_CASE("chance rate: unconditional counts z everywhere, response-conditioned only after r1") {
  for (ChanceRate rate : {ChanceRate::kUnconditional, ChanceRate::kResponse}) {
    Script w(mostly_z(), managed(rate));
    const HypothesisId h = w.agent.create_hypothesis(w.sign("x"), 0, w.sign("z"), 1, 0.5);
    // Two cycles: 10 validated predictions (min_evidence 20: unjudged).
    w.run(90);
    const Hypothesis& hyp = w.agent.hypotheses()[h];
    REQUIRE(hyp.activations == 10);
    REQUIRE(hyp.successes == 8);
    if (rate == ChanceRate::kUnconditional) {
      // z was active at 76 of 90 perceptions, 8 of them predicted by h; 80 perceptions did not
      // follow one of h's 10 predictions.
      CHECK(w.agent.chance_rate(h) == Approx((76.0 - 8.0) / (90.0 - 10.0)));
    } else {
      // After response 0: h's 10 predictions and y's 2; z followed y + 0 never.
      CHECK(w.agent.chance_rate(h) == Approx(0.0));
    }
    // At 20 predictions it is judged: 0.8 < reliable_rate, and against the unconditional rate
    // (0.84) it is at chance and discarded; against the response-conditioned one it is partial.
    w.run(90);
    if (rate == ChanceRate::kUnconditional) {
      CHECK_FALSE(w.agent.hypotheses().alive(h));
    } else {
      REQUIRE(w.agent.hypotheses().alive(h));
      CHECK(w.agent.classify(h) == HypothesisClass::kPartial);
    }
  }
}

TEST_CASE("chance rate: z follows response 0 from y always, from x half the time: x + 0 -> z is at chance") {
  // Unconditionally z is rare (3 perceptions of 8), so x + 0 -> z (0.5) looks better than chance.
  const std::vector<std::pair<std::vector<std::string>, ResponseId>> s = {
      {{"x"}, 0}, {{"z"}, 1}, {{"y"}, 0}, {{"z"}, 1}, {{"x"}, 0}, {{"w"}, 1}, {{"y"}, 0}, {{"z"}, 1}};
  for (ChanceRate rate : {ChanceRate::kUnconditional, ChanceRate::kResponse}) {
    Script w(s, managed(rate));
    const HypothesisId h = w.agent.create_hypothesis(w.sign("x"), 0, w.sign("z"), 1, 0.5);
    w.run(8 * 10 + 1);  // 20 predictions: judged
    if (rate == ChanceRate::kUnconditional) {
      REQUIRE(w.agent.hypotheses().alive(h));
      CHECK(w.agent.classify(h) == HypothesisClass::kPartial);
    } else {
      CHECK_FALSE(w.agent.hypotheses().alive(h));
    }
  }
}

namespace {

// A world of named places, each perceived as one token, with a move per (place, response) and
// the responses available at each place (empty: all).
struct Places {
  std::vector<std::string> token;                 // per place
  std::vector<std::vector<std::size_t>> move;     // per place, per response: the next place
  std::vector<std::vector<ResponseId>> available; // per place
};

struct Walk {
  Walk(Places w, bool fallback) : world(std::move(w)), agent(params(fallback), {1.0, 1.0}, 3) {
    for (const auto& name : world.token) agent.make_sign({agent.intern_token(name)});
  }
  static Params params(bool fallback) {
    Params p;
    p.lambda = 0.0;             // only the hypotheses a test makes,
    p.differentiation = false;  // and none judged (a failing one is never discarded)
    p.fallback = fallback;
    return p;
  }
  SignId sign(const std::string& name) const {
    return agent.signs().token_sign(agent.signs().find_token(name));
  }
  /// One step from place `at`: perceive, decide (checking the preview agrees), move.
  Decision step() {
    agent.perceive({agent.signs().find_token(world.token[at])});
    const std::vector<ResponseId>& av = world.available[at];
    const Decision preview = agent.next_decision(std::nullopt, av);
    const Decision d = agent.decide(std::nullopt, av);
    CHECK(preview.response == d.response);
    CHECK(preview.mode == d.mode);
    CHECK(preview.via_arc == d.via_arc);
    at = world.move[at][d.response];
    return d;
  }
  Places world;
  Agent agent;
  std::size_t at = 0;
};

// Place a (0) is a dead end for response 0; response 1 leads to the goal place g (1).
Places dead_end() { return {{"a", "g"}, {{0, 1}, {0, 0}}, {{}, {}}}; }

}  // namespace

TEST_CASE("fallback: a valenced choice whose prediction failed is not taken again at that perception") {
  for (bool fallback : {false, true}) {
    Walk w(dead_end(), fallback);
    // The animat believes a + 0 -> g: false.
    const HypothesisId wrong = w.agent.create_hypothesis(w.sign("a"), 0, w.sign("g"), 1, 0.9);
    w.agent.assert_goal(w.sign("g"), 1.0);
    const Decision first = w.step();
    CHECK(first.mode == Mode::kValenced);
    CHECK(first.via_arc == wrong);
    std::size_t steps = 1;
    while (w.at != 1 && steps < 60) {
      const Decision d = w.step();
      ++steps;
      // With the fallback, once the prediction failed the choice is the default behaviour's.
      if (fallback) CHECK(d.mode == Mode::kExploring);
    }
    if (fallback) {
      CHECK(w.at == 1);  // explored: 2^-59 odds of missing response 1 so long
      REQUIRE(w.agent.suspended().size() == 1);
      CHECK(w.agent.suspended()[0].arc == wrong);
      CHECK(w.agent.suspended()[0].perception == std::vector<SignId>{w.sign("a")});
    } else {
      CHECK(w.at == 0);  // the one valenced path is followed however often it fails
      CHECK(w.agent.suspended().empty());
    }
  }
}

TEST_CASE("fallback: a corroborated choice that leads where no cheaper path goes on is suspended") {
  // a -0-> b is true; at b only response 1 is available, which leads back to a. The animat
  // believes b + 0 -> g, which it can never take at b: going to b makes no progress.
  const Places w0{{"a", "b", "g"}, {{1, 0}, {0, 0}, {0, 0}}, {{}, {1}, {}}};
  for (bool fallback : {false, true}) {
    Walk w(w0, fallback);
    const HypothesisId ab = w.agent.create_hypothesis(w.sign("a"), 0, w.sign("b"), 1, 0.9);
    w.agent.create_hypothesis(w.sign("b"), 0, w.sign("g"), 1, 0.9);
    w.agent.assert_goal(w.sign("g"), 1.0);
    CHECK(w.step().via_arc == ab);  // at a: towards b
    w.step();                       // at b: a + 0 -> b corroborated, but b offers no path
    const Decision back = w.step(); // at a again
    if (fallback) {
      REQUIRE(w.agent.suspended().size() == 1);
      CHECK(w.agent.suspended()[0].arc == ab);
      CHECK(back.mode == Mode::kExploring);
    } else {
      CHECK(back.via_arc == ab);
    }
  }
}

TEST_CASE("fallback: a new goal episode takes every choice afresh") {
  Walk w(dead_end(), true);
  const HypothesisId wrong = w.agent.create_hypothesis(w.sign("a"), 0, w.sign("g"), 1, 0.9);
  w.agent.assert_goal(w.sign("g"), 1.0);
  while (w.at != 1) w.step();
  REQUIRE_FALSE(w.agent.suspended().empty());
  w.step();  // at g: the goal is satisfied, and this decision is made without one
  CHECK(w.agent.suspended().empty());
  w.at = 0;
  w.agent.assert_goal(w.sign("g"), 1.0);
  CHECK(w.step().via_arc == wrong);  // tried again in the new episode
}

TEST_CASE("DPM through a temporal sign: a prediction that makes it true with what is active now") {
  // a + 0 -> b, and b&c@-1 + 1 -> g (b where c was active the step before). From {a, c}
  // (the sign a&c), response 0 makes b&c@-1 true: a&c is on the valenced path. Without
  // chaining through b&c@-1, b has no path and neither a nor a&c has one.
  for (ChanceRate rate : {ChanceRate::kUnconditional, ChanceRate::kResponse}) {
    Params p;
    p.lambda = 0.0;
    p.differentiation = true;  // the DPM chains through conjunctive and temporal signs with
    p.chance_rate = rate;      // the response-conditioned management only
    Agent agent(p, {1.0, 1.0}, 7);
    for (const char* name : {"a", "b", "c", "g"}) agent.make_sign({agent.intern_token(name)});
    // The temporal token c@-1, as differentiation would make it.
    const TokenId c1 = agent.temporal_token(agent.signs().find_token("c"), 1);
    const auto tok = [&](const char* name) { return agent.signs().find_token(name); };
    const SignId sa = agent.signs().token_sign(tok("a")), sb = agent.signs().token_sign(tok("b"));
    const SignId sg = agent.signs().token_sign(tok("g"));
    const SignId sac = agent.make_sign({tok("a"), tok("c")});
    const SignId sbc1 = agent.make_sign({tok("b"), c1});
    const HypothesisId ab = agent.create_hypothesis(sa, 0, sb, 1, 0.9);
    const HypothesisId bg = agent.create_hypothesis(sbc1, 1, sg, 1, 0.9);
    agent.assert_goal(sg, 1.0);
    agent.perceive({tok("a"), tok("c")});
    const Decision d = agent.decide();
    INFO("mode " << int(d.mode) << " sign " << d.via_sign << " arc " << d.via_arc);
    if (rate == ChanceRate::kResponse) {
      CHECK(d.mode == Mode::kValenced);
      CHECK(d.via_arc == ab);
      CHECK(d.response == 0);
      CHECK(agent.dpm().reached(sbc1));
      CHECK((d.via_sign == sa || d.via_sign == sac));
      agent.perceive({tok("b")});  // b, with c the step before: b&c@-1 is active
      const Decision next = agent.decide();
      CHECK(next.via_arc == bg);
      CHECK(next.response == 1);
    } else {
      CHECK(d.mode == Mode::kExploring);
    }
  }
}
