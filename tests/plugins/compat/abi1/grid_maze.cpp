// grid_maze/grid_maze.cpp — the grid-maze world plugin. Behaviour is documented in grid_maze.hpp.
#include "grid_maze.hpp"

#include <array>
#include <cstring>
#include <string_view>
#include <utility>

namespace srse {
namespace {

constexpr std::array<char, 4> kMagic = {'G', 'M', 'Z', '1'};
constexpr std::array<const char*, 4> kResponseNames = {"N", "E", "S", "W"};
constexpr std::array<int, 4> kDeltaRow = {-1, 0, 1, 0};
constexpr std::array<int, 4> kDeltaCol = {0, 1, 0, -1};

// Saved bytes are little-endian whatever the host, so a checkpoint moves between machines.
void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::uint64_t get_le(const std::vector<std::uint8_t>& in, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{in[at + static_cast<std::size_t>(i)]} << (8 * i);
  return v;
}

[[noreturn]] void fail(const std::string& reason) {
  throw WorldError(std::string(GridMazeWorld::kPluginName) + ": " + reason);
}

}  // namespace

GridMazeWorld::GridMazeWorld(const WorldConfig& config)
    : GridMazeWorld(maze::load_maze(config.world_file), config) {}

GridMazeWorld::GridMazeWorld(maze::MazeFile maze, const WorldConfig& config)
    : maze_(std::move(maze)), seed_(config.seed) {
  // The world has no parameters; a misspelt key must not silently run the wrong experiment.
  for (const auto& [key, value] : config.params) fail("unknown parameter '" + key + "'");

  info_.name = kPluginName;
  info_.version = kPluginVersion;
  info_.world_name = maze_.name;
  for (const char* r : kResponseNames) info_.responses.push_back(ResponseInfo{r, 1.0});
  token_of_cell_.assign(
      static_cast<std::size_t>(maze_.rows) * static_cast<std::size_t>(maze_.cols), kNone);
  for (const auto& [r, c] : maze_.open_cells) {
    const auto token = static_cast<std::uint32_t>(info_.tokens.size());
    token_of_cell_[static_cast<std::size_t>(r) * static_cast<std::size_t>(maze_.cols) +
                   static_cast<std::size_t>(c)] = token;
    info_.tokens.push_back("loc:" + std::to_string(r) + "," + std::to_string(c));
  }
  info_.end_token = token_at(maze_.end_row, maze_.end_col);
  row_ = maze_.start_row;
  col_ = maze_.start_col;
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
  tokens.clear();
  tokens.push_back(token_at(row_, col_));
}

void GridMazeWorld::act(std::uint32_t response) {
  if (response >= kResponseNames.size()) {
    fail("response " + std::to_string(response) + " is out of range (0..3: N, E, S, W)");
  }
  const int r = row_ + kDeltaRow[response];
  const int c = col_ + kDeltaCol[response];
  if (maze_.is_open(r, c)) {
    row_ = r;
    col_ = c;
  }
  ++steps_;
}

bool GridMazeWorld::done() const { return row_ == maze_.end_row && col_ == maze_.end_col; }

std::vector<std::uint8_t> GridMazeWorld::save() const {
  std::vector<std::uint8_t> out(kMagic.begin(), kMagic.end());
  out.reserve(kSavedSize);
  put_le(out, static_cast<std::uint32_t>(row_), 4);
  put_le(out, static_cast<std::uint32_t>(col_), 4);
  put_le(out, steps_, 8);
  return out;
}

void GridMazeWorld::load(const std::vector<std::uint8_t>& bytes) {
  // Everything is checked before anything is assigned: a rejected image leaves the world as it
  // was (srse-plugin(7), load()).
  if (bytes.size() != kSavedSize) {
    fail("saved state has " + std::to_string(bytes.size()) + " bytes, expected " +
         std::to_string(kSavedSize));
  }
  if (std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    fail("saved state does not start with the magic 'GMZ1'");
  }
  const std::uint64_t row = get_le(bytes, 4, 4);
  const std::uint64_t col = get_le(bytes, 8, 4);
  if (row >= static_cast<std::uint64_t>(maze_.rows) ||
      col >= static_cast<std::uint64_t>(maze_.cols) ||
      !maze_.is_open(static_cast<int>(row), static_cast<int>(col))) {
    fail("saved state puts the robot at row " + std::to_string(row) + ", column " +
         std::to_string(col) + ", which is not an open cell of maze '" + maze_.name + "'");
  }
  row_ = static_cast<int>(row);
  col_ = static_cast<int>(col);
  steps_ = get_le(bytes, 12, 8);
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
  // Tokens are indices into open_cells, so the cell of a token is one lookup away. The overlay
  // comes from the host and may name tokens this world never reported; those are skipped.
  const auto mark = [&](const std::vector<std::uint32_t>& tokens, char ch, CellStyle style) {
    for (const std::uint32_t t : tokens) {
      if (t >= maze_.open_cells.size()) continue;
      const auto [r, c] = maze_.open_cells[t];
      canvas.put(c, r, ch, style);
    }
  };
  mark(overlay.path_tokens, '*', CellStyle::kPath);
  mark(overlay.goal_tokens, 'g', CellStyle::kGoal);
  canvas.put(col_, row_, '@', CellStyle::kRobot);
}

std::unique_ptr<World> create_grid_maze(const WorldConfig& config) {
  return std::make_unique<GridMazeWorld>(config);
}

}  // namespace srse

// The exported version string must be a literal; keep it equal to info().version.
static_assert(std::string_view(srse::GridMazeWorld::kPluginVersion) == "1.0.0");
SRSE_WORLD_PLUGIN(srse::create_grid_maze, "1.0.0")
