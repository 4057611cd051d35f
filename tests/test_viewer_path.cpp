// The valenced path the viewer draws is the one the agent follows (issue 9): the choice lives in
// core (Agent::valenced_choice, used by decide) and the viewer only draws Agent::valenced_path.
// Checked twice: on the screen the viewer draws of live runs on latent-33.maze (one active sign
// a step), and on hand-built agents where active signs tie in Pv and arcs tie in Ce, against
// the rule of srse-model(7) (RESPONSE SELECTION) worked out here independently.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <tuple>

#include "core/agent.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "run/animat.hpp"
#include "srse/rng.hpp"
#include "test_support.hpp"
#include "viewer/session.hpp"
#include "viewer/viewer.hpp"

using namespace srse;

namespace {

// The first row of the path panel as drawn at 100x30: {sign, response} of the robot's link, or
// {"(no goal)"} / {"(no path from here)"} when the panel has no path to show (the reason it
// gives left out).
std::vector<std::string> drawn_first_link(const viewer::Viewer& v) {
  Canvas screen(100, 30);
  v.draw(screen);
  const std::string top = screen.row_text(1);
  const std::size_t left = top.find("+- valenced path ");
  REQUIRE(left != std::string::npos);
  const std::size_t right = top.find('+', left + 1);
  REQUIRE(right != std::string::npos);
  auto inside = [&](int y) { return screen.row_text(y).substr(left + 1, right - left - 1); };
  const std::string first = inside(2);
  // "(no goal)", or "(no path from here: <why>)" (which may go on over several lines).
  if (first.rfind("(", 0) == 0) return {first.substr(0, first.find_first_of(":)")) + ")"};
  std::istringstream row(inside(3));
  std::string sign, response;
  row >> sign >> response;
  return {sign, response};
}

// Steps `session` to its end; before each step taken with a goal held, the path panel's first
// row must be the sign and response of the valenced decision the step then takes (or say there
// is no path, when the step explores). Counts the valenced steps, and those whose arc has an
// equal-cost twin (same s1, s2 and delay, another response): a tie the DPM broke by id.
void check_drawn_against_taken(viewer::Session& session, std::size_t& valenced,
                               std::size_t& tied) {
  viewer::Viewer view(session);
  const Animat& animat = session.animat();
  const Agent& agent = animat.agent();
  while (session.blocked().empty()) {
    const bool step_next = animat.in_trial() && !animat.trial_over();
    std::vector<std::string> drawn;
    if (step_next && !agent.goals().empty()) drawn = drawn_first_link(view);
    REQUIRE(session.forward());
    if (drawn.empty()) continue;
    const Decision& d = session.last_decision();
    INFO("seed " << animat.seed() << ", step " << agent.step() - 1 << ", drawn " << drawn[0]);
    if (d.mode != Mode::kValenced) {
      REQUIRE(d.mode == Mode::kExploring);
      CHECK(drawn == std::vector<std::string>{"(no path from here)"});
      continue;
    }
    ++valenced;
    REQUIRE(drawn.size() == 2);
    const Hypothesis& taken = agent.hypotheses()[d.via_arc];
    CHECK(drawn[0] == agent.signs().sign_name(d.via_sign));
    CHECK(drawn[0] == agent.signs().sign_name(taken.s1));
    CHECK(drawn[1] == animat.world().info().responses[taken.r1].name);
    for (ResponseId r = 0; r < agent.response_count(); ++r)
      if (r != taken.r1 && agent.hypotheses().contains(taken.s1, r, taken.s2, taken.delay)) ++tied;
  }
}

RunConfig latent_run(std::uint64_t seed) {
  RunConfig run;
  run.world_file = test::latent_maze().string();
  run.seed = seed;
  run.trials = 14;
  run.goal = "end";
  run.goal_from_trial = 9;  // eight trials of exploration first, then the goal
  run.max_steps = 600;
  return run;
}

}  // namespace

TEST_CASE("the path the viewer draws is the one the agent then follows (latent-33, live)") {
  std::size_t valenced = 0, tied = 0;
  for (std::uint64_t seed : {1, 2, 3, 5, 8, 13}) {
    auto session = viewer::Session::live(latent_run(seed), Params{});
    check_drawn_against_taken(*session, valenced, tied);
  }
  CHECK(valenced > 100);  // the comparison was made, and often
}

