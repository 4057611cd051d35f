// grid_maze/grid_maze.hpp — the grid-maze world plugin (plugin name "grid-maze").
//
// A robot moves through a maze of square cells read from a `.maze` file (maze_file.hpp,
// srse-maze(5)). It is the world of the paper's latent-learning experiment (§3.2, figure 2). The
// robot has four responses, N, E, S and W, each costing 1.0; each moves it one cell, and a move
// into a wall, or off the edge of the grid, leaves it where it is. A trial starts with the robot
// on the start cell 'S' and is over when it stands on the end location 'G'.
//
// Perception (the `perception` parameter, else the file's `perception:` line, else place): the
// robot perceives exactly one token, that of the cell it stands on.
//   place  every open cell is a recognisable location, `loc:<row>,<col>` (0-based; row 0 is the
//          first grid line of the file) — the world as it was before the setting existed.
//   walls  a cell is known only by which of its four sides are walls (or the grid's edge):
//          `walls:` and for N, E, S, W in turn that letter for a wall, '-' for an opening, so
//          `walls:-E-W` is a north-south corridor and `walls:N---` a T-junction open to E, S and
//          W; the end location is `end` (the food box is recognisable, as in tmaze's aliased
//          mode). Cells alike look alike: the perceptual aliasing of §2.3.
//   neigh8 a cell is known by its eight neighbours, as in the mazes of the anticipatory
//          classifier literature (Lanzi's mazes, gym-maze): `n8:` and for N, NE, E, SE, S, SW, W,
//          NW in turn '#' for a wall (or beyond the grid's edge), 'G' for the end location and
//          '.' for any other open cell, so `n8:#G#...##` has the end location to its north-east;
//          the end location itself is `end`.
// The tokens are the distinct names in the row-major order of the first open cell with each
// (so under place, token i is open cell i); under walls only the configurations that occur.
// The end token is the end location's. Like the mask, the setting is configuration, neither
// saved nor hashed: the state is the robot's cell, whatever it perceives there.
//
// Moves (the `moves` parameter, else the file's `moves:` line, else 4): 4, the responses N, E,
// S, W; 8, also NE, SE, SW and NW (indices 4..7, after the four). As in the literature's mazes
// (Wilson's woods, gym-maze), a diagonal move goes to its cell if that cell is open, whatever
// the two cells beside it are: the robot may pass between two walls that touch at a corner. A
// move into a wall leaves the robot in place, diagonal or not. A block bars only the moves
// side by side it lists.
//
// Start (the `start` parameter, else the file's `start:` line, else fixed): fixed, the 'S' cell;
// random, any open cell but the end location, drawn at each reset(seed) with the project's
// bounded draw (srse/rng.hpp, uniform_below) from a pcg32 seeded with the reset's seed alone on
// the world stream: the same seed, the same cell; nothing of the draw is state.
//
// Availability (legal_responses(), the ABI's action mask) is the `mask` setting: `none` (the
// default) lists all four responses always, exactly as before the mask existed; `walls` lists
// only the moves that do not run into a wall or off the grid — the robot senses its walls, as
// the paper's robot did with its infrared range detectors. (On a cell with no open neighbour,
// which only a loaded state can put the robot on, all four are listed: each leaves it there.)
// Acting on an unlisted response is what it always was: the robot stays where it is, and the
// step counts. The setting is configuration, not state: it is neither saved nor hashed.
//
// Blocks (srse-maze(5), BLOCKS): a file may declare blocks A..Z (`block-a: 5,5 4,5`), each a
// set of barriers between neighbouring open cells, and the `block` parameter switches one on.
// A block is invisible, as a barrier a rat has not yet seen: the mask still lists the move, the
// observation does not change, and the move leaves the robot where it is (a step, like a move
// into a wall under mask none). Like the mask it is configuration, neither saved nor hashed.
//
// Parameters (maze::parameters(), the SDK's srse/params.hpp): `mask=walls|none` and
// `perception=place|walls`, each also a header line of the file, which the parameter overrides,
// and `block=none|A|B|...` (a --param only). The spec refuses a bad value (`grid-maze:
// parameter mask: 'X' is not walls or none`), a repeated key and any other key with the SDK's
// standard messages; the world, a block the file does not declare. The world has no
// randomness; the seed is kept only so the world behaves like every other plugin.
//
// True state (the capability srse::TrueState): the key is the robot's cell (row and column as
// u32 little-endian), whatever it perceives there; the routes are the file's route labels, the
// digits 1..9 in the grid (srse-maze(5), ROUTES), named path1..path9, and a cell's route is its
// label's (none for '.', 'S' and 'G').
//
// The latent-learning maze, worlds/latent-33.maze (33 locations; 9 steps from S to G up the
// middle, 13 by the right arm, 17 by the left arm; the three share the alley into G; its header
// says `mask: walls`):
//
//   ##########
//   #####G####
//   #####.####
//   #.....####
//   #.###...##
//   #.###.#.##      '#' wall   '.' open location
//   #.###.#.##      'S' start  'G' end location
//   #.###.#.##
//   #.###.#.##
//   #.###.#.##
//   #....S..##
//   ##########
//
// Saved state (save()/load(), all integers little-endian, 20 bytes):
//   "GMZ1"  magic and layout version
//   u32     robot row
//   u32     robot column
//   u64     steps taken in this trial (responses since the last reset)
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <srse/grid_file.hpp>
#include <srse/params.hpp>
#include <srse/types.hpp>
#include <srse/world.hpp>

