// grid_maze/maze_file.cpp — the `.maze` parser. The rules are listed in maze_file.hpp.
#include "maze_file.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <system_error>

#include <srse/world.hpp>

namespace srse::maze {
namespace {

constexpr std::array<std::string_view, 3> kAllowedKeys = {"name", "plugin", "description"};
constexpr std::string_view kPluginName = "grid-maze";

[[noreturn]] void fail(const std::string& file, int line, int col, const std::string& reason) {
  throw WorldError(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + reason);
}

// Printable characters are shown quoted; anything else as a byte value, so that a stray control
// character or UTF-8 byte never breaks the one-line error message.
std::string describe_char(unsigned char c) {
  if (c >= 0x20 && c < 0x7f) return "'" + std::string(1, static_cast<char>(c)) + "'";
  static constexpr char kHex[] = "0123456789ABCDEF";
  return std::string("byte 0x") + kHex[c >> 4] + kHex[c & 0xf];
}

bool is_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

// A header line is `key:` at the very start of the line. Grid rows can never look like this,
// because no grid character is a key character followed by ':'. Returns the key length, or 0.
std::size_t header_key_length(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && is_key_char(line[i])) ++i;
  return (i > 0 && i < line.size() && line[i] == ':') ? i : 0;
}

bool is_blank(std::string_view line) {
  return line.find_first_not_of(' ') == std::string_view::npos;
}

std::string_view trim_spaces(std::string_view s) {
  const auto first = s.find_first_not_of(' ');
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(' ');
  return s.substr(first, last - first + 1);
}

struct GridRow {
  std::string cells;
  int line = 0;  // 1-based file line, for error positions found after the last line
};

struct Position {
  int line = 0;
  int col = 0;  // 1-based
};

// The line that starts at `pos`, without its '\n'; moves `pos` past it. CRLF files are accepted:
// only the '\r' that ends a line is a line-ending character.
std::string_view next_line(std::string_view text, std::size_t& pos) {
  const std::size_t nl = text.find('\n', pos);
  std::string_view line =
      text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
  pos = (nl == std::string_view::npos) ? text.size() : nl + 1;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

// A header value is free text, but not control characters (tabs were reported before this).
void check_no_control_chars(std::string_view line, std::size_t from, const std::string& filename,
                            int line_no) {
  for (std::size_t i = from; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 || c == 0x7f) {
      fail(filename, line_no, static_cast<int>(i) + 1,
           "unexpected control character " + describe_char(c) + " in a header line");
    }
  }
}

// Pads every row with walls to the longest row and lists the open cells, row-major.
void fill_grid(MazeFile& maze, std::vector<GridRow>& rows) {
  maze.rows = static_cast<int>(rows.size());
  maze.cols = 0;
  for (const auto& r : rows) maze.cols = std::max(maze.cols, static_cast<int>(r.cells.size()));
  maze.grid.reserve(rows.size());
  for (auto& r : rows) {
    r.cells.resize(static_cast<std::size_t>(maze.cols), '#');  // missing cells are walls
    maze.grid.push_back(std::move(r.cells));
  }
  for (int r = 0; r < maze.rows; ++r) {
    for (int c = 0; c < maze.cols; ++c) {
      if (maze.is_open(r, c)) maze.open_cells.emplace_back(r, c);
    }
  }
}

// Breadth-first search from S by N/E/S/W moves through open cells.
bool end_reachable(const MazeFile& maze) {
  const auto index = [&](int r, int c) {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(maze.cols) +
           static_cast<std::size_t>(c);
  };
  std::vector<bool> seen(static_cast<std::size_t>(maze.rows) * static_cast<std::size_t>(maze.cols));
  std::deque<std::pair<int, int>> frontier{{maze.start_row, maze.start_col}};
  seen[index(maze.start_row, maze.start_col)] = true;
  static constexpr int kDr[] = {-1, 0, 1, 0};
  static constexpr int kDc[] = {0, 1, 0, -1};
  while (!frontier.empty()) {
    const auto [r, c] = frontier.front();
    frontier.pop_front();
    for (int d = 0; d < 4; ++d) {
      const int nr = r + kDr[d], nc = c + kDc[d];
      if (maze.is_open(nr, nc) && !seen[index(nr, nc)]) {
        seen[index(nr, nc)] = true;
        frontier.emplace_back(nr, nc);
      }
    }
  }
  return seen[index(maze.end_row, maze.end_col)];
}

// One parse: what the lines read so far have established. Each line is checked as it is read,
// so that the first offending character in the file is the one reported; what can only be
// known at the end (a missing S, an unreachable G) is checked by finish().
class MazeParser {
 public:
  explicit MazeParser(const std::string& filename) : filename_(filename) {}

