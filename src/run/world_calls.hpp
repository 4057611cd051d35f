// run/world_calls.hpp — the host's side of every call into a world plugin during a run.
//
// Whatever the plugin throws, and observations that break the ABI's contract (a token out of
// range, tokens unsorted or repeated), reach the user as one PluginError naming the plugin, the
// agent's step and the call: "plugin NAME: agent step N: act(): why". Both the SRS/E animat and
// the Q-learning baselines go through here, so every agent sees the same checks.
#pragma once

#include <cstdint>
#include <string>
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
    const std::size_t count = world_.info().tokens.size();
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      if (tokens[i] >= count)
        throw error(step, "observe() reported token " + std::to_string(tokens[i]) +
                              ", but the world declares " + std::to_string(count) + " tokens");
      if (i > 0 && tokens[i] <= tokens[i - 1])
        throw error(step, "observe() reported tokens " + std::to_string(tokens[i - 1]) + " and " +
                              std::to_string(tokens[i]) +
                              " out of order or twice (they must be sorted and unique)");
    }
  }

 private:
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
