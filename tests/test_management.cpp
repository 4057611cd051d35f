// Hypothesis management (paper §2.3, srse-model(7) HYPOTHESIS MANAGEMENT): judging against
// chance, discarding, differentiation from current and temporal tokens, and the cap. Each world
// here is a fixed cycle of token sets, driven by hand with response 0 and no creation (λ = 0), so
// that every expected value follows from the cycle.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "core/agent.hpp"
#include "state_support.hpp"

using namespace srse;

namespace {

struct Cycle {
  explicit Cycle(std::vector<std::vector<std::string>> steps, Params p = managed())
      : agent(p, {1.0, 1.0}, 11), cycle(std::move(steps)) {
    for (const auto& step : cycle)
      for (const auto& name : step) {
        const TokenId t = agent.intern_token(name);
        agent.make_sign({t});
      }
  }
  static Params managed() {
    Params p;
    p.lambda = 0.0;  // hypotheses only where a test makes them
    p.differentiation = true;
    return p;
  }
  SignId sign(const std::string& name) const { return agent.signs().token_sign(agent.signs().find_token(name)); }
  /// One perception of the next step of the cycle, then response 0.
  void step() {
    std::vector<TokenId> tokens;
    for (const auto& name : cycle[at % cycle.size()]) tokens.push_back(agent.signs().find_token(name));
    ++at;
    agent.perceive(tokens);
    agent.decide(0);
  }
  void run(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) step();
  }
  /// The live hypotheses whose parent is h.
  std::vector<HypothesisId> children(HypothesisId h) const {
    std::vector<HypothesisId> out;
    for (HypothesisId id = 0; id < agent.hypotheses().id_end(); ++id)
      if (agent.hypotheses().alive(id) && agent.hypotheses()[id].parent == h) out.push_back(id);
    return out;
  }
  Agent agent;
  std::vector<std::vector<std::string>> cycle;
  std::size_t at = 0;
};

double rate(const Hypothesis& h) { return double(h.successes) / h.activations; }

}  // namespace

TEST_CASE("classification: reliable, partial and at chance from the success and chance rates") {
  // x is followed by y twice in three, by z once; z is otherwise the most common token.
  Cycle c({{"x"}, {"y"}, {"x"}, {"y"}, {"x"}, {"z"}, {"z"}, {"z"}, {"z"}, {"w"}});
  const HypothesisId reliable = c.agent.create_hypothesis(c.sign("w"), 0, c.sign("x"), 1, 0.5);
  const HypothesisId partial = c.agent.create_hypothesis(c.sign("x"), 0, c.sign("y"), 1, 0.5);
  const HypothesisId chance = c.agent.create_hypothesis(c.sign("x"), 0, c.sign("z"), 1, 0.5);
  c.run(15);  // fewer than min_evidence predictions each: not judged
  CHECK(c.agent.classify(partial) == HypothesisClass::kUnjudged);
  Params no_discard = Cycle::managed();
  no_discard.differentiation = false;
  no_discard.max_hypotheses = 1000;  // statistics kept, nothing judged away
  Cycle k(c.cycle, no_discard);
  const HypothesisId kr = k.agent.create_hypothesis(k.sign("w"), 0, k.sign("x"), 1, 0.5);
  const HypothesisId kp = k.agent.create_hypothesis(k.sign("x"), 0, k.sign("y"), 1, 0.5);
  const HypothesisId kc = k.agent.create_hypothesis(k.sign("x"), 0, k.sign("z"), 1, 0.5);
  k.run(200);
  const Hypothesis hr = k.agent.hypotheses()[kr], hp = k.agent.hypotheses()[kp], hc = k.agent.hypotheses()[kc];
  REQUIRE(hp.activations >= 20);
  // The classes follow from the counters and the chance rate, as the rule states.
  CHECK(hr.successes + 1 >= hr.activations);  // all but a prediction still pending hold
  CHECK(k.agent.classify(kr) == HypothesisClass::kReliable);
  CHECK(rate(hp) == Approx(2.0 / 3).margin(0.02));
  CHECK(k.agent.chance_rate(kp) == Approx(0.0));  // y is never seen unless x + 0 predicted it
  CHECK(k.agent.classify(kp) == HypothesisClass::kPartial);
  // z: one prediction in three is right, while z fills 4 of the 7 steps x + 0 does not predict.
  CHECK(rate(hc) == Approx(1.0 / 3).margin(0.02));
  CHECK(k.agent.chance_rate(kc) > rate(hc));
  CHECK(k.agent.classify(kc) == HypothesisClass::kAtChance);
  const Census census = k.agent.census();
  CHECK(census[HypothesisClass::kReliable] == 1);
  CHECK(census[HypothesisClass::kPartial] == 1);
  CHECK(census[HypothesisClass::kAtChance] == 1);
  CHECK(k.agent.hypotheses().size() == 3);  // differentiation off: nothing is removed

  // With differentiation on, the at-chance hypothesis is discarded once judged, and only it.
  c.run(185);
  CHECK_FALSE(c.agent.hypotheses().alive(chance));
  CHECK(c.agent.hypotheses().alive(reliable));
  CHECK(c.agent.hypotheses().alive(partial));
  CHECK(c.agent.discarded_count() == 1);
}

