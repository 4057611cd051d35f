// grid_maze/maze_file.hpp — the `.maze` world file format (srse-maze(5)).
//
// A maze file is a short header of `key: value` lines followed by a grid of characters:
//
//   ; comment lines start with ';' and may appear anywhere
//   name: latent-33          (required)
//   plugin: grid-maze        (optional; if present it must say grid-maze)
//   description: free text   (optional)
//   mask: walls              (optional: walls or none, the default; see grid_maze.hpp)
//   #########
//   #...G####
//   #.##.####
//   #...S..##
//   #########
//
// Grid characters: '#' wall, '.' open location, 'S' start (exactly one), 'G' end location
// (exactly one). Rows may differ in length; missing cells are walls. The first grid line is
// row 0 and the first character of a line is column 0; comment lines are not grid rows.
//
// Rules the parser enforces, each failure reported as a WorldError whose what() is exactly one
// line `file:line:col: reason` (1-based line and column of the offending character):
//   - only the keys name, plugin, description and mask; each at most once; `name` non-empty;
//     `mask` is `walls` or `none`;
//   - header lines come before the grid; the first line that is neither a comment, nor blank,
//     nor `key: value` starts the grid;
//   - blank lines (empty or spaces only) may come anywhere before the grid and after it, but a
//     blank line followed by more grid rows is an error (reported at the blank line);
//   - no tabs, no characters other than `#.SG` in grid rows; CRLF line endings are accepted;
//   - at most kMaxRows rows and kMaxCols columns, file at most kMaxFileBytes bytes;
//   - the end location must be reachable from the start by N/E/S/W moves through open cells.
// Open cells may lie on the outer boundary: moving off the grid is like moving into a wall.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace srse::maze {

inline constexpr int kMaxRows = 256;
inline constexpr int kMaxCols = 256;
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  // 1 MiB

/// Which responses the world lists as available (World::legal_responses): every one (kNone), or
/// only those that do not move into a wall or off the grid (kWalls).
enum class Mask { kNone, kWalls };

/// "none" or "walls" (the `mask` header value and the `mask` parameter); nullopt otherwise.
std::optional<Mask> parse_mask(std::string_view text);

/// A parsed, validated maze file. Every invariant listed in the file comment above holds.
struct MazeFile {
  std::string name;                                          ///< the `name` header value
  std::vector<std::pair<std::string, std::string>> header;   ///< all header lines, file order
  int rows = 0;                                              ///< number of grid rows, >= 1
  int cols = 0;                                              ///< length of the longest row
  std::vector<std::string> grid;  ///< rows x cols characters of `#.SG`, padded with '#' to cols
  int start_row = 0, start_col = 0;  ///< the 'S' cell
  int end_row = 0, end_col = 0;      ///< the 'G' cell
  std::vector<std::pair<int, int>> open_cells;  ///< every non-wall cell (row, col), row-major
  Mask mask = Mask::kNone;                      ///< the `mask` header, kNone when absent

  /// True if (row, col) is inside the grid and not a wall. Anything outside is a wall.
  bool is_open(int row, int col) const {
    return row >= 0 && col >= 0 && row < rows && col < cols &&
           grid[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)] != '#';
  }
};

/// Parses the text of a maze file. `filename` is used only in error messages. Throws
/// srse::WorldError (`filename:line:col: reason`) if the text breaks any rule above.
MazeFile parse_maze(std::string_view text, const std::string& filename);

/// Reads and parses the file at `path`. A file that cannot be opened or read throws
/// srse::WorldError `path: cannot open: <strerror text>`; parse errors as parse_maze.
MazeFile load_maze(const std::string& path);

}  // namespace srse::maze
