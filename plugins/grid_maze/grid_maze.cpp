// grid_maze/grid_maze.cpp — the grid-maze world plugin. Behaviour is documented in grid_maze.hpp.
#include "grid_maze.hpp"

#include <array>
#include <map>
#include <string_view>
#include <utility>

#include <srse/rng.hpp>
#include <srse/saved_bytes.hpp>

namespace srse {
namespace {

constexpr std::string_view kMagic = "GMZ1";
// The four moves, then (moves 8) the four diagonal ones: the first four keep their indices.
constexpr std::array<const char*, 8> kResponseNames = {"N", "E", "S", "W", "NE", "SE", "SW", "NW"};
constexpr std::array<int, 8> kDeltaRow = {-1, 0, 1, 0, -1, 1, 1, -1};
constexpr std::array<int, 8> kDeltaCol = {0, 1, 0, -1, 1, 1, -1, -1};
// The eight neighbours in the order a neigh8 token names them: N, NE, E, SE, S, SW, W, NW
// (indices into kDeltaRow/kDeltaCol).
constexpr std::array<std::size_t, 8> kNeighbourOrder = {0, 4, 1, 5, 2, 6, 3, 7};

[[noreturn]] void fail(const std::string& reason) {
  throw WorldError(std::string(GridMazeWorld::kPluginName) + ": " + reason);
}

}  // namespace

namespace maze {

const ParamSpec& parameters() {
  static const ParamSpec spec(GridMazeWorld::kPluginName, {
      choice_param("mask", {"walls", "none"}, "none",
                   "the responses available: walls, the moves that do not run into a wall or off the grid; "
                   "none, all four",
                   ParamInfo::kBoth),
      choice_param("perception", {"place", "walls", "neigh8"}, "place",
                   "what the robot perceives on a cell: place, its location (loc:ROW,COL); walls, which of "
                   "its sides are walls (walls:N-S-, aliased); neigh8, its eight neighbours N to NW as wall, "
                   "open or end (n8:#.#..#G.)",
                   ParamInfo::kBoth),
      choice_param("moves", {"4", "8"}, "4",
                   "the responses: 4, N E S W; 8, also NE SE SW NW (a diagonal move goes to its cell if that "
                   "is open, whatever the cells beside it)",
                   ParamInfo::kBoth),
      choice_param("start", {"fixed", "random"}, "fixed",
                   "where a trial starts: fixed, the 'S' cell; random, any open cell but the end location, "
                   "drawn from the reset's seed",
                   ParamInfo::kBoth),
      text_param("block", "none",
                 "the block of the file switched on: none, or the letter of a block-X line (A for block-a); "
                 "invisible, it leaves the robot in place"),
  });
  return spec;
}

Mask mask_of(const ParamValues& v) { return v.text("mask") == "walls" ? Mask::kWalls : Mask::kNone; }
Perception perception_of(const ParamValues& v) {
  const std::string& p = v.text("perception");
  return p == "walls" ? Perception::kWalls : p == "neigh8" ? Perception::kNeigh8 : Perception::kPlace;
}
int moves_of(const ParamValues& v) { return v.text("moves") == "8" ? 8 : 4; }
bool random_start_of(const ParamValues& v) { return v.text("start") == "random"; }

namespace {

GridFormat format(int moves) {
  GridFormat f;
  f.moves = moves;  // the end reachable from the start by the file's moves
  f.plugins = {GridMazeWorld::kPluginName};
  f.max_bytes = kMaxFileBytes;
  f.routes = true;  // route labels 1..9 (srse-maze(5), ROUTES)
  f.blocks = true;  // block-a..block-z (srse-maze(5), BLOCKS)
  return f;
}

// The settings a file's header gave.
MazeFile with_settings(MazeFile m) {
  m.mask = mask_of(m.values);
  m.perception = perception_of(m.values);
  m.moves = moves_of(m.values);
  m.random_start = random_start_of(m.values);
  return m;
}

}  // namespace

MazeFile parse_maze(std::string_view text, const std::string& filename) {
  // Whether the end must be reachable by 4 moves or by 8 is the file's `moves:` line, known only
  // once the header is read: a first parse that checks no reachability finds it, and the parse
  // that counts checks it. A file without the line is read exactly as it always was: by 4 moves,
  // with every message where it always was (a file the first parse refuses is refused by the
  // second with the same line).
  MazeFile m;
  m.values = parameters().defaults();
  int moves = 4;
  try {
    ParamValues header = parameters().defaults();
    parse_grid_file(text, filename, format(0), parameters(), header);
    moves = moves_of(header);
  } catch (const WorldError&) {
  }
  static_cast<GridFile&>(m) = parse_grid_file(text, filename, format(moves), parameters(), m.values);
  return with_settings(std::move(m));
}

MazeFile load_maze(const std::string& path) { return parse_maze(read_world_text(path, kMaxFileBytes), path); }

}  // namespace maze

GridMazeWorld::GridMazeWorld(const WorldConfig& config)
    : GridMazeWorld(maze::load_maze(config.world_file), config) {}

GridMazeWorld::GridMazeWorld(maze::MazeFile maze, const WorldConfig& config)
    : maze_(std::move(maze)), seed_(config.seed) {
  // The file's header set the values; a parameter overrides it, and a misspelt key must not
  // silently run the wrong experiment.
  ParamValues values = maze_.values;
  maze::parameters().read_params(values, config.params);
  mask_ = maze::mask_of(values);
  perception_ = maze::perception_of(values);
  moves_ = maze::moves_of(values);
  random_start_ = maze::random_start_of(values);
  block_ = select_block(values.text("block"));
  // `--param moves=4` over a file of `moves: 8` is taken as asked, even where four moves cannot
  // reach the end (Woods14): every declared value is a world, and such a trial meets its cap.

  info_.name = kPluginName;
  info_.version = srse_world_version;  // SRSE_WORLD_PLUGIN below: the version, written once
  info_.world_name = maze_.name;
  for (int r = 0; r < moves_; ++r) info_.responses.push_back(ResponseInfo{kResponseNames[static_cast<std::size_t>(r)], 1.0});
  build_tokens();
  build_legal();
  for (const auto& [r, c] : maze_.open_cells)
    if (r != maze_.end_row || c != maze_.end_col) start_cells_.emplace_back(r, c);
  place_at_start();
}

// The tokens are the distinct names of the open cells in the row-major order of the first cell
// that has each, so under place perception token i is open cell i, as it always was.
void GridMazeWorld::build_tokens() {
  token_of_cell_.assign(
      static_cast<std::size_t>(maze_.rows) * static_cast<std::size_t>(maze_.cols), kNone);
  std::map<std::string, std::uint32_t> token_named;  // for lookup only, never iterated
  for (const auto& [r, c] : maze_.open_cells) {
    std::string name = cell_token_name(r, c);
    auto [it, is_new] =
        token_named.emplace(std::move(name), static_cast<std::uint32_t>(info_.tokens.size()));
    if (is_new) {
      info_.tokens.push_back(it->first);
      cells_of_token_.emplace_back();
    }
    token_of_cell_[static_cast<std::size_t>(r) * static_cast<std::size_t>(maze_.cols) +
                   static_cast<std::size_t>(c)] = it->second;
    cells_of_token_[it->second].emplace_back(r, c);
  }
  info_.end_token = token_at(maze_.end_row, maze_.end_col);
}

// The block the `block` parameter switches on: none, or one the file declares.
std::optional<GridBlock> GridMazeWorld::select_block(const std::string& name) const {
  if (name == "none") return std::nullopt;
  if (const GridBlock* b = maze_.find_block(name)) return *b;
  std::vector<std::string> names = {"none"};
  for (const auto& b : maze_.blocks) names.push_back(b.name);
  fail("parameter block: '" + name + "' is not " + params::or_list(names) +
       (maze_.blocks.empty() ? " (" + maze_.name + " has no block-X lines)" : ""));
}

bool GridMazeWorld::barred(int row, int col) const { return block_ && block_->bars(row_, col_, row, col); }

std::string GridMazeWorld::cell_token_name(int row, int col) const {
  if (perception_ == maze::Perception::kPlace)
    return "loc:" + std::to_string(row) + "," + std::to_string(col);
  if (row == maze_.end_row && col == maze_.end_col) return "end";  // the food box is recognisable
  if (perception_ == maze::Perception::kNeigh8) {
    // For N, NE, E, SE, S, SW, W and NW in turn: '#' a wall (or beyond the grid's edge), 'G'
    // the end location, '.' any other open cell.
    std::string name = "n8:";
    for (const std::size_t d : kNeighbourOrder) {
      const int r = row + kDeltaRow[d], c = col + kDeltaCol[d];
      name += !maze_.is_open(r, c) ? '#' : (r == maze_.end_row && c == maze_.end_col) ? 'G' : '.';
    }
    return name;
  }
  // For N, E, S and W in turn, the direction's letter if that side is a wall (or the grid's
  // edge), '-' if it is open.
  std::string name = "walls:";
  for (std::size_t d = 0; d < 4; ++d)
    name += maze_.is_open(row + kDeltaRow[d], col + kDeltaCol[d]) ? '-' : kResponseNames[d][0];
  return name;
}

std::uint32_t GridMazeWorld::token_at(int row, int col) const {
  if (!maze_.is_open(row, col)) return kNone;
  return token_of_cell_[static_cast<std::size_t>(row) * static_cast<std::size_t>(maze_.cols) +
                        static_cast<std::size_t>(col)];
}

void GridMazeWorld::reset(std::uint64_t seed) {
  seed_ = seed;
  place_at_start();
  steps_ = 0;
}

// The 'S' cell, or under start random one of start_cells_ drawn from the seed alone (a
// generator of its own, made here and dropped: the state after reset depends on nothing that
// came before, so nothing of it is saved).
void GridMazeWorld::place_at_start() {
  if (!random_start_ || start_cells_.empty()) {
    row_ = maze_.start_row;
    col_ = maze_.start_col;
    return;
  }
  Rng rng(seed_, kWorldStream);
  const auto& [r, c] = start_cells_[uniform_below(rng, static_cast<std::uint32_t>(start_cells_.size()))];
  row_ = r;
  col_ = c;
}

void GridMazeWorld::observe(std::vector<std::uint32_t>& tokens) const {
  // The robot is always on an open cell (reset(), act() and load() see to it): its token is
  // the cell's. Asked at every step, so the one id is stored where the vector has room.
  tokens.resize(1);
  tokens[0] = token_of_cell_[static_cast<std::size_t>(row_) * static_cast<std::size_t>(maze_.cols) +
                             static_cast<std::size_t>(col_)];
}

void GridMazeWorld::act(std::uint32_t response) {
  if (response >= static_cast<std::uint32_t>(moves_)) {
    fail("response " + std::to_string(response) +
         (moves_ == 8 ? " is out of range (0..7: N, E, S, W, NE, SE, SW, NW)" : " is out of range (0..3: N, E, S, W)"));
  }
  const int r = row_ + kDeltaRow[response];
  const int c = col_ + kDeltaCol[response];
  if (maze_.is_open(r, c) && !barred(r, c)) {
    row_ = r;
    col_ = c;
  }
  ++steps_;
}

bool GridMazeWorld::done() const { return row_ == maze_.end_row && col_ == maze_.end_col; }

// Under mask walls, the moves whose cell is open; on a cell with no open neighbour every move
// leaves the robot there, so all are listed; under mask none, all of them (four or eight).
void GridMazeWorld::build_legal() {
  const auto n = static_cast<std::uint32_t>(moves_);
  Legal all;
  for (std::uint32_t r = 0; r < n; ++r) all.listed[all.count++] = r;
  legal_of_cell_.assign(token_of_cell_.size(), all);
  if (mask_ == maze::Mask::kNone) return;
  for (const auto& [row, col] : maze_.open_cells) {
    Legal open;
    for (std::uint32_t r = 0; r < n; ++r)
      if (maze_.is_open(row + kDeltaRow[r], col + kDeltaCol[r])) open.listed[open.count++] = r;
    legal_of_cell_[static_cast<std::size_t>(row) * static_cast<std::size_t>(maze_.cols) +
                   static_cast<std::size_t>(col)] = open.count == 0 ? all : open;
  }
}

void GridMazeWorld::legal_responses(std::vector<std::uint32_t>& responses) const {
  const Legal& legal =
      legal_of_cell_[static_cast<std::size_t>(row_) * static_cast<std::size_t>(maze_.cols) +
                     static_cast<std::size_t>(col_)];
  responses.assign(legal.listed.begin(), legal.listed.begin() + legal.count);
}

std::vector<std::uint8_t> GridMazeWorld::save() const {
  return ByteWriter(kMagic).u32(static_cast<std::uint32_t>(row_)).u32(static_cast<std::uint32_t>(col_)).u64(steps_).bytes();
}

void GridMazeWorld::load(const std::vector<std::uint8_t>& bytes) {
  // Everything is checked before anything is assigned: a rejected image leaves the world as it
  // was (srse-plugin(7), load()).
  ByteReader in(bytes, std::string(kPluginName) + ": saved state");
  in.size(kSavedSize);
  in.magic(kMagic);
  const std::uint32_t row = in.u32(), col = in.u32();
  const std::uint64_t steps = in.u64();
  if (row >= std::uint32_t(maze_.rows) || col >= std::uint32_t(maze_.cols) ||
      !maze_.is_open(static_cast<int>(row), static_cast<int>(col)))
    in.fail("puts the robot at row " + std::to_string(row) + ", column " + std::to_string(col) +
            ", which is not an open cell of maze '" + maze_.name + "'");
  row_ = static_cast<int>(row);
  col_ = static_cast<int>(col);
  steps_ = steps;
}

void GridMazeWorld::key(std::vector<std::uint8_t>& key) const {
  key = ByteWriter().u32(static_cast<std::uint32_t>(row_)).u32(static_cast<std::uint32_t>(col_)).bytes();
}

std::uint64_t GridMazeWorld::state_hash() const {
  StateHasher h;
  h.u64(static_cast<std::uint64_t>(row_));
  h.u64(static_cast<std::uint64_t>(col_));
  h.u64(steps_);
  return h.value();
}

void GridMazeWorld::render(Canvas& canvas, const Overlay& overlay) const {
  for (int r = 0; r < maze_.rows; ++r) {
    for (int c = 0; c < maze_.cols; ++c) {
      if (!maze_.is_open(r, c)) {
        canvas.put(c, r, '#', CellStyle::kWall);
      } else if (r == maze_.end_row && c == maze_.end_col) {
        canvas.put(c, r, 'G', CellStyle::kEnd);
      } else {
        canvas.put(c, r, '.', CellStyle::kOpen);
      }
    }
  }
  // Every cell that shows a token is marked: one under place perception, all the cells of a
  // wall configuration under walls, since the token stands for each of them alike. The overlay
  // comes from the host and may name tokens this world never reported; those are skipped.
  const auto mark = [&](const std::vector<std::uint32_t>& tokens, char ch, CellStyle style) {
    for (const std::uint32_t t : tokens) {
      if (t >= cells_of_token_.size()) continue;
      for (const auto& [r, c] : cells_of_token_[t]) canvas.put(c, r, ch, style);
    }
  };
  render_block(canvas);
  mark(overlay.path_tokens, '*', CellStyle::kPath);
  mark(overlay.goal_tokens, 'g', CellStyle::kGoal);
  canvas.put(col_, row_, '@', CellStyle::kRobot);
}

// The block on, drawn on the second cell of each barrier: '=' across a move north or south,
// '|' across one east or west (srse-maze(5), BLOCKS).
void GridMazeWorld::render_block(Canvas& canvas) const {
  if (!block_) return;
  for (const GridBarrier& b : block_->barriers)
    canvas.put(b.col1, b.row1, b.col0 == b.col1 ? '=' : '|', CellStyle::kWall);
}

std::unique_ptr<World> create_grid_maze(const WorldConfig& config) {
  return std::make_unique<GridMazeWorld>(config);
}

}  // namespace srse

SRSE_WORLD_PLUGIN(srse::create_grid_maze, "1.2.0")
SRSE_WORLD_PARAMETERS(srse::maze::parameters)
