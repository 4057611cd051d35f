// The ir-robot world (srse-robot(7)): the kinematic limits at every tick, the walls, the
// corridor-following and stopping behaviours, tokens and mask, save/load and a pinned hash.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "ir_robot.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

using Params = std::vector<std::pair<std::string, std::string>>;

IrRobotWorld latent_robot(std::uint64_t seed = 1, Params params = {}) {
  WorldConfig c;
  c.world_file = test::latent_maze().string();
  c.params = std::move(params);
  c.seed = seed;
  return IrRobotWorld(c);
}

// A straight north-south corridor of 12 cells.
IrRobotWorld::Maze corridor() {
  std::string text = "name: corridor\n###\n#G#\n";
  for (int i = 0; i < 10; ++i) text += "#.#\n";
  text += "#S#\n###\n";
  return IrRobotWorld::parse_maze(text, "corridor.maze");
}

// The disc's distance into the nearest wall box of the world's own geometry (ABI 5), computed
// here independently of the plugin's collision code: > 0 means it overlaps a wall.
double overlap(const Geometry& g, double x, double y) {
  double worst = -1e9;
  for (const Box& b : g.walls) {
    const double dx = std::max({b.x0 - x, 0.0, x - b.x1}), dy = std::max({b.y0 - y, 0.0, y - b.y1});
    worst = std::max(worst, g.robot_radius - std::sqrt(dx * dx + dy * dy));
  }
  return worst;
}

// Checks every tick of the last response against the model's limits, continuing from `prev`
// (the state before the response: v and omega carry over). Returns the number of ticks.
std::size_t check_ticks(const IrRobotWorld& w, IrRobotWorld::Tick& prev) {
  const double dt = w.dt(), eps = 1e-12;
  Geometry g;
  w.geometry(g);
  for (const auto& t : w.tick_log()) {
    REQUIRE(std::fabs(t.v) <= IrRobotWorld::kMaxSpeed + eps);
    REQUIRE(std::fabs(t.omega) <= IrRobotWorld::kMaxTurn + eps);
    REQUIRE(std::fabs(t.omega - prev.omega) <= IrRobotWorld::kMaxTurnAccel * dt + eps);
    // Speeding up or slowing down within the limit, except when the bumper stops the robot.
    if (!t.contact) REQUIRE(std::fabs(t.v - prev.v) <= IrRobotWorld::kMaxAccel * dt + eps);
    const double moved = std::hypot(t.x - prev.x, t.y - prev.y);
    REQUIRE(moved <= IrRobotWorld::kMaxSpeed * dt + eps);
    const double turned = std::fabs(std::remainder(t.heading - prev.heading, 360.0));
    REQUIRE(turned <= IrRobotWorld::kMaxTurn * dt + 1e-9);
    REQUIRE(overlap(g, t.x, t.y) <= 0.0);
    prev = t;
  }
  return w.tick_log().size();
}

IrRobotWorld::Tick rest_of(const IrRobotWorld& w) {
  return IrRobotWorld::Tick{w.x(), w.y(), w.heading_deg(), 0.0, 0.0, false};
}

}  // namespace

TEST_CASE("ir-robot: cos_sin_deg agrees with libm and is exact at multiples of 90 degrees") {
  for (int k = -8; k <= 8; ++k) {
    double c, s;
    cos_sin_deg(90.0 * k, c, s);
    CHECK(std::fabs(c) + std::fabs(s) == 1.0);
  }
  double worst = 0;
  for (int i = -7200; i <= 7200; ++i) {
    const double deg = i * 0.137;
    double c, s;
    cos_sin_deg(deg, c, s);
    const double rad = deg * 3.14159265358979323846 / 180.0;
    worst = std::max({worst, std::fabs(c - std::cos(rad)), std::fabs(s - std::sin(rad))});
  }
  INFO("largest difference from libm " << worst);
  CHECK(worst < 1e-14);
}