TEST_CASE("the drawn path follows the agent where equal-cost arcs tie (latent-33, checkpoint)") {
  // After exploration every hypothesis gets a twin for another response with the same Cm, so
  // every arc of the DPM ties with one of higher id; the session resumes from a checkpoint.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("srse-test-viewer-path-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::size_t valenced = 0, tied = 0;
  for (std::uint64_t seed : {4, 7, 9}) {
    const RunConfig run = latent_run(seed);
    Animat animat(test::latent_source(), {}, Params{}, seed);
    TrialSpec explore;
    explore.max_steps = run.max_steps;
    for (std::uint64_t t = 1; t < run.goal_from_trial; ++t) animat.run_trial(explore);
    Agent& agent = animat.agent();
    const std::size_t learnt = agent.hypotheses().size();
    for (HypothesisId h = 0; h < learnt; ++h) {
      const Hypothesis x = agent.hypotheses()[h];
      const auto twin = static_cast<ResponseId>((x.r1 + 1) % agent.response_count());
      agent.create_hypothesis(x.s1, twin, x.s2, x.delay, x.cm);
    }
    const auto file = dir / ("seed" + std::to_string(seed) + ".srck");
    write_file_atomically(file, encode_checkpoint(run, animat));
    auto session = viewer::Session::from_checkpoint(file);
    check_drawn_against_taken(*session, valenced, tied);
  }
  std::filesystem::remove_all(dir);
  CHECK(valenced > 30);
  CHECK(tied > 30);  // ties were met on the way, and broken alike
}

namespace {

// An agent over signs 0..kSigns-1 (goal kSigns-1), responses of cost 1 and 2, and few Cm
// values: equal Pv between signs and equal Ce between arcs are common.
constexpr int kSigns = 7;

Agent tie_prone_agent(Rng& rng, std::vector<SignId>& sign) {
  Params p;
  p.lambda = 0.0;  // no creation: the graph is the hand-built one
  Agent a(p, {1.0, 2.0}, 11);
  sign.clear();
  for (int i = 0; i < kSigns; ++i)
    sign.push_back(a.make_sign({a.intern_token("s" + std::to_string(i))}));
  const double cms[] = {0.5, 1.0};
  const std::uint32_t arcs = 4 + uniform_below(rng, 10);
  for (std::uint32_t k = 0; k < arcs; ++k) {
    const SignId s1 = sign[uniform_below(rng, kSigns - 1)];
    const SignId s2 = sign[uniform_below(rng, kSigns)];
    if (s1 != s2)
      a.create_hypothesis(s1, uniform_below(rng, 2), s2, 1, cms[uniform_below(rng, 2)]);
  }
  a.assert_goal(sign.back(), 1.0);
  return a;
}

// The rule of srse-model(7) worked out here, not by core: the active sign of least Pv among
// those with a best arc, the lower sign id on equal Pv.
SignId least_pv_sign(const Agent& a) {
  const DynamicPolicyMap& dpm = a.dpm();
  SignId best = kNone;
  for (SignId s : a.active_signs()) {
    if (dpm.best_arc(s) == kNone) continue;
    if (best == kNone || std::make_tuple(dpm.pv(s), s) < std::make_tuple(dpm.pv(best), best))
      best = s;
  }
  return best;
}

}  // namespace

TEST_CASE("valenced path = decide's choice where active signs tie in Pv and arcs tie in Ce") {
  Rng rng(2024, 3);
  std::size_t ties = 0, choices = 0;
  for (int graph = 0; graph < 400; ++graph) {
    std::vector<SignId> sign;
    Agent a = tie_prone_agent(rng, sign);
    for (int step = 0; step < 4; ++step) {
      std::vector<TokenId> tokens;
      for (int i = 0; i < kSigns - 1; ++i)
        if (bernoulli(rng, 0.5)) tokens.push_back(a.signs().items(sign[i])[0]);
      a.perceive(tokens);
      a.plan();  // what decide() does first: the map the path is drawn from
      const std::vector<ValencedArc> path = a.valenced_path();
      const SignId expected = least_pv_sign(a);
      for (SignId s : a.active_signs())
        if (s != expected && expected != kNone && a.dpm().best_arc(s) != kNone &&
            a.dpm().pv(s) == a.dpm().pv(expected))
          ++ties;
      const Decision d = a.decide();
      INFO("graph " << graph << ", step " << step);
      if (expected == kNone) {
        CHECK(path.empty());
        CHECK(d.mode == Mode::kExploring);
        continue;
      }
      ++choices;
      REQUIRE(!path.empty());
      CHECK(path.front().sign == expected);
      CHECK(d.mode == Mode::kValenced);
      CHECK(d.via_sign == path.front().sign);
      CHECK(d.via_arc == path.front().arc);
      CHECK(d.response == a.hypotheses()[path.front().arc].r1);
      // Best arcs all the way to the goal, one valence level a link.
      CHECK(path.size() == a.dpm().level(expected) + 1);
      CHECK(path.back().sign == sign.back());
      CHECK(path.back().arc == kNone);
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        CHECK(path[i].arc == a.dpm().best_arc(path[i].sign));
        CHECK(a.hypotheses()[path[i].arc].s2 == path[i + 1].sign);
      }
    }
  }
  CHECK(choices > 300);
  CHECK(ties > 50);  // the tie-break was exercised
}

