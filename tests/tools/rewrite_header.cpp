// rewrite_header IN OUT FIELD VALUE — a hostile file for the tests: the frame of a checkpoint or
// replay re-encoded with one header field changed and every checksum recomputed, so that only
// srse's own rules (not a checksum) can refuse it. FIELD: plugin-name | plugin-version.
#include <cstdio>
#include <exception>
#include <string>

#include "io/atomic_file.hpp"
#include "io/frame.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: rewrite_header IN OUT plugin-name|plugin-version VALUE\n");
    return 2;
  }
  try {
    const std::string image = srse::read_file(argv[1]);
    const std::string_view magic = image.compare(0, 8, srse::kReplayMagic) == 0
                                       ? srse::kReplayMagic
                                       : srse::kCheckpointMagic;
    std::string_view payload;
    srse::FrameHeader h = srse::decode_frame(image, magic, payload);
    const std::string field = argv[3];
    if (field == "plugin-name") h.plugin_name = argv[4];
    else if (field == "plugin-version") h.plugin_version = argv[4];
    else throw std::runtime_error("unknown field " + field);
    srse::write_file_atomically(argv[2], srse::encode_frame(h, payload));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rewrite_header: %s\n", e.what());
    return 1;
  }
  return 0;
}
