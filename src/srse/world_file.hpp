// srse/world_file.hpp — reading a world file and its `key: value` header (srse-plugin(7), WORLD
// FILES). Header-only; it needs nothing but the C++ standard library and world.hpp.
//
// A world file, as grid-maze's .maze files and the other world files of srse are laid out:
//
//   ; a comment: a line whose first character is ';', anywhere in the file
//   name: latent-33            a header line: `key:` at column 1, the key of [A-Za-z0-9_-]
//   plugin: grid-maze          the value: the rest of the line, without leading and trailing
//                              spaces (it may be empty, and may contain ':')
//   ...                        the body: from the first line that is neither a comment, nor
//                              blank (empty or spaces only), nor a header line; its format is
//                              the plugin's own
//
// Lines end with "\n" or "\r\n". WorldFileReader checks, in file order, so that the first
// offending character is the one reported: no UTF-8 byte-order mark at the start; in a header
// line no tab, only allowed keys, each at most once, no other control character in the value.
// Each failure is a WorldFileError whose what() is one line `file:line:col: reason` (1-based).
//
//   srse::WorldFileReader reader(text, path, {"name", "length"});
//   while (const srse::HeaderLine* h = reader.next_header())
//     if (h->key == "length" && h->value.empty()) reader.fail_value(*h, "empty length");
//   for (std::string_view line; reader.next_line(line);) { /* the body, comments skipped */ }
#pragma once

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <system_error>
#include <vector>

#include <srse/world.hpp>

namespace srse {

/// A problem at a place in a world file. what() is the one line `file:line:column: reason`.
/// A plugin rethrows it as srse::WorldError(e.what()) (world.hpp), or lets it propagate: the
/// host reports any exception from the factory as "plugin NAME: what()".
class WorldFileError : public std::runtime_error {
 public:
  WorldFileError(const std::string& file, int line, int column, const std::string& reason)
      : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                           ": " + reason),
        file_(file), line_(line), column_(column), reason_(reason) {}
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }      ///< 1-based
  int column() const noexcept { return column_; }  ///< 1-based
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  int line_, column_;
  std::string reason_;
};

/// One header line, as read and checked.
struct HeaderLine {
  std::string key;
  std::string value;     ///< without leading and trailing spaces; may be empty
  int line = 0;          ///< 1-based line number
  int value_column = 0;  ///< 1-based column of the value's first character (just past ':' if empty)
};

namespace world_file {

/// A comment line: its first character is ';'.
inline bool is_comment(std::string_view line) { return !line.empty() && line.front() == ';'; }

/// A blank line: empty, or spaces only.
inline bool is_blank(std::string_view line) {
  return line.find_first_not_of(' ') == std::string_view::npos;
}

inline bool is_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

/// Whether `key` is the allowed key `entry`: equal to it, or, for an entry that names a range
/// of keys by their last character ("block-a..block-z"), one of them.
inline bool key_matches(std::string_view entry, std::string_view key) {
  const std::size_t dots = entry.find("..");
  if (dots == std::string_view::npos) return entry == key;
  const std::string_view first = entry.substr(0, dots), last = entry.substr(dots + 2);
  if (first.empty() || first.size() != last.size() || key.size() != first.size()) return false;
  const std::string_view stem = first.substr(0, first.size() - 1);
  return key.substr(0, stem.size()) == stem && last.substr(0, stem.size()) == stem &&
         key.back() >= first.back() && key.back() <= last.back();
}

/// The length of the key of a header line (`key:` at column 1), or 0 if `line` is not one.
inline std::size_t header_key_length(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && is_key_char(line[i])) ++i;
  return (i > 0 && i < line.size() && line[i] == ':') ? i : 0;
}

/// A byte for an error message: printable ASCII quoted ('x'), anything else as "byte 0x0D", so
/// that a stray control character or UTF-8 byte never breaks the one-line message.
inline std::string describe_char(unsigned char c) {
  if (c >= 0x20 && c < 0x7f) return "'" + std::string(1, static_cast<char>(c)) + "'";
  static constexpr char kHex[] = "0123456789ABCDEF";
  return std::string("byte 0x") + kHex[c >> 4] + kHex[c & 0xf];
}

}  // namespace world_file

