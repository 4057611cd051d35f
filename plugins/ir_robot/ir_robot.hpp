// ir_robot/ir_robot.hpp — the ir-robot world plugin (plugin name "ir-robot"), srse-robot(7).
//
// A Nomad 200-like robot in the maze of a `.maze` file (read with the SDK's srse/grid_file.hpp, as
// grid-maze reads it; srse-maze(5)):
// the '#' cells are walls, squares of `cell_size` metres. The robot is a disc of radius 0.225 m
// with a synchro-drive (it translates along its heading and turns in place; translation
// <= 0.61 m/s, rotation <= 60 deg/s, accelerations <= 0.5 m/s^2 and 120 deg/s^2), 16 infrared
// range sensors every 22.5 degrees around its turret (range 0.6 m from the disc's edge,
// optionally with seeded uniform noise) and a bumper ring. Time advances in fixed ticks of `dt`.
//
// Each response (N, E, S, W) is a compound behaviour run to its end within one act(): turn in
// place to the heading, then translate towards the centre of the neighbouring cell in that
// direction, steering to the corridor's centre line (from the side IR readings where both sides
// see a wall, else from odometry), slowing for what the front IR reads, and stopping at the
// centre — or earlier, kStandoff short of a wall the front sensor sees, or on a bump. A
// behaviour that has not ended after kMaxResponseSeconds is stuck: it stops and reports a bump.
//
// Tokens (indices in this order): `loc:r,c` per open cell (as grid-maze; place=on only), then
// `ir:D:near|far|none` for D in N E S W (the sensor pointing nearest to D), then `bump`, then
// (place=off only) `end`, perceived on the end cell. See srse-robot(7) for the thresholds.
// place defaults to on, or to off for a file whose header says `perception: walls`.
//
// Parameters (parameters(), srse/params.hpp; srse-robot(7) PARAMETERS): cell_size, dt, noise,
// place, ir and mask (also the file's `mask:` line, else walls); the file's `perception:` line
// is read too. True state (srse::TrueState), offered without noise only: the key is the pose and
// the bump flag (x, y, heading, v, omega as bit patterns; the IR readings follow from them), not
// the counts; no routes. With noise the readings are drawn from the world's stream, so no key of
// the state can say what the robot perceives, and the world offers none.
//
// Exact reproducibility: the loop uses only + - * / and sqrt. The heading is kept in degrees;
// its unit vector comes from a Taylor polynomial on the angle reduced to [-45, 45] degrees, and
// the sensors' directions from constants built with sqrt alone (k * 22.5 degrees).
//
// Saved state (little-endian, kSavedSize bytes): "IRB1"; u64 rng state, u64 rng increment;
// f64 x, y, heading (deg), v (m/s), omega (deg/s); u64 ticks, u64 bumps, u64 responses;
// u8 bump flag; 16 x f64 IR readings (metres, kRange meaning nothing in range).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <srse/grid_file.hpp>
#include <srse/params.hpp>
#include <srse/rng.hpp>
#include <srse/types.hpp>
#include <srse/world.hpp>

namespace srse {

class IrRobotWorld : public World, public TrueState {
 public:
  static constexpr const char* kPluginName = "ir-robot";
  static constexpr std::uint32_t kNorth = 0, kEast = 1, kSouth = 2, kWest = 3;
  static constexpr int kSensors = 16;
  /// Every parameter (WorldConfig::params and the file's header keys), as srse-robot(7) lists them.
  static const ParamSpec& parameters();
  /// A `.maze` file as ir-robot reads it: the grid, and the values its header lines set.
  struct Maze : GridFile {
    ParamValues values;  ///< of parameters()
  };
  /// Parses the text of a `.maze` file (WorldError `file:line:col: reason`).
  static Maze parse_maze(std::string_view text, const std::string& filename);
  // The Nomad 200-like base (srse-robot(7), MODEL).
  static constexpr double kRadius = 0.225;         ///< m
  static constexpr double kMaxSpeed = 0.61;        ///< m/s
  static constexpr double kMaxAccel = 0.5;         ///< m/s^2
  static constexpr double kMaxTurn = 60.0;         ///< deg/s
  static constexpr double kMaxTurnAccel = 120.0;   ///< deg/s^2
  static constexpr double kRange = 0.6;            ///< m, from the disc's edge
  static constexpr double kStandoff = 0.05;        ///< m: where a wall ahead stops the robot
  static constexpr double kMaxResponseSeconds = 30.0;
  static constexpr std::size_t kSavedSize = 4 + 8 * 2 + 8 * 5 + 8 * 3 + 1 + 8 * kSensors;

