// Fuzz targets for the file loaders (libFuzzer entry points). Exactly one target is compiled in,
// chosen by a macro:
//
//   FUZZ_CHECKPOINT          the input is a whole checkpoint image (.srck): decode_checkpoint, and
//                            if that succeeds restore_animat. Most mutations die at the frame
//                            checksums, which is itself worth checking.
//   FUZZ_CHECKPOINT_PAYLOAD  the input is a raw checkpoint payload; it is framed with valid
//                            checksums (a header for worlds/latent-33-v1.maze with the version of
//                            the grid-maze plugin that is loaded) and then decoded and restored, so
//                            hostile content reaches the Cereal layer, the agent's checks as it is
//                            loaded (Agent::restore_loaded) and
//                            Animat::restore.
//   FUZZ_MAZE                the input is the text of a .maze file: srse::parse_grid_file (the
//                            SDK's reader, as grid-maze and ir-robot call it).
//   FUZZ_REPLAY              the input is a replay image (.srr): srse::decode_replay.
//   FUZZ_REPLAY_PAYLOAD      the input is a raw replay payload, framed with valid checksums like
//                            FUZZ_CHECKPOINT_PAYLOAD; a replay that decodes is then opened in a
//                            ReplayPlayer (restoring its initial state), verified (every event
//                            re-executed) and seeked to its middle, as `srse replay` would.
//
// The documented errors of each loader are caught; anything else — another exception (including
// std::bad_alloc), a crash, a sanitizer report, a timeout — is a finding. The checkpoint and
// replay payload targets name their world by the relative path worlds/latent-33-v1.maze (the
// checkpoint targets check it is there): run them from the source root. It is the layout the
// payload seeds were recorded on, kept unchanged; worlds/latent-33.maze was redrawn, and a
// payload whose tokens are not the world's stops before Animat::restore.
// The same file is linked with regression_main.cpp to replay the corpora in `meson test`.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#if defined(FUZZ_CHECKPOINT) || defined(FUZZ_CHECKPOINT_PAYLOAD) || defined(FUZZ_REPLAY_PAYLOAD)
#define FUZZ_NEEDS_WORLD 1
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "io/checkpoint.hpp"
#include "io/frame.hpp"
#include "run/plugin_loader.hpp"
#include "srse/world.hpp"
#include "version.hpp"
#endif

#if defined(FUZZ_MAZE)
#include "srse/grid_file.hpp"
#include "srse/world.hpp"
#endif

#if defined(FUZZ_REPLAY) || defined(FUZZ_REPLAY_PAYLOAD)
#include "io/frame.hpp"
#include "io/replay.hpp"
#include "run/plugin_loader.hpp"
#include "srse/world.hpp"
#endif

#if !defined(FUZZ_CHECKPOINT) && !defined(FUZZ_CHECKPOINT_PAYLOAD) && !defined(FUZZ_MAZE) && \
    !defined(FUZZ_REPLAY) && !defined(FUZZ_REPLAY_PAYLOAD)
#error "define one of FUZZ_CHECKPOINT, FUZZ_CHECKPOINT_PAYLOAD, FUZZ_MAZE, FUZZ_REPLAY, FUZZ_REPLAY_PAYLOAD"
#endif