/// Reads a world file's text line by line: first the header (next_header), then the body
/// (next_line). `text` must outlive the reader.
class WorldFileReader {
 public:
  /// `file` is used only in messages. An empty `allowed_keys` allows every key; an entry
  /// "block-a..block-z" allows each key of that range (world_file::key_matches). Throws
  /// WorldFileError at 1:1 if the text starts with a UTF-8 byte-order mark.
  WorldFileReader(std::string_view text, std::string file, std::vector<std::string> allowed_keys)
      : text_(text), file_(std::move(file)), allowed_(std::move(allowed_keys)) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF")
      fail(1, 1, "the file starts with a UTF-8 byte-order mark (save it without one)");
  }

  /// The next header line, checked, skipping comment and blank lines; nullptr at the end of the
  /// text or at the first line of the body (which next_line() then returns first).
  const HeaderLine* next_header() {
    if (in_body_) return nullptr;
    std::string_view line;
    while (read_raw(line)) {
      if (world_file::is_comment(line) || world_file::is_blank(line)) continue;
      const std::size_t key_len = world_file::header_key_length(line);
      if (key_len == 0) {
        in_body_ = true;
        held_ = line;
        held_valid_ = true;
        return nullptr;
      }
      header_.push_back(check_header_line(line, key_len));
      return &header_.back();
    }
    in_body_ = true;
    return nullptr;
  }

  /// The next line of the body, comment lines skipped (blank lines are returned); false at the
  /// end. Reads (and checks) whatever is left of the header first.
  bool next_line(std::string_view& line) {
    while (next_header() != nullptr) {
    }
    if (held_valid_) {  // line_no_ is still its number
      held_valid_ = false;
      line = held_;
      return true;
    }
    while (read_raw(line))
      if (!world_file::is_comment(line)) return true;
    return false;
  }

  /// The 1-based number of the line last returned or read.
  int line_number() const { return line_no_; }
  /// Every header line read so far, in file order.
  const std::vector<HeaderLine>& header() const { return header_; }
  /// The header line with this key, or nullptr.
  const HeaderLine* find(std::string_view key) const {
    for (const auto& h : header_)
      if (h.key == key) return &h;
    return nullptr;
  }
  /// Whether any line read so far is not blank (comment lines count).
  bool has_content() const { return has_content_; }
  const std::string& file() const { return file_; }

  /// Throws WorldFileError `file:line:column: reason`.
  [[noreturn]] void fail(int line, int column, const std::string& reason) const {
    throw WorldFileError(file_, line, column, reason);
  }
  /// Throws WorldFileError at the value of `h` (for a value the plugin does not accept).
  [[noreturn]] void fail_value(const HeaderLine& h, const std::string& reason) const {
    fail(h.line, h.value_column, reason);
  }

 private:
  // The next line without its line ending; counts it and notes whether it has content.
  bool read_raw(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    line = text_.substr(pos_, nl == std::string_view::npos ? std::string_view::npos : nl - pos_);
    pos_ = (nl == std::string_view::npos) ? text_.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // only the one ending it
    ++line_no_;
    if (!world_file::is_blank(line)) has_content_ = true;
    return true;
  }

  HeaderLine check_header_line(std::string_view line, std::size_t key_len) const {
    if (const auto tab = line.find('\t'); tab != std::string_view::npos)
      fail(line_no_, static_cast<int>(tab) + 1, "tab characters are not allowed");
    HeaderLine h;
    h.key = std::string(line.substr(0, key_len));
    h.line = line_no_;
    check_key(h.key);
    for (std::size_t i = key_len + 1; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c < 0x20 || c == 0x7f)
        fail(line_no_, static_cast<int>(i) + 1,
             "unexpected control character " + world_file::describe_char(c) + " in a header line");
    }
    const std::string_view raw = line.substr(key_len + 1);
    const std::size_t first = raw.find_first_not_of(' ');
    if (first != std::string_view::npos)
      h.value = std::string(raw.substr(first, raw.find_last_not_of(' ') - first + 1));
    h.value_column = static_cast<int>(key_len + 2 + (h.value.empty() ? 0 : first));
    return h;
  }

  void check_key(const std::string& key) const {
    const auto allows = [&](const std::string& entry) { return world_file::key_matches(entry, key); };
    if (!allowed_.empty() && std::none_of(allowed_.begin(), allowed_.end(), allows)) {
      std::string list;
      for (const auto& k : allowed_) list += (list.empty() ? "" : ", ") + k;
      fail(line_no_, 1, "unknown header key '" + key + "' (allowed: " + list + ")");
    }
    if (const HeaderLine* first = find(key))
      fail(line_no_, 1,
           "duplicate header key '" + key + "' (first given on line " +
               std::to_string(first->line) + ")");
  }

  std::string_view text_;
  std::string file_;
  std::vector<std::string> allowed_;
  std::vector<HeaderLine> header_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
  bool has_content_ = false;
  bool in_body_ = false;
  std::string_view held_;  // the line that ended the header, returned first by next_line()
  bool held_valid_ = false;
};

/// "1 MiB", "64 KiB" or "1000 bytes": a size limit for a message.
inline std::string size_text(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= 1024 && bytes % 1024 == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

/// The text of the world file at `path` (WorldConfig::world_file: read it by name, once; it may
/// be /proc/self/fd/N). Throws WorldError "path: cannot open: <reason>" when it cannot be read
/// (no such file, a directory) and "path:1:1: file is larger than 1 MiB" when it has more than
/// `max_bytes`; nothing past max_bytes + 1 is read.
inline std::string read_world_text(const std::string& path, std::size_t max_bytes = std::size_t{1} << 20) {
  const auto cannot_open = [&](int err) {
    throw WorldError(path + ": cannot open: " + std::system_category().message(err));
  };
  errno = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) cannot_open(errno);
  std::string text;
  std::array<char, 65536> buffer;
  while (text.size() <= max_bytes) {
    errno = 0;
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), file.get());
    text.append(buffer.data(), n);
    if (n < buffer.size()) {
      // A directory opens on Linux and fails here with EISDIR.
      if (std::ferror(file.get())) cannot_open(errno != 0 ? errno : EIO);
      break;
    }
  }
  if (text.size() > max_bytes) throw WorldError(WorldFileError(path, 1, 1, "file is larger than " + size_text(max_bytes)).what());
  return text;
}

}  // namespace srse
