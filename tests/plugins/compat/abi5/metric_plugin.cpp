// A world plugin with metric geometry (World::geometry() and poses(), ABI 5), for the host side
// of trajectories and simulated seconds until the ir-robot world exists (tests/test_trajectory.sh,
// tests/test_experiment.cpp, tests/test_check_plugin.sh).
//
// A corridor of `cells: N` cells of 1 m (2..50), in a box of walls 0.1 m thick, N + 0.2 m by
// 1.2 m; the robot, a disc of radius 0.2 m, starts at the centre of c0 facing east, and the end
// is the last cell. Responses E (east) and W (west), cost 1, always available: the robot first
// turns to face that way (one tick, if it faced the other way), then drives 1 m in 5 ticks of
// 0.2 m to the next cell's centre; with no cell there it bumps the wall (one tick, no move). A
// tick is 100 simulated ms. counters(): {"time_ms", simulated ms since reset()}, {"bumps",
// bumps this trial}. poses(): one per tick of the last act(), or the one current pose after
// reset() or load().
//
//   ##########
//   #@ .  . G#    cells: 3 (c0 .. c2, '@' the robot at c0)
//   ##########
#include <array>
#include <charconv>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "srse/types.hpp"
#include "srse/world.hpp"
#include "srse/world_file.hpp"
#include "saved_text.hpp"

namespace {

constexpr std::uint32_t kEast = 0, kWest = 1;
constexpr double kWall = 0.1, kRadius = 0.2, kStride = 0.2, kPi = 3.141592653589793;
constexpr int kTicksPerCell = 5;
constexpr std::uint64_t kTickMs = 100;

class Metric final : public srse::World {
 public:
  explicit Metric(const srse::WorldConfig& config) {
    for (const auto& [key, value] : config.params)
      throw srse::WorldError("metric: unknown parameter '" + key + "'");
    std::ifstream in(config.world_file, std::ios::binary);
    if (!in) throw srse::WorldError("metric: " + config.world_file + ": cannot open");
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    srse::WorldFileReader file(text, config.world_file, {"plugin", "cells"});
    while (file.next_header() != nullptr) {
    }
    const srse::HeaderLine* h = file.find("cells");
    if (h == nullptr) file.fail(1, 1, "missing 'cells' header");
    const char* end = h->value.data() + h->value.size();
    if (std::from_chars(h->value.data(), end, cells_).ptr != end || cells_ < 2 || cells_ > 50)
      file.fail_value(*h, "'" + h->value + "' is not a number in 2..50");
    info_.name = "metric";
    info_.version = srse_world_version;
    info_.world_name = "metric-" + std::to_string(cells_);
    for (std::uint32_t i = 0; i < cells_; ++i) info_.tokens.push_back("c" + std::to_string(i));
    info_.responses = {{"E", 1.0}, {"W", 1.0}};
    info_.end_token = cells_ - 1;
    geometry_.width = cells_ + 2 * kWall;
    geometry_.height = 1 + 2 * kWall;
    geometry_.robot_radius = kRadius;
    const double w = geometry_.width, h2 = geometry_.height;
    geometry_.walls = {{0, 0, w, kWall}, {0, h2 - kWall, w, h2}, {0, kWall, kWall, h2 - kWall},
                       {w - kWall, kWall, w, h2 - kWall}};
    poses_ = {pose(0)};
  }

