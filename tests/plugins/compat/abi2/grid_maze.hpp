// grid_maze/grid_maze.hpp — the grid-maze world plugin (plugin name "grid-maze").
//
// A robot moves through a maze of square cells read from a `.maze` file (maze_file.hpp,
// srse-maze(5)). It is the world of the paper's latent-learning experiment (§3.2, figure 2):
// every open cell is a recognisable location, and the robot perceives exactly one token, the
// location it stands on, named `loc:<row>,<col>` (0-based; row 0 is the first grid line of the
// file). The robot has four responses, N, E, S and W, each costing 1.0; each moves it one cell,
// and a move into a wall, or off the edge of the grid, leaves it where it is. A trial starts with
// the robot on the start cell 'S' and is over when it stands on the end location 'G'.
//
// Availability (legal_responses(), the ABI's action mask) is the `mask` setting: `none` (the
// default) lists all four responses always, exactly as before the mask existed; `walls` lists
// only the moves that do not run into a wall or off the grid — the robot senses its walls, as
// the paper's robot did with its infrared range detectors. (On a cell with no open neighbour,
// which only a loaded state can put the robot on, all four are listed: each leaves it there.)
// Acting on an unlisted response is what it always was: the robot stays where it is, and the
// step counts. The setting is configuration, not state: it is neither saved nor hashed.
//
// Parameters (WorldConfig::params): `mask=walls|none`, which overrides the file's `mask:` header
// line. A bad value is rejected with `grid-maze: parameter mask: 'X' is not walls or none`, a
// repeated key with `grid-maze: parameter 'mask' given twice`, and any other key with
// `grid-maze: unknown parameter 'KEY'`. The world has no randomness; the seed is kept only so
// the world behaves like every other plugin.
//
// The latent-learning maze, worlds/latent-33.maze (33 locations; 9 steps from S to G up the
// middle, 13 by the right arm, 15 by the left arm):
//
//   #########
//   #...G####
//   #.##.####
//   #.##.####
//   #.##...##
//   #.##.#.##      '#' wall   '.' open location
//   #.##.#.##      'S' start  'G' end location
//   #.##.#.##
//   #.##.#.##
//   #.##.#.##
//   #...S..##
//   #########
//
// Saved state (save()/load(), all integers little-endian, 20 bytes):
//   "GMZ1"  magic and layout version
//   u32     robot row
//   u32     robot column
//   u64     steps taken in this trial (responses since the last reset)
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <srse/types.hpp>
#include <srse/world.hpp>

#include "maze_file.hpp"

namespace srse {

class GridMazeWorld : public World {
 public:
  static constexpr const char* kPluginName = "grid-maze";
  static constexpr const char* kPluginVersion = "1.1.0";
  /// Response indices, in the order of info().responses.
  static constexpr std::uint32_t kNorth = 0, kEast = 1, kSouth = 2, kWest = 3;
  static constexpr std::size_t kSavedSize = 20;

  /// Loads `config.world_file` and checks `config.params`. Throws WorldError on a bad file
  /// (`file:line:col: reason`, or `file: cannot open: ...`), an unknown parameter or a bad
  /// `mask` value. The robot starts on 'S'.
  explicit GridMazeWorld(const WorldConfig& config);
  /// The same from an already parsed maze (`config.world_file` is not read).
  GridMazeWorld(maze::MazeFile maze, const WorldConfig& config);

  const WorldInfo& info() const override { return info_; }
  /// Robot to 'S', step count to 0. The seed is stored, nothing else: the state after reset
  /// depends on nothing that came before.
  void reset(std::uint64_t seed) override;
  /// Exactly one token: the robot's location.
  void observe(std::vector<std::uint32_t>& tokens) const override;
  /// Moves the robot (walls and the grid's edge block it) and counts one step, also when the
  /// move is blocked and also after done(). response >= 4 throws WorldError, state unchanged.
  void act(std::uint32_t response) override;
  bool done() const override;
  /// Under mask walls, the directions whose cell is open (all four on a cell with none); under
  /// mask none, all four.
  void legal_responses(std::vector<std::uint32_t>& responses) const override;
  std::vector<std::uint8_t> save() const override;
  /// Rejects (WorldError, state unchanged) bytes of the wrong size or magic, or a robot cell
  /// outside the grid or on a wall.
  void load(const std::vector<std::uint8_t>& bytes) override;
  /// FNV-1a over row, column and steps (each as u64), the saved state in order.
  std::uint64_t state_hash() const override;
  /// One canvas cell per maze cell (x = column, y = row): '#' walls, '.' open cells, 'G' the end
  /// location, then '*' on overlay path tokens, 'g' on goal tokens, and '@' on the robot last.
  /// Token indices out of range are ignored; so are cells outside the canvas.
  void render(Canvas& canvas, const Overlay& overlay) const override;

  const maze::MazeFile& maze() const { return maze_; }
  int robot_row() const { return row_; }
  int robot_col() const { return col_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t seed() const { return seed_; }
  /// The mask in force: the `mask` parameter if given, else the file's `mask:` line, else none.
  maze::Mask mask() const { return mask_; }
  /// The token of an open cell, or kNone for walls and cells outside the grid.
  std::uint32_t token_at(int row, int col) const;

 private:
  maze::MazeFile maze_;
  WorldInfo info_;
  std::vector<std::uint32_t> token_of_cell_;  // rows x cols, row-major; kNone on walls
  int row_ = 0, col_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t seed_ = 0;
  maze::Mask mask_ = maze::Mask::kNone;
};

/// The plugin's factory (exported as `srse_create_world`): a GridMazeWorld from `config`.
std::unique_ptr<World> create_grid_maze(const WorldConfig& config);

}  // namespace srse
