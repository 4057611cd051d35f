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
#include "run/run_config.hpp"

namespace srse {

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
/// against the header (FormatError "plugin: ..." / "world: ..."), and restores the animat, which
/// keeps the WorldSource opened here.
std::unique_ptr<Animat> restore_animat(const Checkpoint& checkpoint,
                                       const std::filesystem::path& world_override = {});

/// For a run of a protocol's group (RunConfig::protocol): that the protocol file, or
/// `protocol_override` when given, is the one the run was started with (its FNV-1a 64 is the
/// recorded one); nothing for a run without one, unless an override is given. Throws
/// FormatError "protocol: ...".
void check_protocol_file(const RunConfig& run, const std::filesystem::path& protocol_override = {});

/// The frame header fields for `animat` (payload length and checksum left 0): its world's
/// plugin name and version, and its source's world file hash.
FrameHeader header_for(const Animat& animat);

namespace payload {
/// Cereal (de)serialisation of a payload value with capped counts; used by replays too.
template <class T>
std::string encode(const T& value);
template <class T>
T decode(std::string_view bytes, const char* what);
}  // namespace payload

}  // namespace srse
