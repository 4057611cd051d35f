// io/checkpoint.hpp — checkpoint files (.srck, srse-files(5)): one instant of a run.
//
// A checkpoint holds the run's configuration and the animat's complete state (agent, world
// bytes, trial protocol), framed by io/frame.hpp. Loading it checks the frame, then that the
// plugin (name and version) and the world file (its hash) are the ones it was written with —
// all before any state is touched — and then restores an animat whose state_hash equals the
// saved one and whose continuation is bit-identical to the uninterrupted run.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/frame.hpp"
#include "run/animat.hpp"

namespace srse {

/// How a run was started, so that `srse resume` can go on with it.
struct RunConfig {
  std::string world_file;
  std::string plugin;  ///< the plugin's name
  std::vector<std::pair<std::string, std::string>> world_params;
  std::uint64_t seed = 1;
  std::uint64_t trials = 10;
  std::string goal;  ///< empty: no goal
  std::uint64_t goal_from_trial = 1;
  std::uint64_t max_steps = 100000;
  std::uint64_t checkpoint_every = 0;  ///< steps; 0: no periodic checkpoints
  std::string checkpoint_path;
};

struct Checkpoint {
  FrameHeader header;
  RunConfig run;
  AnimatState animat;
};

/// The framed file image of a checkpoint of `animat` in the run `run`.
std::string encode_checkpoint(const RunConfig& run, const Animat& animat);
/// Decodes a checkpoint image; throws FormatError naming what failed.
Checkpoint decode_checkpoint(std::string_view image);
/// Reads and decodes a checkpoint file; errors are "<path>: <what>: <why>".
Checkpoint read_checkpoint(const std::filesystem::path& path);
/// Writes `image` atomically (temporary, fsync, rename).
void write_checkpoint(const std::filesystem::path& path, std::string_view image);

/// Opens the checkpoint's world with its plugin, checks plugin name, version and world hash
/// against the header (FormatError "plugin: ..." / "world: ..."), and restores the animat.
std::unique_ptr<Animat> restore_animat(const Checkpoint& checkpoint,
                                       const std::filesystem::path& world_override = {});

/// The frame header fields for `animat` in `run` (payload length and checksum left 0).
FrameHeader header_for(const RunConfig& run, const Animat& animat);

namespace payload {
/// Cereal (de)serialisation of a payload value with capped counts; used by replays too.
template <class T>
std::string encode(const T& value);
template <class T>
T decode(std::string_view bytes, const char* what);
}  // namespace payload

}  // namespace srse
