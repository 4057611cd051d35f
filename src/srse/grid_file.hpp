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
//   #.##x####                'G' the end (exactly one), and any character of
//   #...S..##                GridFormat::labels: an open cell that carries it as its label
//   #########
//
// Two optional parts of the format (srse-maze(5), ROUTES and BLOCKS), each on when the plugin
// asks for it: route labels (GridFormat::routes), the digits 1 to 9 in the grid, an open cell of
// route `path1` .. `path9`; and blocks (GridFormat::blocks), header lines `block-a:` ..
// `block-z:` that each declare block A .. Z, barriers between pairs of neighbouring open cells
// (`block-a: 5,5 4,5` bars the move between row 5, column 5 and row 4, column 5; 0-based, as
// the grid's coordinates are), which the plugin switches on by a parameter. The end must be
// reachable from the start with any one block on.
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
#include <cstdint>
#include <cstdlib>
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
  /// Route labels: the digits 1..9 in the grid are open cells of the routes `path1`..`path9`.
  bool routes = false;
  /// Blocks: header lines `block-a:`..`block-z:` declare blocks A..Z (GridFile::blocks).
  bool blocks = false;
  int max_rows = 256, max_cols = 256;
  std::size_t max_bytes = std::size_t{1} << 20;
};

/// A barrier between two neighbouring open cells (row0, col0) and (row1, col1): a move between
/// them, either way, is barred while its block is on.
struct GridBarrier {
  int row0 = 0, col0 = 0, row1 = 0, col1 = 0;
};

/// A block: the barriers of one `block-X:` header line, switched on together.
struct GridBlock {
  std::string name;                   ///< "A" for the line `block-a:`
  std::vector<GridBarrier> barriers;  ///< in the order the line lists them
  int line = 0;                       ///< the header line's number
  /// Whether the block bars the move between (r0, c0) and (r1, c1), in either direction.
  bool bars(int r0, int c0, int r1, int c1) const {
    for (const GridBarrier& b : barriers)
      if ((b.row0 == r0 && b.col0 == c0 && b.row1 == r1 && b.col1 == c1) ||
          (b.row0 == r1 && b.col0 == c1 && b.row1 == r0 && b.col1 == c0))
        return true;
    return false;
  }
};

/// A grid file, read and checked.
struct GridFile {
  /// route_at() of a cell that carries no route label.
  static constexpr std::uint32_t kNoRoute = 0xffffffffu;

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
  /// GridFormat::routes: the routes whose labels the grid holds, "path1".."path9", ascending.
  std::vector<std::string> routes;
  /// GridFormat::blocks: the blocks the header declares, in file order.
  std::vector<GridBlock> blocks;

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
  /// The route of the cell: an index into `routes`, or kNoRoute for a cell without a label (and
  /// for every cell when the format has no routes).
  std::uint32_t route_at(int row, int col) const {
    const char c = at(row, col);
    if (c < '1' || c > '9') return kNoRoute;
    const std::string name = std::string("path") + c;
    for (std::size_t i = 0; i < routes.size(); ++i)
      if (routes[i] == name) return static_cast<std::uint32_t>(i);
    return kNoRoute;
  }
  /// The block named `name` ("A"), or nullptr.
  const GridBlock* find_block(std::string_view name) const {
    for (const auto& b : blocks)
      if (b.name == name) return &b;
    return nullptr;
  }
  /// Whether (row1, col1) can be reached from (row0, col0) through open cells by 4 or 8 moves,
  /// with the barriers of `closed` (if not null) in the way.
  bool reachable(int row0, int col0, int row1, int col1, int moves = 4, const GridBlock* closed = nullptr) const {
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
        if (closed != nullptr && closed->bars(r, c, nr, nc)) continue;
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
    const bool block = format_.blocks && world_file::key_matches(kBlockKeys, h.key);
    if (block) read_block(h);
    if (h.key != "name" && h.key != "plugin" && h.key != "description" && !block && hook) hook(h, reader_);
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
      else if (format_.routes && c >= '1' && c <= '9') route_seen_[c - '1'] = true;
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
    for (char d = '1'; d <= '9'; ++d)
      if (route_seen_[d - '1']) grid_.routes.push_back(std::string("path") + d);
    // A grid whose end cannot be reached can never finish a trial: every run on it would hang.
    if (format_.moves != 0 && !grid_.reachable(grid_.start_row, grid_.start_col, grid_.end_row, grid_.end_col, format_.moves))
      fail(end_->first, end_->second, "end location is not reachable from the start");
    for (const GridBlock& b : grid_.blocks) check_block(b);
    return std::move(grid_);
  }