namespace {

[[maybe_unused]] std::string_view as_view(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

#if defined(FUZZ_NEEDS_WORLD)
constexpr const char* kWorldFile = "worlds/latent-33-v1.maze";

/// Once per process: checks that the world file is where the checkpoints say it is (the source
/// root is the working directory; without it every restore would stop at the world hash), and
/// pins the grid-maze plugin in memory. restore_animat loads and unloads the plugin for every
/// input; libFuzzer keeps pointers to the coverage counters of every instrumented library it
/// has seen, so an instrumented plugin must never be unmapped (dlclose) while it runs.
/// Returns the pinned plugin.
const srse::Plugin& init_once() {
  static const auto* pinned = [] {
    if (!std::filesystem::is_regular_file(kWorldFile)) {
      std::fprintf(stderr, "fuzz: %s not found: run from the srse source root\n", kWorldFile);
      std::exit(2);
    }
    return new std::shared_ptr<srse::Plugin>(srse::Plugin::load(srse::find_plugin("grid-maze")));
  }();
  return **pinned;
}

/// The frame header of a genuine grid-maze file for kWorldFile with `magic`. The plugin version
/// is the loaded plugin's, so that a new grid-maze version does not stop every input at the
/// version check of restore_animat.
[[maybe_unused]] srse::FrameHeader genuine_header(std::string_view magic) {
  srse::FrameHeader f;
  f.magic = std::string(magic);
  f.srse_version = srse::kVersion;
  f.plugin_name = "grid-maze";
  f.plugin_version = init_once().version();
  f.world_hash = srse::file_hash(kWorldFile);
  return f;
}
#endif

#if defined(FUZZ_CHECKPOINT) || defined(FUZZ_CHECKPOINT_PAYLOAD)
/// Decodes a checkpoint image and, if it is well formed, restores an animat from it.
void load_checkpoint(std::string_view image, const std::filesystem::path& world_override) {
  try {
    const srse::Checkpoint c = srse::decode_checkpoint(image);
    auto animat = srse::restore_animat(c, world_override);
    (void)animat->state_hash();
  } catch (const srse::FormatError&) {
  } catch (const srse::PluginError&) {
  } catch (const srse::WorldError&) {
  } catch (const std::invalid_argument&) {
  }
}
#endif

#if defined(FUZZ_REPLAY_PAYLOAD)
/// Decodes a replay image and, if it is well formed, plays it as `srse replay` would.
void play_replay(std::string_view image) {
  try {
    srse::FrameHeader header;
    srse::ReplayData data = srse::decode_replay(image, &header);
    // As in FUZZ_CHECKPOINT_PAYLOAD: the payload's world file name is not what is being tested.
    data.run.world_file = kWorldFile;
    srse::ReplayPlayer player(std::move(data), std::move(header));
    (void)player.verify();
    player.seek(player.size() / 2);
    (void)player.animat().state_hash();
  } catch (const srse::FormatError&) {
  } catch (const srse::PluginError&) {
  } catch (const srse::WorldError&) {
  } catch (const std::invalid_argument&) {
  }
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#if defined(FUZZ_CHECKPOINT)
  init_once();
  load_checkpoint(as_view(data, size), {});
#elif defined(FUZZ_CHECKPOINT_PAYLOAD)
  init_once();
  // The world file is overridden so that a mutated world_file string in the payload does not
  // stop every input at the world hash; the payload's other fields still reach the plugin.
  static const srse::FrameHeader header = genuine_header(srse::kCheckpointMagic);
  load_checkpoint(srse::encode_frame(header, as_view(data, size)), kWorldFile);
#elif defined(FUZZ_MAZE)
  try {
    srse::GridFormat format;  // grid-maze's: its plugin name, its header keys, and labels
    format.plugins = {"grid-maze"};
    format.keys = {"mask", "perception"};
    format.labels = "123";
    const auto m = srse::parse_grid_file(as_view(data, size), "fuzz.maze", format);
    (void)m;
  } catch (const srse::WorldError&) {
  }
#elif defined(FUZZ_REPLAY)
  try {
    const auto r = srse::decode_replay(as_view(data, size));
    (void)r;
  } catch (const srse::FormatError&) {
  } catch (const srse::PluginError&) {
  } catch (const srse::WorldError&) {
  } catch (const std::invalid_argument&) {
  }
#elif defined(FUZZ_REPLAY_PAYLOAD)
  init_once();
  static const srse::FrameHeader header = genuine_header(srse::kReplayMagic);
  play_replay(srse::encode_frame(header, as_view(data, size)));
#endif
  return 0;
}
