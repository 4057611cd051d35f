// check/conformance.hpp — the generic conformance suite of a world plugin: what every world must
// do, whatever it is (srse-check-plugin(1), srse-plugin(7)).
//
// A Checker loads a plugin file with the loader's ELF and ABI checks, makes worlds from a world
// file and key=value parameters, and checks a fixed list of named properties against them.
// Each property is held or failed with a one-line reason. Every call into the plugin is guarded:
// a plugin that throws fails the property it was being checked for, and the suite goes on with
// the next one. Every random choice comes from pcg32 seeded with the target's seed, so the
// result is a function of the plugin, the world file, the parameters and the seed.
//
// Used by `srse check-plugin` and by tests/test_conformance.cpp (every in-tree plugin).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "run/plugin_loader.hpp"

namespace srse::check {

/// What to check: a plugin file, the world file and parameters every world is made with, and
/// the seed of the check's own random choices (also WorldConfig::seed).
struct Target {
  std::filesystem::path plugin_file;
  std::string world_file;  ///< may be empty, for a world that reads no file
  std::vector<std::pair<std::string, std::string>> params;
  std::uint64_t seed = 1;
  /// Whether the property "declared choices" runs the others again with each choice of each
  /// declared parameter (srse-check-plugin(1)); off, it is held without running them.
  bool each_choice = true;
};

/// One property of the suite: its name (as printed, no ':' in it) and what it means.
struct Property {
  std::string_view name;
  std::string_view meaning;
};

/// Every property, in the order they are checked (srse-check-plugin(1) lists them so).
const std::vector<Property>& properties();

/// The outcome of one property.
struct Outcome {
  std::string name;
  bool held = false;
  std::string detail;  ///< what was checked (held), or why it failed: one line
  /// "ok    NAME: detail" or "FAIL  NAME: reason".
  std::string line() const;
};

class Checker {
 public:
  /// Loads the plugin and makes one world from `target`, to know it is usable: throws
  /// PluginError (the loader's message, or "plugin NAME: <what the factory threw>").
  explicit Checker(Target target);

  const Plugin& plugin() const { return *plugin_; }
  const Target& target() const { return target_; }

  /// Checks every property in order, calling `each` (if set) after each one. Never throws for
  /// anything the plugin does.
  std::vector<Outcome> run(const std::function<void(const Outcome&)>& each = {}) const;

 private:
  Target target_;
  std::shared_ptr<Plugin> plugin_;
};

/// "NAME VERSION: all N properties hold" or "NAME VERSION: K of N properties fail: a, b".
std::string verdict(const Plugin& plugin, const std::vector<Outcome>& outcomes);

}  // namespace srse::check
