// tests/test_tmaze.cpp — the .tmaze parser, the tmaze world's responses, mask, doors, error
// counting, perceptions and saved state, and the 14-unit Tolman-Honzik maze (srse-tmaze(5)).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <srse/world.hpp>

#include "tmaze.hpp"
#include "tmaze_file.hpp"

namespace {

using srse::TMazeWorld;
using Ids = std::vector<std::uint32_t>;
constexpr std::uint32_t F = TMazeWorld::kForward, L = TMazeWorld::kLeft, R = TMazeWorld::kRight,
                        U = TMazeWorld::kTurnAbout;

const std::string kDistinctPath = std::string(SRSE_SOURCE_DIR) + "/worlds/tolman-honzik-14.tmaze";
const std::string kAliasedPath = std::string(SRSE_SOURCE_DIR) + "/worlds/tolman-honzik-14-aliased.tmaze";

// Two units: R then L, stems of 1, arms of 2, culs of 2, a door past each junction.
const std::string kTwo =
    "name: two\nplugin: tmaze\nstart-alley: 1\nend-alley: 1\nstem: 1\narm: 2\ncul: 2\nR\nL\n";

std::string parse_error(std::string_view text) {
  try {
    srse::tmaze::parse_tmaze(text, "t.tmaze");
  } catch (const srse::WorldError& e) {
    return e.what();
  }
  return "(no error)";
}

std::unique_ptr<TMazeWorld> make(const std::string& text, std::vector<std::pair<std::string, std::string>> params = {}) {
  srse::WorldConfig config;
  config.params = std::move(params);
  return std::make_unique<TMazeWorld>(srse::tmaze::parse_tmaze(text, "t.tmaze"), config);
}

std::unique_ptr<TMazeWorld> open(const std::string& path, std::vector<std::pair<std::string, std::string>> params = {}) {
  srse::WorldConfig config;
  config.world_file = path;
  config.params = std::move(params);
  return std::make_unique<TMazeWorld>(config);
}

Ids mask(const TMazeWorld& w) {
  Ids m;
  w.legal_responses(m);
  return m;
}

std::vector<std::string> seen(const TMazeWorld& w) {
  Ids t;
  w.observe(t);
  std::vector<std::string> names;
  for (auto i : t) names.push_back(w.info().tokens[i]);
  return names;
}

std::string where(const TMazeWorld& w) { return w.layout().places[static_cast<std::size_t>(w.place())].name; }

void run(TMazeWorld& w, const Ids& script) {
  for (auto r : script) w.act(r);
}

// The responses of the route without error through the units of `file`, from the start.
Ids correct_route(const srse::tmaze::TMazeFile& file) {
  Ids script(static_cast<std::size_t>(file.start_alley + file.units.front().stem), F);
  for (std::size_t k = 0; k < file.units.size(); ++k) {
    const auto& u = file.units[k];
    script.push_back(u.open == srse::tmaze::Side::kLeft ? L : R);
    script.insert(script.end(), static_cast<std::size_t>(u.arm - 1), F);
    const int then = k + 1 < file.units.size() ? file.units[k + 1].stem : file.end_alley;
    script.insert(script.end(), static_cast<std::size_t>(then + 1), F);  // up to the next junction, or the end
  }
  return script;
}

// The fewest responses from the start to the end, by breadth-first search over the saved states.
int shortest_route(TMazeWorld& w) {
  w.reset(0);
  std::map<std::vector<std::uint8_t>, int> depth{{w.save(), 0}};
  std::deque<std::vector<std::uint8_t>> frontier{w.save()};
  while (!frontier.empty()) {
    const auto state = frontier.front();
    frontier.pop_front();
    for (std::uint32_t r = 0; r < 4; ++r) {
      w.load(state);
      w.act(r);
      if (w.done()) return depth[state] + 1;
      auto s = w.save();
      std::fill(s.begin() + 12, s.end(), 0);  // steps and errors are not where the animal is
      if (depth.emplace(s, depth[state] + 1).second) frontier.push_back(s);
    }
  }
  return -1;
}

}  // namespace

