// io/frame.hpp — the fixed header that frames every checkpoint (.srck) and replay (.srr) file
// (srse-files(5)). All integers little-endian:
//
//   offset  size  field
//   0       8     magic: "SRSECKPT" (checkpoint) or "SRSEREPL" (replay)
//   8       4     u32 format version (kFormatVersion)
//   12      4     u32 header length H: bytes from offset 0 to the end of the header checksum
//   16      2+n   srse version: u16 length n (<= 64), then n bytes
//   ..      2+n   plugin name, likewise
//   ..      2+n   plugin version, likewise
//   ..      8     u64 FNV-1a 64 of the world file's bytes
//   ..      8     u64 payload length P
//   ..      8     u64 FNV-1a 64 of the payload
//   H-8     8     u64 FNV-1a 64 of bytes 0 .. H-9 (the header checksum)
//   H       P     payload: a Cereal portable-binary archive
//
// The file is exactly H + P bytes. A reader checks, in this order, the size, magic, format
// version, header length, header checksum, the file size against H + P, and the payload
// checksum; nothing reaches Cereal before all of these pass.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/state_archive.hpp"

namespace srse {

/// 2: the state hashes recorded in replays cover every field of the saved state.
/// 3: replays store cheap marks per event and seek points placed by a byte budget instead of
/// four state hashes per event and a state every 100 events (replay.hpp).
/// 4: hypothesis management (paper §2.3): the saved state holds the free hypothesis ids,
/// temporal tokens, studies and counters, and srse run's default is --differentiation on.
/// Older files of either kind are refused, naming the remedy (frame.cpp).
inline constexpr std::uint32_t kFormatVersion = 4;
inline constexpr std::string_view kCheckpointMagic = "SRSECKPT";
inline constexpr std::string_view kReplayMagic = "SRSEREPL";

struct FrameHeader {
  std::string magic;  ///< one of the two magics
  std::uint32_t format_version = kFormatVersion;
  std::string srse_version;
  std::string plugin_name;
  std::string plugin_version;
  std::uint64_t world_hash = 0;
  std::uint64_t payload_length = 0;
  std::uint64_t payload_checksum = 0;
  std::uint32_t header_length = 0;  ///< filled by encode/decode
};

/// FNV-1a 64 of bytes.
std::uint64_t fnv1a(std::string_view bytes);
/// FNV-1a 64 of a file's bytes; throws FormatError "world file: cannot read" if unreadable.
std::uint64_t file_hash(const std::filesystem::path& path);

/// Header + payload as one file image (fills length and checksum from `payload`).
std::string encode_frame(FrameHeader header, std::string_view payload);
/// The header alone, for a payload of `payload_length` bytes whose FNV-1a 64 is
/// `payload_checksum` (a file streamed, whose header is written last). Its size does not
/// depend on the two numbers.
std::string encode_frame_header(FrameHeader header, std::uint64_t payload_length,
                                std::uint64_t payload_checksum);
/// Checks the frame of `image` (expecting `magic`) and returns the header; `payload` is set to
/// the payload's bytes. Throws FormatError naming what failed (magic, version, header, size,
/// checksum).
FrameHeader decode_frame(std::string_view image, std::string_view magic, std::string_view& payload);

/// Reads a whole file (at most `max_bytes`); throws FormatError.
std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes = 1ull << 32);
/// Reads a checkpoint or replay file in two stages: its first bytes, whose header is checked
/// (the magic, `magic` or either when empty, then the version, the length, the checksum and the
/// fields), then, once the file's size is the header's length plus the payload length it gives
/// and at most `max_bytes`, the rest. A file that is not one is refused having read at most the
/// longest header (246 bytes). Throws FormatError; the image is then checked by decode_frame.
std::string read_frame_file(const std::filesystem::path& path, std::string_view magic = {},
                            std::uint64_t max_bytes = 1ull << 32);

}  // namespace srse
