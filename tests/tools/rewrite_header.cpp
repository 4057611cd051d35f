// rewrite_header IN OUT FIELD [VALUE] — a hostile file for the tests, with every checksum
// recomputed, so that only srse's own rules (not a checksum) can refuse it:
//   plugin-name V | plugin-version V   the frame of a checkpoint or replay, one header field changed;
//   run-trials N | run-goal TEXT       a checkpoint or replay whose run settings say so;
//   shard-checksum                     a shard file (srse sweep --shard) edited by hand, its
//                                      '# end' line made to match its rows again.
#include <cstdio>
#include <exception>
#include <string>

#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/frame.hpp"
#include "io/payload_codec.hpp"
#include "io/replay.hpp"

namespace {

// The shard's '# end R rows, checksum C' line for the rows between line 7 and it.
std::string reframe_shard(const std::string& text) {
  std::size_t at = 0;
  for (int line = 0; line < 6; ++line) at = text.find('\n', at) + 1;
  const std::size_t end = text.rfind("# end ");
  if (at == 0 || end == std::string::npos || end < at) throw std::runtime_error("not a shard file");
  const std::string rows = text.substr(at, end - at);
  std::size_t count = 0;
  for (const char c : rows) count += c == '\n';
  char line[80];
  std::snprintf(line, sizeof line, "# end %zu rows, checksum %016llx\n", count,
                static_cast<unsigned long long>(srse::fnv1a(rows)));
  return text.substr(0, end) + line;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: rewrite_header IN OUT plugin-name|plugin-version|run-trials|run-goal VALUE\n"
                         "       rewrite_header IN OUT shard-checksum\n");
    return 2;
  }
  try {
    const std::string image = srse::read_file(argv[1]);
    const std::string field = argv[3];
    if (field == "shard-checksum") {
      srse::write_file_atomically(argv[2], reframe_shard(image));
      return 0;
    }
    if (argc != 5) throw std::runtime_error(field + " needs a VALUE");
    const std::string value = argv[4];
    const bool replay = image.compare(0, 8, srse::kReplayMagic) == 0;
    std::string_view payload;
    srse::FrameHeader h = srse::decode_frame(image, replay ? srse::kReplayMagic : srse::kCheckpointMagic, payload);
    if (field == "plugin-name" || field == "plugin-version") {
      (field == "plugin-name" ? h.plugin_name : h.plugin_version) = value;
      srse::write_file_atomically(argv[2], srse::encode_frame(h, payload));
      return 0;
    }
    if (field != "run-trials" && field != "run-goal") throw std::runtime_error("unknown field " + field);
    auto set = [&](srse::RunConfig& run) {
      if (field == "run-trials") run.trials = std::stoull(value);
      else run.goal = value;
    };
    if (replay) {
      srse::ReplayData d = srse::decode_replay(image);
      set(d.run);
      srse::write_file_atomically(argv[2], srse::encode_replay(d, h));
    } else {
      auto p = srse::payload::decode<srse::CheckpointPayload>(payload, "checkpoint");
      set(p.run);
      h.magic = std::string(srse::kCheckpointMagic);
      srse::write_file_atomically(argv[2], srse::encode_frame(h, srse::payload::encode(p)));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rewrite_header: %s\n", e.what());
    return 1;
  }
  return 0;
}