  /// One integration tick, for the kinematics tests: the state after it.
  struct Tick {
    double x, y, heading, v, omega;
    bool contact;  ///< the bumper touched a wall in this tick (the move was cut short)
  };

  explicit IrRobotWorld(const WorldConfig& config);
  IrRobotWorld(Maze maze, const WorldConfig& config);

  const WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t seed) override;
  void observe(std::vector<std::uint32_t>& tokens) const override;
  void act(std::uint32_t response) override;
  bool done() const override;
  void legal_responses(std::vector<std::uint32_t>& responses) const override;
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& counters) const override;
  std::vector<std::uint8_t> save() const override;
  void load(const std::vector<std::uint8_t>& bytes) override;
  std::uint64_t state_hash() const override;
  void render(Canvas& canvas, const Overlay& overlay) const override;
  void geometry(Geometry& geometry) const override { geometry = geometry_; }
  void poses(std::vector<Pose>& poses) const override { poses = poses_; }
  /// TrueState only without noise: with it, what the robot perceives is drawn from the world's
  /// stream, and no key of the pose can say what it perceives.
  void* capability(std::string_view name) override { return noise_ == 0.0 ? offer<TrueState>(this, name) : nullptr; }
  void key(std::vector<std::uint8_t>& key) const override;
  void route_names(std::vector<std::string>& names) const override { names.clear(); }
  std::uint32_t route() const override { return kNoRoute; }

  // For tests and the benchmark.
  const Maze& maze() const { return maze_; }
  double cell_size() const { return cell_; }
  double dt() const { return dt_; }
  double x() const { return x_; }
  double y() const { return y_; }
  double heading_deg() const { return heading_; }
  std::uint64_t ticks() const { return ticks_; }
  /// The cell (row, column) the robot's centre is in.
  int row() const;
  int col() const;
  /// The centre of cell (row, col) in metres.
  double centre_x(int col) const { return (col + 0.5) * cell_; }
  double centre_y(int row) const { return (maze_.rows - row - 0.5) * cell_; }
  /// Distance from the robot's centre to the nearest wall, minus the radius (>= 0 always).
  double clearance() const { return clearance_at(x_, y_); }
  double clearance_at(double x, double y) const;
  const std::array<double, kSensors>& readings() const { return readings_; }
  /// Every tick of the last act() (cleared by reset() and load()).
  const std::vector<Tick>& tick_log() const { return tick_log_; }
  /// Puts the robot at a pose at rest (tests); throws WorldError if the disc would overlap a wall.
  void place(double x, double y, double heading_deg);
  /// The open threshold: a sensor reading at least this reads its direction open.
  double open_threshold() const { return 0.5 * cell_ - kRadius + 0.25 * cell_; }

 private:
  double cast(int sensor);              // one reading, with noise drawn if noise_ > 0
  double cast_exact(double ox, double oy, double dx, double dy) const;
  void sense_all();
  // render()'s sensor panel, placed from the robot's cell (rx, ry) of the drawing.
  void render_panel(Canvas& canvas, const Overlay& overlay, int rx, int ry) const;
  bool wall(int row, int col) const { return !maze_.is_open(row, col); }
  void record_pose();
  void step_tick(double v_cmd, double omega_cmd);
  int sensor_towards(std::uint32_t direction) const;
  std::uint32_t sector_level(std::uint32_t direction) const;  // 0 near, 1 far, 2 none

  Maze maze_;
  WorldInfo info_;
  Geometry geometry_;
  std::vector<std::uint32_t> token_of_cell_;
  std::uint32_t ir_token0_ = 0, bump_token_ = 0, end_token_ = kNone;
  double cell_ = 1.0;
  std::uint32_t dt_ms_ = 100;
  double dt_ = 0.1;
  double noise_ = 0.0;
  bool place_ = true;
  bool ir_ = false;
  bool mask_ = true;
  // Mutable state (saved and hashed).
  Rng rng_;
  double x_ = 0, y_ = 0, heading_ = 0, v_ = 0, omega_ = 0;
  std::uint64_t ticks_ = 0, bumps_ = 0, responses_ = 0;
  bool bumped_ = false;
  std::array<double, kSensors> readings_{};
  // Not state: what the last reset/act/load produced.
  std::vector<Pose> poses_;
  std::vector<Tick> tick_log_;
};

/// cos and sin of an angle in degrees, from + - * / alone (exact at multiples of 90 degrees).
void cos_sin_deg(double degrees, double& c, double& s);

std::unique_ptr<World> create_ir_robot(const WorldConfig& config);

}  // namespace srse