TEST_CASE("ir-robot: speed and turn limits hold and no wall is entered at every tick") {
  // Random responses, listed or not, with and without noise and mask; every tick checked.
  for (const Params& params : {Params{}, Params{{"noise", "0.02"}}, Params{{"mask", "none"}, {"noise", "0.05"}},
                               Params{{"cell_size", "0.6"}, {"dt", "0.05"}}}) {
    INFO("params " << (params.empty() ? "" : params[0].first + "=" + params[0].second));
    IrRobotWorld w = latent_robot(3, params);
    Rng rng(11, 5);
    IrRobotWorld::Tick prev = rest_of(w);
    std::vector<std::uint32_t> legal;
    std::size_t ticks = 0;
    for (int i = 0; i < 400; ++i) {
      w.legal_responses(legal);
      const std::uint32_t r = i % 5 == 4 ? uniform_below(rng, 4) : uniform_among(rng, legal, 4);
      w.act(r);
      ticks += check_ticks(w, prev);
      REQUIRE(w.clearance() >= 0.0);
    }
    CHECK(ticks > 400 * 5);
  }
}

TEST_CASE("ir-robot: a response into a wall stops kStandoff short of it and perceives it") {
  IrRobotWorld w = latent_robot(1, {{"ir", "on"}});
  const int r0 = w.row(), c0 = w.col();
  std::vector<std::uint32_t> legal;
  w.legal_responses(legal);
  CHECK(legal == std::vector<std::uint32_t>{IrRobotWorld::kNorth, IrRobotWorld::kEast, IrRobotWorld::kWest});
  w.act(IrRobotWorld::kSouth);  // the start cell's south side is a wall
  CHECK(w.row() == r0);
  CHECK(w.col() == c0);
  CHECK(w.clearance() == Approx(IrRobotWorld::kStandoff).margin(0.005));
  CHECK(w.heading_deg() == 270.0);
  std::vector<std::uint32_t> obs;
  w.observe(obs);
  std::set<std::string> names;
  for (auto t : obs) names.insert(w.info().tokens[t]);
  CHECK(names.count("ir:S:near") == 1);
  CHECK(names.count("bump") == 0);  // stopped by what it saw, not by touching
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  w.counters(counters);
  CHECK(counters[1] == std::pair<std::string, std::uint64_t>{"bumps", 0});
}

TEST_CASE("ir-robot: the bump token is perceived exactly when the bumper touched or the behaviour was stuck") {
  // Under mask none, with 5 cm of IR noise, some responses into walls end on the bumper.
  IrRobotWorld w = latent_robot(5, {{"mask", "none"}, {"noise", "0.05"}});
  Rng rng(3, 3);
  std::vector<std::uint32_t> obs;
  std::uint64_t contacts = 0;
  for (int i = 0; i < 600; ++i) {
    w.act(uniform_below(rng, 4));
    bool contact = false;
    for (const auto& t : w.tick_log()) contact = contact || t.contact;
    w.observe(obs);
    const bool bump = std::find(obs.begin(), obs.end(), w.info().tokens.size() - 1) != obs.end();
    INFO("response " << i << " ticks " << w.tick_log().size() << " contact " << contact);
    REQUIRE(bump == (contact || w.tick_log().size() >= 300));
    contacts += contact;
  }
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  w.counters(counters);
  CHECK(counters[1].second == contacts);
  CHECK(contacts > 0);  // the noise of 5 cm does push the robot into walls
}

TEST_CASE("ir-robot: a straight corridor keeps the robot centred within 1 cm (noise 1 cm)") {
  WorldConfig c;
  c.params = {{"noise", "0.01"}};
  c.seed = 4;
  IrRobotWorld w(corridor(), c);
  const double line = w.centre_x(1);
  double worst = 0;
  for (int i = 0; i < 11; ++i) {
    w.act(IrRobotWorld::kNorth);
    for (const auto& t : w.tick_log()) worst = std::max(worst, std::fabs(t.x - line));
  }
  INFO("largest offset from the centre line " << worst << " m");
  CHECK(worst < 0.01);
  CHECK(w.done());
}

TEST_CASE("ir-robot: started 10 cm off the centre line, the robot is back within 1 cm in two cells") {
  WorldConfig c;
  c.seed = 4;
  IrRobotWorld w(corridor(), c);
  const double line = w.centre_x(1);
  w.place(line + 0.1, w.y(), 90.0);
  w.act(IrRobotWorld::kNorth);
  w.act(IrRobotWorld::kNorth);
  INFO("offset after two cells " << w.x() - line);
  CHECK(std::fabs(w.x() - line) < 0.01);
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    w.act(IrRobotWorld::kNorth);
    for (const auto& t : w.tick_log()) worst = std::max(worst, std::fabs(t.x - line));
  }
  CHECK(worst < 0.01);
}