TEST_CASE("discarding: judged at its min_evidence-th prediction, removed with its pending predictions") {
  // x + 0 -> z holds once in three; z fills 3 of the 7 other steps.
  Cycle c({{"x"}, {"y"}, {"x"}, {"y"}, {"x"}, {"z"}, {"z"}, {"z"}, {"z"}, {"w"}});
  const HypothesisId h = c.agent.create_hypothesis(c.sign("x"), 0, c.sign("z"), 1, 0.5);
  std::size_t removed_at = 0;
  for (std::size_t i = 1; i <= 200 && removed_at == 0; ++i) {
    c.step();
    for (const Removal& r : c.agent.removed())
      if (r.id == h) {
        removed_at = i;
        CHECK_FALSE(r.evicted);
        CHECK(r.hypothesis.activations == c.agent.params().min_evidence);
        CHECK(r.hypothesis.s1 == c.sign("x"));
      }
  }
  REQUIRE(removed_at != 0);
  CHECK_FALSE(c.agent.hypotheses().alive(h));
  CHECK(c.agent.hypotheses().size() == 0);
  for (const auto& [due, id] : c.agent.pending()) CHECK(id != h);
  for (const Corroboration& k : c.agent.corroborations()) CHECK(k.hypothesis != h);
  // The id is free, and is not reused at the perception that removed it.
  const auto free = c.agent.hypotheses().free_ids();
  CHECK(std::find(free.begin(), free.end(), h) != free.end());
  // A new hypothesis made after the next perception takes it (the lowest free id).
  c.step();
  const HypothesisId again = c.agent.create_hypothesis(c.sign("w"), 0, c.sign("w"), 1, 0.5);
  CHECK(again == h);
}

TEST_CASE("differentiation from a current token: the competitor adds the token its successes share") {
  // a + 0 -> b holds when k is active with a, fails (c follows) when m is.
  Cycle c({{"a", "k"}, {"b"}, {"a", "m"}, {"c"}});
  const HypothesisId h = c.agent.create_hypothesis(c.sign("a"), 0, c.sign("b"), 1, 0.5);
  c.run(200);
  REQUIRE(c.agent.hypotheses().alive(h));
  CHECK(c.agent.classify(h) == HypothesisClass::kPartial);
  const auto kids = c.children(h);
  REQUIRE(kids.size() == 1);
  const Hypothesis competitor = c.agent.hypotheses()[kids[0]];
  // k, c@-1 and m@-2 all tell the successes apart here; a current token is preferred.
  const std::vector<TokenId> expected{c.agent.signs().find_token("a"), c.agent.signs().find_token("k")};
  CHECK(c.agent.signs().items(competitor.s1) == expected);
  CHECK(competitor.r1 == 0);
  CHECK(competitor.s2 == c.sign("b"));
  CHECK(c.agent.extra_tokens(kids[0]) == std::vector<TokenId>{c.agent.signs().find_token("k")});
  // The competitor predicts only where it holds.
  CHECK(competitor.activations > 0);
  CHECK(competitor.successes == competitor.activations);
  CHECK(c.agent.differentiated_count() == 1);
}

