#include "io/frame.hpp"

#include <fstream>

#include "srse/types.hpp"

namespace srse {

namespace {

void put_u16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out += static_cast<char>(v >> (8 * i));
}
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>(v >> (8 * i));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>(v >> (8 * i));
}
void put_str(std::string& out, const std::string& s) {
  if (s.size() > 64) throw FormatError("header: a name is longer than 64 bytes");
  put_u16(out, static_cast<std::uint16_t>(s.size()));
  out += s;
}

// A bounds-checked little-endian reader over the header bytes.
struct Reader {
  std::string_view bytes;
  std::size_t pos = 0;
  std::uint64_t get(int n, const char* what) {
    if (bytes.size() - pos < std::size_t(n))
      throw FormatError(std::string("header: truncated in ") + what);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(static_cast<unsigned char>(bytes[pos + i])) << (8 * i);
    pos += n;
    return v;
  }
  std::string str(const char* what) {
    const auto n = get(2, what);
    if (n > 64) throw FormatError(std::string("header: ") + what + " is longer than 64 bytes");
    if (bytes.size() - pos < n) throw FormatError(std::string("header: truncated in ") + what);
    std::string s(bytes.substr(pos, n));
    pos += n;
    return s;
  }
};

constexpr std::size_t kMinHeader = 8 + 4 + 4 + 3 * 2 + 4 * 8;
constexpr std::size_t kMaxHeader = kMinHeader + 3 * 64;

}  // namespace

std::uint64_t fnv1a(std::string_view bytes) {
  StateHasher h;
  h.bytes(bytes.data(), bytes.size());
  return h.value();
}