TEST_CASE("ir-robot: each open response ends at the next cell's centre (1 mm; 5 mm with noise)") {
  for (const char* noise : {"0", "0.01"}) {
    const double tol = std::string(noise) == "0" ? 0.001 : 0.005;
    INFO("noise " << noise);
    IrRobotWorld w = latent_robot(9, {{"noise", noise}});
    Rng rng(2, 2);
    std::vector<std::uint32_t> legal;
    double worst = 0;
    for (int i = 0; i < 500; ++i) {
      w.legal_responses(legal);
      const std::uint32_t r = uniform_among(rng, legal, 4);
      static constexpr int kDr[] = {-1, 0, 1, 0}, kDc[] = {0, 1, 0, -1};
      const int tr = w.row() + kDr[r], tc = w.col() + kDc[r];
      REQUIRE(w.maze().is_open(tr, tc));  // the mask lists only open directions
      w.act(r);
      REQUIRE(w.row() == tr);
      REQUIRE(w.col() == tc);
      worst = std::max({worst, std::fabs(w.x() - w.centre_x(tc)), std::fabs(w.y() - w.centre_y(tr))});
    }
    INFO("largest distance from a cell centre " << worst << " m");
    CHECK(worst < tol);
  }
}

TEST_CASE("ir-robot: the IR mask at every cell centre is grid-maze's wall mask") {
  // grid-maze's mask walls (grid_maze.hpp): the directions whose neighbouring cell is open.
  IrRobotWorld w = latent_robot();
  const IrRobotWorld::Maze& m = w.maze();
  std::vector<std::uint32_t> a, b;
  for (const auto& [r, c] : m.open_cells) {
    for (double h : {0.0, 90.0, 180.0, 270.0}) {
      w.place(w.centre_x(c), w.centre_y(r), h);
      w.legal_responses(a);
      b.clear();
      static constexpr int kDr[] = {-1, 0, 1, 0}, kDc[] = {0, 1, 0, -1};
      for (std::uint32_t d = 0; d < 4; ++d)
        if (m.is_open(r + kDr[d], c + kDc[d])) b.push_back(d);
      INFO("cell " << r << "," << c << " heading " << h);
      REQUIRE(a == b);
    }
  }
}

TEST_CASE("ir-robot: tokens, place on and off, and the end token") {
  // The grid-maze plugin's own token table, loaded as the host loads it.
  const auto grid = test::latent_source()->create(1);
  const std::size_t cells = grid->info().tokens.size();
  IrRobotWorld on = latent_robot();  // place on, ir off: the locations and bump
  REQUIRE(on.info().tokens.size() == cells + 1);
  CHECK(on.info().tokens.back() == "bump");
  IrRobotWorld both = latent_robot(1, {{"ir", "on"}});
  const auto& t = both.info().tokens;
  REQUIRE(std::set<std::string>(t.begin(), t.end()).size() == t.size());
  REQUIRE(t.size() == cells + 12 + 1);
  for (std::size_t i = 0; i < cells; ++i) {
    REQUIRE(t[i] == grid->info().tokens[i]);
    REQUIRE(on.info().tokens[i] == grid->info().tokens[i]);
  }
  CHECK(t[both.info().end_token] == "loc:1,5");
  CHECK(on.info().end_token == both.info().end_token);
  std::vector<std::uint32_t> obs;
  on.observe(obs);
  REQUIRE(obs.size() == 1);
  CHECK(on.info().tokens[obs[0]] == "loc:10,5");  // the start, as grid-maze reports it
  both.observe(obs);
  CHECK(obs.size() == 5);
  IrRobotWorld off = latent_robot(1, {{"place", "off"}});
  const auto& u = off.info().tokens;
  CHECK(u.size() == 12 + 2);
  CHECK(u[off.info().end_token] == "end");
  for (const auto& name : u) CHECK(name.rfind("loc:", 0) == std::string::npos);
  // The end token is perceived on the end cell and nowhere else.
  for (const auto& [r, c] : off.maze().open_cells) {
    off.place(off.centre_x(c), off.centre_y(r), 90.0);
    off.observe(obs);
    const bool end = std::find(obs.begin(), obs.end(), off.info().end_token) != obs.end();
    CHECK(end == (r == off.maze().end_row && c == off.maze().end_col));
    CHECK(end == off.done());
    CHECK(obs.size() == 4 + (end ? 1 : 0));
  }
}

