// tests/test_world_calls.cpp — the host's checks of geometry() and poses() (ABI 5,
// run/world_calls.hpp): each rule of the contract refused by itself with its one-line reason,
// and the metric test plugin's poses read through them as srse run --trajectory reads them;
// render(), save() and load() through the same checks.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "run/plugin_loader.hpp"
#include "run/world_calls.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

// A world that reports whatever geometry and poses the test gives it.
class Scripted final : public World {
 public:
  Geometry geometry_;
  std::vector<Pose> poses_;
  bool throws = false;
  enum class Render { kFine, kThrows, kTwoRobots, kNewCanvas } render_ = Render::kFine;
  bool load_throws_int = false;

  Scripted() {
    info_.name = "scripted";
    info_.tokens = {"a"};
    info_.responses = {{"R", 1.0}};
  }
  const WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t) override {}
  void observe(std::vector<std::uint32_t>& t) const override { t = {0}; }
  void act(std::uint32_t) override {}
  void legal_responses(std::vector<std::uint32_t>& r) const override { r = {0}; }
  bool done() const override { return false; }
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& c) const override { c.clear(); }
  std::vector<std::uint8_t> save() const override { return {}; }
  void load(const std::vector<std::uint8_t>& b) override {
    if (load_throws_int) throw 7;
    if (!b.empty()) throw WorldError("not a state of this world");
  }
  std::uint64_t state_hash() const override { return 0; }
  void render(Canvas& c, const Overlay&) const override {
    if (render_ == Render::kThrows) throw std::out_of_range("vector::at");
    if (render_ == Render::kNewCanvas) c = Canvas(c.width() + 1, c.height());
    c.put(0, 0, '@', CellStyle::kRobot);
    if (render_ == Render::kTwoRobots) c.put(2, 0, '@', CellStyle::kRobot);
  }
  void geometry(Geometry& g) const override {
    if (throws) throw WorldError("no map today");
    g = geometry_;
  }
  void poses(std::vector<Pose>& p) const override { p = poses_; }

 private:
  WorldInfo info_;
};

Geometry map(double w, double h, std::vector<Box> walls = {}) {
  Geometry g;
  g.width = w, g.height = h, g.robot_radius = 0.2, g.walls = std::move(walls);
  return g;
}

}  // namespace

TEST_CASE("geometry_problem: every rule of the contract by itself") {
  CHECK(geometry_problem(Geometry{}) == "");
  CHECK(geometry_problem(map(4, 2, {{0, 0, 4, 0.1}, {1, 1, 2, 2}})) == "");
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(geometry_problem(map(inf, 2)) == "a width, height or robot_radius is not finite");
  CHECK(geometry_problem(map(std::nan(""), 2)) == "a width, height or robot_radius is not finite");
  CHECK(geometry_problem(map(-1, 2)) == "width -1, height 2, robot_radius 0.2 (none may be negative)");
  Geometry r = map(4, 2);
  r.robot_radius = -0.1;
  CHECK(geometry_problem(r) == "width 4, height 2, robot_radius -0.1 (none may be negative)");
  CHECK(geometry_problem(map(4, 0)) == "width 4 but height 0 (a map has both or neither)");
  Geometry flat;
  flat.walls = {{0, 0, 1, 1}};
  CHECK(geometry_problem(flat).find("no extent but a robot_radius or walls") == 0);
  CHECK(geometry_problem(map(4, 2, {{1, 0, 1, 1}})) ==
        "wall 0 (1,0)-(1,1) is empty or inverted (x0 < x1 and y0 < y1)");
  CHECK(geometry_problem(map(4, 2, {{0, 0, 1, 1}, {0, 1.5, 1, 1}})) ==
        "wall 1 (0,1.5)-(1,1) is empty or inverted (x0 < x1 and y0 < y1)");
  CHECK(geometry_problem(map(4, 2, {{3, 0, 4.5, 1}})) == "wall 0 (3,0)-(4.5,1) lies outside the extent 4 x 2");
  CHECK(geometry_problem(map(4, 2, {{-0.5, 0, 1, 1}})) == "wall 0 (-0.5,0)-(1,1) lies outside the extent 4 x 2");
  CHECK(geometry_problem(map(4, 2, {{0, 0, 1, inf}})) == "wall 0 (0,0)-(1,inf) is not finite");
}

TEST_CASE("pose_problem: finite, not before the pose before it, inside the extent") {
  const Geometry g = map(4, 2);
  CHECK(pose_problem({0, 0, 0, 0}, g, std::nullopt) == "");
  CHECK(pose_problem({1.5, 4, 2, -3}, g, 1.5) == "");  // the corner, the same t as before
  CHECK(pose_problem({1, 4.01, 1, 0}, g, std::nullopt) == "pose t=1 (4.01,1) heading 0 lies outside the extent 4 x 2");
  CHECK(pose_problem({1, 1, -0.01, 0}, g, std::nullopt) == "pose t=1 (1,-0.01) heading 0 lies outside the extent 4 x 2");
  CHECK(pose_problem({1, 1, 1, 0}, g, 1.25) ==
        "pose t=1 (1,1) heading 0 is earlier than the pose before it, t=1.25 (t never decreases within a trial)");
  CHECK(pose_problem({-0.1, 1, 1, 0}, g, std::nullopt) == "pose t=-0.1 (1,1) heading 0 has a negative time");
  CHECK(pose_problem({1, 1, 1, std::nan("")}, g, std::nullopt) == "pose t=1 (1,1) heading nan is not finite");
}