std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FormatError("no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw FormatError("not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw FormatError("cannot read: " + ec.message());
  if (size > max_bytes) throw FormatError("file is larger than " + std::to_string(max_bytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) throw FormatError("cannot read");
  return bytes;
}

std::uint64_t file_hash(const std::filesystem::path& path) {
  try {
    return fnv1a(read_file(path, 1ull << 30));
  } catch (const FormatError& e) {
    throw FormatError("world file " + path.string() + ": " + e.what());
  }
}

std::string encode_frame(FrameHeader h, std::string_view payload) {
  std::string out = encode_frame_header(std::move(h), payload.size(), fnv1a(payload));
  out.append(payload);
  return out;
}

std::string encode_frame_header(FrameHeader h, std::uint64_t payload_length,
                                std::uint64_t payload_checksum) {
  std::string out(h.magic);
  put_u32(out, h.format_version);
  const std::size_t length_at = out.size();
  put_u32(out, 0);  // header length, filled below
  put_str(out, h.srse_version);
  put_str(out, h.plugin_name);
  put_str(out, h.plugin_version);
  put_u64(out, h.world_hash);
  put_u64(out, payload_length);
  put_u64(out, payload_checksum);
  const auto header_length = static_cast<std::uint32_t>(out.size() + 8);
  for (int i = 0; i < 4; ++i) out[length_at + i] = static_cast<char>(header_length >> (8 * i));
  put_u64(out, fnv1a(out));
  return out;
}

namespace {

// The header of `image` (the whole file, or at least its first kMaxHeader bytes): magic
// (`magic`, or either when empty), version, length, checksum and fields, checked in that order.
FrameHeader decode_header(std::string_view image, std::string_view magic) {
  if (image.size() < 16) throw FormatError("size: " + std::to_string(image.size()) +
                                           " bytes is too short for a header");
  FrameHeader h;
  h.magic = std::string(image.substr(0, 8));
  if (magic.empty() && (h.magic == kCheckpointMagic || h.magic == kReplayMagic)) magic = h.magic;
  if (h.magic != magic) {
    const bool other = h.magic == kCheckpointMagic || h.magic == kReplayMagic;
    throw FormatError(std::string("magic: ") +
                      (other ? "this is a " + std::string(h.magic == kReplayMagic ? "replay" : "checkpoint") +
                                   " file, not a " + (magic == kReplayMagic ? "replay" : "checkpoint")
                             : std::string("not an srse file")));
  }
  Reader r{image, 8};
  h.format_version = static_cast<std::uint32_t>(r.get(4, "format version"));
  if (h.format_version > kFormatVersion)
    throw FormatError("version: format version " + std::to_string(h.format_version) +
                      " is newer than this srse (reads " + std::to_string(kFormatVersion) + ")");
  if (h.format_version == 0) throw FormatError("version: format version 0 is not valid");
  // Format 4 added hypothesis management to the saved state and made it the model's default;
  // format 3 changed a replay's payload (marks per event, budgeted seek points) and format 2
  // what its hashes cover. An older file of either kind is refused; srse-files(5) says which
  // options give the same run again.
  if (h.format_version < kFormatVersion)
    throw FormatError("version: " + std::string(magic == kReplayMagic ? "replay" : "checkpoint") +
                      " format version " + std::to_string(h.format_version) + ", this srse reads " +
                      std::to_string(kFormatVersion) +
                      (magic == kReplayMagic ? ": re-record it (srse-files(5), format version: the same run)"
                                             : ": resume it with the srse that wrote it, or run it again "
                                               "(srse-files(5), format version: the same run)"));
  h.header_length = static_cast<std::uint32_t>(r.get(4, "header length"));
  if (h.header_length < kMinHeader || h.header_length > kMaxHeader)
    throw FormatError("header: header length " + std::to_string(h.header_length) + " is impossible");
  if (h.header_length > image.size())
    throw FormatError("size: " + std::to_string(image.size()) +
                      " bytes is shorter than the header (" + std::to_string(h.header_length) + ")");
  const std::string_view header = image.substr(0, h.header_length);
  r.bytes = header;
  // The header checksum is checked before any field past the length is trusted.
  Reader tail{header, h.header_length - 8};
  if (tail.get(8, "header checksum") != fnv1a(header.substr(0, h.header_length - 8)))
    throw FormatError("checksum: the header checksum does not match (the header is corrupt)");
  h.srse_version = r.str("srse version");
  h.plugin_name = r.str("plugin name");
  h.plugin_version = r.str("plugin version");
  h.world_hash = r.get(8, "world hash");
  h.payload_length = r.get(8, "payload length");
  h.payload_checksum = r.get(8, "payload checksum");
  if (r.pos + 8 != h.header_length) throw FormatError("header: header length does not match its fields");
  return h;
}

// "size: the file has N bytes, its header says M" unless it has exactly the header's bytes.
void check_size(const FrameHeader& h, std::uint64_t size) {
  const std::uint64_t expected = std::uint64_t(h.header_length) + h.payload_length;
  if (size != expected)
    throw FormatError("size: the file has " + std::to_string(size) + " bytes, its header says " +
                      std::to_string(expected) + (size < expected ? " (truncated)" : ""));
}

}  // namespace

FrameHeader decode_frame(std::string_view image, std::string_view magic, std::string_view& payload) {
  FrameHeader h = decode_header(image, magic);
  check_size(h, image.size());
  payload = image.substr(h.header_length);
  if (fnv1a(payload) != h.payload_checksum)
    throw FormatError("checksum: the payload checksum does not match (the payload is corrupt)");
  return h;
}

std::string read_frame_file(const std::filesystem::path& path, std::string_view magic, std::uint64_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FormatError("no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw FormatError("not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError("cannot read");
  // The header first (the whole file when it is shorter): nothing more is read of a file that
  // is not a checkpoint or replay, or whose size is not the one its header gives.
  std::string bytes(kMaxHeader, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  const FrameHeader h = decode_header(bytes, magic);
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw FormatError("cannot read: " + ec.message());
  check_size(h, size);
  if (size > max_bytes) throw FormatError("file is larger than " + std::to_string(max_bytes) + " bytes");
  const std::size_t start = bytes.size();
  bytes.resize(size);
  if (!in.read(bytes.data() + start, static_cast<std::streamsize>(size - start)) ||
      in.peek() != std::ifstream::traits_type::eof())
    throw FormatError("cannot read (it changed while being read?)");
  return bytes;
}

}  // namespace srse
