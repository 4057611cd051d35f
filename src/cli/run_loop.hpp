// cli/run_loop.hpp — the trial loop shared by `srse run` and `srse resume`: trials, printing,
// periodic checkpoints, stopping at a step, and recording a replay.
#pragma once

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "io/checkpoint.hpp"
#include "io/replay.hpp"
#include "run/animat.hpp"
#include "run/knowledge.hpp"

namespace srse::cli {

struct RunLoopOptions {
  RunConfig run;
  std::string record_path;            ///< empty: no replay
  std::uint64_t record_from_trial = 1;
  std::uint64_t record_seek_budget = kSeekBytesPerEvent;  ///< bytes of seek points per event
  std::uint64_t stop_at = 0;          ///< 0: run to the end; else stop once agent step >= this
  bool quiet = false;
  std::string trajectory_path;        ///< empty: no trajectory (srse-run(1), TRAJECTORY)
  bool plot = true;                   ///< with a trajectory, its plot too (gnuplot)
  /// --knowledge: a copy of the world (same source and parameters, never the animat's) on which
  /// the knowledge measure enumerates transitions at each trial's end (run/knowledge.hpp).
  std::shared_ptr<World> knowledge_world;
};

/// Prints the column header of the per-trial lines; `management`: with the hypothesis
/// management columns (the agent judges hypotheses or has a cap).
void print_trial_header(bool management, bool knowledge = false);
/// Prints one per-trial line, with the knowledge column if given; then, for a world with
/// counters (World::counters()), their values at the trial's end, read from `animat`'s world as
/// "  NAME VALUE, NAME VALUE".
void print_trial_line(const TrialResult& r, bool management, Animat& animat,
                      const std::optional<Knowledge>& knowledge = std::nullopt);

/// Runs `animat` until `options.run.trials` trials are done (or the stop step), and writes the
/// trajectory if asked (its world must have metric geometry: check_trajectory()). Returns 0.
/// Throws std::runtime_error "--trajectory: WORLD-FILE: the world has no metric geometry" for a
/// world whose geometry() has no extent (checked through WorldCalls before a run starts).
void check_trajectory(const Animat& animat, const std::string& world_file);

int run_loop(Animat& animat, const RunLoopOptions& options);

}  // namespace srse::cli