TEST_CASE("ir-robot: a file that says perception: walls has no place tokens unless place=on") {
  const auto has_loc = [](const IrRobotWorld& w) {
    const auto& t = w.info().tokens;
    return std::any_of(t.begin(), t.end(), [](const std::string& n) { return n.rfind("loc:", 0) == 0; });
  };
  const auto robot = [](const std::string& header, Params params) {
    WorldConfig c;
    c.params = std::move(params);
    return IrRobotWorld(IrRobotWorld::parse_maze("name: m\n" + header + "#####\n#S.G#\n#####\n", "m.maze"), c);
  };
  CHECK(has_loc(robot("", {})));
  CHECK(has_loc(robot("perception: place\n", {})));
  const IrRobotWorld walls = robot("perception: walls\n", {});
  CHECK_FALSE(has_loc(walls));
  // What place=off gives: the IR sectors, bump and end, the end token being `end`.
  CHECK(walls.info().tokens == robot("", {{"place", "off"}}).info().tokens);
  CHECK(walls.info().tokens[walls.info().end_token] == "end");
  // The parameter overrides the file either way.
  CHECK(has_loc(robot("perception: walls\n", {{"place", "on"}})));
  CHECK_FALSE(has_loc(robot("perception: walls\n", {{"place", "off"}})));
  CHECK(robot("perception: walls\n", {{"place", "on"}}).info().tokens == robot("", {}).info().tokens);
  // The shipped aliased maze, as the host would open it.
  WorldConfig c;
  c.world_file = (test::source_dir() / "worlds" / "aliased-corridors.maze").string();
  CHECK_FALSE(has_loc(IrRobotWorld(c)));
}

TEST_CASE("ir-robot: bad parameters are refused with one line naming them") {
  const auto refused = [](Params p, const std::string& what) {
    try {
      (void)latent_robot(1, std::move(p));
      FAIL("accepted");
    } catch (const WorldError& e) {
      CHECK(std::string(e.what()) == what);
    }
  };
  refused({{"cell_size", "2"}}, "ir-robot: parameter cell_size: 2 is outside [0.6, 1.5] m");
  refused({{"cell_size", "x"}}, "ir-robot: parameter cell_size: 'x' is not a number");
  refused({{"dt", "0.0005"}}, "ir-robot: parameter dt: 0.0005 is outside [0.01, 0.2] s");
  refused({{"dt", "0.0125"}}, "ir-robot: parameter dt: 0.0125 is not a whole number of milliseconds");
  refused({{"noise", "-1"}}, "ir-robot: parameter noise: -1 is outside [0, 0.05] m");
  refused({{"place", "yes"}}, "ir-robot: parameter place: 'yes' is not on or off");
  refused({{"mask", "ir"}}, "ir-robot: parameter mask: 'ir' is not walls or none");
  refused({{"dt", "0.1"}, {"dt", "0.1"}}, "ir-robot: parameter 'dt' given twice");
  refused({{"speed", "1"}}, "ir-robot: unknown parameter 'speed'");
  refused({{"place", "off"}, {"ir", "off"}},
          "ir-robot: parameters place=off and ir=off leave the robot nothing to perceive of where it is");
}

TEST_CASE("ir-robot: geometry, poses per tick and the time counter") {
  IrRobotWorld w = latent_robot(1, {{"cell_size", "0.8"}, {"dt", "0.04"}});
  Geometry g;
  w.geometry(g);
  CHECK(g.width == Approx(10 * 0.8));
  CHECK(g.height == Approx(12 * 0.8));
  CHECK(g.robot_radius == 0.225);
  double wall_area = 0;
  for (const Box& b : g.walls) wall_area += (b.x1 - b.x0) * (b.y1 - b.y0);
  CHECK(wall_area == Approx((120 - 33) * 0.8 * 0.8));
  std::vector<Pose> poses;
  w.poses(poses);
  REQUIRE(poses.size() == 1);
  CHECK(poses[0].t == 0.0);
  CHECK(poses[0].heading == Approx(3.14159265358979 / 2));
  double last_t = 0;
  for (int i = 0; i < 3; ++i) {
    const std::uint64_t before = w.ticks();
    w.act(IrRobotWorld::kNorth);
    w.poses(poses);
    REQUIRE(poses.size() == w.ticks() - before);
    for (const Pose& p : poses) {
      CHECK(p.t == Approx(last_t + 0.04));
      last_t = p.t;
      CHECK((p.x >= 0 && p.x <= g.width && p.y >= 0 && p.y <= g.height));
    }
    CHECK(poses.back().x == w.x());
    CHECK(poses.back().y == w.y());
  }
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  w.counters(counters);
  REQUIRE(counters.size() == 3);
  CHECK(counters[0].first == "time_ms");
  CHECK(counters[0].second == w.ticks() * 40);
  // One cell of 0.8 m: turn none, accelerate and brake: at least 0.8 / 0.61 s each.
  CHECK(counters[0].second > 3 * 1311);
}

