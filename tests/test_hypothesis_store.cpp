// The hypothesis store's layout (core/hypothesis.hpp): each hypothesis's mutable state lives
// in its by-(s1, r1) entry, found by id through a location that insertions keep up to date,
// and by the step loop through the position it was predicted at.
#include <catch2/catch.hpp>

#include <algorithm>
#include <tuple>
#include <vector>

#include "core/agent.hpp"
#include "core/hypothesis.hpp"
#include "srse/rng.hpp"

using namespace srse;

namespace {

// Every invariant of the store against a plain list of what was added (and changed).
void check_store(const HypothesisStore& store, const std::vector<Hypothesis>& expected,
                 std::size_t signs) {
  REQUIRE(store.size() == expected.size());
  for (HypothesisId h = 0; h < expected.size(); ++h) {
    const Hypothesis& e = expected[h];
    const Hypothesis got = store[h];
    CHECK(std::tie(got.s1, got.r1, got.s2, got.delay, got.cm, got.activations, got.successes,
                   got.created, got.parent) ==
          std::tie(e.s1, e.r1, e.s2, e.delay, e.cm, e.activations, e.successes, e.created,
                   e.parent));
    // The location names h's own entry, and the entry holds h's key and state.
    const HypothesisStore::Location at = store.location(h);
    CHECK(at.s1 == e.s1);
    const OutArc& arc = store.at(at);
    CHECK(arc.id == h);
    CHECK(std::tie(arc.r1, arc.s2, arc.delay, arc.cm) == std::tie(e.r1, e.s2, e.delay, e.cm));
    CHECK(store.contains(e.s1, e.r1, e.s2, e.delay));
  }
  std::size_t out_total = 0, in_total = 0;
  for (SignId s = 0; s < signs; ++s) {
    const auto out = store.from(s);
    out_total += out.size();
    for (std::size_t i = 1; i < out.size(); ++i)
      CHECK(std::tie(out[i - 1].r1, out[i - 1].s2, out[i - 1].delay) <
            std::tie(out[i].r1, out[i].s2, out[i].delay));
    const auto in = store.predicting(s);
    in_total += in.size();
    for (std::size_t i = 0; i < in.size(); ++i) {
      CHECK(expected[in[i].id].s2 == s);
      CHECK(in[i].s1 == expected[in[i].id].s1);
      if (i > 0) CHECK(in[i - 1].id < in[i].id);
    }
  }
  CHECK(out_total == expected.size());
  CHECK(in_total == expected.size());
}

}  // namespace

TEST_CASE("store: random insertions keep every location, index and record consistent") {
  constexpr std::uint32_t kSigns = 7, kResponses = 3, kDelays = 3;
  Rng rng(11, 3);
  HypothesisStore store;
  std::vector<Hypothesis> expected;
  for (int round = 0; round < 400; ++round) {
    const SignId s1 = uniform_below(rng, kSigns), s2 = uniform_below(rng, kSigns);
    const ResponseId r1 = uniform_below(rng, kResponses);
    const std::uint32_t t = 1 + uniform_below(rng, kDelays);
    const double cm = uniform_unit(rng);
    const bool known = store.contains(s1, r1, s2, t);
    const HypothesisId parent = expected.empty() || uniform_below(rng, 4) != 0
                                    ? kNone
                                    : uniform_below(rng, static_cast<std::uint32_t>(expected.size()));
    // Creation steps of 2^32 and more are kept whole (the store holds most in 32 bits).
    const Step created = round % 5 == 0   ? (Step{1} << 40) + static_cast<Step>(round)
                         : round % 7 == 0 ? Step{kNone}
                                          : static_cast<Step>(round);
    const HypothesisId h = store.add(s1, r1, s2, t, cm, created, parent);
    if (known) {
      CHECK(h == kNone);  // the exact hypothesis exists: nothing is added
    } else {
      REQUIRE(h == expected.size());
      expected.push_back(Hypothesis{s1, r1, s2, t, cm, 0, 0, created, parent});
    }
    // Changes through the id and through a location land in the same record.
    if (!expected.empty()) {
      const HypothesisId k = uniform_below(rng, static_cast<std::uint32_t>(expected.size()));
      const double new_cm = uniform_unit(rng);
      switch (uniform_below(rng, 4)) {
        case 0: store.set_cm(k, new_cm); expected[k].cm = new_cm; break;
        case 1: store.count_activation(store.location(k)); ++expected[k].activations; break;
        case 2: store.count_success(k); ++expected[k].successes; break;
        default:
          store.corroborate(store.location(k), new_cm, true);
          expected[k].cm = new_cm;
          ++expected[k].successes;
      }
    }
  }
  check_store(store, expected, kSigns);
  const std::vector<Hypothesis> all = store.all();
  REQUIRE(all.size() == expected.size());
  for (std::size_t i = 0; i < all.size(); ++i) CHECK(all[i].cm == expected[i].cm);
}