TEST_CASE("tmaze: parse errors are one line at the offending character") {
  CHECK(parse_error("") == "t.tmaze:1:1: empty file");
  CHECK(parse_error("plugin: tmaze\nR\n") == "t.tmaze:1:1: missing 'name' header");
  CHECK(parse_error("name: x\n") == "t.tmaze:1:1: the file has no units (one line per T unit: L or R)");
  CHECK(parse_error("name: x\nplugin: grid-maze\nR\n") == "t.tmaze:2:9: plugin must be 'tmaze', not 'grid-maze'");
  CHECK(parse_error("name: x\nsize: 3\nR\n") ==
        "t.tmaze:2:1: unknown header key 'size' (allowed: name, plugin, description, perception, start-alley, "
        "end-alley, stem, arm, cul, door)");
  CHECK(parse_error("name: x\nperception: blurry\nR\n") ==
        "t.tmaze:2:13: perception must be 'distinct' or 'aliased', not 'blurry'");
  CHECK(parse_error("name: x\narm: 0\nR\n") == "t.tmaze:2:6: arm must be a whole number from 1 to 32, not '0'");
  CHECK(parse_error("name: x\nstem: 33\nR\n") == "t.tmaze:2:7: stem must be a whole number from 0 to 32, not '33'");
  CHECK(parse_error("name: x\ndoor: open\nR\n") ==
        "t.tmaze:2:7: door must be 'junction', 'arm-end' or 'none', not 'open'");
  CHECK(parse_error("name: x\nR\nX\n") == "t.tmaze:3:1: expected the open side of a unit, 'L' or 'R', not 'X'");
  CHECK(parse_error("name: x\nR  cul=x\n") == "t.tmaze:2:8: cul must be a whole number from 1 to 32, not 'x'");
  CHECK(parse_error("name: x\nL stem=2 stem=3\n") == "t.tmaze:2:10: unit field 'stem' given twice");
  CHECK(parse_error("name: x\nL width=2\n") == "t.tmaze:2:3: unknown unit field 'width' (allowed: stem, arm, cul, door)");
  CHECK(parse_error("name: x\nL 2\n") ==
        "t.tmaze:2:3: expected a field KEY=VALUE (stem, arm, cul or door), not '2'");
  CHECK(parse_error("name: x\nL door=shut\n") ==
        "t.tmaze:2:8: door must be 'junction', 'arm-end' or 'none', not 'shut'");
  CHECK(parse_error("name: x\nR\nL\tcul=2\n") == "t.tmaze:3:2: tab characters are not allowed");
  CHECK(parse_error("name: x\nR\narm: 2\n") == "t.tmaze:3:1: header line after the units (header lines come first)");
  CHECK(parse_error("name: x\nR \x01\n") == "t.tmaze:2:3: unexpected character byte 0x01 in a unit line");
  std::string many = "name: x\nstem: 0\n";
  for (int i = 0; i < 65; ++i) many += "R\n";
  CHECK(parse_error(many) == "t.tmaze:67:1: more than 64 units");
  std::string tall = "name: x\nstem: 32\n";
  for (int i = 0; i < 4; ++i) tall += "R\n";
  CHECK(parse_error(tall) ==
        "t.tmaze:6:1: the maze is drawn 13 x 267 cells from this unit on, more than 256 x 256 (use fewer or shorter "
        "units)");
  // Comments and blank lines anywhere; CRLF endings; fields override the header's lengths.
  const auto f = srse::tmaze::parse_tmaze("; c\r\nname: x\r\n\r\nR stem=0 arm=3\r\n; c\r\n\r\nL\r\n", "t.tmaze");
  REQUIRE(f.units.size() == 2);
  CHECK(f.units[0].stem == 0);
  CHECK(f.units[0].arm == 3);
  CHECK(f.units[1].stem == 1);
  CHECK(f.units[1].open == srse::tmaze::Side::kLeft);
}

TEST_CASE("tmaze: the 14-unit maze is the chosen sequence, balanced, with a door past each junction") {
  const auto file = srse::tmaze::load_tmaze(kDistinctPath);
  std::string sides;
  for (const auto& u : file.units) {
    sides += u.open == srse::tmaze::Side::kLeft ? 'L' : 'R';
    CHECK(u.door == srse::tmaze::Door::kJunction);
  }
  CHECK(sides == "RLLRLRRLRLLRLR");
  CHECK(std::count(sides.begin(), sides.end(), 'L') == 7);
  CHECK(sides.find("LLL") == std::string::npos);
  CHECK(sides.find("RRR") == std::string::npos);
  // The aliased file is the same maze.
  const auto aliased = srse::tmaze::load_tmaze(kAliasedPath);
  CHECK(aliased.perception == srse::tmaze::Perception::kAliased);
  REQUIRE(aliased.layout.places.size() == file.layout.places.size());
  for (std::size_t i = 0; i < file.layout.places.size(); ++i) {
    CHECK(aliased.layout.places[i].name == file.layout.places[i].name);
    CHECK(aliased.layout.places[i].exit == file.layout.places[i].exit);
    CHECK(aliased.layout.places[i].door_blocks == file.layout.places[i].door_blocks);
  }
}

