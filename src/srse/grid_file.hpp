// srse/grid_file.hpp — reading a grid world file, the `.maze` format (srse-maze(5); srse-plugin(7),
// GRID FILES). Header-only; it needs nothing but the C++ standard library and the other SDK headers.
//
// A grid file is a `key: value` header (srse/world_file.hpp) followed by a grid of characters:
//
//   ; comment lines start with ';' and may appear anywhere
//   name: latent-33          (required, not empty)
//   plugin: grid-maze        (optional; if present, one of GridFormat::plugins)
//   description: free text   (optional)
//   mask: walls              (a key of GridFormat::keys: the plugin checks the value)
//   #########
//   #...G####                '#' a wall, '.' an open cell, 'S' the start (exactly one),
//   #.##1####                'G' the end (exactly one), and any character of
//   #...S..##                GridFormat::labels: an open cell that carries it as its label
//   #########
//
// Rows may differ in length (missing cells are walls); the first grid line is row 0 and a line's
// first character column 0; comment lines are not rows. Blank lines may come before and after the
// grid, not inside it; no header line after it; no tabs; at most max_rows x max_cols cells and
// max_bytes bytes; the end reachable from the start by GridFormat::moves. Each failure is a
// WorldError whose what() is the one line `file:line:col: reason`, at the first offending
// character in the file.
//
//   srse::GridFormat format;
//   format.plugins = {"grid-maze"};
//   srse::ParamValues values = parameters().defaults();   // srse/params.hpp
//   const srse::GridFile grid = srse::load_grid_file(config.world_file, format, parameters(), values);
//   parameters().read_params(values, config.params);      // a --param overrides a header line
#pragma once

#include <algorithm>
#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <srse/params.hpp>
#include <srse/world.hpp>
#include <srse/world_file.hpp>

namespace srse {

/// What a plugin's grid files may hold beyond the format's own keys (name, plugin, description)
/// and characters (# . S G).
struct GridFormat {
  std::vector<std::string> plugins;  ///< the values a `plugin:` line may have; the first is named in messages
  std::vector<std::string> keys;     ///< further header keys, handed to the header hook in file order
  std::string labels;                ///< further grid characters: open cells labelled with the character
  int moves = 4;                     ///< the end is reachable from the start by 4 (N E S W) or 8 moves; 0: unchecked
  int max_rows = 256, max_cols = 256;
  std::size_t max_bytes = std::size_t{1} << 20;
};

/// A grid file, read and checked.
struct GridFile {
  std::string file;                             ///< the name used in messages
  std::string name;                             ///< the `name` header value
  std::vector<HeaderLine> header;               ///< every header line, in file order
  int rows = 0;                                 ///< grid rows, >= 1
  int cols = 0;                                 ///< the longest row's length
  std::vector<std::string> grid;                ///< rows x cols characters, padded with '#'
  std::vector<int> row_line;                    ///< the 1-based file line of each row
  int start_row = 0, start_col = 0;             ///< the 'S' cell
  int end_row = 0, end_col = 0;                 ///< the 'G' cell
  std::vector<std::pair<int, int>> open_cells;  ///< every cell that is not a wall, row-major

