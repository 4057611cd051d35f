#include "io/checkpoint.hpp"

#include <sstream>

#include "io/atomic_file.hpp"
#include "io/payload_codec.hpp"
#include "run/plugin_loader.hpp"
#include "version.hpp"

namespace srse {

FrameHeader header_for(const Animat& animat) {
  FrameHeader h;
  h.srse_version = kVersion;
  h.plugin_name = animat.world().info().name;
  h.plugin_version = animat.world().info().version;
  h.world_hash = animat.source().hash();
  return h;
}

std::string encode_checkpoint(const RunConfig& run, const Animat& animat) {
  FrameHeader h = header_for(animat);
  h.magic = std::string(kCheckpointMagic);
  const CheckpointPayloadView p{run, animat.snapshot()};
  return encode_frame(h, payload::encode(p));
}

Checkpoint decode_checkpoint(std::string_view image) {
  std::string_view body;
  Checkpoint c;
  c.header = decode_frame(image, kCheckpointMagic, body);
  auto p = payload::decode<CheckpointPayload>(body, "checkpoint");
  if (const std::string why = check_run_config(p.run); !why.empty())
    throw FormatError("payload: run settings: " + why);
  c.run = std::move(p.run);
  c.animat = std::move(p.animat);
  return c;
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  try {
    return decode_checkpoint(read_frame_file(path, kCheckpointMagic));
  } catch (const FormatError& e) {
    throw FormatError(path.string() + ": " + e.what());
  }
}

void write_checkpoint(const std::filesystem::path& path, std::string_view image) {
  write_file_atomically(path, image);
}

std::unique_ptr<Animat> restore_animat(const Checkpoint& c, const std::filesystem::path& world_override) {
  const std::filesystem::path world_file =
      world_override.empty() ? std::filesystem::path(c.run.world_file) : world_override;
  std::shared_ptr<const WorldSource> source;
  try {
    source = WorldSource::open(world_file, c.header.plugin_name, WorldSource::PluginFrom::kSavedFile);
  } catch (const PluginError& e) {
    // A world file named relative to where the run was started is not found from elsewhere.
    std::error_code ec;
    const bool missing = !std::filesystem::exists(world_file, ec);
    throw FormatError(std::string(missing ? "world: " : "plugin: ") + e.what() +
                      (missing && world_override.empty() ? " (give --world FILE if it has moved)" : ""));
  }
  const Plugin& plugin = source->plugin();
  if (plugin.version() != c.header.plugin_version)
    throw FormatError("plugin: written by " + c.header.plugin_name + " " + c.header.plugin_version +
                      ", this is " + plugin.name() + " " + plugin.version());
  if (source->hash() != c.header.world_hash)
    throw FormatError("world: " + world_file.string() +
                      " has changed since the file was written (its hash differs" +
                      (world_override.empty() ? "; give --world FILE for the original)" : ")"));
  // A run of a protocol's group follows its schedule, each phase's world made as srse
  // experiment makes it (PhasedWorlds).
  std::shared_ptr<const PhasedWorlds> phases;
  if (!c.run.phases.empty()) phases = std::make_shared<PhasedWorlds>(PhasedWorlds{source, c.run.seed, c.run.phases});
  std::unique_ptr<Animat> animat;
  try {
    // The animat keeps the source the header was checked against: its world, and every
    // checkpoint or replay it writes, are of these bytes.
    animat = phases ? std::make_unique<Animat>(phases, c.animat.agent.params())
                    : std::make_unique<Animat>(source, c.run.world_params, c.animat.agent.params(), c.run.seed);
    const WorldInfo& info = animat->world().info();
    if (info.name != c.header.plugin_name)
      throw FormatError("plugin: the file was written by " + c.header.plugin_name + ", not " + info.name);
    if (const std::string why = check_run_goal(c.run, info.tokens, info.world_name); !why.empty())
      throw FormatError("payload: run settings: " + why);
    animat->restore(c.animat);
  } catch (const std::invalid_argument& e) {
    throw FormatError(std::string("payload: ") + e.what());
  } catch (const WorldError& e) {
    throw FormatError(std::string("payload: world state: ") + e.what());
  }
  return animat;
}

void check_protocol_file(const RunConfig& run, const std::filesystem::path& protocol_override) {
  if (run.protocol.empty()) {
    if (!protocol_override.empty())
      throw FormatError("protocol: " + protocol_override.string() + ": the run follows no protocol");
    return;
  }
  const std::filesystem::path file = protocol_override.empty() ? std::filesystem::path(run.protocol) : protocol_override;
  std::uint64_t hash = 0;
  try {
    hash = file_hash(file);
  } catch (const FormatError&) {
    throw FormatError("protocol: " + file.string() + " cannot be read" +
                      (protocol_override.empty() ? " (give --protocol FILE if it has moved)" : ""));
  }
  if (hash != run.protocol_hash)
    throw FormatError("protocol: " + file.string() +
                      (protocol_override.empty() ? " has changed since the file was written (its hash differs)"
                                                 : " is not the protocol the run follows (its hash differs from " +
                                                       run.protocol + "'s when the file was written)"));
}

}  // namespace srse