TEST_CASE("tmaze: the shortest route of the 14-unit maze is 59 steps, and it makes no error") {
  auto w = open(kDistinctPath);
  CHECK(shortest_route(*w) == 59);
  w->reset(1);
  const Ids route = correct_route(w->file());
  CHECK(route.size() == 59);
  for (std::size_t i = 0; i < route.size(); ++i) {
    INFO("step " << i << " at " << where(*w));
    REQUIRE_FALSE(w->done());
    const Ids m = mask(*w);
    REQUIRE(std::binary_search(m.begin(), m.end(), route[i]));
    w->act(route[i]);
  }
  CHECK(w->done());
  CHECK(w->cul_entries() == 0);
  CHECK(w->steps() == 59);
  CHECK(seen(*w) == std::vector<std::string>{"end"});
  // The aliased maze has the same dynamics.
  auto a = open(kAliasedPath);
  a->reset(1);
  run(*a, route);
  CHECK(a->done());
}

TEST_CASE("tmaze: the mask at an alley, a junction, a cul end and a door") {
  auto w = make(kTwo);
  CHECK(where(*w) == "start:0");
  CHECK(mask(*w) == Ids{F, U});  // an alley: forward, turn about
  run(*w, {F, F});
  CHECK(where(*w) == "u1:junction");
  CHECK(mask(*w) == Ids{L, R, U});  // met from the stem: the wall ahead, an arm on each side
  w->act(L);                        // unit 1 is R: its cul is on the left
  CHECK(where(*w) == "u1:cul:1");
  CHECK(mask(*w) == Ids{F, U});
  w->act(F);
  CHECK(where(*w) == "u1:cul:2");
  CHECK(mask(*w) == Ids{U});  // the cul end: only turn about
  run(*w, {U, F, F});
  CHECK(where(*w) == "u1:junction");
  CHECK(w->heading() == srse::tmaze::kEast);  // out of the cul, facing the open arm
  CHECK(mask(*w) == Ids{F, R, U});            // ahead the arm, on the right the stem
  w->act(F);
  CHECK(where(*w) == "u1:arm:1");
  w->act(U);                      // facing the door just passed, from its far side
  CHECK(mask(*w) == Ids{U});
  // Turning about again, forward goes on along the arm and round its bend.
  run(*w, {U, F});
  CHECK(where(*w) == "u1:arm:2");
  CHECK(w->heading() == srse::tmaze::kNorth);
  CHECK(mask(*w) == Ids{F, U});
  w->act(U);  // back along the arm, round the bend
  CHECK(w->heading() == srse::tmaze::kWest);
}

TEST_CASE("tmaze: doors are one-way, and an unavailable response leaves the animal, spending a step") {
  auto w = make(kTwo);
  run(*w, {F, F, R});
  CHECK(where(*w) == "u1:arm:1");
  w->act(U);
  const auto before = w->save();
  w->act(F);  // through the door backwards: refused
  CHECK(where(*w) == "u1:arm:1");
  CHECK(w->heading() == srse::tmaze::kWest);
  CHECK(w->steps() == 5);
  w->act(L);  // left in an alley: nothing
  CHECK(where(*w) == "u1:arm:1");
  CHECK(w->steps() == 6);
  auto b = before;
  std::fill(b.begin() + 12, b.end(), 0);
  auto after = w->save();
  std::fill(after.begin() + 12, after.end(), 0);
  CHECK(b == after);  // place and heading unchanged
  // A door at the arm's end: the animal may go back to the junction, but not out of the unit.
  auto e = make("name: e\nstem: 1\narm: 1\ncul: 1\ndoor: arm-end\nR\nR\n");
  run(*e, {F, R, U});
  CHECK(mask(*e) == Ids{F, U});
  e->act(F);
  CHECK(where(*e) == "u1:junction");
  run(*e, {U, F, F});  // facing the cul: about, to the arm, round its bend and through the door
  CHECK(where(*e) == "u2:stem:1");
  e->act(U);
  CHECK(mask(*e) == Ids{U});  // the door behind: no way back into unit 1
  // No door: the animal can walk back to the start.
  auto n = make("name: n\nstart-alley: 1\ndoor: none\nR\n");
  run(*n, {F, F, R, U, F, L, F});
  CHECK(where(*n) == "start:0");
}