TEST_CASE("ir-robot: save/load round trip, and bad bytes leave the state unchanged") {
  IrRobotWorld a = latent_robot(21, {{"noise", "0.02"}});
  Rng rng(8, 8);
  std::vector<std::uint32_t> legal;
  for (int i = 0; i < 37; ++i) {
    a.legal_responses(legal);
    a.act(uniform_among(rng, legal, 4));
  }
  const auto bytes = a.save();
  REQUIRE(bytes.size() == IrRobotWorld::kSavedSize);
  IrRobotWorld b = latent_robot(99, {{"noise", "0.02"}});
  b.act(0);
  b.load(bytes);
  CHECK(b.state_hash() == a.state_hash());
  CHECK(b.save() == bytes);
  std::vector<Pose> pa, pb;
  b.poses(pb);
  REQUIRE(pb.size() == 1);
  CHECK(pb[0].x == a.x());
  for (int i = 0; i < 50; ++i) {
    a.legal_responses(legal);
    const std::uint32_t r = uniform_among(rng, legal, 4);
    a.act(r);
    b.act(r);
    REQUIRE(a.state_hash() == b.state_hash());
  }
  // A robot inside a wall (x = 0.1 m: the west wall column) is refused.
  auto bad = a.save();
  const double x = 0.1;
  std::memcpy(&bad[4 + 16], &x, 8);
  const std::uint64_t h = a.state_hash();
  CHECK_THROWS_AS(a.load(bad), WorldError);
  CHECK(a.state_hash() == h);
  bad = a.save();
  bad[4 + 16 + 40 + 24] = 2;  // the bump flag
  CHECK_THROWS_AS(a.load(bad), WorldError);
  CHECK(a.state_hash() == h);
}

TEST_CASE("ir-robot: a fixed seed and response sequence gives a pinned state hash") {
  // Any change to the kinematics, the controller, the sensing or the noise draws changes this
  // hash: such a change must be deliberate, and change the pinned values with it.
  IrRobotWorld w = latent_robot(2026, {{"noise", "0.01"}});
  const char* seq = "NNNEEWWNNNNNNWWWWSSSSSSENNNNNNEEEEEEEESNNNNNN";
  for (const char* p = seq; *p; ++p) {
    const std::string_view names = "NESW";
    w.act(static_cast<std::uint32_t>(names.find(*p)));
  }
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  w.counters(counters);
  INFO("hash " << w.state_hash() << " time_ms " << counters[0].second << " bumps " << counters[1].second);
  CHECK(counters[0].second == 117200);
  CHECK(w.state_hash() == 9954449429929032911ull);
}

TEST_CASE("ir-robot: srse-robot(7) documents every parameter, token family and counter") {
  std::ifstream in(test::source_dir() / "man" / "srse-robot.7");
  REQUIRE(in);
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& p : IrRobotWorld::parameters().params()) {
    if (!(p.where & srse::ParamInfo::kParam)) continue;  // the file's perception: line, srse-maze(5)
    INFO("parameter " << p.name);
    const std::string& k = p.name;
    CHECK((page.find("\n.BI " + k + "=") != std::string::npos || page.find("\n.BR " + k + "=") != std::string::npos));
  }
  IrRobotWorld w = latent_robot(1, {{"ir", "on"}});
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  w.counters(counters);
  for (const auto& [name, value] : counters) {
    INFO("counter " << name);
    CHECK(page.find("\n.B " + name + "\n") != std::string::npos);
  }
  for (const char* token : {"\n.BI loc: row", "\n.BI ir: D", "\n.B bump\n", "\n.B end\n"}) {
    INFO("token " << token);
    CHECK(page.find(token) != std::string::npos);
  }
}