  /// Inside the grid and not a wall; anything outside is a wall.
  bool is_open(int row, int col) const { return at(row, col) != '#'; }
  /// The cell's character ('#' outside the grid).
  char at(int row, int col) const {
    if (row < 0 || col < 0 || row >= rows || col >= cols) return '#';
    return grid[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
  }
  /// The header line with this key, or nullptr.
  const HeaderLine* find(std::string_view key) const {
    for (const auto& h : header)
      if (h.key == key) return &h;
    return nullptr;
  }
  /// Whether (row1, col1) can be reached from (row0, col0) through open cells by 4 or 8 moves.
  bool reachable(int row0, int col0, int row1, int col1, int moves = 4) const {
    if (!is_open(row0, col0)) return false;
    const auto index = [&](int r, int c) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c); };
    std::vector<bool> seen(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
    std::deque<std::pair<int, int>> frontier{{row0, col0}};
    seen[index(row0, col0)] = true;
    static constexpr int kDr[] = {-1, 0, 1, 0, -1, 1, 1, -1};
    static constexpr int kDc[] = {0, 1, 0, -1, 1, 1, -1, -1};
    while (!frontier.empty()) {
      const auto [r, c] = frontier.front();
      frontier.pop_front();
      if (r == row1 && c == col1) return true;
      for (int d = 0; d < (moves == 8 ? 8 : 4); ++d) {
        const int nr = r + kDr[d], nc = c + kDc[d];
        if (is_open(nr, nc) && !seen[index(nr, nc)]) seen[index(nr, nc)] = true, frontier.emplace_back(nr, nc);
      }
    }
    return false;
  }
  /// Throws WorldError `file:line:col: reason` at cell (row, col) of the grid.
  [[noreturn]] void fail(int row, int col, const std::string& reason) const {
    throw WorldError(WorldFileError(file, row_line.at(static_cast<std::size_t>(row)), col + 1, reason).what());
  }
};

/// Called with each header line whose key is one of GridFormat::keys, in file order, to check its
/// value (with reader.fail_value) and take it.
using GridHeaderHook = std::function<void(const HeaderLine&, const WorldFileReader&)>;

namespace grid_file {

// One parse: what the lines read so far have established. Each line is checked as it is read,
// so that the first offending character in the file is the one reported; what can only be known
// at the end (a missing S, an unreachable G) is checked by finish().
class Parser {
 public:
  Parser(const WorldFileReader& reader, const GridFormat& format) : reader_(reader), format_(format) {
    grid_.file = reader.file();
  }

  void read_header_line(const HeaderLine& h, const GridHeaderHook& hook) {
    if (h.key == "name" && h.value.empty()) reader_.fail_value(h, "empty value for header key 'name'");
    if (h.key == "plugin" && std::find(format_.plugins.begin(), format_.plugins.end(), h.value) == format_.plugins.end())
      reader_.fail_value(h, "plugin must be '" + (format_.plugins.empty() ? std::string() : format_.plugins.front()) +
                                "', not '" + h.value + "'");
    if (h.key == "name") grid_.name = h.value;
    if (h.key != "name" && h.key != "plugin" && h.key != "description" && hook) hook(h, reader_);
    grid_.header.push_back(h);
  }

  // A line after the header (comment lines are skipped by the reader).
  void read_line(std::string_view line, int line_no) {
    if (world_file::is_blank(line)) {
      if (!rows_.empty() && pending_blank_line_ == 0) pending_blank_line_ = line_no;
      return;
    }
    if (const auto tab = line.find('\t'); tab != std::string_view::npos)
      fail(line_no, static_cast<int>(tab) + 1, "tab characters are not allowed");
    if (world_file::header_key_length(line) > 0) fail(line_no, 1, "header line after the grid (header lines come first)");
    if (pending_blank_line_ != 0) fail(pending_blank_line_, 1, "blank line inside the grid");
    if (static_cast<int>(rows_.size()) >= format_.max_rows)
      fail(line_no, 1, "grid has more than " + std::to_string(format_.max_rows) + " rows");
    for (std::size_t i = 0; i < line.size(); ++i) {
      const int col = static_cast<int>(i) + 1;
      if (col > format_.max_cols)
        fail(line_no, col, "grid row is longer than " + std::to_string(format_.max_cols) + " columns");
      const char c = line[i];
      if (c == 'S' || c == 'G') mark_start_or_end(c, line_no, col);
      else if (c != '#' && c != '.' && format_.labels.find(c) == std::string::npos)
        fail(line_no, col, "unexpected character " + world_file::describe_char(static_cast<unsigned char>(c)) +
                               " in the grid (expected " + expected() + ")");
    }
    rows_.emplace_back(line);
    grid_.row_line.push_back(line_no);
  }