TEST_CASE("differentiation from the token trace: a temporal token when no current token discriminates") {
  // a + 0 -> b holds after p, fails after q: only the trace tells them apart.
  Cycle c({{"p"}, {"a"}, {"b"}, {"q"}, {"a"}, {"c"}});
  const HypothesisId h = c.agent.create_hypothesis(c.sign("a"), 0, c.sign("b"), 1, 0.5);
  c.run(300);
  const auto kids = c.children(h);
  REQUIRE(kids.size() == 1);
  const Hypothesis competitor = c.agent.hypotheses()[kids[0]];
  const auto& items = c.agent.signs().items(competitor.s1);
  REQUIRE(items.size() == 2);
  const TemporalToken* t = c.agent.signs().temporal(items[1]);
  REQUIRE(t != nullptr);
  CHECK(t->base == c.agent.signs().find_token("p"));
  CHECK(t->lag == 1);  // p@-1 and c@-2 both discriminate: the shorter lag wins
  CHECK(c.agent.signs().sign_name(competitor.s1) == "a&p@-1");
  // A world token of the temporal token's name is a token of its own.
  CHECK(c.agent.signs().find_token("p@-1") == kNone);
  CHECK(competitor.activations >= c.agent.params().min_evidence);
  CHECK(competitor.successes == competitor.activations);
  CHECK(c.agent.classify(kids[0]) == HypothesisClass::kReliable);
}

TEST_CASE("differentiation: no competitor when no feature removes half the failures") {
  // Six activations of a per cycle, followed by b c c b b c. The token before each a is the
  // outcome before it (c b c c b b): at the successes it is c, c, b; at the failures b, c, b. So
  // c@-1 holds at 2 of 3 successes and 1 of 3 failures (rate 2/3), b@-1 at 1/3, and a@-2 at all
  // (1/2): none reaches 1/2 + (1 − 1/2)/2 = 3/4 (nor reliable_rate), and there is no current
  // token besides a.
  Cycle c({{"a"}, {"b"}, {"a"}, {"c"}, {"a"}, {"c"}, {"a"}, {"b"}, {"a"}, {"b"}, {"a"}, {"c"}});
  const HypothesisId h = c.agent.create_hypothesis(c.sign("a"), 0, c.sign("b"), 1, 0.5);
  c.run(600);
  REQUIRE(c.agent.hypotheses().alive(h));
  CHECK(c.agent.classify(h) == HypothesisClass::kPartial);
  CHECK(c.agent.hypotheses()[h].activations >= 4 * c.agent.params().min_evidence);  // studied twice
  CHECK(c.children(h).empty());
  CHECK(c.agent.differentiated_count() == 0);
}

