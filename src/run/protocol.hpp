// run/protocol.hpp — an experiment stated as data: the protocol file of srse-protocol(5).
//
// A protocol file is an INI subset, read line by line so that every refusal names its line:
//
//   [experiment]                      the world, the agents, the counts, the defaults
//   name = latent-learning
//   world = ../worlds/latent-33.maze  (relative to the protocol file's directory)
//   trials = 20
//   reward-trial = 11                 a named trial, for the phases and labels below
//   [group group 2]                   a group; its animats are clones of every other group's
//   animats = 50                      (optional) its own count ...
//   clones = none                     ... and whose clones they are: none, or a group's name
//   label = no reward until trial {reward-trial}
//   [phase 1..reward-trial-1]         a phase of the group above: trials first..last
//   [phase reward-trial..last]
//   goal = end
//
// The command line's options of srse experiment override the [experiment] section's values;
// a group's and a phase's settings are laid over both (srse-protocol(5), PRECEDENCE).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "run/experiment.hpp"

namespace srse {

/// A protocol file that is not well formed: "FILE:LINE: why".
struct ProtocolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One phase as written: its trial bounds (numbers, `last`, or the named trial plus or minus a
/// number) and its settings; `line` is its section's.
struct ProtocolPhase {
  std::string first, last;
  int line = 0;
  GroupPhase phase;  ///< first and last are filled in by protocol_groups()
};

struct ProtocolGroup {
  std::string name, label;
  int line = 0;
  Settings world, model;  ///< laid under each of its phases' own
  std::vector<ProtocolPhase> phases;
  std::optional<std::uint32_t> animats;  ///< unset: the experiment's
  std::string clones;                    ///< "": the experiment's animats; "none"; or a group's name
  int animats_line = 0, clones_line = 0;
};

/// A parsed protocol file: the [experiment] section's values (unset: srse experiment's
/// defaults) and the groups.
struct ProtocolSpec {
  std::string file;  ///< as given
  std::string name;  ///< default: the file's name without its extension
  std::string world, plugin;  ///< world: as written (relative to the file's directory)
  std::optional<std::uint32_t> trials, animats, reward_trial;
  std::optional<std::uint64_t> seed, max_steps;
  std::optional<std::vector<AgentKind>> agents;
  std::optional<RewardProtocol> reward;
  bool errors_per_day = false;
  WorldParams world_params;
  /// vary.NAME = V1, V2, ...: every group runs once per value (variant-major), with {NAME} in
  /// its labels, goals and settings replaced by the value.
  std::vector<std::pair<std::string, std::vector<std::string>>> variants;
  std::vector<ProtocolGroup> groups;
  int reward_trial_line = 0;
  int world_line = 0;  ///< the line of `world =` (0: none)
};


/// Parses a protocol file's text (`file` names it in messages). Throws ProtocolError
/// "FILE:LINE: why" for anything not in srse-protocol(5): an unknown section or key, a value of
/// the wrong kind, a key given twice, a phase outside a group, a group without phases.
ProtocolSpec parse_protocol_file(const std::string& text, const std::string& file);

/// The groups of `spec` for an experiment of `trials` trials and `animats` animats a group
/// (the file's, or --animats') whose named trial is `reward_trial` (the file's, or
/// --reward-trial's): each phase's bounds worked out and checked (in order, disjoint, covering
/// 1..trials, none past the last), each label's {reward-trial} filled in, the group's settings
/// laid under its phases', its animats and whose clones they are (Group::animats, ::seeds)
/// checked: a group's clones are of a group that exists, not through a cycle, and as many;
/// with variants, each group once per combination of their values (the first variant's values
/// outermost; the copies of a group are clones), {NAME} replaced. Each GroupPhase's `where` is
/// "FILE:LINE" of its phase. Throws ProtocolError "FILE:LINE: why".
std::vector<Group> protocol_groups(const ProtocolSpec& spec, std::uint32_t trials, std::uint32_t animats,
                                   std::optional<std::uint32_t> reward_trial);

}  // namespace srse
