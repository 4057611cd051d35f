// run/world_calls.hpp — the host's side of every call into a world plugin during a run.
//
// Whatever the plugin throws, and observations or availability masks that break the ABI's
// contract (a token or response out of range, unsorted or repeated; no response available while
// the trial is not over), reach the user as one PluginError naming the plugin, the
// agent's step and the call: "plugin NAME: agent step N: act(): why". Both the SRS/E animat and
// the Q-learning baselines go through here, so every agent sees the same checks.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "run/plugin_loader.hpp"
#include "srse/world.hpp"

namespace srse {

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
  void check_ids(const std::vector<std::uint32_t>& ids, std::size_t count, std::uint64_t step,
                 const std::string& what, const std::string& noun) const {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] >= count)
        throw error(step, what + " " + noun + " " + std::to_string(ids[i]) +
                              ", but the world declares " + std::to_string(count) + " " + noun +
                              "s");
      if (i > 0 && ids[i] <= ids[i - 1])
        throw error(step, what + " " + noun + "s " + std::to_string(ids[i - 1]) + " and " +
                              std::to_string(ids[i]) +
                              " out of order or twice (they must be sorted and unique)");
    }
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