  const srse::WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t) override {
    cell_ = 0, west_ = 0, time_ms_ = 0, bumps_ = 0;
    poses_ = {pose(0)};
  }
  void observe(std::vector<std::uint32_t>& tokens) const override { tokens.assign(1, cell_); }
  void act(std::uint32_t r) override {
    if (r >= info_.responses.size()) throw srse::WorldError("metric: no response " + std::to_string(r));
    poses_.clear();
    const std::uint32_t west = r == kWest ? 1 : 0;
    if (west != west_) {  // turn on the spot
      west_ = west;
      tick(0);
    }
    if (west_ == 0 ? cell_ + 1 >= cells_ : cell_ == 0) {  // the wall: bump, no move
      ++bumps_;
      tick(0);
      return;
    }
    for (int k = 1; k < kTicksPerCell; ++k) tick(west_ == 0 ? k : -k);
    cell_ = west_ == 0 ? cell_ + 1 : cell_ - 1;
    tick(0);
  }
  void legal_responses(std::vector<std::uint32_t>& responses) const override { responses = {kEast, kWest}; }
  bool done() const override { return cell_ + 1 == cells_; }
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& c) const override {
    c = {{"time_ms", time_ms_}, {"bumps", bumps_}};
  }
  void geometry(srse::Geometry& g) const override { g = geometry_; }
  void poses(std::vector<srse::Pose>& p) const override { p = poses_; }
  // Saved as text (saved_text.hpp), "metric CELL WEST TIME-MS BUMPS.".
  std::vector<std::uint8_t> save() const override { return srse_test::saved_text("metric", fields()); }
  void load(const std::vector<std::uint8_t>& b) override {
    std::array<std::uint64_t, 4> f{};
    if (!srse_test::load_saved_text("metric", b, f))
      throw srse::WorldError("metric: saved state: not 'metric CELL WEST TIME-MS BUMPS.'");
    if (f[0] >= cells_ || f[1] > 1 || f[2] > (std::uint64_t{1} << 50))
      throw srse::WorldError("metric: saved state: out of range");
    cell_ = static_cast<std::uint32_t>(f[0]), west_ = static_cast<std::uint32_t>(f[1]);
    time_ms_ = f[2], bumps_ = f[3];
    poses_ = {pose(0)};
  }
  std::uint64_t state_hash() const override {
    srse::StateHasher h;
    for (const std::uint64_t v : fields()) h.u64(v);
    return h.value();
  }
  // Row 1 the cells ('G' the end, '@' the robot), in a box of '#'.
  void render(srse::Canvas& c, const srse::Overlay&) const override {
    const int n = static_cast<int>(cells_);
    for (int x = 0; x < n + 2; ++x) {
      c.put(x, 0, '#', srse::CellStyle::kWall);
      c.put(x, 2, '#', srse::CellStyle::kWall);
    }
    c.put(0, 1, '#', srse::CellStyle::kWall);
    c.put(n + 1, 1, '#', srse::CellStyle::kWall);
    for (int i = 0; i < n; ++i)
      c.put(i + 1, 1, i + 1 == n ? 'G' : '.', i + 1 == n ? srse::CellStyle::kEnd : srse::CellStyle::kOpen);
    c.put(static_cast<int>(cell_) + 1, 1, '@', srse::CellStyle::kRobot);
  }

 private:
  // The pose `k` strides east of the current cell's centre, now.
  srse::Pose pose(int k) const {
    srse::Pose p;
    p.t = double(time_ms_) / 1000.0;
    p.x = kWall + 0.5 + double(cell_) + kStride * k;
    p.y = kWall + 0.5;
    p.heading = west_ != 0 ? kPi : 0.0;
    return p;
  }
  // One tick of 100 ms, ending `k` strides east of the current cell's centre.
  void tick(int k) {
    time_ms_ += kTickMs;
    poses_.push_back(pose(k));
  }
  std::array<std::uint64_t, 4> fields() const { return {cell_, west_, time_ms_, bumps_}; }

  srse::WorldInfo info_;
  srse::Geometry geometry_;
  std::uint32_t cells_ = 2;
  std::uint32_t cell_ = 0, west_ = 0;
  std::uint64_t time_ms_ = 0, bumps_ = 0;
  std::vector<srse::Pose> poses_;  // since the last reset(), act() or load(); not state
};

std::unique_ptr<srse::World> create_metric(const srse::WorldConfig& config) {
  return std::make_unique<Metric>(config);
}

}  // namespace

SRSE_WORLD_PLUGIN(create_metric, "0.0.1")
