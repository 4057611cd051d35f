// run/world_calls.hpp — the host's side of every call into a world plugin during a run.
//
// Whatever the plugin throws, and observations or availability masks that break the ABI's
// contract (a token or response out of range, unsorted or repeated; no response available while
// the trial is not over), reach the user as one PluginError naming the plugin, the
// agent's step and the call: "plugin NAME: agent step N: act(): why". Both the SRS/E animat and
// the Q-learning baselines go through here, so every agent sees the same checks, and so does the
// viewer's render(); the message is the host's own, so it outlives the plugin's library. The contract
// of geometry() and poses() (ABI 5) is stated once, in geometry_problem() and pose_problem(),
// which `srse check-plugin` uses too.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "run/plugin_loader.hpp"
#include "srse/world.hpp"

namespace srse {

/// True for a world with metric geometry (ABI 5): a map of positive extent.
inline bool is_metric(const Geometry& g) { return g.width > 0; }

/// "%g" of a number, for a reason line.
inline std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Why `g` breaks the contract of World::geometry(), or "": every number finite; width, height
/// and robot_radius >= 0; a width > 0 with a height > 0 (a map has both or neither), and
/// without a map nothing else (Geometry{}); every wall x0 < x1 and y0 < y1 within [0,width] x
/// [0,height].
inline std::string geometry_problem(const Geometry& g) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(g.width) || !finite(g.height) || !finite(g.robot_radius))
    return "a width, height or robot_radius is not finite";
  if (g.width < 0 || g.height < 0 || g.robot_radius < 0)
    return "width " + number_text(g.width) + ", height " + number_text(g.height) + ", robot_radius " +
           number_text(g.robot_radius) + " (none may be negative)";
  if ((g.width > 0) != (g.height > 0))
    return "width " + number_text(g.width) + " but height " + number_text(g.height) +
           " (a map has both or neither)";
  if (!is_metric(g) && (g.robot_radius != 0 || !g.walls.empty()))
    return "no extent but a robot_radius or walls (a world without metric geometry assigns "
           "Geometry{})";
  for (std::size_t i = 0; i < g.walls.size(); ++i) {
    const Box& b = g.walls[i];
    const std::string wall = "wall " + std::to_string(i) + " (" + number_text(b.x0) + "," +
                             number_text(b.y0) + ")-(" + number_text(b.x1) + "," + number_text(b.y1) + ")";
    if (!finite(b.x0) || !finite(b.y0) || !finite(b.x1) || !finite(b.y1)) return wall + " is not finite";
    if (!(b.x0 < b.x1 && b.y0 < b.y1)) return wall + " is empty or inverted (x0 < x1 and y0 < y1)";
    if (b.x0 < 0 || b.y0 < 0 || b.x1 > g.width || b.y1 > g.height)
      return wall + " lies outside the extent " + number_text(g.width) + " x " + number_text(g.height);
  }
  return "";
}

/// "t=T (X,Y) heading H", for a reason line.
inline std::string pose_text(const Pose& p) {
  return "t=" + number_text(p.t) + " (" + number_text(p.x) + "," + number_text(p.y) + ") heading " +
         number_text(p.heading);
}

/// Why `p` breaks the contract of World::poses() in a world of geometry `g`, or "": t, x, y and
/// heading finite, t >= 0 and, when `after` is given (the t of the trial's previous pose), no
/// earlier than it; (x, y) within [0,width] x [0,height].
inline std::string pose_problem(const Pose& p, const Geometry& g, std::optional<double> after) {
  const std::string pose = "pose " + pose_text(p);
  if (!std::isfinite(p.t) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading))
    return pose + " is not finite";
  if (p.t < 0) return pose + " has a negative time";
  if (after && p.t < *after)
    return pose + " is earlier than the pose before it, t=" + number_text(*after) +
           " (t never decreases within a trial)";
  if (p.x < 0 || p.y < 0 || p.x > g.width || p.y > g.height)
    return pose + " lies outside the extent " + number_text(g.width) + " x " + number_text(g.height);
  return "";
}

class WorldCalls {
 public:
  explicit WorldCalls(World& world) : world_(world) {}

