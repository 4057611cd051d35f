// grid_maze/grid_maze.cpp — the grid-maze world plugin. Behaviour is documented in grid_maze.hpp.
#include "grid_maze.hpp"

#include <array>
#include <map>
#include <string_view>
#include <utility>

#include <srse/saved_bytes.hpp>

namespace srse {
namespace {

constexpr std::string_view kMagic = "GMZ1";
constexpr std::array<const char*, 4> kResponseNames = {"N", "E", "S", "W"};
constexpr std::array<int, 4> kDeltaRow = {-1, 0, 1, 0};
constexpr std::array<int, 4> kDeltaCol = {0, 1, 0, -1};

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
      choice_param("perception", {"place", "walls"}, "place",
                   "what the robot perceives on a cell: place, its location (loc:ROW,COL); walls, which of "
                   "its sides are walls (walls:N-S-, aliased)",
                   ParamInfo::kBoth),
      text_param("block", "none",
                 "the block of the file switched on: none, or the letter of a block-X line (A for block-a); "
                 "invisible, it leaves the robot in place"),
  });
  return spec;
}

Mask mask_of(const ParamValues& v) { return v.text("mask") == "walls" ? Mask::kWalls : Mask::kNone; }
Perception perception_of(const ParamValues& v) {
  return v.text("perception") == "walls" ? Perception::kWalls : Perception::kPlace;
}

namespace {

GridFormat format() {
  GridFormat f;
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
  return m;
}

}  // namespace

MazeFile parse_maze(std::string_view text, const std::string& filename) {
  MazeFile m;
  m.values = parameters().defaults();
  static_cast<GridFile&>(m) = parse_grid_file(text, filename, format(), parameters(), m.values);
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
  block_ = select_block(values.text("block"));

  info_.name = kPluginName;
  info_.version = srse_world_version;  // SRSE_WORLD_PLUGIN below: the version, written once
  info_.world_name = maze_.name;
  for (const char* r : kResponseNames) info_.responses.push_back(ResponseInfo{r, 1.0});
  build_tokens();
  build_legal();
  row_ = maze_.start_row;
  col_ = maze_.start_col;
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
  // For N, E, S and W in turn, the direction's letter if that side is a wall (or the grid's
  // edge), '-' if it is open.
  std::string name = "walls:";
  for (std::size_t d = 0; d < kResponseNames.size(); ++d)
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
  row_ = maze_.start_row;
  col_ = maze_.start_col;
  steps_ = 0;
}

void GridMazeWorld::observe(std::vector<std::uint32_t>& tokens) const {
  // The robot is always on an open cell (reset(), act() and load() see to it): its token is
  // the cell's. Asked at every step, so the one id is stored where the vector has room.
  tokens.resize(1);
  tokens[0] = token_of_cell_[static_cast<std::size_t>(row_) * static_cast<std::size_t>(maze_.cols) +
                             static_cast<std::size_t>(col_)];
}

void GridMazeWorld::act(std::uint32_t response) {
  if (response >= kResponseNames.size()) {
    fail("response " + std::to_string(response) + " is out of range (0..3: N, E, S, W)");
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

// Under mask walls, the directions whose cell is open; on a cell with no open neighbour every
// move leaves the robot there, so all are listed; under mask none, all four.
void GridMazeWorld::build_legal() {
  Legal all;
  for (std::uint32_t r = 0; r < kResponseNames.size(); ++r) all.listed[all.count++] = r;
  legal_of_cell_.assign(token_of_cell_.size(), all);
  if (mask_ == maze::Mask::kNone) return;
  for (const auto& [row, col] : maze_.open_cells) {
    Legal open;
    for (std::uint32_t r = 0; r < kResponseNames.size(); ++r)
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