namespace srse {

namespace maze {

/// The `.maze` format (srse-maze(5)) as grid-maze reads it: srse/grid_file.hpp's grid, with the
/// header keys of its parameters. What breaks it is a WorldError `file:line:col: reason`.
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  // 1 MiB

/// Which responses the world lists as available (World::legal_responses): every one (kNone), or
/// only those that do not move into a wall or off the grid (kWalls).
enum class Mask { kNone, kWalls };

/// What the robot perceives on a cell (World::observe): its location (kPlace, one token per cell),
/// or which of its four sides are walls (kWalls, one token per wall configuration; `end` on the
/// end location).
enum class Perception { kPlace, kWalls, kNeigh8 };

/// grid-maze's parameters: mask and perception, each also a header key of its files.
const ParamSpec& parameters();

/// A maze file: the grid, and the parameter values its header lines set.
struct MazeFile : GridFile {
  ParamValues values;                          ///< of parameters(), as the header sets them
  Mask mask = Mask::kNone;                     ///< the `mask` header, kNone when absent
  Perception perception = Perception::kPlace;  ///< the `perception` header, kPlace when absent
  int moves = 4;                               ///< the `moves` header (4 or 8), 4 when absent
  bool random_start = false;                   ///< the `start` header is random
};

/// The mask and the perception a set of values of parameters() says.
Mask mask_of(const ParamValues& values);
Perception perception_of(const ParamValues& values);
/// The number of moves (4 or 8) and whether the start is random, as `moves` and `start` say.
int moves_of(const ParamValues& values);
bool random_start_of(const ParamValues& values);

/// Parses the text of a maze file. `filename` is used only in error messages. Throws
/// srse::WorldError (`filename:line:col: reason`) if the text breaks a rule of the format.
MazeFile parse_maze(std::string_view text, const std::string& filename);

/// Reads and parses the file at `path`. A file that cannot be opened or read throws
/// srse::WorldError `path: cannot open: <strerror text>`; parse errors as parse_maze.
MazeFile load_maze(const std::string& path);

}  // namespace maze

class GridMazeWorld : public World, public TrueState {
 public:
  static constexpr const char* kPluginName = "grid-maze";
  /// Response indices, in the order of info().responses.
  static constexpr std::uint32_t kNorth = 0, kEast = 1, kSouth = 2, kWest = 3;
  /// Under moves 8, the diagonal moves follow the four.
  static constexpr std::uint32_t kNorthEast = 4, kSouthEast = 5, kSouthWest = 6, kNorthWest = 7;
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
  /// Exactly one token: the robot's cell's (its location, or its walls; see perception()).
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
  /// location, then '*' on every cell of an overlay path token, 'g' on every cell of a goal
  /// token (under walls perception a token has all the cells of its configuration), and '@' on
  /// the robot last. Token indices out of range are ignored; so are cells outside the canvas.
  void render(Canvas& canvas, const Overlay& overlay) const override;
  void* capability(std::string_view name) override { return offer<TrueState>(this, name); }
  /// TrueState: the robot's cell; the routes are the file's route labels (path1..path9), and a
  /// cell's route is its label's.
  void key(std::vector<std::uint8_t>& key) const override;
  void route_names(std::vector<std::string>& names) const override { names = maze_.routes; }
  std::uint32_t route() const override { return maze_.route_at(row_, col_); }

  const maze::MazeFile& maze() const { return maze_; }
  int robot_row() const { return row_; }
  int robot_col() const { return col_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t seed() const { return seed_; }
  /// The mask in force: the `mask` parameter if given, else the file's `mask:` line, else none.
  maze::Mask mask() const { return mask_; }
  /// The perception in force: the `perception` parameter if given, else the file's
  /// `perception:` line, else place.
  maze::Perception perception() const { return perception_; }
  /// The moves in force (4 or 8): the `moves` parameter, else the file's `moves:` line, else 4.
  int moves() const { return moves_; }
  /// Whether a trial starts on a random open cell (`start random`) rather than on 'S'.
  bool random_start() const { return random_start_; }
  /// The token of an open cell, or kNone for walls and cells outside the grid.
  std::uint32_t token_at(int row, int col) const;
  /// The block in force (the `block` parameter), or nullptr for none.
  const GridBlock* block() const { return block_ ? &*block_ : nullptr; }

 private:
  void build_tokens();
  /// Puts the robot on its start cell for seed_: 'S', or under start random a drawn one.
  void place_at_start();
  void build_legal();
  std::optional<GridBlock> select_block(const std::string& name) const;
  /// Whether the block in force bars the move from the robot's cell to (row, col).
  bool barred(int row, int col) const;
  void render_block(Canvas& canvas) const;
  /// The token name of open cell (row, col) under perception_.
  std::string cell_token_name(int row, int col) const;

  maze::MazeFile maze_;
  WorldInfo info_;
  std::vector<std::uint32_t> token_of_cell_;  // rows x cols, row-major; kNone on walls
  // rows x cols, row-major: the responses legal_responses() lists on that cell (asked at
  // every step; the cells and the mask never change)
  struct Legal {
    std::array<std::uint32_t, 8> listed{};  // up to eight moves (moves: 8)
    std::uint32_t count = 0;
  };
  std::vector<Legal> legal_of_cell_;
  std::vector<std::vector<std::pair<int, int>>> cells_of_token_;  // per token, row-major
  int row_ = 0, col_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t seed_ = 0;
  maze::Mask mask_ = maze::Mask::kNone;
  maze::Perception perception_ = maze::Perception::kPlace;
  int moves_ = 4;
  bool random_start_ = false;
  std::vector<std::pair<int, int>> start_cells_;  // under start random: open cells but the end, row-major
  std::optional<GridBlock> block_;
};

/// The plugin's factory (exported as `srse_create_world`): a GridMazeWorld from `config`.
std::unique_ptr<World> create_grid_maze(const WorldConfig& config);

}  // namespace srse