  void read_line(std::string_view line, int line_no);
  MazeFile finish();

 private:
  void read_header_line(std::string_view line, int line_no, std::size_t key_len);
  void check_key(const std::string& key, int line_no) const;
  void check_value(const std::string& key, const std::string& value, int line_no,
                   int value_col) const;
  void read_grid_row(std::string_view line, int line_no);
  void mark_start_or_end(char c, Position at);
  void check_complete() const;

  const std::string& filename_;
  MazeFile maze_;
  std::vector<int> header_lines_;  // parallel to maze_.header, for the duplicate-key message
  std::vector<GridRow> rows_;
  int pending_blank_line_ = 0;  // first blank line seen since the last grid row, 0 if none
  bool any_content_ = false;    // any line that is not blank (comments count)
  std::optional<Position> start_, end_;
};

void MazeParser::read_line(std::string_view line, int line_no) {
  if (!line.empty() && line.front() == ';') {
    any_content_ = true;
    return;  // comments are free text, anywhere
  }
  if (is_blank(line)) {
    if (!rows_.empty() && pending_blank_line_ == 0) pending_blank_line_ = line_no;
    return;
  }
  any_content_ = true;
  if (const auto tab = line.find('\t'); tab != std::string_view::npos) {
    fail(filename_, line_no, static_cast<int>(tab) + 1, "tab characters are not allowed");
  }
  if (const std::size_t key_len = header_key_length(line); key_len > 0) {
    read_header_line(line, line_no, key_len);
  } else {
    read_grid_row(line, line_no);
  }
}

void MazeParser::read_header_line(std::string_view line, int line_no, std::size_t key_len) {
  if (!rows_.empty()) {
    fail(filename_, line_no, 1, "header line after the grid (header lines come first)");
  }
  const std::string key(line.substr(0, key_len));
  check_key(key, line_no);
  check_no_control_chars(line, key_len + 1, filename_, line_no);
  const std::string_view raw_value = line.substr(key_len + 1);
  const std::string value(trim_spaces(raw_value));
  // Point value errors at the value itself (or just past the ':' when it is missing).
  const int value_col =
      static_cast<int>(key_len + 2 + (value.empty() ? 0 : raw_value.find_first_not_of(' ')));
  check_value(key, value, line_no, value_col);
  if (key == "name") maze_.name = value;
  maze_.header.emplace_back(key, value);
  header_lines_.push_back(line_no);
}

void MazeParser::check_key(const std::string& key, int line_no) const {
  if (std::find(kAllowedKeys.begin(), kAllowedKeys.end(), key) == kAllowedKeys.end()) {
    fail(filename_, line_no, 1,
         "unknown header key '" + key + "' (allowed: name, plugin, description)");
  }
  for (std::size_t i = 0; i < maze_.header.size(); ++i) {
    if (maze_.header[i].first == key) {
      fail(filename_, line_no, 1,
           "duplicate header key '" + key + "' (first given on line " +
               std::to_string(header_lines_[i]) + ")");
    }
  }
}

void MazeParser::check_value(const std::string& key, const std::string& value, int line_no,
                             int value_col) const {
  if (key == "name" && value.empty()) {
    fail(filename_, line_no, value_col, "empty value for header key 'name'");
  }
  if (key == "plugin" && value != kPluginName) {
    fail(filename_, line_no, value_col, "plugin must be 'grid-maze', not '" + value + "'");
  }
}

void MazeParser::read_grid_row(std::string_view line, int line_no) {
  if (pending_blank_line_ != 0) {
    fail(filename_, pending_blank_line_, 1, "blank line inside the grid");
  }
  if (static_cast<int>(rows_.size()) >= kMaxRows) {
    fail(filename_, line_no, 1, "grid has more than " + std::to_string(kMaxRows) + " rows");
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    const int col = static_cast<int>(i) + 1;
    if (col > kMaxCols) {
      fail(filename_, line_no, col,
           "grid row is longer than " + std::to_string(kMaxCols) + " columns");
    }
    const char c = line[i];
    if (c == 'S' || c == 'G') {
      mark_start_or_end(c, Position{line_no, col});
    } else if (c != '#' && c != '.') {
      fail(filename_, line_no, col,
           "unexpected character " + describe_char(static_cast<unsigned char>(c)) +
               " in the grid (expected '#', '.', 'S' or 'G')");
    }
  }
  rows_.push_back(GridRow{std::string(line), line_no});
}

// `c` is 'S' or 'G', found at `at` in the row being read (not yet in rows_).
void MazeParser::mark_start_or_end(char c, Position at) {
  auto& seen = (c == 'S') ? start_ : end_;
  const char* what = (c == 'S') ? "start 'S'" : "end 'G'";
  if (seen) {
    fail(filename_, at.line, at.col,
         std::string("second ") + what + " (the first is at line " + std::to_string(seen->line) +
             ", column " + std::to_string(seen->col) + ")");
  }
  seen = at;
  (c == 'S' ? maze_.start_row : maze_.end_row) = static_cast<int>(rows_.size());
  (c == 'S' ? maze_.start_col : maze_.end_col) = at.col - 1;
}

void MazeParser::check_complete() const {
  if (!any_content_) fail(filename_, 1, 1, "empty file");
  if (rows_.empty()) fail(filename_, 1, 1, "the file has no grid");
  if (maze_.name.empty()) fail(filename_, 1, 1, "missing 'name' header");
  const int first_grid_line = rows_.front().line;
  if (!start_) fail(filename_, first_grid_line, 1, "the grid has no start 'S'");
  if (!end_) fail(filename_, first_grid_line, 1, "the grid has no end 'G'");
}

MazeFile MazeParser::finish() {
  check_complete();
  fill_grid(maze_, rows_);
  // A maze whose end cannot be reached can never finish a trial, which would make every run on
  // it hang rather than fail.
  if (!end_reachable(maze_)) {
    fail(filename_, end_->line, end_->col, "end location is not reachable from the start");
  }
  return std::move(maze_);
}

}  // namespace