  void reset(std::uint64_t seed, std::uint64_t step) {
    call("reset()", step, [&] { world_.reset(seed); });
  }
  void act(std::uint32_t response, std::uint64_t step) {
    call("act()", step, [&] { world_.act(response); });
  }
  bool done(std::uint64_t step) const {
    return call("done()", step, [&] { return world_.done(); });
  }
  /// observe(), then the contract: every token below the world's count, ascending, unique.
  void observe(std::vector<std::uint32_t>& tokens, std::uint64_t step) const {
    call("observe()", step, [&] { world_.observe(tokens); });
    check_ids(tokens, world_.info().tokens.size(), step, "observe() reported", "token");
  }
  /// legal_responses(), then the contract: every response below the world's count, ascending,
  /// unique, and at least one while the world is not done.
  void legal_responses(std::vector<std::uint32_t>& responses, std::uint64_t step) const {
    call("legal_responses()", step, [&] { world_.legal_responses(responses); });
    check_ids(responses, world_.info().responses.size(), step, "legal_responses() listed",
              "response");
    if (responses.empty() && !done(step))
      throw error(step, "legal_responses() listed no response, but the trial is not over (a "
                        "world lists at least one response until done())");
  }
  /// counters(), then the contract: every name non-empty, without control characters, and
  /// listed once.
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& out, std::uint64_t step) const {
    call("counters()", step, [&] { world_.counters(out); });
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::string& name = out[i].first;
      if (name.empty()) throw error(step, "counters() reported a counter with an empty name");
      for (const char c : name)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          throw error(step, "counters() reported a counter name with a control character");
      for (std::size_t j = 0; j < i; ++j)
        if (out[j].first == name)
          throw error(step, "counters() reported counter '" + name + "' twice (names must be unique)");
    }
  }
  /// geometry(), then its contract (geometry_problem()).
  Geometry geometry(std::uint64_t step) const {
    Geometry g;
    call("geometry()", step, [&] { world_.geometry(g); });
    if (const std::string why = geometry_problem(g); !why.empty())
      throw error(step, "geometry(): " + why);
    return g;
  }
  /// poses() after a reset() or act(), then the contract: each pose valid in `geometry` (the
  /// world's, from geometry()) by pose_problem(), none before `last_t`, the t of the trial's
  /// last pose so far (nullopt after reset(): a new trial), which is updated; not empty for a
  /// world with metric geometry, empty for one without.
  void poses(std::vector<Pose>& out, const Geometry& geometry, std::optional<double>& last_t,
             std::uint64_t step) const {
    call("poses()", step, [&] { world_.poses(out); });
    if (!is_metric(geometry)) {
      if (!out.empty())
        throw error(step, "poses() reported " + std::to_string(out.size()) +
                              " pose(s), but the world has no metric geometry (it clears them)");
      return;
    }
    if (out.empty())
      throw error(step, "poses() reported no pose after reset() or act() (a world with metric "
                        "geometry reports at least where the robot is)");
    for (const Pose& p : out) {
      if (const std::string why = pose_problem(p, geometry, last_t); !why.empty())
        throw error(step, "poses(): " + why);
      last_t = p.t;
    }
  }
  /// render() into `canvas`, then the contract: the canvas keeps the size it was given (the
  /// viewer reads it by its own sizes) and at most one cell has the style CellStyle::kRobot (one
  /// where the whole drawing fits; a canvas too small may show none).
  void render(Canvas& canvas, const Overlay& overlay, std::uint64_t step) const {
    const int width = canvas.width(), height = canvas.height();
    call("render()", step, [&] { world_.render(canvas, overlay); });
    if (canvas.width() != width || canvas.height() != height)
      throw error(step, "render() replaced the canvas of " + std::to_string(width) + " x " +
                            std::to_string(height) + " with one of " + std::to_string(canvas.width()) +
                            " x " + std::to_string(canvas.height()) + " (a world draws into the canvas it is given)");
    int robots = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) robots += canvas.at(x, y).style == CellStyle::kRobot;
    if (robots > 1)
      throw error(step, "render() drew " + std::to_string(robots) +
                            " cells in the style CellStyle::kRobot (a world draws the robot once)");
  }
  /// save(): the world's state as bytes.
  std::vector<std::uint8_t> save(std::uint64_t step) const {
    return call("save()", step, [&] { return world_.save(); });
  }
  /// load(): a WorldError (the world refuses the bytes, which the caller reports as a bad file)
  /// passes through as it is; anything else the plugin throws is its fault, reported as the
  /// other calls'.
  void load(const std::vector<std::uint8_t>& bytes, std::uint64_t step) {
    std::optional<WorldError> refused;
    call("load()", step, [&] {
      try {
        world_.load(bytes);
      } catch (const WorldError& e) {
        refused.emplace(e);
      }
    });
    if (refused) throw *refused;
  }
  /// Whether the world offers its true state (srse::TrueState, capability srse.true-state/1).
  bool has_true_state() const { return truth() != nullptr; }
  /// TrueState::key() into `key`, then the contract: not empty. Only for a world that offers it.
  void true_state_key(std::vector<std::uint8_t>& key, std::uint64_t step) const {
    call("key()", step, [&] { truth()->key(key); });
    if (key.empty()) throw error(step, "key() reported an empty key (a true state's key is not empty)");
  }
  /// TrueState::route_names(); empty for a world without a true state.
  std::vector<std::string> true_state_route_names(std::uint64_t step) const {
    std::vector<std::string> names;
    if (truth() != nullptr) call("route_names()", step, [&] { truth()->route_names(names); });
    return names;
  }
  /// TrueState::route(), then the contract: an index into route_names() or kNoRoute. Only for a
  /// world that offers it.
  std::uint32_t true_state_route(std::uint64_t step) const {
    const std::uint32_t r = call("route()", step, [&] { return truth()->route(); });
    if (r == TrueState::kNoRoute) return r;
    std::vector<std::string> names;
    call("route_names()", step, [&] { truth()->route_names(names); });
    if (r >= names.size())
      throw error(step, "route() reported route " + std::to_string(r) + ", but route_names() lists " +
                            std::to_string(names.size()));
    return r;
  }

  /// The value of the counter `name` now (through counters() and its checks); nullopt if the
  /// world reports none by that name.
  std::optional<std::uint64_t> counter(const std::string& name, std::uint64_t step) const {
    std::vector<std::pair<std::string, std::uint64_t>> all;
    counters(all, step);
    for (const auto& [n, value] : all)
      if (n == name) return value;
    return std::nullopt;
  }
  /// The counter `name`, which the world has reported before: throws if it is gone now.
  std::uint64_t required_counter(const std::string& name, std::uint64_t step) const {
    if (const auto value = counter(name, step)) return *value;
    throw error(step, "counters() no longer reports '" + name +
                          "' (a world lists the same names in every state)");
  }

 private:
  // `ids` (reported by `what`, e.g. "observe() reported") must be below `count`, sorted, unique.
  // This runs twice at every step: the test is inline, and the message is built out of line
  // (its labels are C strings, so that nothing is built or allocated while the ids are fine).
  void check_ids(const std::vector<std::uint32_t>& ids, std::size_t count, std::uint64_t step,
                 const char* what, const char* noun) const {
    std::uint64_t prev = 0;  // one below the least id allowed next, plus one
    for (const std::uint32_t id : ids) {
      if (id >= count || id < prev) [[unlikely]] ids_error(ids, count, step, what, noun);
      prev = std::uint64_t{id} + 1;
    }
  }
  [[noreturn]] void ids_error(const std::vector<std::uint32_t>& ids, std::size_t count,
                              std::uint64_t step, const char* what, const char* noun) const {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] >= count)
        throw error(step, std::string(what) + " " + noun + " " + std::to_string(ids[i]) +
                              ", but the world declares " + std::to_string(count) + " " + noun +
                              "s");
      if (i > 0 && ids[i] <= ids[i - 1])
        throw error(step, std::string(what) + " " + noun + "s " + std::to_string(ids[i - 1]) +
                              " and " + std::to_string(ids[i]) +
                              " out of order or twice (they must be sorted and unique)");
    }
    throw error(step, std::string(what) + " " + noun + "s that break the contract");  // unreachable
  }
  const TrueState* truth() const {
    return call("capability()", 0, [&] { return find_capability<TrueState>(std::as_const(world_)); });
  }
  PluginError error(std::uint64_t step, const std::string& why) const {
    return PluginError("plugin " + world_.info().name + ": agent step " + std::to_string(step) +
                       ": " + why);
  }
  template <class F>
  auto call(const char* what, std::uint64_t step, F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const PluginError&) {
      throw;
    } catch (const std::exception& e) {
      throw error(step, std::string(what) + ": " + e.what());
    } catch (...) {
      throw error(step, std::string(what) + ": threw an unknown exception");
    }
  }

  World& world_;
};

}  // namespace srse
