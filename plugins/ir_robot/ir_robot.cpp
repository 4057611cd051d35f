// ir_robot/ir_robot.cpp — the ir-robot world plugin. Behaviour is documented in ir_robot.hpp
// and srse-robot(7).
#include "ir_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <utility>

#include <srse/saved_bytes.hpp>

namespace srse {
namespace {

constexpr std::array<const char*, 4> kResponseNames = {"N", "E", "S", "W"};
constexpr std::array<const char*, 4> kSectorNames = {"N", "E", "S", "W"};
constexpr std::array<const char*, 3> kLevelNames = {"near", "far", "none"};
constexpr std::array<int, 4> kDeltaRow = {-1, 0, 1, 0};
constexpr std::array<int, 4> kDeltaCol = {0, 1, 0, -1};
constexpr std::array<double, 4> kHeadingOf = {90.0, 0.0, 270.0, 180.0};  // degrees, 0 east, ccw
constexpr std::array<double, 4> kAxisX = {0.0, 1.0, 0.0, -1.0};
constexpr std::array<double, 4> kAxisY = {1.0, 0.0, -1.0, 0.0};
constexpr double kDegToRad = 0.017453292519943295;  // pi / 180, the double nearest
constexpr double kSensorStep = 22.5;                // degrees between sensors
// The corridor-following controller (srse-robot(7), BEHAVIOURS).
constexpr double kLateralGain = 150.0;   // degrees of heading offset per metre off the line
constexpr double kMaxOffset = 30.0;      // degrees: the most the heading leaves the axis
constexpr double kHeadingGain = 2.5;     // deg/s of turn per degree of heading error
constexpr double kStopDistance = 1e-6;   // m: the target is reached
constexpr double kTurnDone = 1e-9;       // degrees (and deg/s): the turn is done
constexpr double kBrakeShare = 0.8;      // of kMaxAccel, planned for braking

[[noreturn]] void fail(const std::string& reason) {
  throw WorldError(std::string(IrRobotWorld::kPluginName) + ": " + reason);
}

double clamp_abs(double v, double limit) { return std::clamp(v, -limit, limit); }

// An angle in degrees brought into (-180, 180].
double wrap180(double a) {
  while (a > 180.0) a -= 360.0;
  while (a <= -180.0) a += 360.0;
  return a;
}
// ... and into [0, 360) (a tiny negative angle plus 360 rounds to 360, which is 0).
double wrap360(double a) {
  while (a >= 360.0) a -= 360.0;
  while (a < 0.0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

// cos and sin of k * 22.5 degrees, k = 0..15, built with sqrt alone: cos 22.5 = sqrt(2 + sqrt 2)
// / 2, sin 22.5 = sqrt(2 - sqrt 2) / 2, cos 45 = sqrt 2 / 2; the other quadrants by symmetry.
struct SensorDirections {
  std::array<double, IrRobotWorld::kSensors> c{}, s{};
  SensorDirections() {
    const double r2 = std::sqrt(2.0);
    const double c1 = std::sqrt(2.0 + r2) / 2.0, s1 = std::sqrt(2.0 - r2) / 2.0, h = r2 / 2.0;
    const std::array<double, 4> qc = {1.0, c1, h, s1}, qs = {0.0, s1, h, c1};
    for (int k = 0; k < IrRobotWorld::kSensors; ++k) {
      const int q = k / 4, i = k % 4;
      const double a = qc[static_cast<std::size_t>(i)], b = qs[static_cast<std::size_t>(i)];
      const double cs[4] = {a, -b, -a, b}, sn[4] = {b, a, -b, -a};
      c[static_cast<std::size_t>(k)] = cs[q];
      s[static_cast<std::size_t>(k)] = sn[q];
    }
  }
};
const SensorDirections& sensor_directions() {
  static const SensorDirections d;
  return d;
}

}  // namespace

void cos_sin_deg(double degrees, double& c, double& s) {
  // Reduce to r in [-45, 45] degrees and a quadrant q; then Taylor polynomials in Horner form,
  // whose error for |x| <= pi/4 is below 1e-17 (the x^17 and x^18 terms).
  const double q = std::floor(degrees / 90.0 + 0.5);
  const double r = (degrees - 90.0 * q) * kDegToRad;
  const double x2 = r * r;
  double sn = 1.0 / 1307674368000.0;                      // 1/15!
  sn = 1.0 / 6227020800.0 - x2 * sn;                      // 1/13!
  sn = 1.0 / 39916800.0 - x2 * sn;                        // 1/11!
  sn = 1.0 / 362880.0 - x2 * sn;                          // 1/9!
  sn = 1.0 / 5040.0 - x2 * sn;                            // 1/7!
  sn = 1.0 / 120.0 - x2 * sn;                             // 1/5!
  sn = 1.0 / 6.0 - x2 * sn;                               // 1/3!
  sn = r - r * x2 * sn;
  double cs = 1.0 / 20922789888000.0;                     // 1/16!
  cs = 1.0 / 87178291200.0 - x2 * cs;                     // 1/14!
  cs = 1.0 / 479001600.0 - x2 * cs;                       // 1/12!
  cs = 1.0 / 3628800.0 - x2 * cs;                         // 1/10!
  cs = 1.0 / 40320.0 - x2 * cs;                           // 1/8!
  cs = 1.0 / 720.0 - x2 * cs;                             // 1/6!
  cs = 1.0 / 24.0 - x2 * cs;                              // 1/4!
  cs = 0.5 - x2 * cs;                                     // 1/2!
  cs = 1.0 - x2 * cs;
  long quadrant = static_cast<long>(q) % 4;
  if (quadrant < 0) quadrant += 4;
  switch (quadrant) {
    case 0: c = cs, s = sn; break;
    case 1: c = -sn, s = cs; break;
    case 2: c = -cs, s = -sn; break;
    default: c = sn, s = -cs; break;
  }
}

const ParamSpec& IrRobotWorld::parameters() {
  static const ParamSpec spec(kPluginName, {
      real_param("cell_size", 0.6, 1.5, "m", "1", "the side of a maze cell"),
      real_param("dt", 0.01, 0.2, "s", "0.1", "the integration tick, a whole number of milliseconds"),
      real_param("noise", 0, 0.05, "m", "0", "the IR readings' uniform noise, drawn from the world's stream"),
      on_off_param("place", "", "place tokens loc:ROW,COL (default on, off for a file that says 'perception: walls')"),
      on_off_param("ir", "", "the IR sector tokens ir:D:near|far|none (default on exactly when place is off)"),
      choice_param("mask", {"walls", "none"}, "walls",
                   "the responses available: walls, the directions the IR reads open; none, all four",
                   ParamInfo::kBoth),
      choice_param("perception", {"place", "walls"}, "place",
                   "the file's 'perception:' line (srse-maze(5)): walls makes place off by default", ParamInfo::kHeader),
  });
  return spec;
}

IrRobotWorld::Maze IrRobotWorld::parse_maze(std::string_view text, const std::string& filename) {
  GridFormat format;
  format.plugins = {"grid-maze"};  // it reads grid-maze's files (srse-robot(7))
  format.routes = true;            // and their route labels and blocks, which it ignores
  format.blocks = true;
  Maze m;
  m.values = parameters().defaults();
  static_cast<GridFile&>(m) = parse_grid_file(text, filename, format, parameters(), m.values);
  return m;
}

IrRobotWorld::IrRobotWorld(const WorldConfig& config)
    : IrRobotWorld(parse_maze(read_world_text(config.world_file), config.world_file), config) {}

IrRobotWorld::IrRobotWorld(Maze maze, const WorldConfig& config) : maze_(std::move(maze)) {
  ParamValues values = maze_.values;  // the file's mask: and perception: lines
  parameters().read_params(values, config.params);
  cell_ = values.real("cell_size");
  const double dt = values.real("dt");
  const double ms = std::floor(dt * 1000.0 + 0.5);
  if (std::fabs(dt * 1000.0 - ms) > 1e-9) fail("parameter dt: " + values.text("dt") + " is not a whole number of milliseconds");
  dt_ms_ = static_cast<std::uint32_t>(ms);
  noise_ = values.real("noise");
  mask_ = values.text("mask") == "walls";
  // A file that says `perception: walls` means its places are not to be recognised: by default
  // the robot has no place tokens there (and so perceives by IR); `place=` overrides it.
  place_ = values.given("place") ? values.on("place") : values.text("perception") == "place";
  dt_ = dt_ms_ / 1000.0;
  // The IR tokens are perceived by default only without place recognition (srse-robot(7),
  // TOKENS: with both, location-independent IR signs enter the policy map).
  ir_ = values.given("ir") ? values.on("ir") : !place_;
  if (!place_ && !ir_) fail("parameters place=off and ir=off leave the robot nothing to perceive of where it is");

  info_.name = kPluginName;
  info_.version = srse_world_version;
  info_.world_name = maze_.name;
  // Cost: the nominal distance of one response, one cell (srse-robot(7), RESPONSE COST).
  for (const char* r : kResponseNames) info_.responses.push_back(ResponseInfo{r, cell_});
  token_of_cell_.assign(static_cast<std::size_t>(maze_.rows) * static_cast<std::size_t>(maze_.cols), kNone);
  if (place_) {
    for (const auto& [r, c] : maze_.open_cells) {
      token_of_cell_[static_cast<std::size_t>(r) * static_cast<std::size_t>(maze_.cols) +
                     static_cast<std::size_t>(c)] = static_cast<std::uint32_t>(info_.tokens.size());
      info_.tokens.push_back("loc:" + std::to_string(r) + "," + std::to_string(c));
    }
  }
  ir_token0_ = static_cast<std::uint32_t>(info_.tokens.size());
  if (ir_)
    for (const char* d : kSectorNames)
      for (const char* l : kLevelNames) info_.tokens.push_back(std::string("ir:") + d + ":" + l);
  bump_token_ = static_cast<std::uint32_t>(info_.tokens.size());
  info_.tokens.push_back("bump");
  if (place_) {
    info_.end_token = token_of_cell_[static_cast<std::size_t>(maze_.end_row) * static_cast<std::size_t>(maze_.cols) +
                                     static_cast<std::size_t>(maze_.end_col)];
  } else {
    end_token_ = static_cast<std::uint32_t>(info_.tokens.size());
    info_.tokens.push_back("end");
    info_.end_token = end_token_;
  }

  geometry_.width = maze_.cols * cell_;
  geometry_.height = maze_.rows * cell_;
  geometry_.robot_radius = kRadius;
  for (int r = 0; r < maze_.rows; ++r) {
    for (int c = 0; c < maze_.cols;) {
      if (!wall(r, c)) {
        ++c;
        continue;
      }
      int e = c;
      while (e < maze_.cols && wall(r, e)) ++e;
      geometry_.walls.push_back(Box{c * cell_, (maze_.rows - r - 1) * cell_, e * cell_, (maze_.rows - r) * cell_});
      c = e;
    }
  }
  reset(config.seed);
}

int IrRobotWorld::row() const { return maze_.rows - 1 - static_cast<int>(std::floor(y_ / cell_)); }
int IrRobotWorld::col() const { return static_cast<int>(std::floor(x_ / cell_)); }

double IrRobotWorld::clearance_at(double x, double y) const {
  const int r0 = maze_.rows - 1 - static_cast<int>(std::floor(y / cell_));
  const int c0 = static_cast<int>(std::floor(x / cell_));
  double best = std::numeric_limits<double>::infinity();
  for (int r = r0 - 1; r <= r0 + 1; ++r) {
    for (int c = c0 - 1; c <= c0 + 1; ++c) {
      if (!wall(r, c)) continue;
      const double x0 = c * cell_, x1 = x0 + cell_;
      const double y0 = (maze_.rows - r - 1) * cell_, y1 = y0 + cell_;
      const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
      best = std::min(best, std::sqrt(dx * dx + dy * dy));
    }
  }
  return best - kRadius;
}

// The distance along (dx, dy) from (ox, oy) to the first wall, at most kRange: slab tests
// against the wall cells within two cells of the robot, all a ray of kRange can reach.
double IrRobotWorld::cast_exact(double ox, double oy, double dx, double dy) const {
  const int r0 = row(), c0 = col();
  double best = kRange;
  for (int r = r0 - 2; r <= r0 + 2; ++r) {
    for (int c = c0 - 2; c <= c0 + 2; ++c) {
      if (!wall(r, c)) continue;
      const double x0 = c * cell_, x1 = x0 + cell_;
      const double y0 = (maze_.rows - r - 1) * cell_, y1 = y0 + cell_;
      double tnear = 0.0, tfar = best;
      if (dx != 0.0) {
        double a = (x0 - ox) / dx, b = (x1 - ox) / dx;
        if (a > b) std::swap(a, b);
        tnear = std::max(tnear, a), tfar = std::min(tfar, b);
      } else if (ox < x0 || ox > x1) {
        continue;
      }
      if (dy != 0.0) {
        double a = (y0 - oy) / dy, b = (y1 - oy) / dy;
        if (a > b) std::swap(a, b);
        tnear = std::max(tnear, a), tfar = std::min(tfar, b);
      } else if (oy < y0 || oy > y1) {
        continue;
      }
      if (tnear <= tfar) best = tnear;
    }
  }
  return best;
}

double IrRobotWorld::cast(int sensor) {
  const auto& d = sensor_directions();
  double hc, hs;
  cos_sin_deg(heading_, hc, hs);
  const auto k = static_cast<std::size_t>(sensor);
  const double dx = hc * d.c[k] - hs * d.s[k], dy = hs * d.c[k] + hc * d.s[k];
  double reading = cast_exact(x_ + kRadius * dx, y_ + kRadius * dy, dx, dy);
  // Noise: uniform in [-noise, noise], drawn only for a wall in range (nothing seen stays none).
  if (noise_ > 0.0 && reading < kRange)
    reading = std::clamp(reading + noise_ * (2.0 * uniform_unit(rng_) - 1.0), 0.0, kRange);
  return reading;
}

void IrRobotWorld::sense_all() {
  for (int k = 0; k < kSensors; ++k) readings_[static_cast<std::size_t>(k)] = cast(k);
}

void IrRobotWorld::record_pose() {
  poses_.push_back(Pose{static_cast<double>(ticks_ * dt_ms_) / 1000.0, x_, y_, heading_ * kDegToRad});
}

void IrRobotWorld::step_tick(double v_cmd, double omega_cmd) {
  const double v = clamp_abs(v_ + clamp_abs(v_cmd - v_, kMaxAccel * dt_), kMaxSpeed);
  const double w = clamp_abs(omega_ + clamp_abs(omega_cmd - omega_, kMaxTurnAccel * dt_), kMaxTurn);
  double hc, hs;
  cos_sin_deg(heading_ + 0.5 * w * dt_, hc, hs);  // translate along the mid-tick heading
  const double step = v * dt_;
  double nx = x_ + step * hc, ny = y_ + step * hs;
  bool contact = false;
  if (step != 0.0 && clearance_at(nx, ny) < 0.0) {
    // The bumper: the move is cut to the longest fraction that keeps the disc out of every wall
    // (bisection; fraction 0 is where the robot stands, which is clear), and the robot stops.
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (clearance_at(x_ + mid * step * hc, y_ + mid * step * hs) >= 0.0) lo = mid; else hi = mid;
    }
    nx = x_ + lo * step * hc, ny = y_ + lo * step * hs;
    contact = true;
  }
  x_ = nx, y_ = ny;
  v_ = contact ? 0.0 : v;
  omega_ = w;
  heading_ = wrap360(heading_ + w * dt_);
  ++ticks_;
  record_pose();
  tick_log_.push_back(Tick{x_, y_, heading_, v_, omega_, contact});
}

void IrRobotWorld::reset(std::uint64_t seed) {
  rng_ = Rng(seed, kWorldStream);
  x_ = centre_x(maze_.start_col);
  y_ = centre_y(maze_.start_row);
  heading_ = 90.0;  // facing north, up the map
  v_ = omega_ = 0.0;
  ticks_ = bumps_ = responses_ = 0;
  bumped_ = false;
  sense_all();
  poses_.clear();
  tick_log_.clear();
  record_pose();
}

void IrRobotWorld::act(std::uint32_t response) {
  if (response >= kResponseNames.size())
    fail("response " + std::to_string(response) + " is out of range (0..3: N, E, S, W)");
  poses_.clear();
  tick_log_.clear();
  bumped_ = false;
  ++responses_;
  const double target_heading = kHeadingOf[response];
  const double ax = kAxisX[response], ay = kAxisY[response];
  const double px = centre_x(col() + kDeltaCol[response]), py = centre_y(row() + kDeltaRow[response]);
  const auto max_ticks = static_cast<std::uint64_t>(kMaxResponseSeconds * 1000.0) / dt_ms_;
  bool turned = false, stopping = false, contact = false;
  std::uint64_t n = 0;
  for (; n < max_ticks; ++n) {
    if (!turned) {
      // Turn in place: a trapezoidal profile that can land on the heading in the last tick.
      const double e = wrap180(target_heading - heading_);
      if (std::fabs(e) <= kTurnDone && std::fabs(omega_) <= kTurnDone) {
        heading_ = target_heading;
        turned = true;
      } else {
        const double w = std::min({kMaxTurn, std::sqrt(2.0 * kMaxTurnAccel * std::fabs(e)), std::fabs(e) / dt_});
        step_tick(0.0, e < 0 ? -w : w);
        continue;
      }
    }
    if (stopping) {
      if (v_ == 0.0 && omega_ == 0.0) break;
      step_tick(0.0, 0.0);
      continue;
    }
    // Translate: along-track distance left, cross-track offset (left of the axis positive).
    const double s = (px - x_) * ax + (py - y_) * ay;
    const double e_odo = -(x_ - px) * ay + (y_ - py) * ax;
    const double front = cast(0), left = cast(4), right = cast(12);
    // Centred between the side walls when the IR sees both, else by odometry.
    const double e = (left < kRange && right < kRange) ? 0.5 * (right - left) : e_odo;
    const double phi = wrap180(heading_ - target_heading);
    const double phi_want = clamp_abs(-kLateralGain * e, kMaxOffset);
    const double w = clamp_abs(kHeadingGain * (phi_want - phi), kMaxTurn);
    const double room = front < kRange ? std::min(s, front - kStandoff) : s;
    if (room <= kStopDistance || contact) {
      stopping = true;
      --n;  // the stop is decided now; its ticks follow
      continue;
    }
    // Braking planned at kBrakeShare of the limit, so that the discrete ticks never overrun it.
    // The fastest speed from which braking at b = kBrakeShare of the limit, one step of b dt a
    // tick, stops within `room`: v^2 / 2b + v dt / 2 = room. The last tick lands on the target.
    const double b = kBrakeShare * kMaxAccel, half = 0.5 * b * dt_;
    double v = std::min({kMaxSpeed, std::sqrt(half * half + 2.0 * b * room) - half, room / dt_});
    if (std::fabs(phi) > 45.0) v = 0.0;
    step_tick(v, w);
    contact = tick_log_.back().contact;
  }
  for (const Tick& t : tick_log_) contact = contact || t.contact;  // braking may touch too
  if (n >= max_ticks || contact) {
    bumped_ = true;  // a bump, or a behaviour that could not finish: perceived as a bump
    ++bumps_;
  }
  if (tick_log_.empty()) step_tick(0.0, 0.0);  // every response takes at least one tick
  sense_all();
}

int IrRobotWorld::sensor_towards(std::uint32_t direction) const {
  const double rel = wrap360(kHeadingOf[direction] - heading_);
  return static_cast<int>(std::floor(rel / kSensorStep + 0.5)) % kSensors;
}

std::uint32_t IrRobotWorld::sector_level(std::uint32_t direction) const {
  const double r = readings_[static_cast<std::size_t>(sensor_towards(direction))];
  if (r < open_threshold()) return 0;
  return r < kRange ? 1 : 2;
}

void IrRobotWorld::observe(std::vector<std::uint32_t>& tokens) const {
  tokens.clear();
  if (place_) tokens.push_back(token_of_cell_[static_cast<std::size_t>(row()) * static_cast<std::size_t>(maze_.cols) +
                                              static_cast<std::size_t>(col())]);
  if (ir_)
    for (std::uint32_t d = 0; d < 4; ++d) tokens.push_back(ir_token0_ + 3 * d + sector_level(d));
  if (bumped_) tokens.push_back(bump_token_);
  if (!place_ && done()) tokens.push_back(end_token_);
}

bool IrRobotWorld::done() const { return row() == maze_.end_row && col() == maze_.end_col; }

void IrRobotWorld::legal_responses(std::vector<std::uint32_t>& responses) const {
  responses.clear();
  if (mask_)
    for (std::uint32_t d = 0; d < 4; ++d)
      if (readings_[static_cast<std::size_t>(sensor_towards(d))] >= open_threshold()) responses.push_back(d);
  if (responses.empty())  // no mask, or nothing reads open: every response is listed
    for (std::uint32_t d = 0; d < 4; ++d) responses.push_back(d);
}

void IrRobotWorld::counters(std::vector<std::pair<std::string, std::uint64_t>>& counters) const {
  counters.clear();
  counters.emplace_back("time_ms", ticks_ * dt_ms_);
  counters.emplace_back("bumps", bumps_);
  counters.emplace_back("ticks", ticks_);
}

std::vector<std::uint8_t> IrRobotWorld::save() const {
  ByteWriter out("IRB1");
  out.u64(rng_.raw_state()).u64(rng_.raw_increment());
  for (const double d : {x_, y_, heading_, v_, omega_}) out.f64(d);
  out.u64(ticks_).u64(bumps_).u64(responses_).u8(bumped_ ? 1 : 0);
  for (const double r : readings_) out.f64(r);
  return std::move(out).bytes();
}

void IrRobotWorld::load(const std::vector<std::uint8_t>& bytes) {
  ByteReader in(bytes, std::string(kPluginName) + ": saved state");
  in.size(kSavedSize);
  in.magic("IRB1");
  const std::uint64_t state = in.u64(), inc = in.u64();
  const double x = in.f64(), y = in.f64(), h = in.f64(), v = in.f64(), w = in.f64();
  const std::uint64_t ticks = in.u64(), bumps = in.u64(), responses = in.u64();
  const std::uint8_t flag = in.u8();
  std::array<double, kSensors> readings{};
  for (double& r : readings) r = in.f64();
  // Everything is checked before anything is assigned.
  if (!(x > 0.0 && x < geometry_.width && y > 0.0 && y < geometry_.height) || !(clearance_at(x, y) >= 0.0))
    in.fail("puts the robot where the disc overlaps a wall or leaves the map of maze '" + maze_.name + "'");
  if (!(h >= 0.0 && h < 360.0) || !(std::fabs(v) <= kMaxSpeed) || !(std::fabs(w) <= kMaxTurn))
    in.fail("has a heading outside [0, 360) or a speed above the robot's limits");
  if (flag > 1) in.fail("has a bump flag that is neither 0 nor 1");
  for (const double r : readings)
    if (!(r >= 0.0 && r <= kRange)) in.fail("has an IR reading outside [0, 0.6] m");
  if (ticks > (std::uint64_t{1} << 53) || bumps > responses)
    in.fail("has more bumps than responses, or an impossible tick count");
  rng_.set_raw(state, inc);
  x_ = x, y_ = y, heading_ = h, v_ = v, omega_ = w;
  ticks_ = ticks, bumps_ = bumps, responses_ = responses;
  bumped_ = flag == 1;
  readings_ = readings;
  poses_.clear();
  tick_log_.clear();
  record_pose();
}

void IrRobotWorld::key(std::vector<std::uint8_t>& key) const {
  ByteWriter out;
  for (const double d : {x_, y_, heading_, v_, omega_}) out.f64(d);
  out.u8(bumped_ ? 1 : 0);
  key = std::move(out).bytes();
}

std::uint64_t IrRobotWorld::state_hash() const {
  StateHasher h;
  h.u64(rng_.raw_state());
  h.u64(rng_.raw_increment());
  for (const double d : {x_, y_, heading_, v_, omega_}) h.f64(d);
  h.u64(ticks_);
  h.u64(bumps_);
  h.u64(responses_);
  h.u64(bumped_ ? 1 : 0);
  for (const double r : readings_) h.f64(r);
  return h.value();
}

void IrRobotWorld::place(double x, double y, double heading_deg) {
  if (!(x > 0.0 && x < geometry_.width && y > 0.0 && y < geometry_.height) || !(clearance_at(x, y) >= 0.0))
    fail("place: the disc would overlap a wall");
  x_ = x, y_ = y, heading_ = wrap360(heading_deg), v_ = omega_ = 0.0;
  sense_all();
  poses_.clear();
  tick_log_.clear();
  record_pose();
}

namespace {
constexpr int kCellW = 4, kCellH = 2;  // characters a maze cell is drawn in
}  // namespace

// The map at kCellW x kCellH characters a cell (srse-robot(7), VIEWER), the IR ray endpoints,
// the robot's heading, and a sensor panel: under the map, or inside the window the viewer shows.
void IrRobotWorld::render(Canvas& canvas, const Overlay& overlay) const {
  const auto to_cx = [&](double x) { return static_cast<int>(std::floor(x / cell_ * kCellW)); };
  const auto to_cy = [&](double y) {
    return static_cast<int>(std::floor((geometry_.height - y) / cell_ * kCellH));
  };
  for (int r = 0; r < maze_.rows; ++r)
    for (int c = 0; c < maze_.cols; ++c)
      for (int j = 0; j < kCellH; ++j)
        for (int i = 0; i < kCellW; ++i) {
          if (wall(r, c)) canvas.put(c * kCellW + i, r * kCellH + j, '#', CellStyle::kWall);
        }
  const auto centre_mark = [&](int r, int c, char ch, CellStyle style) {
    canvas.put(to_cx(centre_x(c)), to_cy(centre_y(r)), ch, style);  // where the robot stops
  };
  for (const auto& [r, c] : maze_.open_cells) centre_mark(r, c, '.', CellStyle::kOpen);
  centre_mark(maze_.end_row, maze_.end_col, 'G', CellStyle::kEnd);
  const auto mark = [&](const std::vector<std::uint32_t>& tokens, char ch, CellStyle style) {
    for (const std::uint32_t t : tokens) {
      if (place_ && t < maze_.open_cells.size()) {
        const auto [r, c] = maze_.open_cells[t];
        centre_mark(r, c, ch, style);
      } else if (t == end_token_) {
        centre_mark(maze_.end_row, maze_.end_col, ch, style);
      }
    }
  };
  mark(overlay.path_tokens, '*', CellStyle::kPath);
  mark(overlay.goal_tokens, 'g', CellStyle::kGoal);
  // IR ray endpoints: 'o' where a sensor sees a wall, ':' at the end of a ray that sees nothing.
  const auto& d = sensor_directions();
  double hc, hs;
  cos_sin_deg(heading_, hc, hs);
  for (int k = 0; k < kSensors; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    const double dx = hc * d.c[sk] - hs * d.s[sk], dy = hs * d.c[sk] + hc * d.s[sk];
    const double reach = kRadius + readings_[sk];
    canvas.put(to_cx(x_ + reach * dx), to_cy(y_ + reach * dy), readings_[sk] < kRange ? 'o' : ':',
               CellStyle::kText);
  }
  // The robot: an arrow for its heading (the nearest of the four), the one kRobot cell.
  const char arrows[4] = {'>', '^', '<', 'v'};
  const int octant = static_cast<int>(std::floor(heading_ / 90.0 + 0.5)) % 4;
  const int rx = to_cx(x_), ry = to_cy(y_);
  canvas.put(rx, ry, arrows[octant], CellStyle::kRobot);
  render_panel(canvas, overlay, rx, ry);
}

void IrRobotWorld::render_panel(Canvas& canvas, const Overlay& overlay, int rx, int ry) const {
  // The sensor panel, 22 x 6: right under the map, beneath the robot's column; or, when the
  // viewer shows a window of the drawing (Overlay::view_w) that does not hold that place, inside
  // the window, in the corner away from the robot, over the map.
  constexpr int kPanelW = 22, kPanelH = 6;
  const int map_w = maze_.cols * kCellW;
  int px = std::clamp(rx - kPanelW / 2, 0, std::max(0, map_w - kPanelW));
  int py = maze_.rows * kCellH;
  const bool in_view = px >= overlay.view_x && px + kPanelW <= overlay.view_x + overlay.view_w &&
                       py >= overlay.view_y && py + kPanelH <= overlay.view_y + overlay.view_h;
  if (!in_view && overlay.view_w >= kPanelW && overlay.view_h >= 2 * kPanelH) {
    const bool robot_low = ry >= overlay.view_y + overlay.view_h / 2;
    const bool robot_right = rx >= overlay.view_x + overlay.view_w / 2;
    px = robot_right ? overlay.view_x : overlay.view_x + overlay.view_w - kPanelW;
    py = robot_low ? overlay.view_y : overlay.view_y + overlay.view_h - kPanelH;
    for (int j = 0; j < kPanelH; ++j)
      for (int i = 0; i < kPanelW; ++i) canvas.put(px + i, py + j, ' ', CellStyle::kText);
  }
  const auto text = [&](const std::string& s) {
    for (std::size_t i = 0; i < s.size(); ++i) canvas.put(px + static_cast<int>(i), py, s[i], CellStyle::kText);
    ++py;
  };
  const auto fixed = [](double v, int decimals) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return std::string(buf);
  };
  text("hdg " + fixed(heading_, 0) + " t " + fixed(ticks_ * dt_ms_ / 1000.0, 1) + "s" + (bumped_ ? " BUMP" : ""));
  text("IR cm: 0 front, ccw");
  for (int g = 0; g < 4; ++g) {
    std::string line = std::to_string(4 * g) + "-" + std::to_string(4 * g + 3);
    line.resize(6, ' ');
    for (int k = 4 * g; k < 4 * g + 4; ++k) {
      const double r = readings_[static_cast<std::size_t>(k)];
      char buf[8];
      if (r < kRange) std::snprintf(buf, sizeof buf, " %3d", static_cast<int>(r * 100.0));
      else std::snprintf(buf, sizeof buf, "   -");
      line += buf;
    }
    text(line);
  }
}

std::unique_ptr<World> create_ir_robot(const WorldConfig& config) {
  return std::make_unique<IrRobotWorld>(config);
}

}  // namespace srse

SRSE_WORLD_PLUGIN(srse::create_ir_robot, "1.1.0")
SRSE_WORLD_PARAMETERS(srse::IrRobotWorld::parameters)