  /// The header keys of blocks, as an allowed-key range (world_file::key_matches).
  static constexpr const char* kBlockKeys = "block-a..block-z";

 private:
  [[noreturn]] void fail(int line, int col, const std::string& reason) const { reader_.fail(line, col, reason); }

  // "'#', '.', 'S' or 'G'" and the labels.
  std::string expected() const {
    std::vector<std::string> chars = {"#", ".", "S", "G"};
    for (const char c : format_.labels) chars.emplace_back(1, c);
    const std::string list = params::or_list(chars, "'");
    return format_.routes ? list.substr(0, list.rfind(" or ")) + ", " + list.substr(list.rfind(" or ") + 4) +
                                " or a route label '1' to '9'"
                          : list;
  }

  // A `block-X:` line: pairs of cells "ROW,COL ROW,COL", two by two; what needs the grid (open
  // cells, neighbours) is checked by finish().
  void read_block(const HeaderLine& h) {
    GridBlock block;
    block.name = std::string(1, static_cast<char>(h.key.back() - 'a' + 'A'));
    block.line = h.line;
    std::vector<std::pair<int, int>> cells;
    std::size_t pos = 0;
    while (pos < h.value.size()) {
      const std::size_t end = std::min(h.value.find(' ', pos), h.value.size());
      if (end > pos) cells.push_back(read_cell(h, pos, end));
      pos = end + 1;
    }
    if (cells.empty() || cells.size() % 2 != 0)
      reader_.fail_value(h, h.key + " lists " + std::to_string(cells.size()) +
                                " cell(s): a block is pairs of neighbouring cells 'ROW,COL ROW,COL ...'");
    for (std::size_t i = 0; i < cells.size(); i += 2)
      block.barriers.push_back({cells[i].first, cells[i].second, cells[i + 1].first, cells[i + 1].second});
    block_columns_.push_back(h.value_column);
    grid_.blocks.push_back(std::move(block));
  }

  // "ROW,COL" at h.value[pos, end).
  std::pair<int, int> read_cell(const HeaderLine& h, std::size_t pos, std::size_t end) const {
    const std::string_view word = std::string_view(h.value).substr(pos, end - pos);
    const std::size_t comma = word.find(',');
    std::int64_t row = -1, col = -1;
    if (comma == std::string_view::npos || !params::parse_integer(word.substr(0, comma), row) ||
        !params::parse_integer(word.substr(comma + 1), col) || row < 0 || col < 0 || row > 9999 || col > 9999)
      reader_.fail(h.line, h.value_column + static_cast<int>(pos),
                   "'" + std::string(word) + "' is not a cell ROW,COL (0-based, as in loc:ROW,COL)");
    return {static_cast<int>(row), static_cast<int>(col)};
  }

  // Each barrier lies between two neighbouring open cells, and the end stays reachable.
  void check_block(const GridBlock& b) const {
    const int column = block_columns_.at(static_cast<std::size_t>(&b - grid_.blocks.data()));
    const auto cell = [](int r, int c) { return std::to_string(r) + "," + std::to_string(c); };
    for (const GridBarrier& x : b.barriers) {
      for (const auto& [r, c] : {std::pair{x.row0, x.col0}, std::pair{x.row1, x.col1}})
        if (!grid_.is_open(r, c))
          fail(b.line, column, "block " + b.name + ": " + cell(r, c) + " is not an open cell of the grid");
      if (std::abs(x.row0 - x.row1) + std::abs(x.col0 - x.col1) != 1)
        fail(b.line, column, "block " + b.name + ": " + cell(x.row0, x.col0) + " and " + cell(x.row1, x.col1) +
                                 " are not neighbours (a barrier lies between two cells side by side or one above the other)");
    }
    if (format_.moves != 0 &&
        !grid_.reachable(grid_.start_row, grid_.start_col, grid_.end_row, grid_.end_col, format_.moves, &b))
      fail(b.line, column, "with block " + b.name + " on, the end location is not reachable from the start");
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
  bool route_seen_[9] = {};      // route labels '1'..'9' in the grid
  std::vector<int> block_columns_;  // per block: its header line's value column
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
    if (format.blocks) keys.emplace_back(grid_file::Parser::kBlockKeys);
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