TEST_CASE("tmaze: errors count the steps from a junction into its cul") {
  auto w = make(kTwo);
  run(*w, {F, F, L});  // into unit 1's cul: one error
  CHECK(w->cul_entries() == 1);
  run(*w, {F, U, F});  // deeper, turn, out: not another
  CHECK(w->cul_entries() == 1);
  w->act(F);
  CHECK(where(*w) == "u1:junction");
  w->act(U);  // facing the cul again
  w->act(F);  // re-entered after backing out: counts again
  CHECK(w->cul_entries() == 2);
  run(*w, {U, F, F, F, F, F});  // out, along the arm and up u2's stem
  CHECK(where(*w) == "u2:junction");
  w->act(R);  // unit 2 is L: its cul is on the right
  CHECK(w->cul_entries() == 3);
  run(*w, {U, F, F});  // out, then forward (west) along the open arm
  CHECK(w->cul_entries() == 3);
  run(*w, {F, F, F});
  CHECK(w->done());
  CHECK(w->cul_entries() == 3);
  w->reset(7);
  CHECK(w->cul_entries() == 0);
  // The correct path counts none.
  run(*w, correct_route(w->file()));
  CHECK(w->done());
  CHECK(w->cul_entries() == 0);
}

TEST_CASE("tmaze: save and load keep the error counter, which the hash covers") {
  auto w = make(kTwo);
  run(*w, {F, F, L, U});
  REQUIRE(w->cul_entries() == 1);
  const auto bytes = w->save();
  CHECK(bytes.size() == TMazeWorld::kSavedSize);
  const auto hash = w->state_hash();
  auto other = make(kTwo);
  other->load(bytes);
  CHECK(other->cul_entries() == 1);
  CHECK(other->state_hash() == hash);
  CHECK(other->save() == bytes);
  // The counter is in the hash: one entry more, another hash.
  auto more = bytes;
  more[20] = 2;
  other->load(more);
  CHECK(other->cul_entries() == 2);
  CHECK(other->state_hash() != hash);
  // More entries than steps is no state the world can be in: refused, nothing changed.
  auto bad = bytes;
  bad[20] = 9;
  CHECK_THROWS_WITH(other->load(bad), "tmaze: saved state counts 9 cul entries in 4 steps");
  CHECK(other->cul_entries() == 2);
  auto nowhere = bytes;
  nowhere[4] = 0;  // the start alley facing east: not a state of the maze
  nowhere[8] = 1;
  CHECK_THROWS_WITH(other->load(nowhere),
                    "tmaze: saved state puts the animal at place 0 heading 1, where it cannot be in maze 'two'");
  bad = bytes;
  bad[0] = 'X';
  CHECK_THROWS_WITH(other->load(bad), "tmaze: saved state does not start with the magic 'TMZ1'");
  CHECK_THROWS_WITH(other->load({1, 2}), "tmaze: saved state has 2 bytes, expected 28");
}

TEST_CASE("tmaze: distinct tokens name the place and heading") {
  auto w = make(kTwo);
  CHECK(seen(*w) == std::vector<std::string>{"start:0/N"});
  run(*w, {F, F});
  CHECK(seen(*w) == std::vector<std::string>{"u1:junction/N"});
  w->act(L);
  CHECK(seen(*w) == std::vector<std::string>{"u1:cul:1/W"});
  run(*w, {F, U});
  CHECK(seen(*w) == std::vector<std::string>{"u1:cul:2/E"});
  CHECK(w->info().tokens[w->info().end_token] == "end");
  // Every token names one state: the observation identifies where the animal is and faces.
  const auto& t = w->info().tokens;
  CHECK(std::find(t.begin(), t.end(), "u2:arm:2/N") != t.end());
  CHECK(std::find(t.begin(), t.end(), "u1:arm:1/E") != t.end());
}