TEST_CASE("differentiation: a feature that removes most failures but leaves the competitor partial") {
  // a + 0 -> b holds 4 times in 8. k comes before a at the 4 successes and at 1 failure: k@-1
  // would remove 3 of the 4 failures (rate 4/5 = 0.8 >= 3/4) but its competitor would be
  // partial (0.8 < reliable_rate 0.9); b@-2 reaches 3/4 only. So no competitor is made.
  Cycle c({{"k"}, {"a"}, {"b"}, {"k"}, {"a"}, {"b"}, {"k"}, {"a"}, {"b"}, {"k"}, {"a"}, {"b"},
           {"k"}, {"a"}, {"c"}, {"n"}, {"a"}, {"c"}, {"n"}, {"a"}, {"c"}, {"n"}, {"a"}, {"c"}});
  const HypothesisId h = c.agent.create_hypothesis(c.sign("a"), 0, c.sign("b"), 1, 0.5);
  c.run(600);
  REQUIRE(c.agent.classify(h) == HypothesisClass::kPartial);
  CHECK(c.children(h).empty());
  // With reliable_rate at 0.7 (the floor is then 3/4) the same studies make a&k@-1.
  Params p = Cycle::managed();
  p.reliable_rate = 0.7;
  Cycle d(c.cycle, p);
  const HypothesisId g = d.agent.create_hypothesis(d.sign("a"), 0, d.sign("b"), 1, 0.5);
  d.run(600);
  REQUIRE(d.children(g).size() == 1);
  CHECK(d.agent.signs().sign_name(d.agent.hypotheses()[d.children(g)[0]].s1) == "a&k@-1");
}

TEST_CASE("a delayed hypothesis is judged on its validated predictions, not its pending ones") {
  // k + 0 ->6 k always holds (k is active every other step), with three predictions pending
  // whenever one falls due: counted as failures they would make it partial (17 of 20).
  Params p = Cycle::managed();
  p.trace_length = 10;
  Cycle c({{"k", "m"}, {"n"}}, p);
  const HypothesisId h = c.agent.create_hypothesis(c.sign("k"), 0, c.sign("k"), 6, 0.5);
  c.run(200);
  REQUIRE(c.agent.hypotheses().alive(h));
  CHECK(c.agent.hypotheses()[h].successes + 3 == c.agent.hypotheses()[h].activations);
  CHECK(c.children(h).empty());
  CHECK(c.agent.studies().empty());
  CHECK(c.agent.differentiated_count() == 0);
}

TEST_CASE("max_sign_items 1 judges and discards but never differentiates") {
  Params p = Cycle::managed();
  p.max_sign_items = 1;
  Cycle c({{"a", "k"}, {"b"}, {"a", "m"}, {"c"}}, p);
  const HypothesisId h = c.agent.create_hypothesis(c.sign("a"), 0, c.sign("b"), 1, 0.5);
  c.run(200);
  CHECK(c.agent.classify(h) == HypothesisClass::kPartial);
  CHECK(c.children(h).empty());
  CHECK(c.agent.studies().empty());
}