TEST_CASE("store: a location taken before an insertion is relocated, never misread") {
  HypothesisStore store;
  // Sign 0's entries are sorted by (r1, s2, t): inserting (0, 1, 1) puts it before (0, 5, 1).
  const HypothesisId late = store.add(0, 0, 5, 1, 0.25, 0);
  const HypothesisStore::Location before = store.location(late);
  CHECK(store.relocate(late, before).pos == before.pos);  // nothing moved: the hint is right
  const HypothesisId early = store.add(0, 0, 1, 1, 0.75, 0);
  const HypothesisStore::Location moved = store.relocate(late, before);
  CHECK(moved.pos == before.pos + 1);
  CHECK(store.at(moved).id == late);
  CHECK(store.at(store.relocate(early, before)).id == early);  // the slot now holds `early`
  // A hint past the end of the sign's entries (from a larger sign's position) is relocated too.
  CHECK(store.at(store.relocate(late, {0, 99})).id == late);
  store.corroborate(moved, 0.5, false);
  CHECK(store[late].cm == 0.5);
  CHECK(store[late].successes == 0);
  CHECK(store[early].cm == 0.75);
}

TEST_CASE("agent: a prediction pending while a hypothesis is inserted before it validates it") {
  Params p;
  p.lambda = 0.0;
  p.differentiation = false;  // (a trace of 3 is too short to study delay 2)
  p.trace_length = 3;
  p.creation_delays = {1, 2};
  Agent a(p, {1.0}, 5);
  SignId sign[4];
  for (int i = 0; i < 4; ++i) sign[i] = a.make_sign({a.intern_token(std::string(1, char('A' + i)))});
  // A + r0 ->2 D: predicted at step 0, due at step 2.
  const HypothesisId far = a.create_hypothesis(sign[0], 0, sign[3], 2, 0.5);
  a.perceive({a.signs().find_token("A")});
  a.decide(0);
  REQUIRE(a.pending().size() == 1);
  // A + r0 ->1 B sorts before (r0, D, 2) in A's entries: `far` moves while its prediction waits.
  a.perceive({a.signs().find_token("C")});
  const HypothesisId near = a.create_hypothesis(sign[0], 0, sign[1], 1, 0.5);
  REQUIRE(a.hypotheses().location(far).pos == a.hypotheses().location(near).pos + 1);
  a.decide(0);
  a.perceive({a.signs().find_token("D")});  // step 2: the prediction of D is corroborated
  REQUIRE(a.corroborations().size() == 1);
  CHECK(a.corroborations()[0].hypothesis == far);
  CHECK(a.corroborations()[0].success);
  CHECK(a.hypotheses()[far].cm == Approx(0.5 + p.alpha * 0.5));
  CHECK(a.hypotheses()[far].successes == 1);
  CHECK(a.hypotheses()[far].activations == 1);
  CHECK(a.hypotheses()[near].cm == 0.5);  // untouched
  CHECK(a.hypotheses()[near].successes == 0);
}