  GridFile finish() {
    if (!reader_.has_content()) fail(1, 1, "empty file");
    if (rows_.empty()) fail(1, 1, "the file has no grid");
    if (grid_.name.empty()) fail(1, 1, "missing 'name' header");
    if (!start_) fail(grid_.row_line.front(), 1, "the grid has no start 'S'");
    if (!end_) fail(grid_.row_line.front(), 1, "the grid has no end 'G'");
    grid_.rows = static_cast<int>(rows_.size());
    for (const auto& r : rows_) grid_.cols = std::max(grid_.cols, static_cast<int>(r.size()));
    for (auto& r : rows_) {
      r.resize(static_cast<std::size_t>(grid_.cols), '#');  // missing cells are walls
      grid_.grid.push_back(std::move(r));
    }
    for (int r = 0; r < grid_.rows; ++r)
      for (int c = 0; c < grid_.cols; ++c)
        if (grid_.is_open(r, c)) grid_.open_cells.emplace_back(r, c);
    // A grid whose end cannot be reached can never finish a trial: every run on it would hang.
    if (format_.moves != 0 && !grid_.reachable(grid_.start_row, grid_.start_col, grid_.end_row, grid_.end_col, format_.moves))
      fail(end_->first, end_->second, "end location is not reachable from the start");
    return std::move(grid_);
  }

 private:
  [[noreturn]] void fail(int line, int col, const std::string& reason) const { reader_.fail(line, col, reason); }

  // "'#', '.', 'S' or 'G'" and the labels.
  std::string expected() const {
    std::vector<std::string> chars = {"#", ".", "S", "G"};
    for (const char c : format_.labels) chars.emplace_back(1, c);
    return params::or_list(chars, "'");
  }

  void mark_start_or_end(char c, int line, int col) {
    auto& seen = c == 'S' ? start_ : end_;
    const char* what = c == 'S' ? "start 'S'" : "end 'G'";
    if (seen)
      fail(line, col, std::string("second ") + what + " (the first is at line " + std::to_string(seen->first) +
                          ", column " + std::to_string(seen->second) + ")");
    seen = {line, col};
    (c == 'S' ? grid_.start_row : grid_.end_row) = static_cast<int>(rows_.size());
    (c == 'S' ? grid_.start_col : grid_.end_col) = col - 1;
  }

  const WorldFileReader& reader_;
  const GridFormat& format_;
  GridFile grid_;
  std::vector<std::string> rows_;
  int pending_blank_line_ = 0;  // the first blank line since the last grid row, 0 if none
  std::optional<std::pair<int, int>> start_, end_;  // line and column, 1-based
};

}  // namespace grid_file

/// Parses the text of a grid file; `file` is used only in messages. Throws WorldError
/// (`file:line:col: reason`) if the text breaks a rule of the format.
inline GridFile parse_grid_file(std::string_view text, const std::string& file, const GridFormat& format,
                                const GridHeaderHook& on_header = {}) {
  try {
    if (text.size() > format.max_bytes)
      throw WorldFileError(file, 1, 1, "file is larger than " + size_text(format.max_bytes));
    std::vector<std::string> keys = {"name", "plugin", "description"};
    keys.insert(keys.end(), format.keys.begin(), format.keys.end());
    WorldFileReader reader(text, file, std::move(keys));
    grid_file::Parser parser(reader, format);
    while (const HeaderLine* h = reader.next_header()) parser.read_header_line(*h, on_header);
    for (std::string_view line; reader.next_line(line);) parser.read_line(line, reader.line_number());
    return parser.finish();
  } catch (const WorldFileError& e) {
    throw WorldError(e.what());
  }
}

/// Reads (read_world_text) and parses the grid file at `path`.
inline GridFile load_grid_file(const std::string& path, const GridFormat& format, const GridHeaderHook& on_header = {}) {
  return parse_grid_file(read_world_text(path, format.max_bytes), path, format, on_header);
}

/// The same, the header keys of `spec`'s header parameters allowed too, each checked and taken
/// into `values` (ParamSpec::read_header) as it is read.
inline GridFile parse_grid_file(std::string_view text, const std::string& file, GridFormat format,
                                const ParamSpec& spec, ParamValues& values) {
  for (const auto& key : spec.header_keys()) format.keys.push_back(key);
  return parse_grid_file(text, file, format,
                         [&](const HeaderLine& h, const WorldFileReader& r) { spec.read_header(values, h, r); });
}
inline GridFile load_grid_file(const std::string& path, const GridFormat& format, const ParamSpec& spec,
                               ParamValues& values) {
  return parse_grid_file(read_world_text(path, format.max_bytes), path, format, spec, values);
}

}  // namespace srse