TEST_CASE("the cap evicts at chance first, then the lowest Cm, never a valenced-path arc") {
  Params p = Cycle::managed();
  p.differentiation = false;
  p.max_hypotheses = 64;
  // A chain s0 -> s1 -> ... -> s7 walked by response 0, whose arcs have the lowest Cm of all.
  std::vector<std::vector<std::string>> steps;
  for (int i = 0; i < 8; ++i) steps.push_back({"s" + std::to_string(i)});
  Cycle c(steps, p);
  std::vector<HypothesisId> path;
  for (int i = 0; i + 1 < 8; ++i)
    path.push_back(c.agent.create_hypothesis(c.sign("s" + std::to_string(i)), 0,
                                             c.sign("s" + std::to_string(i + 1)), 1, 0.01));
  c.agent.assert_goal(c.sign("s7"), 1.0);
  c.step();  // perceives s0 and builds the map: s0 ... s7 on the path
  REQUIRE(c.agent.dpm().best_arc(c.sign("s0")) == path[0]);
  // Spare arcs into signs that lead nowhere, Cm above the path's; none has evidence, so the
  // ranking is by Cm, then id.
  std::vector<HypothesisId> spare;
  for (int u = 0; u < 10; ++u) {
    const SignId dead_end = c.agent.make_sign({c.agent.intern_token("u" + std::to_string(u))});
    for (int i = 0; i < 8; ++i)
      spare.push_back(c.agent.create_hypothesis(c.sign("s" + std::to_string(i)), 1, dead_end, 1,
                                                0.95 - 0.005 * (10 * i + u)));
  }
  const std::size_t before = c.agent.hypotheses().size();
  REQUIRE(before == path.size() + spare.size());
  c.step();  // the perception that enforces the cap
  CHECK(c.agent.hypotheses().size() == 64 - 64 / 32);
  CHECK(c.agent.evicted_count() == before - (64 - 64 / 32));
  // The arcs of the path the last decision followed (from s0) survive although their Cm is the
  // lowest of all.
  for (std::size_t i = 0; i < path.size(); ++i) CHECK(c.agent.hypotheses().alive(path[i]));
  // Every spare arc still live has a Cm no lower than every evicted one's.
  REQUIRE(c.agent.removed().size() == c.agent.evicted_count());
  for (const Removal& r : c.agent.removed()) {
    CHECK(r.evicted);
    for (HypothesisId h : spare)
      if (c.agent.hypotheses().alive(h)) CHECK(c.agent.hypotheses()[h].cm >= r.hypothesis.cm);
  }
  // Later evictions keep the path too, when new hypotheses take the freed ids (which drops the
  // map's copy of the graph in the same perception that enforces the cap).
  for (int round = 0; round < 3; ++round) {
    c.step();  // frees the ids removed at the last perception; the map is built for s2...
    std::size_t made = 0;
    for (int u = 10; made < 20; ++u) {
      const SignId dead_end =
          c.agent.make_sign({c.agent.intern_token("v" + std::to_string(round) + "." + std::to_string(u))});
      for (int i = 0; i < 8 && made < 20; ++i, ++made)
        c.agent.create_hypothesis(c.sign("s" + std::to_string(i)), 1, dead_end, 1, 0.9);
    }
    REQUIRE(c.agent.hypotheses().size() > 64);
    REQUIRE_FALSE(c.agent.kept_arcs().empty());
    c.step();
    CHECK(c.agent.hypotheses().size() <= 64);
    // The last decision was made at s{at}: every path arc from it on is kept.
    const std::size_t at = (c.at - 2) % 8;
    for (std::size_t i = at; i < path.size(); ++i) {
      INFO("round " << round << ", active s" << at << ", path arc " << i);
      CHECK(c.agent.hypotheses().alive(path[i]));
    }
  }
}

TEST_CASE("the cap evicts hypotheses judged at chance before any of lower Cm") {
  Params p = Cycle::managed();
  p.differentiation = false;
  p.max_hypotheses = 2;
  // z fills most steps; x + 0 -> z predicts it less often than chance.
  Cycle c({{"x"}, {"y"}, {"x"}, {"y"}, {"x"}, {"z"}, {"z"}, {"z"}, {"z"}, {"w"}}, p);
  const HypothesisId chance = c.agent.create_hypothesis(c.sign("x"), 0, c.sign("z"), 1, 0.5);
  const HypothesisId low = c.agent.create_hypothesis(c.sign("w"), 0, c.sign("y"), 1, 0.5);
  c.run(120);  // x + 0 -> z is judged at chance; w + 0 -> y always fails: its Cm is near 0
  REQUIRE(c.agent.classify(chance) == HypothesisClass::kAtChance);
  REQUIRE(c.agent.hypotheses()[low].cm < c.agent.hypotheses()[chance].cm);
  c.agent.create_hypothesis(c.sign("y"), 0, c.sign("x"), 1, 0.5);  // a third: over the cap
  c.step();
  CHECK(c.agent.hypotheses().size() == 2);
  CHECK_FALSE(c.agent.hypotheses().alive(chance));
  CHECK(c.agent.hypotheses().alive(low));
}