TEST_CASE("tmaze: aliased places look alike; the senses follow the heading") {
  using V = std::vector<std::string>;
  auto w = make(kTwo, {{"perception", "aliased"}});
  CHECK(w->perception() == srse::tmaze::Perception::kAliased);
  CHECK(w->info().tokens.size() == 11);
  CHECK(seen(*w) == V{"alley", "open-ahead", "blocked-left", "blocked-right"});
  run(*w, {F, F});
  const V junction = {"junction", "door", "blocked-ahead", "open-left", "open-right"};
  CHECK(seen(*w) == junction);
  w->act(U);  // facing back down the stem: ahead open, an arm either side
  CHECK(seen(*w) == V{"junction", "door", "open-ahead", "open-left", "open-right"});
  run(*w, {U, L, F});
  CHECK(seen(*w) == V{"cul-end", "blocked-ahead", "blocked-left", "blocked-right"});
  w->act(U);
  CHECK(seen(*w) == V{"cul-end", "open-ahead", "blocked-left", "blocked-right"});
  run(*w, {F, F});  // back at the junction, facing east along the bar
  CHECK(seen(*w) == V{"junction", "door", "open-ahead", "blocked-left", "open-right"});
  w->act(F);
  CHECK(seen(*w) == V{"alley", "door", "open-ahead", "blocked-left", "blocked-right"});
  w->act(U);  // the door from its far side
  CHECK(seen(*w) == V{"alley", "door", "blocked-ahead", "blocked-left", "blocked-right"});
  // Two junctions with the same open side give the same observation (units 1 and 4, both R), as
  // do two of opposite sides (units 1 and 2): nothing at a choice point tells the cul's side.
  auto m = open(kAliasedPath);
  const auto route = correct_route(m->file());
  std::vector<V> at_junction;
  for (auto r : route) {
    if (where(*m).find(":junction") != std::string::npos) at_junction.push_back(seen(*m));
    m->act(r);
  }
  REQUIRE(at_junction.size() == 14);
  CHECK(at_junction[0] == junction);
  CHECK(at_junction[3] == at_junction[0]);
  CHECK(at_junction[1] == at_junction[0]);
  CHECK(seen(*m) == V{"end"});
  // The parameter overrides the header, both ways.
  CHECK(open(kAliasedPath, {{"perception", "distinct"}})->info().tokens.size() == 203);
  CHECK(open(kDistinctPath, {{"perception", "aliased"}})->info().tokens.size() == 11);
}

TEST_CASE("tmaze: parameters are refused with one line naming them") {
  const auto refused = [](std::vector<std::pair<std::string, std::string>> params) {
    try {
      make(kTwo, std::move(params));
    } catch (const srse::WorldError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(refused({{"mask", "walls"}}) == "tmaze: unknown parameter 'mask'");
  CHECK(refused({{"perception", "foggy"}}) == "tmaze: parameter perception: 'foggy' is not distinct or aliased");
  CHECK(refused({{"perception", "aliased"}, {"perception", "aliased"}}) == "tmaze: parameter 'perception' given twice");
  CHECK_THROWS_WITH(make(kTwo)->act(4), "tmaze: response 4 is out of range (0..3: forward, left, right, turn-about)");
}

TEST_CASE("tmaze: the drawing shows the culs, doors, the end and the animal with its heading") {
  auto w = make(kTwo);
  srse::Canvas c(w->layout().width(), w->layout().height());
  w->render(c, {});
  std::vector<std::string> rows;
  for (int y = 0; y < c.height(); ++y) rows.push_back(c.row_text(y));
  const std::vector<std::string> expected = {
      "    ###        ",  //
      "    #G#        ",  // the end
      "    #.#        ",  //
      "    #.#        ",  // the end alley
      "    #.#########",  //
      "    #...|+:::x#",  // unit 2 (L): the door just west of its junction, the cul east
      "    #####.#####",  //
      "        #.#    ",  // unit 2's stem
      "#########.#    ",  //
      "#x:::+|...#    ",  // unit 1 (R): its arm turns north at its second place
      "#####.#####    ",  //
      "    #.#        ",  // unit 1's stem
      "    #.#        ",  //
      "    #^#        ",  // the animal on the start, facing north
      "    ###        ",  //
  };
  CHECK(rows == expected);
  run(*w, {F, F, R});
  srse::Overlay ov;
  ov.goal_tokens = {w->info().end_token};
  w->render(c, ov);
  CHECK(c.row_text(9) == "#x:::+|>..#    ");
  CHECK(c.row_text(1) == "    #g#        ");
  CHECK(c.at(7, 9).style == srse::CellStyle::kRobot);
}
