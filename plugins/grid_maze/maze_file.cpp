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
#include <srse/world_file.hpp>

namespace srse::maze {
namespace {

constexpr std::array<const char*, 5> kAllowedKeys = {"name", "plugin", "description", "mask",
                                                     "perception"};
constexpr std::string_view kPluginName = "grid-maze";

[[noreturn]] void fail(const std::string& file, int line, int col, const std::string& reason) {
  throw WorldError(WorldFileError(file, line, col, reason).what());
}

struct GridRow {
  std::string cells;
  int line = 0;  // 1-based file line, for error positions found after the last line
};

struct Position {
  int line = 0;
  int col = 0;  // 1-based
};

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

// One parse: what the lines read so far have established. Each line is checked as it is read
// (the header by WorldFileReader, srse/world_file.hpp), so that the first offending character in
// the file is the one reported; what can only be known at the end (a missing S, an unreachable
// G) is checked by finish().
class MazeParser {
 public:
  explicit MazeParser(const WorldFileReader& reader) : reader_(reader) {}

  void read_header_line(const HeaderLine& h);
  void read_line(std::string_view line, int line_no);
  MazeFile finish();

 private:
  void read_grid_row(std::string_view line, int line_no);
  void mark_start_or_end(char c, Position at);
  void check_complete() const;
  [[noreturn]] void fail(int line, int col, const std::string& reason) const {
    reader_.fail(line, col, reason);
  }

  const WorldFileReader& reader_;
  MazeFile maze_;
  std::vector<GridRow> rows_;
  int pending_blank_line_ = 0;  // first blank line seen since the last grid row, 0 if none
  std::optional<Position> start_, end_;
};

// Keys, duplicates and control characters were checked by the reader; the values are the maze's.
void MazeParser::read_header_line(const HeaderLine& h) {
  if (h.key == "name" && h.value.empty()) reader_.fail_value(h, "empty value for header key 'name'");
  if (h.key == "plugin" && h.value != kPluginName)
    reader_.fail_value(h, "plugin must be 'grid-maze', not '" + h.value + "'");
  if (h.key == "mask" && !parse_mask(h.value))
    reader_.fail_value(h, "mask must be 'walls' or 'none', not '" + h.value + "'");
  if (h.key == "perception" && !parse_perception(h.value))
    reader_.fail_value(h, "perception must be 'place' or 'walls', not '" + h.value + "'");
  if (h.key == "name") maze_.name = h.value;
  if (h.key == "mask") maze_.mask = *parse_mask(h.value);
  if (h.key == "perception") maze_.perception = *parse_perception(h.value);
  maze_.header.emplace_back(h.key, h.value);
}

// A line after the header (comment lines are skipped by the reader).
void MazeParser::read_line(std::string_view line, int line_no) {
  if (world_file::is_blank(line)) {
    if (!rows_.empty() && pending_blank_line_ == 0) pending_blank_line_ = line_no;
    return;
  }
  if (const auto tab = line.find('\t'); tab != std::string_view::npos) {
    fail(line_no, static_cast<int>(tab) + 1, "tab characters are not allowed");
  }
  if (world_file::header_key_length(line) > 0) {
    fail(line_no, 1, "header line after the grid (header lines come first)");
  }
  read_grid_row(line, line_no);
}

void MazeParser::read_grid_row(std::string_view line, int line_no) {
  if (pending_blank_line_ != 0) {
    fail(pending_blank_line_, 1, "blank line inside the grid");
  }
  if (static_cast<int>(rows_.size()) >= kMaxRows) {
    fail(line_no, 1, "grid has more than " + std::to_string(kMaxRows) + " rows");
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    const int col = static_cast<int>(i) + 1;
    if (col > kMaxCols) {
      fail(line_no, col,
           "grid row is longer than " + std::to_string(kMaxCols) + " columns");
    }
    const char c = line[i];
    if (c == 'S' || c == 'G') {
      mark_start_or_end(c, Position{line_no, col});
    } else if (c != '#' && c != '.') {
      fail(line_no, col,
           "unexpected character " + world_file::describe_char(static_cast<unsigned char>(c)) +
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
    fail(at.line, at.col,
         std::string("second ") + what + " (the first is at line " + std::to_string(seen->line) +
             ", column " + std::to_string(seen->col) + ")");
  }
  seen = at;
  (c == 'S' ? maze_.start_row : maze_.end_row) = static_cast<int>(rows_.size());
  (c == 'S' ? maze_.start_col : maze_.end_col) = at.col - 1;
}

void MazeParser::check_complete() const {
  if (!reader_.has_content()) fail(1, 1, "empty file");
  if (rows_.empty()) fail(1, 1, "the file has no grid");
  if (maze_.name.empty()) fail(1, 1, "missing 'name' header");
  const int first_grid_line = rows_.front().line;
  if (!start_) fail(first_grid_line, 1, "the grid has no start 'S'");
  if (!end_) fail(first_grid_line, 1, "the grid has no end 'G'");
}

MazeFile MazeParser::finish() {
  check_complete();
  fill_grid(maze_, rows_);
  // A maze whose end cannot be reached can never finish a trial, which would make every run on
  // it hang rather than fail.
  if (!end_reachable(maze_)) {
    fail(end_->line, end_->col, "end location is not reachable from the start");
  }
  return std::move(maze_);
}

}  // namespace

std::optional<Mask> parse_mask(std::string_view text) {
  if (text == "none") return Mask::kNone;
  if (text == "walls") return Mask::kWalls;
  return std::nullopt;
}

std::optional<Perception> parse_perception(std::string_view text) {
  if (text == "place") return Perception::kPlace;
  if (text == "walls") return Perception::kWalls;
  return std::nullopt;
}

MazeFile parse_maze(std::string_view text, const std::string& filename) {
  try {
    if (text.size() > kMaxFileBytes) fail(filename, 1, 1, "file is larger than 1 MiB");
    WorldFileReader reader(text, filename, {kAllowedKeys.begin(), kAllowedKeys.end()});
    MazeParser parser(reader);
    while (const HeaderLine* h = reader.next_header()) parser.read_header_line(*h);
    for (std::string_view line; reader.next_line(line);) parser.read_line(line, reader.line_number());
    return parser.finish();
  } catch (const WorldFileError& e) {
    throw WorldError(e.what());
  }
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