TEST_CASE("a managed agent's state round-trips: free ids, temporal signs, studies") {
  // a + 0 -> b is differentiated by p@-1; x + 0 -> z is discarded (its id stays free).
  Cycle c({{"p"}, {"a"}, {"b"}, {"q"}, {"a"}, {"c"},
           {"x"}, {"y"}, {"x"}, {"y"}, {"x"}, {"z"}, {"z"}, {"z"}, {"z"}, {"z"}, {"z"}, {"z"}, {"z"},
           {"w"}});
  c.agent.create_hypothesis(c.sign("a"), 0, c.sign("b"), 1, 0.5);
  c.agent.create_hypothesis(c.sign("x"), 0, c.sign("z"), 1, 0.5);
  bool saw_free = false, saw_temporal = false, saw_study = false;
  for (int i = 0; i < 400; ++i) {
    c.step();
    saw_free |= !c.agent.hypotheses().free_ids().empty();
    saw_temporal |= !c.agent.signs().temporal_tokens().empty();
    saw_study |= !c.agent.studies().empty();
    if (i % 37 != 0) continue;
    const Agent copy = test::round_trip(c.agent);
    REQUIRE(copy.state_hash() == c.agent.state_hash());
    REQUIRE(payload::encode(copy) == payload::encode(c.agent));
  }
  CHECK(saw_free);
  CHECK(saw_temporal);
  CHECK(saw_study);
  // A restored agent continues exactly.
  Agent copy = test::round_trip(c.agent);
  for (int i = 0; i < 100; ++i) {
    c.step();
    std::vector<TokenId> tokens;
    for (const auto& name : c.cycle[(c.at - 1) % c.cycle.size()]) tokens.push_back(copy.signs().find_token(name));
    copy.perceive(tokens);
    copy.decide(0);
    REQUIRE(copy.state_hash() == c.agent.state_hash());
  }
}

TEST_CASE("a loaded state with inconsistent management state is refused") {
  Cycle c({{"a", "k"}, {"b"}, {"a", "m"}, {"c"}});
  c.agent.create_hypothesis(c.sign("a"), 0, c.sign("b"), 1, 0.5);
  c.run(60);
  const Agent& good = c.agent;
  const std::size_t ids = good.hypotheses().id_end();
  REQUIRE_NOTHROW(test::round_trip(good));
  CHECK_THROWS_AS(test::tampered<std::vector<HypothesisId>>(
                      good, "free_hypotheses",
                      [&](auto& free) { free.push_back(static_cast<HypothesisId>(ids + 5)); }),
                  std::invalid_argument);
  // A token that is its own base.
  CHECK_THROWS_AS(test::tampered<std::vector<TemporalToken>>(
                      good, "temporal_tokens", [](auto& t) { t.push_back(TemporalToken{0, 0, 1}); }),
                  std::invalid_argument);
  CHECK_THROWS_AS(test::tampered<std::vector<Study>>(good, "studies",
                                                     [](auto& s) { s.push_back(Study{99, 0, 0, {}}); }),
                  std::invalid_argument);
  // One prediction twice (of hypothesis 0 due next, if none is pending).
  using Pending = std::vector<std::pair<Step, HypothesisId>>;
  CHECK_THROWS_AS(test::tampered<Pending>(
                      good, "pending",
                      [&](auto& pending) {
                        if (pending.empty()) pending.emplace_back(good.step(), 0);
                        pending.insert(pending.begin(), pending.front());
                      }),
                  std::invalid_argument);
  // A removed hypothesis that names a sign that does not exist.
  CHECK_THROWS_AS(test::tampered<std::vector<Removal>>(good, "removed_now",
                                                       [&](auto& removed) {
                                                         removed.push_back(Removal{static_cast<HypothesisId>(ids),
                                                                                   Hypothesis{999, 0, 0}, false});
                                                       }),
                  std::invalid_argument);
  // Unchanged, the same fields load.
  CHECK_NOTHROW(test::tampered<std::vector<Study>>(good, "studies", [](auto&) {}));
  // The check is for what a loader read: on a running agent it refuses, changing nothing.
  Agent running = good;
  CHECK_THROWS_WITH(loaded(running), Catch::Matchers::Contains("the agent was not read from a saved state"));
  CHECK(running.state_hash() == good.state_hash());
}