TEST_CASE("valenced path: two active signs of equal Pv, and one sign with two equal arcs") {
  std::vector<SignId> sign;
  Params p;
  p.lambda = 0.0;
  Agent a(p, {1.0, 1.0}, 5);
  for (const char* name : {"A", "B", "G"})
    sign.push_back(a.make_sign({a.intern_token(name)}));
  const SignId A = sign[0], B = sign[1], G = sign[2];
  const HypothesisId b_to_g = a.create_hypothesis(B, 1, G, 1, 1.0);  // Pv(B) = 1
  const HypothesisId a_to_g1 = a.create_hypothesis(A, 1, G, 1, 1.0);  // Pv(A) = 1, twice
  a.create_hypothesis(A, 0, G, 1, 1.0);
  a.assert_goal(G, 1.0);
  a.perceive({a.signs().items(B)[0], a.signs().items(A)[0]});
  a.plan();
  const auto path = a.valenced_path();
  REQUIRE(path.size() == 2);
  CHECK(path[0].sign == A);          // equal Pv: the lower sign id
  CHECK(path[0].arc == a_to_g1);     // equal Ce: the lower hypothesis id (r1, not r0)
  CHECK(path[1].sign == G);
  const Decision d = a.decide();
  CHECK(d.via_sign == A);
  CHECK(d.via_arc == a_to_g1);
  CHECK(d.response == 1);
  // B alone: its own arc.
  a.perceive({a.signs().items(B)[0]});
  a.plan();
  CHECK(a.valenced_path().front().arc == b_to_g);
  CHECK(a.decide().via_arc == b_to_g);
}