TEST_CASE("WorldCalls: geometry() and poses() through the checks, one line naming the plugin and step") {
  Scripted w;
  WorldCalls calls(w);
  CHECK(calls.geometry(3).width == 0);
  w.geometry_ = map(4, 2, {{2, 1, 1, 2}});
  CHECK_THROWS_WITH(calls.geometry(7), "plugin scripted: agent step 7: geometry(): wall 0 (2,1)-(1,2) is empty or "
                                       "inverted (x0 < x1 and y0 < y1)");
  w.throws = true;
  CHECK_THROWS_WITH(calls.geometry(7), "plugin scripted: agent step 7: geometry(): no map today");
  w.throws = false;

  std::vector<Pose> got;
  std::optional<double> last;
  // Without metric geometry: no poses, and any pose is refused.
  calls.poses(got, Geometry{}, last, 1);
  CHECK(got.empty());
  w.poses_ = {{0, 0, 0, 0}};
  CHECK_THROWS_WITH(calls.poses(got, Geometry{}, last, 1),
                    "plugin scripted: agent step 1: poses() reported 1 pose(s), but the world has no metric "
                    "geometry (it clears them)");
  // With it: at least one, each checked, the last t carried from call to call.
  const Geometry g = map(4, 2);
  w.poses_.clear();
  CHECK_THROWS_WITH(calls.poses(got, g, last, 2), Catch::Contains("poses() reported no pose after reset() or act()"));
  w.poses_ = {{0, 1, 1, 0}, {0.5, 1.5, 1, 0}};
  calls.poses(got, g, last, 2);
  CHECK(got.size() == 2);
  REQUIRE(last.has_value());
  CHECK(*last == 0.5);
  w.poses_ = {{0.4, 1.5, 1, 0}};  // earlier than the last pose of the call before
  CHECK_THROWS_WITH(calls.poses(got, g, last, 3), Catch::Contains("agent step 3: poses(): pose t=0.4 (1.5,1) heading 0 "
                                                                   "is earlier than the pose before it, t=0.5"));
  last.reset();  // a new trial: t starts again
  calls.poses(got, g, last, 4);
  CHECK(*last == 0.4);
}

TEST_CASE("WorldCalls: render() and load() through the checks, one line naming the plugin and step") {
  Scripted w;
  WorldCalls calls(w);
  Canvas c(8, 2);
  calls.render(c, {}, 4);
  CHECK(c.at(0, 0).style == CellStyle::kRobot);
  Canvas tiny(0, 0);
  calls.render(tiny, {}, 4);  // a canvas too small for the robot: none drawn is no fault
  w.render_ = Scripted::Render::kThrows;
  CHECK_THROWS_MATCHES(calls.render(c, {}, 5), PluginError,
                       Catch::Matchers::Message("plugin scripted: agent step 5: render(): vector::at"));
  w.render_ = Scripted::Render::kTwoRobots;
  CHECK_THROWS_MATCHES(calls.render(c, {}, 6), PluginError,
                       Catch::Matchers::Message("plugin scripted: agent step 6: render() drew 2 cells in the style "
                                                "CellStyle::kRobot (a world draws the robot once)"));
  w.render_ = Scripted::Render::kNewCanvas;
  CHECK_THROWS_MATCHES(calls.render(c, {}, 7), PluginError,
                       Catch::Matchers::Message("plugin scripted: agent step 7: render() replaced the canvas of 8 x 2 "
                                                "with one of 9 x 2 (a world draws into the canvas it is given)"));
  // load(): the world's refusal of the bytes stays a WorldError (the caller names the file); any
  // other throw is the plugin's fault.
  calls.load({}, 8);
  CHECK_THROWS_MATCHES(calls.load({1}, 8), WorldError, Catch::Matchers::Message("not a state of this world"));
  w.load_throws_int = true;
  CHECK_THROWS_MATCHES(calls.load({}, 9), PluginError,
                       Catch::Matchers::Message("plugin scripted: agent step 9: load(): threw an unknown exception"));
  CHECK(calls.save(9).empty());
}

TEST_CASE("WorldCalls: the metric test plugin's poses, one per tick, through the checks") {
  const auto source = WorldSource::open((test::source_dir() / "tests" / "metric-4.world").string(),
                                        std::string(SRSE_TEST_PLUGIN_DIR) + "/metric.so");
  const auto world = source->create(1, {});
  WorldCalls calls(*world);
  const Geometry g = calls.geometry(0);
  CHECK(g.width == Approx(4.2));
  CHECK(g.walls.size() == 4);
  std::vector<Pose> poses;
  std::optional<double> last;
  calls.reset(1, 0);
  calls.poses(poses, g, last, 0);
  REQUIRE(poses.size() == 1);
  CHECK(poses[0].x == Approx(0.6));
  calls.act(0, 1);  // east: 5 ticks to c1, 0.1 s apart
  calls.poses(poses, g, last, 1);
  REQUIRE(poses.size() == 5);
  CHECK(poses.back().x == Approx(1.6));
  CHECK(poses.back().t == Approx(0.5));
  calls.act(1, 2);  // west: a turn, then 5 ticks back to c0
  calls.poses(poses, g, last, 2);
  REQUIRE(poses.size() == 6);
  CHECK(poses.front().heading == Approx(3.14159265));
  CHECK(poses.back().x == Approx(0.6));
  calls.act(1, 3);  // west again: the wall, one tick, a bump
  calls.poses(poses, g, last, 3);
  CHECK(poses.size() == 1);
  CHECK(calls.counter("bumps", 3) == std::optional<std::uint64_t>(1));
  CHECK(calls.counter("time_ms", 3) == std::optional<std::uint64_t>(1200));
}