MazeFile parse_maze(std::string_view text, const std::string& filename) {
  if (text.size() > kMaxFileBytes) fail(filename, 1, 1, "file is larger than 1 MiB");
  if (text.substr(0, 3) == "\xEF\xBB\xBF")
    fail(filename, 1, 1, "the file starts with a UTF-8 byte-order mark (save it without one)");
  MazeParser parser(filename);
  int line_no = 0;
  for (std::size_t pos = 0; pos < text.size();) parser.read_line(next_line(text, pos), ++line_no);
  return parser.finish();
}

MazeFile load_maze(const std::string& path) {
  const auto cannot_open = [&](int err) {
    throw WorldError(path + ": cannot open: " + std::system_category().message(err));
  };
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                        &std::fclose);
  if (!file) cannot_open(errno);
  std::string text;
  std::array<char, 65536> buffer;
  // Read at most one byte past the limit: enough to know the file is too large without
  // reading an arbitrarily large file into memory.
  while (text.size() <= kMaxFileBytes) {
    errno = 0;
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), file.get());
    text.append(buffer.data(), n);
    if (n < buffer.size()) {
      // A directory opens fine on Linux and fails here with EISDIR.
      if (std::ferror(file.get())) cannot_open(errno != 0 ? errno : EIO);
      break;
    }
  }
  if (text.size() > kMaxFileBytes) fail(path, 1, 1, "file is larger than 1 MiB");
  return parse_maze(text, path);
}

}  // namespace srse::maze