TEST_CASE("the live timeline seeks by the recorder's budget: back lands where stepping was") {
  // A live session stores states as a recording does (io/replay.hpp): seeking back to any
  // event restores the nearest one and re-executes from it, giving the state stepping gave;
  // acting in the past cuts the timeline there, and what it writes verifies.
  auto session = viewer::Session::live(latent_run(3), Params{});
  std::vector<std::uint64_t> hashes{session->animat().state_hash()};
  while (hashes.size() < 1800 && session->forward()) hashes.push_back(session->animat().state_hash());
  REQUIRE(hashes.size() == 1800);
  Rng rng(77, 1);
  for (int i = 0; i < 40; ++i) {
    const std::size_t k = uniform_below(rng, std::uint32_t(hashes.size()));
    session->seek(k);
    INFO("seek to " << k);
    REQUIRE(session->position() == k);
    CHECK(session->animat().state_hash() == hashes[k]);
  }
  // Seek points before the cut stay; the timeline grows again from it.
  session->seek(1000);  // past the first seek point
  while (session->animat().trial_over() || !session->animat().in_trial()) session->forward();
  const std::size_t cut = session->position();
  REQUIRE(session->operator_step(0));
  CHECK(session->size() == cut + 1);
  for (int i = 0; i < 500; ++i) session->forward();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("srse-test-viewer-timeline-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  session->write_replay(dir / "live.srr");
  auto player = ReplayPlayer::open(dir / "live.srr");
  CHECK(player->size() == session->size());
  CHECK_FALSE(player->verify().has_value());
  CHECK(player->animat().state_hash() == session->animat().state_hash());
  REQUIRE(player->data().checkpoints.size() >= 2);  // a stored state besides the final one
  CHECK(player->data().checkpoints.back().at == session->size());
  std::filesystem::remove_all(dir);
}

// --- hypothesis management in the viewer (paper §2.3) -------------------------------------------

namespace {

// The rows of the large browser at 100x30 with the map and goal list hidden (the whole width):
// the title, and each row's id and class cells.
struct BrowserDump {
  std::string title;
  std::vector<std::pair<HypothesisId, std::string>> rows;
};

BrowserDump dump_browser(const viewer::Viewer& v) {
  Canvas screen(100, 30);
  v.draw(screen);
  BrowserDump d;
  d.title = screen.row_text(1);
  const std::string header = screen.row_text(2);
  const std::size_t class_at = header.find(" class ");
  REQUIRE(header.rfind("|id s1 ", 0) != std::string::npos);
  REQUIRE(class_at != std::string::npos);
  for (int y = 3; y < 28; ++y) {
    const std::string row = screen.row_text(y);
    if (row.size() < class_at + 2 || row.find_first_not_of(" |") == std::string::npos) break;
    std::istringstream id(row.substr(1));
    HypothesisId h = 0;
    if (!(id >> h)) break;
    std::istringstream cls(row.substr(class_at + 1));
    std::string c;
    cls >> c;
    d.rows.emplace_back(h, c);
  }
  return d;
}

// "hypotheses 1-24 of 66, ..." -> 66; "hypotheses 0" -> 0.
std::size_t matching(const std::string& title) {
  const std::size_t of = title.find(" of ");
  if (of == std::string::npos) return 0;
  return std::stoul(title.substr(of + 4));
}

}  // namespace

TEST_CASE("the viewer lists live hypotheses by class and shows each step's removals (aliased)") {
  RunConfig run;
  run.world_file = (test::source_dir() / "worlds" / "aliased-corridors.maze").string();
  run.trials = 40;
  run.goal = "end";
  run.max_steps = 600;
  Params params;
  params.differentiation = true;
  params.max_hypotheses = 60;  // evictions as well as discards
  auto session = viewer::Session::live(run, params);
  const Agent& agent = session->animat().agent();
  viewer::Viewer events(*session), browser(*session);
  for (int key : {'h', 'M', 'L'}) browser.handle_key(key);
  std::size_t gaps = 0, differentiated = 0, discarded = 0, evicted = 0, filtered = 0;
  while (session->blocked().empty() && agent.step() < 6000) {
    REQUIRE(session->forward());
    const auto& store = agent.hypotheses();
    // This step's events are in the predictions panel.
    if (!agent.differentiated().empty() || !agent.removed().empty()) {
      Canvas screen(100, 30);
      events.draw(screen);
      std::string all;
      for (int y = 0; y < 30; ++y) all += screen.row_text(y) + "\n";
      INFO("step " << agent.step() << "\n" << all);
      for (HypothesisId id : agent.differentiated()) {
        const HypothesisId parent = store[id].parent;
        const std::string from =
            std::to_string(id) + " from " + (store.alive(parent) ? std::to_string(parent) : "-");
        CHECK(all.find(from) != std::string::npos);
        ++differentiated;
      }
      for (const Removal& rm : agent.removed()) {
        CHECK(!store.alive(rm.id));
        CHECK(all.find(rm.evicted ? "evicted (the cap)" : "discarded (at chance)") != std::string::npos);
        ++(rm.evicted ? evicted : discarded);
      }
    }
    if (store.id_end() == store.size() || agent.step() % 50 != 0) continue;
    // Ids have gaps: every class filter lists exactly the live hypotheses of that class.
    ++gaps;
    std::array<std::size_t, kHypothesisClassCount> count{};
    for (HypothesisId h = 0; h < store.id_end(); ++h)
      if (store.alive(h)) ++count[static_cast<std::size_t>(agent.classify(h))];
    std::size_t listed = 0;
    for (const HypothesisClass c : {HypothesisClass::kReliable, HypothesisClass::kPartial,
                                    HypothesisClass::kAtChance, HypothesisClass::kUnjudged}) {
      browser.handle_key('C');
      const BrowserDump d = dump_browser(browser);
      INFO("step " << agent.step() << ", class " << class_name(c) << ": " << d.title);
      CHECK(d.title.find(std::string("+- ") + class_name(c) + " hypotheses ") != std::string::npos);
      CHECK(matching(d.title) == count[static_cast<std::size_t>(c)]);
      CHECK(d.rows.size() == std::min<std::size_t>(count[static_cast<std::size_t>(c)], 24));
      for (const auto& [h, name] : d.rows) {
        CHECK(store.alive(h));
        CHECK(name == class_name(c));
      }
      listed += matching(d.title);
      if (d.rows.size() < store.size()) ++filtered;
    }
    CHECK(listed == store.size());
    browser.handle_key('C');  // back to all
    const BrowserDump all = dump_browser(browser);
    CHECK(matching(all.title) == store.size());
    CHECK(all.title.rfind("+- hypotheses ", 0) == 0);
  }
  CHECK(gaps > 10);
  CHECK(differentiated > 0);
  CHECK(discarded > 0);
  CHECK(evicted > 0);
  CHECK(filtered > 0);
}
