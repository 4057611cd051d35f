// tests/test_maze.cpp — the .maze parser, the latent-learning maze and the grid-maze world.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <srse/world.hpp>

#include "grid_maze.hpp"

#ifndef SRSE_SOURCE_DIR
#error "SRSE_SOURCE_DIR must be defined as the source root, as a string literal"
#endif

namespace {

using srse::GridMazeWorld;
using srse::maze::MazeFile;
using Catch::Matchers::Message;
using Cell = std::pair<int, int>;

const std::string kLatentPath = std::string(SRSE_SOURCE_DIR) + "/worlds/latent-33.maze";
// The world tests below use the first layout, which is kept unchanged (worlds/latent-33-v1.maze).
const std::string kFirstLayoutPath = std::string(SRSE_SOURCE_DIR) + "/worlds/latent-33-v1.maze";

// The message of the WorldError that parsing `text` throws, or "(no error)".
std::string parse_error(std::string_view text) {
  try {
    srse::maze::parse_maze(text, "t.maze");
  } catch (const srse::WorldError& e) {
    return e.what();
  }
  return "(no error)";
}

// Shortest number of N/E/S/W moves from S to G avoiding `blocked` cells, or -1.
int shortest_route(const MazeFile& m, const std::set<Cell>& blocked = {}) {
  std::vector<int> dist(static_cast<std::size_t>(m.rows * m.cols), -1);
  const auto at = [&](int r, int c) -> int& { return dist[static_cast<std::size_t>(r * m.cols + c)]; };
  std::deque<Cell> frontier{{m.start_row, m.start_col}};
  at(m.start_row, m.start_col) = 0;
  const int dr[] = {-1, 0, 1, 0}, dc[] = {0, 1, 0, -1};
  while (!frontier.empty()) {
    const auto [r, c] = frontier.front();
    frontier.pop_front();
    for (int d = 0; d < 4; ++d) {
      const int nr = r + dr[d], nc = c + dc[d];
      if (m.is_open(nr, nc) && !blocked.count({nr, nc}) && at(nr, nc) < 0) {
        at(nr, nc) = at(r, c) + 1;
        frontier.emplace_back(nr, nc);
      }
    }
  }
  return at(m.end_row, m.end_col);
}

// Number of simple paths (no cell visited twice) from (r, c) to G, and their lengths.
void simple_paths(const MazeFile& m, int r, int c, std::set<Cell>& on_path, int length,
                  std::vector<int>& lengths) {
  if (r == m.end_row && c == m.end_col) {
    lengths.push_back(length);
    return;
  }
  const int dr[] = {-1, 0, 1, 0}, dc[] = {0, 1, 0, -1};
  for (int d = 0; d < 4; ++d) {
    const int nr = r + dr[d], nc = c + dc[d];
    if (!m.is_open(nr, nc) || on_path.count({nr, nc})) continue;
    on_path.insert({nr, nc});
    simple_paths(m, nr, nc, on_path, length + 1, lengths);
    on_path.erase({nr, nc});
  }
}

srse::WorldConfig latent_config() {
  srse::WorldConfig config;
  config.world_file = kFirstLayoutPath;
  config.seed = 7;
  return config;
}

GridMazeWorld world_from_text(std::string_view text) {
  return GridMazeWorld(srse::maze::parse_maze(text, "t.maze"), srse::WorldConfig{});
}

std::uint32_t token_named(const srse::World& w, const std::string& name) {
  const auto& tokens = w.info().tokens;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i] == name) return static_cast<std::uint32_t>(i);
  }
  FAIL("no token " << name);
  return srse::kNone;
}

// legal_responses(), from a vector that must be replaced, not appended to.
std::vector<std::uint32_t> legal(const srse::World& w) {
  std::vector<std::uint32_t> responses{7, 7, 7};
  w.legal_responses(responses);
  return responses;
}

std::vector<std::uint32_t> observed(const srse::World& w) {
  std::vector<std::uint32_t> tokens{99, 98};  // observe() must replace, not append
  w.observe(tokens);
  return tokens;
}

std::string rows_of(const std::string& row, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += row + "\n";
  return s;
}

}  // namespace

// --------------------------------------------------------------------------------------------
// The latent-learning maze
// --------------------------------------------------------------------------------------------

TEST_CASE("latent-33.maze: 33 locations, S at the bottom, G at the top", "[maze]") {
  const MazeFile m = srse::maze::load_maze(kLatentPath);
  CHECK(m.name == "latent-33");
  REQUIRE(m.header.size() >= 2);
  CHECK((m.header[0].key == "name" && m.header[0].value == "latent-33"));
  CHECK((m.header[1].key == "plugin" && m.header[1].value == "grid-maze"));
  CHECK(m.open_cells.size() == 33);
  CHECK(m.mask == srse::maze::Mask::kWalls);  // the robot senses its walls (§3.2)
  CHECK(m.start_row == m.rows - 2);  // the bottom row of the maze
  CHECK(m.end_row == 1);             // the top row
  // open_cells is row-major.
  for (std::size_t i = 1; i < m.open_cells.size(); ++i) CHECK(m.open_cells[i - 1] < m.open_cells[i]);
}

TEST_CASE("latent-33.maze: three paths that converge before the end, the shortest 9 steps",
          "[maze]") {
  const MazeFile m = srse::maze::load_maze(kLatentPath);
  CHECK(shortest_route(m) == 9);
  // Exactly three simple paths from the start to the end, of three different lengths.
  std::set<Cell> on_path{{m.start_row, m.start_col}};
  std::vector<int> lengths;
  simple_paths(m, m.start_row, m.start_col, on_path, 0, lengths);
  std::multiset<int> sorted(lengths.begin(), lengths.end());
  REQUIRE(sorted.size() == 3);
  CHECK(*sorted.begin() == 9);
  CHECK(std::set<int>(lengths.begin(), lengths.end()).size() == 3);
  // The end has one way in: the final alley all three paths share. Blocking the cell before
  // the end leaves no route; blocking any other single cell leaves at least one.
  std::vector<Cell> ways_in;
  for (const auto& [dr, dc] : std::vector<Cell>{{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
    const Cell c{m.end_row + dr, m.end_col + dc};
    if (std::find(m.open_cells.begin(), m.open_cells.end(), c) != m.open_cells.end())
      ways_in.push_back(c);
  }
  REQUIRE(ways_in.size() == 1);
  CHECK(shortest_route(m, {ways_in[0]}) == -1);
}

TEST_CASE("latent-33-v1.maze: the first layout, routes of 9, 13 and 15 steps", "[maze]") {
  const MazeFile m = srse::maze::load_maze(kFirstLayoutPath);
  CHECK(m.name == "latent-33-v1");
  CHECK(m.open_cells.size() == 33);
  CHECK(m.grid[10] == "#...S..##");
  CHECK(m.grid[1] == "#...G####");
  CHECK(shortest_route(m) == 9);
  // Block the middle below the point where the right arm rejoins it (row 4).
  CHECK(shortest_route(m, {{5, 4}}) == 13);
  // Block the middle and the right arm: only the left arm is left.
  CHECK(shortest_route(m, {{7, 4}, {7, 6}}) == 15);
  CHECK(shortest_route(m, {{7, 4}, {7, 6}, {7, 1}}) == -1);
  std::set<Cell> on_path{{m.start_row, m.start_col}};
  std::vector<int> lengths;
  simple_paths(m, m.start_row, m.start_col, on_path, 0, lengths);
  std::multiset<int> sorted(lengths.begin(), lengths.end());
  CHECK(sorted == std::multiset<int>{9, 13, 15});
}

// --------------------------------------------------------------------------------------------
// The parser
// --------------------------------------------------------------------------------------------

TEST_CASE("parse_maze rejects malformed files with file:line:col: reason", "[maze]") {
  struct BadCase {
    const char* what;
    std::string text;
    std::string message;
  };
  const std::string long_row = "S" + std::string(255, '.') + "G";  // 257 columns
  const std::vector<BadCase> cases = {
      {"no name", "#S.G#\n", "t.maze:1:1: missing 'name' header"},
      {"no name, header present", "description: x\nSG\n", "t.maze:1:1: missing 'name' header"},
      {"empty name", "name:   \nSG\n", "t.maze:1:6: empty value for header key 'name'"},
      {"duplicate key", "name: a\n; c\nname: b\nSG\n",
       "t.maze:3:1: duplicate header key 'name' (first given on line 1)"},
      {"unknown key", "name: a\ncolour: red\nSG\n",
       "t.maze:2:1: unknown header key 'colour' (allowed: name, plugin, description, mask, perception, moves, start, block-a..block-z)"},
      {"keys are case-sensitive", "Name: a\nSG\n",
       "t.maze:1:1: unknown header key 'Name' (allowed: name, plugin, description, mask, perception, moves, start, block-a..block-z)"},
      {"another plugin's file", "name: a\nplugin: t-maze\nSG\n",
       "t.maze:2:9: plugin must be 'grid-maze', not 't-maze'"},
      {"bad mask", "name: a\nmask:  wall\nSG\n",
       "t.maze:2:8: mask must be 'walls' or 'none', not 'wall'"},
      {"empty mask", "name: a\nmask:\nSG\n", "t.maze:2:6: mask must be 'walls' or 'none', not ''"},
      {"mask is case-sensitive", "name: a\nmask: Walls\nSG\n",
       "t.maze:2:7: mask must be 'walls' or 'none', not 'Walls'"},
      {"duplicate mask", "name: a\nmask: walls\nmask: none\nSG\n",
       "t.maze:3:1: duplicate header key 'mask' (first given on line 2)"},
      {"bad character", "name: a\n#####\n#S.x#\n#..G#\n",
       "t.maze:3:4: unexpected character 'x' in the grid (expected '#', '.', 'S', 'G' or a route label '1' to '9')"},
      {"space in the grid", "name: a\nS G\n",
       "t.maze:2:2: unexpected character ' ' in the grid (expected '#', '.', 'S', 'G' or a route label '1' to '9')"},
      {"control character in the grid", std::string("name: a\nS\x01G\n"),
       "t.maze:2:2: unexpected character byte 0x01 in the grid (expected '#', '.', 'S', 'G' or a route label '1' to '9')"},
      {"carriage return inside a line", "name: a\nS\r.G\n",
       "t.maze:2:2: unexpected character byte 0x0D in the grid (expected '#', '.', 'S', 'G' or a route label '1' to '9')"},
      {"control character in a header", std::string("name: a\x02z\nSG\n"),
       "t.maze:1:8: unexpected control character byte 0x02 in a header line"},
      {"tab in the grid", "name: a\n#S\t.G\n", "t.maze:2:3: tab characters are not allowed"},
      {"tab in a header", "name:\ta\nSG\n", "t.maze:1:6: tab characters are not allowed"},
      {"two S", "name: a\nS.S\n..G\n",
       "t.maze:2:3: second start 'S' (the first is at line 2, column 1)"},
      {"no S", "name: a\n; c\n#..G\n", "t.maze:3:1: the grid has no start 'S'"},
      {"two G", "name: a\nG.S\n..G\n",
       "t.maze:3:3: second end 'G' (the first is at line 2, column 1)"},
      {"no G", "name: a\nS..\n", "t.maze:2:1: the grid has no end 'G'"},
      {"G unreachable", "name: a\nS.#.\n..#G\n",
       "t.maze:3:4: end location is not reachable from the start"},
      {"G unreachable, diagonal only", "name: a\nS#\n#G\n",
       "t.maze:3:2: end location is not reachable from the start"},
      {"empty file", "", "t.maze:1:1: empty file"},
      {"blank lines only", "\n  \r\n\n", "t.maze:1:1: empty file"},
      {"comment-only file", "; only\n; comments\n", "t.maze:1:1: the file has no grid"},
      {"header-only file", "name: a\nplugin: grid-maze\n", "t.maze:1:1: the file has no grid"},
      {"header after grid", "name: a\nSG\nplugin: grid-maze\n",
       "t.maze:3:1: header line after the grid (header lines come first)"},
      {"header after grid and a blank line", "name: a\nSG\n\ndescription: x\n",
       "t.maze:4:1: header line after the grid (header lines come first)"},
      {"blank line inside the grid", "name: a\nS.\n\n; c\n\n.G\n",
       "t.maze:3:1: blank line inside the grid"},
      {"too many columns", "name: a\n" + long_row + "\n",
       "t.maze:2:257: grid row is longer than 256 columns"},
      {"too many rows", "name: a\nS\n" + rows_of(".", 255) + "G\n",
       "t.maze:258:1: grid has more than 256 rows"},
      {"larger than 1 MiB", std::string(srse::maze::kMaxFileBytes + 1, ';'),
       "t.maze:1:1: file is larger than 1 MiB"},
      {"indented comment is not a comment", "name: a\n ; c\nSG\n",
       "t.maze:2:1: unexpected character ' ' in the grid (expected '#', '.', 'S', 'G' or a route label '1' to '9')"},
  };
  for (const auto& c : cases) {
    INFO("case: " << c.what);
    const std::string message = parse_error(c.text);
    CHECK(message == c.message);
    CHECK(message.find('\n') == std::string::npos);
  }
}

TEST_CASE("parse_maze accepts what the format allows", "[maze]") {
  SECTION("CRLF line endings") {
    const MazeFile m = srse::maze::parse_maze("name: crlf\r\n; c\r\nS.\r\n.G\r\n\r\n", "t.maze");
    CHECK(m.name == "crlf");
    CHECK(m.grid == std::vector<std::string>{"S.", ".G"});
    CHECK(m.open_cells.size() == 4);
  }
  SECTION("ragged rows are padded with walls") {
    const MazeFile m = srse::maze::parse_maze("name: r\nS\n...G\n.\n", "t.maze");
    CHECK(m.rows == 3);
    CHECK(m.cols == 4);
    CHECK(m.grid == std::vector<std::string>{"S###", "...G", ".###"});
    CHECK(m.open_cells == std::vector<Cell>{{0, 0}, {1, 0}, {1, 1}, {1, 2}, {1, 3}, {2, 0}});
  }
  SECTION("comments anywhere, trailing blank lines, no final newline, trimmed values") {
    const MazeFile m = srse::maze::parse_maze(
        "; top\nname:   two words  \n; between\ndescription: a: b\n\nplugin: grid-maze\nS.\n; in "
        "the grid\n.G\n\n  \n; after\n\n; last",
        "t.maze");
    CHECK(m.name == "two words");
    REQUIRE(m.header.size() == 3);
    CHECK((m.header[1].key == "description" && m.header[1].value == "a: b"));
    CHECK(m.rows == 2);
    CHECK(m.start_row == 0);
    CHECK(m.end_row == 1);
    CHECK(m.end_col == 1);
  }
  SECTION("exactly 256 rows and 256 columns") {
    const std::string wide = "S" + std::string(254, '.') + "G";
    CHECK(parse_error("name: a\n" + wide + "\n") == "(no error)");
    CHECK(parse_error("name: a\nS\n" + rows_of(".", 254) + "G\n") == "(no error)");
  }
  SECTION("open cells on the boundary, unreachable open cells") {
    const MazeFile m = srse::maze::parse_maze("name: edge\nS.G#.\n", "t.maze");
    CHECK(m.open_cells.size() == 4);
  }
}

TEST_CASE("load_maze reports files it cannot read", "[maze]") {
  const std::string missing = std::string(SRSE_SOURCE_DIR) + "/worlds/no-such-file.maze";
  CHECK_THROWS_MATCHES(srse::maze::load_maze(missing), srse::WorldError,
                       Message(missing + ": cannot open: No such file or directory"));
  const std::string directory = std::string(SRSE_SOURCE_DIR) + "/worlds";
  CHECK_THROWS_MATCHES(srse::maze::load_maze(directory), srse::WorldError,
                       Message(directory + ": cannot open: Is a directory"));
}

// --------------------------------------------------------------------------------------------
// The world
// --------------------------------------------------------------------------------------------

TEST_CASE("grid-maze: info", "[maze][world]") {
  const auto world = srse::create_grid_maze(latent_config());
  const srse::WorldInfo& info = world->info();
  CHECK(info.name == "grid-maze");
  CHECK(info.version == "1.2.0");
  CHECK(info.world_name == "latent-33-v1");
  REQUIRE(info.tokens.size() == 33);
  CHECK(info.tokens.front() == "loc:1,1");
  CHECK(info.tokens[1] == "loc:1,2");
  CHECK(info.tokens.back() == "loc:10,6");
  CHECK(info.tokens[info.end_token] == "loc:1,4");
  REQUIRE(info.responses.size() == 4);
  const char* names[] = {"N", "E", "S", "W"};
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(info.responses[i].name == names[i]);
    CHECK(info.responses[i].cost == 1.0);
  }
}

TEST_CASE("grid-maze: moves, walls and the end location", "[maze][world]") {
  const auto world = srse::create_grid_maze(latent_config());
  auto& w = dynamic_cast<GridMazeWorld&>(*world);
  w.reset(1);
  CHECK(observed(w) == std::vector<std::uint32_t>{token_named(w, "loc:10,4")});
  CHECK_FALSE(w.done());

  w.act(GridMazeWorld::kNorth);
  CHECK(observed(w) == std::vector<std::uint32_t>{token_named(w, "loc:9,4")});
  w.act(GridMazeWorld::kEast);  // wall at (9,5)
  CHECK(observed(w) == std::vector<std::uint32_t>{token_named(w, "loc:9,4")});
  w.act(GridMazeWorld::kSouth);
  w.act(GridMazeWorld::kSouth);  // wall at (11,4)
  CHECK(observed(w) == std::vector<std::uint32_t>{token_named(w, "loc:10,4")});
  for (int i = 0; i < 4; ++i) w.act(GridMazeWorld::kWest);  // the fourth hits (10,0)
  CHECK(observed(w) == std::vector<std::uint32_t>{token_named(w, "loc:10,1")});
  CHECK(w.steps() == 8);  // blocked moves count as steps

  w.reset(2);
  CHECK(w.steps() == 0);
  CHECK(w.seed() == 2);
  for (int i = 0; i < 8; ++i) {
    w.act(GridMazeWorld::kNorth);
    CHECK_FALSE(w.done());
  }
  w.act(GridMazeWorld::kNorth);
  CHECK(w.done());
  CHECK(observed(w) == std::vector<std::uint32_t>{w.info().end_token});
  CHECK(w.steps() == 9);
}

TEST_CASE("grid-maze: the edge of the grid is a wall", "[maze][world]") {
  GridMazeWorld w = world_from_text("name: edge\nS.G\n");
  for (const auto r : {GridMazeWorld::kNorth, GridMazeWorld::kWest, GridMazeWorld::kSouth}) {
    w.act(r);
    CHECK(w.robot_row() == 0);
    CHECK(w.robot_col() == 0);
  }
  w.act(GridMazeWorld::kEast);
  w.act(GridMazeWorld::kEast);
  CHECK(w.done());
  w.act(GridMazeWorld::kEast);  // off the right edge
  CHECK(w.robot_col() == 2);
}

TEST_CASE("grid-maze: out-of-range responses and unknown parameters are rejected", "[maze][world]") {
  const auto world = srse::create_grid_maze(latent_config());
  world->reset(0);
  world->act(GridMazeWorld::kNorth);
  const std::uint64_t before = world->state_hash();
  CHECK_THROWS_MATCHES(world->act(4), srse::WorldError,
                       Message("grid-maze: response 4 is out of range (0..3: N, E, S, W)"));
  CHECK_THROWS_AS(world->act(0xffffffffu), srse::WorldError);
  CHECK(world->state_hash() == before);

  srse::WorldConfig config = latent_config();
  config.params = {{"slip", "0.1"}};
  CHECK_THROWS_MATCHES(srse::create_grid_maze(config), srse::WorldError,
                       Message("grid-maze: unknown parameter 'slip'"));

  srse::WorldConfig missing;
  missing.world_file = "/nonexistent/x.maze";
  CHECK_THROWS_WITH(srse::create_grid_maze(missing),
                    "/nonexistent/x.maze: cannot open: No such file or directory");
}

TEST_CASE("grid-maze: save and load", "[maze][world]") {
  const auto world = srse::create_grid_maze(latent_config());
  auto& w = dynamic_cast<GridMazeWorld&>(*world);
  w.reset(0);
  w.act(GridMazeWorld::kEast);
  w.act(GridMazeWorld::kNorth);  // (9,5) is a wall: stays at (10,5)
  w.act(GridMazeWorld::kEast);
  w.act(GridMazeWorld::kNorth);  // (9,6)
  const std::vector<std::uint8_t> saved = w.save();
  const std::uint64_t hash = w.state_hash();

  REQUIRE(saved.size() == GridMazeWorld::kSavedSize);
  CHECK(std::string(saved.begin(), saved.begin() + 4) == "GMZ1");
  CHECK(saved[4] == 9);   // row, little-endian u32
  CHECK(saved[8] == 6);   // column
  CHECK(saved[12] == 4);  // steps, u64

  w.act(GridMazeWorld::kNorth);
  w.reset(5);
  CHECK(w.state_hash() != hash);
  w.load(saved);
  CHECK(w.state_hash() == hash);
  CHECK(w.save() == saved);
  CHECK(w.robot_row() == 9);
  CHECK(w.robot_col() == 6);
  CHECK(w.steps() == 4);

  // A second world brought to the same state hashes the same.
  const auto other = srse::create_grid_maze(latent_config());
  other->load(saved);
  CHECK(other->state_hash() == hash);

  SECTION("bad bytes throw and leave the state unchanged") {
    w.act(GridMazeWorld::kNorth);
    const std::vector<std::uint8_t> current = w.save();
    const std::uint64_t current_hash = w.state_hash();
    const auto with = [&](std::size_t at, std::uint8_t value) {
      std::vector<std::uint8_t> b = saved;
      b[at] = value;
      return b;
    };
    std::vector<std::uint8_t> longer = saved;
    longer.push_back(0);
    const std::vector<std::vector<std::uint8_t>> bad = {
        {},
        std::vector<std::uint8_t>(saved.begin(), saved.end() - 1),
        longer,
        with(3, '2'),   // another layout version
        with(0, 'X'),   // not a grid-maze state
        with(4, 12),    // row 12: outside the grid
        with(7, 0x80),  // row 2^31 + 9: far outside, must not wrap to a valid int
        with(8, 9),     // column 9: outside the grid
        with(8, 5),     // (9,5): a wall
    };
    for (std::size_t i = 0; i < bad.size(); ++i) {
      INFO("bad image " << i);
      CHECK_THROWS_AS(w.load(bad[i]), srse::WorldError);
      CHECK(w.save() == current);
      CHECK(w.state_hash() == current_hash);
    }
    CHECK_THROWS_WITH(w.load({}), "grid-maze: saved state has 0 bytes, expected 20");
    CHECK_THROWS_WITH(w.load(with(8, 5)),
                      "grid-maze: saved state puts the robot at row 9, column 5, which is not an "
                      "open cell of maze 'latent-33-v1'");
  }
}

TEST_CASE("grid-maze: state_hash follows the state", "[maze][world]") {
  GridMazeWorld a = world_from_text("name: h\nS..\n..G\n");
  GridMazeWorld b = world_from_text("name: h\nS..\n..G\n");
  CHECK(a.state_hash() == b.state_hash());
  a.act(GridMazeWorld::kEast);
  CHECK(a.state_hash() != b.state_hash());
  b.act(GridMazeWorld::kEast);
  CHECK(a.state_hash() == b.state_hash());
  b.act(GridMazeWorld::kNorth);  // blocked, but a step was taken
  CHECK(a.state_hash() != b.state_hash());
}

TEST_CASE("grid-maze: render", "[maze][world]") {
  const auto world = srse::create_grid_maze(latent_config());
  world->reset(0);
  world->act(GridMazeWorld::kEast);  // robot at (10,5)

  srse::Canvas plain(9, 12);
  world->render(plain, srse::Overlay{});
  CHECK(plain.row_text(0) == "#########");
  CHECK(plain.row_text(1) == "#...G####");
  CHECK(plain.row_text(10) == "#....@.##");  // the start is drawn as an open cell
  CHECK(plain.at(0, 0).style == srse::CellStyle::kWall);
  CHECK(plain.at(1, 1).style == srse::CellStyle::kOpen);
  CHECK(plain.at(4, 1).style == srse::CellStyle::kEnd);
  CHECK(plain.at(5, 10).style == srse::CellStyle::kRobot);

  srse::Overlay overlay;
  overlay.path_tokens = {token_named(*world, "loc:10,5"), token_named(*world, "loc:10,6"),
                         token_named(*world, "loc:9,6"), 999};
  overlay.goal_tokens = {world->info().end_token, 12345};
  srse::Canvas canvas(9, 12);
  world->render(canvas, overlay);
  CHECK(canvas.row_text(10) == "#....@*##");
  CHECK(canvas.row_text(9) == "#.##.#*##");
  CHECK(canvas.row_text(1) == "#...g####");
  CHECK(canvas.at(5, 10).style == srse::CellStyle::kRobot);
  CHECK(canvas.at(6, 9).style == srse::CellStyle::kPath);
  CHECK(canvas.at(4, 1).style == srse::CellStyle::kGoal);

  // A canvas smaller than the maze is clipped, not overrun.
  srse::Canvas small(3, 2);
  world->render(small, overlay);
  CHECK(small.row_text(1) == "#..");
}

// --------------------------------------------------------------------------------------------
// The mask (legal_responses)
// --------------------------------------------------------------------------------------------

TEST_CASE("grid-maze: mask walls lists exactly the moves that do not hit a wall", "[maze][world]") {
  srse::WorldConfig config = latent_config();
  config.params = {{"mask", "walls"}};
  GridMazeWorld w(srse::maze::load_maze(kFirstLayoutPath), config);
  CHECK(w.mask() == srse::maze::Mask::kWalls);
  constexpr auto N = GridMazeWorld::kNorth, E = GridMazeWorld::kEast, S = GridMazeWorld::kSouth,
                 W = GridMazeWorld::kWest;
  using List = std::vector<std::uint32_t>;
  w.reset(0);  // S (10,4): N up the middle, E and W along the bottom row
  CHECK(legal(w) == List{N, E, W});
  w.act(N);  // (9,4): a corridor cell
  CHECK(legal(w) == List{N, S});
  w.reset(0);
  w.act(E);
  w.act(E);  // (10,6): the bottom-right corner
  CHECK(legal(w) == List{N, W});
  for (int i = 0; i < 6; ++i) w.act(N);  // (4,6): the top of the right arm
  CHECK(legal(w) == List{S, W});
  w.act(W);  // (4,5)
  CHECK(legal(w) == List{E, W});
  w.act(W);  // (4,4): the junction of the middle and the right arm
  CHECK(legal(w) == List{N, E, S});
  for (int i = 0; i < 3; ++i) w.act(N);  // G (1,4)
  CHECK(w.done());
  CHECK(legal(w) == List{S, W});

  // Every open cell of the maze: exactly the directions whose neighbour is open.
  const MazeFile& m = w.maze();
  const int dr[] = {-1, 0, 1, 0}, dc[] = {0, 1, 0, -1};
  for (const auto& [r, c] : m.open_cells) {
    INFO("cell " << r << "," << c);
    std::vector<std::uint8_t> state = w.save();
    state[4] = static_cast<std::uint8_t>(r);
    state[8] = static_cast<std::uint8_t>(c);
    w.load(state);
    List expected;
    for (std::uint32_t d = 0; d < 4; ++d)
      if (m.is_open(r + dr[d], c + dc[d])) expected.push_back(d);
    CHECK(legal(w) == expected);
  }
}

TEST_CASE("grid-maze: mask none, the default, lists all four everywhere", "[maze][world]") {
  const std::vector<std::uint32_t> all{0, 1, 2, 3};
  const auto world = srse::create_grid_maze(latent_config());  // latent-33-v1 has no mask: line
  auto& w = dynamic_cast<GridMazeWorld&>(*world);
  CHECK(w.mask() == srse::maze::Mask::kNone);
  w.reset(0);
  CHECK(legal(w) == all);
  w.act(GridMazeWorld::kNorth);
  CHECK(legal(w) == all);
  srse::WorldConfig none = latent_config();
  none.params = {{"mask", "none"}};
  GridMazeWorld explicit_none(srse::maze::load_maze(kFirstLayoutPath), none);
  explicit_none.act(GridMazeWorld::kEast);
  CHECK(legal(explicit_none) == all);
}

TEST_CASE("grid-maze: the mask header line, and the parameter that overrides it", "[maze][world]") {
  const std::string text = "name: m\nmask: walls\n#####\n#S.G#\n#####\n";
  const MazeFile m = srse::maze::parse_maze(text, "t.maze");
  CHECK(m.mask == srse::maze::Mask::kWalls);
  CHECK((m.header.back().key == "mask" && m.header.back().value == "walls"));
  CHECK(legal(GridMazeWorld(m, srse::WorldConfig{})) == std::vector<std::uint32_t>{GridMazeWorld::kEast});
  srse::WorldConfig none;
  none.params = {{"mask", "none"}};
  CHECK(legal(GridMazeWorld(m, none)) == std::vector<std::uint32_t>{0, 1, 2, 3});
  CHECK(srse::maze::parse_maze("name: m\nmask: none\nSG\n", "t.maze").mask == srse::maze::Mask::kNone);

  // A cell with no open neighbour (only a loaded state can put the robot there): all four.
  srse::WorldConfig walls;
  walls.params = {{"mask", "walls"}};
  GridMazeWorld island(srse::maze::parse_maze("name: i\nS.G#.\n", "t.maze"), walls);
  std::vector<std::uint8_t> state = island.save();
  state[8] = 4;
  island.load(state);
  CHECK(legal(island) == std::vector<std::uint32_t>{0, 1, 2, 3});
}

TEST_CASE("grid-maze: acting on an unavailable response leaves the robot where it is", "[maze][world]") {
  srse::WorldConfig config = latent_config();
  config.params = {{"mask", "walls"}};
  GridMazeWorld w(srse::maze::load_maze(kFirstLayoutPath), config);
  w.reset(0);
  w.act(GridMazeWorld::kNorth);  // (9,4): E and W are walls
  for (const auto r : {GridMazeWorld::kEast, GridMazeWorld::kWest}) {
    REQUIRE_NOTHROW(w.act(r));
    CHECK(w.robot_row() == 9);
    CHECK(w.robot_col() == 4);
  }
  CHECK(w.steps() == 3);  // and each still counts as a step
}

TEST_CASE("grid-maze: bad mask parameters are rejected with one line", "[maze][world]") {
  const auto rejects = [](std::vector<std::pair<std::string, std::string>> params,
                          const std::string& message) {
    srse::WorldConfig config = latent_config();
    config.params = std::move(params);
    CHECK_THROWS_MATCHES(srse::create_grid_maze(config), srse::WorldError, Message(message));
  };
  rejects({{"mask", "wall"}}, "grid-maze: parameter mask: 'wall' is not walls or none");
  rejects({{"mask", ""}}, "grid-maze: parameter mask: '' is not walls or none");
  rejects({{"mask", "walls"}, {"mask", "none"}}, "grid-maze: parameter 'mask' given twice");
  rejects({{"mask", "walls"}, {"slip", "0.1"}}, "grid-maze: unknown parameter 'slip'");
}

// --------------------------------------------------------------------------------------------
// Perception: place (the default) or walls
// --------------------------------------------------------------------------------------------

namespace {

// The name a cell of `rows` (the grid lines as written, ragged) should have under walls
// perception, from the characters themselves: a side is a wall when the neighbour is '#', past
// the end of its row or outside the grid.
std::string expected_walls_name(const std::vector<std::string>& rows, int r, int c) {
  if (rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == 'G') return "end";
  const auto open = [&](int rr, int cc) {
    if (rr < 0 || cc < 0 || rr >= static_cast<int>(rows.size())) return false;
    const std::string& row = rows[static_cast<std::size_t>(rr)];
    return cc < static_cast<int>(row.size()) && row[static_cast<std::size_t>(cc)] != '#';
  };
  const int dr[] = {-1, 0, 1, 0}, dc[] = {0, 1, 0, -1};
  std::string name = "walls:";
  for (int d = 0; d < 4; ++d) name += open(r + dr[d], c + dc[d]) ? '-' : "NESW"[d];
  return name;
}

// Puts the robot of `w` on (r, c) through its saved state (bytes 4 and 8: row and column).
void put_robot(GridMazeWorld& w, int r, int c) {
  std::vector<std::uint8_t> state = w.save();
  state[4] = static_cast<std::uint8_t>(r);
  state[8] = static_cast<std::uint8_t>(c);
  w.load(state);
}

std::string token_name_at(const GridMazeWorld& w) {
  const auto tokens = observed(w);
  REQUIRE(tokens.size() == 1);
  return w.info().tokens.at(tokens[0]);
}

}  // namespace

TEST_CASE("parse_maze: the perception header", "[maze][perception]") {
  CHECK(srse::maze::parse_maze("name: a\nSG\n", "t.maze").perception == srse::maze::Perception::kPlace);
  CHECK(srse::maze::parse_maze("name: a\nperception: place\nSG\n", "t.maze").perception ==
        srse::maze::Perception::kPlace);
  const MazeFile walls = srse::maze::parse_maze("name: a\nperception:  walls \nSG\n", "t.maze");
  CHECK(walls.perception == srse::maze::Perception::kWalls);
  CHECK((walls.header.back().key == "perception" && walls.header.back().value == "walls"));
  const std::pair<std::string, std::string> bad[] = {
      {"name: a\nperception: wall\nSG\n", "t.maze:2:13: perception must be 'place', 'walls' or 'neigh8', not 'wall'"},
      {"name: a\nperception:   Walls\nSG\n",
       "t.maze:2:15: perception must be 'place', 'walls' or 'neigh8', not 'Walls'"},
      {"name: a\nperception:\nSG\n", "t.maze:2:12: perception must be 'place', 'walls' or 'neigh8', not ''"},
      {"name: a\nperception: aliased\nSG\n",
       "t.maze:2:13: perception must be 'place', 'walls' or 'neigh8', not 'aliased'"},
      {"name: a\nperception: walls\n; c\nperception: walls\nSG\n",
       "t.maze:4:1: duplicate header key 'perception' (first given on line 2)"},
      {"name: a\nSG\nperception: walls\n", "t.maze:3:1: header line after the grid (header lines come first)"},
  };
  for (const auto& [text, message] : bad) {
    INFO(text);
    const std::string error = parse_error(text);
    CHECK(error == message);
    CHECK(error.find('\n') == std::string::npos);
  }
}

TEST_CASE("grid-maze: walls perception gives each cell the token of its wall configuration",
          "[maze][world][perception]") {
  // Ragged rows (missing cells are walls), cells on every edge of the grid, and two cells with
  // the same walls: (0,1) and (2,1), both walled north and south.
  const std::vector<std::string> rows = {"S..", ".#.G", "..."};
  std::string text = "name: small\nperception: walls\n";
  for (const auto& r : rows) text += r + "\n";
  GridMazeWorld w = world_from_text(text);
  CHECK(w.perception() == srse::maze::Perception::kWalls);
  const auto& tokens = w.info().tokens;

  // The tokens are the names of the cells, each once, in the row-major order of the first cell
  // that has it; every open cell perceives its own.
  std::vector<std::string> expected_tokens;
  for (const auto& [r, c] : w.maze().open_cells) {
    const std::string name = expected_walls_name(rows, r, c);
    INFO("cell " << r << "," << c << ": " << name);
    if (std::find(expected_tokens.begin(), expected_tokens.end(), name) == expected_tokens.end())
      expected_tokens.push_back(name);
    put_robot(w, r, c);
    CHECK(token_name_at(w) == name);
    CHECK(tokens.at(w.token_at(r, c)) == name);
  }
  CHECK(tokens == expected_tokens);
  CHECK(tokens.size() == w.maze().open_cells.size() - 1);  // 9 cells, one name shared by two
  // A few by hand, to hold the derivation above to the spelling of srse-maze(5).
  CHECK(tokens.front() == "walls:N--W");      // S: the grid's edge north and west
  CHECK(tokens.at(w.token_at(0, 1)) == "walls:N-S-");
  CHECK(w.token_at(2, 1) == w.token_at(0, 1));
  CHECK(tokens.at(w.token_at(0, 2)) == "walls:NE--");  // east: past the end of a short row
  CHECK(tokens.at(w.token_at(1, 2)) == "walls:---W");
  CHECK(w.token_at(1, 1) == srse::kNone);
  CHECK(tokens[w.info().end_token] == "end");
  CHECK(w.token_at(1, 3) == w.info().end_token);

  // Walking: what the robot perceives follows its cell; the responses are as ever.
  w.reset(0);
  CHECK(token_name_at(w) == "walls:N--W");
  w.act(GridMazeWorld::kEast);
  CHECK(token_name_at(w) == "walls:N-S-");
  w.act(GridMazeWorld::kSouth);  // into the wall: stays
  CHECK(token_name_at(w) == "walls:N-S-");
  w.act(GridMazeWorld::kEast);
  w.act(GridMazeWorld::kSouth);
  w.act(GridMazeWorld::kEast);
  CHECK(w.done());
  CHECK(token_name_at(w) == "end");
  CHECK(w.steps() == 5);
}

TEST_CASE("grid-maze: perception is configuration, not state; place is the world as before",
          "[maze][world][perception]") {
  const std::string grid = "#####\n#S..#\n#.#G#\n#...#\n#####\n";
  GridMazeWorld place = world_from_text("name: m\n" + grid);
  GridMazeWorld named_place = world_from_text("name: m\nperception: place\n" + grid);
  GridMazeWorld walls = world_from_text("name: m\nperception: walls\n" + grid);
  CHECK(place.perception() == srse::maze::Perception::kPlace);
  CHECK(named_place.info().tokens == place.info().tokens);
  CHECK(named_place.info().end_token == place.info().end_token);
  REQUIRE(place.info().tokens.size() == place.maze().open_cells.size());
  for (std::size_t i = 0; i < place.maze().open_cells.size(); ++i) {
    const auto [r, c] = place.maze().open_cells[i];
    CHECK(place.info().tokens[i] == "loc:" + std::to_string(r) + "," + std::to_string(c));
  }
  // The same responses, the same states: only the names of what is perceived differ.
  for (const auto r : {GridMazeWorld::kEast, GridMazeWorld::kEast, GridMazeWorld::kSouth,
                       GridMazeWorld::kWest, GridMazeWorld::kSouth}) {
    place.act(r);
    walls.act(r);
    CHECK(walls.save() == place.save());
    CHECK(walls.state_hash() == place.state_hash());
    CHECK(legal(walls) == legal(place));
  }
  CHECK(walls.done() == place.done());
}

TEST_CASE("grid-maze: the perception parameter overrides the header; bad ones are one line",
          "[maze][world][perception]") {
  const MazeFile plain = srse::maze::parse_maze("name: m\nS.G\n", "t.maze");
  const MazeFile walled = srse::maze::parse_maze("name: m\nperception: walls\nS.G\n", "t.maze");
  const auto with = [](const MazeFile& m, std::vector<std::pair<std::string, std::string>> params) {
    srse::WorldConfig config;
    config.params = std::move(params);
    return GridMazeWorld(m, config);
  };
  CHECK(GridMazeWorld(plain, srse::WorldConfig{}).info().tokens ==
        std::vector<std::string>{"loc:0,0", "loc:0,1", "loc:0,2"});
  CHECK(GridMazeWorld(walled, srse::WorldConfig{}).info().tokens ==
        std::vector<std::string>{"walls:N-SW", "walls:N-S-", "end"});
  CHECK(with(plain, {{"perception", "walls"}}).info().tokens == GridMazeWorld(walled, {}).info().tokens);
  CHECK(with(walled, {{"perception", "place"}}).info().tokens == GridMazeWorld(plain, {}).info().tokens);
  const GridMazeWorld both = with(plain, {{"mask", "walls"}, {"perception", "walls"}});
  CHECK(both.mask() == srse::maze::Mask::kWalls);
  CHECK(both.perception() == srse::maze::Perception::kWalls);

  const auto rejects = [&](std::vector<std::pair<std::string, std::string>> params, const std::string& message) {
    INFO(message);
    CHECK_THROWS_MATCHES(with(plain, std::move(params)), srse::WorldError, Message(message));
  };
  rejects({{"perception", "wall"}}, "grid-maze: parameter perception: 'wall' is not place, walls or neigh8");
  rejects({{"perception", ""}}, "grid-maze: parameter perception: '' is not place, walls or neigh8");
  rejects({{"perception", "Walls"}}, "grid-maze: parameter perception: 'Walls' is not place, walls or neigh8");
  rejects({{"perception", "walls"}, {"perception", "walls"}}, "grid-maze: parameter 'perception' given twice");
  rejects({{"perception", "walls"}, {"mask", "walls"}, {"mask", "none"}}, "grid-maze: parameter 'mask' given twice");
  rejects({{"perception", "walls"}, {"perceptions", "walls"}}, "grid-maze: unknown parameter 'perceptions'");
}

TEST_CASE("grid-maze: under walls perception the overlay marks every cell of a token", "[maze][world][perception]") {
  GridMazeWorld w = world_from_text("name: small\nperception: walls\nS..\n.#.G\n...\n");
  w.reset(0);
  srse::Overlay overlay;
  overlay.path_tokens = {w.token_at(0, 1), 999};  // walls:N-S-, at (0,1) and (2,1)
  overlay.goal_tokens = {w.info().end_token};
  srse::Canvas canvas(4, 3);
  w.render(canvas, overlay);
  CHECK(canvas.row_text(0) == "@*.#");
  CHECK(canvas.row_text(1) == ".#.g");
  CHECK(canvas.row_text(2) == ".*.#");
  CHECK(canvas.at(1, 2).style == srse::CellStyle::kPath);
  CHECK(canvas.at(3, 1).style == srse::CellStyle::kGoal);
}

// --------------------------------------------------------------------------------------------
// worlds/aliased-corridors.maze
// --------------------------------------------------------------------------------------------

namespace {

// The token sequences (oldest first, ending with `to`'s token) of every walk of `k` moves that
// ends on `to`, turning back allowed, never through the end cell (a trial is over there).
std::set<std::vector<std::uint32_t>> walk_traces(const GridMazeWorld& w, Cell to, int k) {
  const MazeFile& m = w.maze();
  const int dr[] = {-1, 0, 1, 0}, dc[] = {0, 1, 0, -1};
  std::set<std::vector<std::uint32_t>> out;
  std::vector<Cell> walk{to};  // backwards from `to`
  const auto extend = [&](const auto& self) -> void {
    if (static_cast<int>(walk.size()) == k + 1) {
      std::vector<std::uint32_t> trace;
      for (auto it = walk.rbegin(); it != walk.rend(); ++it) trace.push_back(w.token_at(it->first, it->second));
      out.insert(trace);
      return;
    }
    const auto [r, c] = walk.back();
    for (int d = 0; d < 4; ++d) {
      const Cell from{r + dr[d], c + dc[d]};
      if (!m.is_open(from.first, from.second) || from == Cell{m.end_row, m.end_col}) continue;
      walk.push_back(from);
      self(self);
      walk.pop_back();
    }
  };
  extend(extend);
  return out;
}

// The unique shortest route from S to G, S first; empty if there are two.
std::vector<Cell> the_shortest_route(const MazeFile& m) {
  std::vector<int> dist(static_cast<std::size_t>(m.rows * m.cols), -1), ways(dist.size(), 0);
  std::vector<Cell> parent(dist.size());
  const auto at = [&](Cell x) { return static_cast<std::size_t>(x.first * m.cols + x.second); };
  const Cell s{m.start_row, m.start_col}, g{m.end_row, m.end_col};
  std::deque<Cell> frontier{s};
  dist[at(s)] = 0;
  ways[at(s)] = 1;
  const int dr[] = {-1, 0, 1, 0}, dc[] = {0, 1, 0, -1};
  while (!frontier.empty()) {
    const Cell x = frontier.front();
    frontier.pop_front();
    for (int d = 0; d < 4; ++d) {
      const Cell y{x.first + dr[d], x.second + dc[d]};
      if (!m.is_open(y.first, y.second)) continue;
      if (dist[at(y)] < 0) {
        dist[at(y)] = dist[at(x)] + 1, parent[at(y)] = x;
        frontier.push_back(y);
      }
      if (dist[at(y)] == dist[at(x)] + 1) ways[at(y)] += ways[at(x)];
    }
  }
  if (ways[at(g)] != 1) return {};
  std::vector<Cell> route{g};
  while (route.back() != s) route.push_back(parent[at(route.back())]);
  return {route.rbegin(), route.rend()};
}

}  // namespace

TEST_CASE("aliased-corridors.maze: 13 wall tokens; one tells no cell of the short route from its "
          "aliases, the last three do",
          "[maze][perception]") {
  srse::WorldConfig config;
  config.world_file = std::string(SRSE_SOURCE_DIR) + "/worlds/aliased-corridors.maze";
  GridMazeWorld w(config);
  const MazeFile& m = w.maze();
  REQUIRE(m.perception == srse::maze::Perception::kWalls);
  CHECK(m.mask == srse::maze::Mask::kWalls);
  CHECK(m.open_cells.size() == 35);

  // Three routes (no cell visited twice) of 11, 15 and 17 steps.
  std::set<Cell> on_path{{m.start_row, m.start_col}};
  std::vector<int> lengths;
  simple_paths(m, m.start_row, m.start_col, on_path, 0, lengths);
  std::sort(lengths.begin(), lengths.end());
  CHECK(lengths == std::vector<int>{11, 15, 17});

  // 13 distinct tokens: 5 of one cell each, 8 shared.
  std::vector<std::vector<Cell>> cells(w.info().tokens.size());
  for (const auto& [r, c] : m.open_cells) cells.at(w.token_at(r, c)).push_back({r, c});
  CHECK(cells.size() == 13);
  CHECK(std::count_if(cells.begin(), cells.end(), [](const auto& v) { return v.size() == 1; }) == 5);

  const std::vector<Cell> route = the_shortest_route(m);
  REQUIRE(route.size() == 12);
  const std::set<Cell> on_route(route.begin(), route.end());
  // For each cell of the route: how many tokens of the trace, back from its own, a robot walking
  // the route must hold to tell the cell from every other cell with its token, reached by any
  // walk (0: its token alone does); -1 if the route is too short behind it.
  int shared = 0, depth_one = 0, depth_two = 0, deepest = 0;
  for (std::size_t i = 0; i < route.size(); ++i) {
    const Cell x = route[i];
    const auto& aliases = cells[w.token_at(x.first, x.second)];
    const bool shares = std::any_of(aliases.begin(), aliases.end(), [&](Cell y) { return !on_route.count(y); });
    shared += shares ? 1 : 0;
    int depth = -1;
    for (int k = 0; k <= static_cast<int>(i) && depth < 0; ++k) {
      std::vector<std::uint32_t> trace;
      for (std::size_t j = i - static_cast<std::size_t>(k); j <= i; ++j)
        trace.push_back(w.token_at(route[j].first, route[j].second));
      bool told_apart = true;
      for (const Cell& y : aliases)
        if (y != x && walk_traces(w, y, k).count(trace)) told_apart = false;
      if (told_apart) depth = k;
    }
    INFO("route cell " << i << " at " << x.first << "," << x.second << ", "
                       << w.info().tokens[w.token_at(x.first, x.second)] << ": depth " << depth);
    CHECK(depth >= 0);
    depth_one += depth == 1 ? 1 : 0;
    depth_two += depth == 2 ? 1 : 0;
    deepest = std::max(deepest, depth);
  }
  // As the file's comment says: 9 cells of the route share their token with a cell off it, 6
  // are told apart by the token before theirs, the other 3 by the two before, none needs more.
  CHECK(shared == 9);
  CHECK(depth_one == 6);
  CHECK(depth_two == 3);
  CHECK(deepest == 2);
}

// --------------------------------------------------------------------------------------------
// Routes and blocks (srse-maze(5), ROUTES and BLOCKS): latent-33-detour.maze
// --------------------------------------------------------------------------------------------

namespace {

const std::string kDetourPath = std::string(SRSE_SOURCE_DIR) + "/worlds/latent-33-detour.maze";

GridMazeWorld detour_world(const std::string& block) {
  srse::WorldConfig config;
  config.world_file = kDetourPath;
  if (!block.empty()) config.params = {{"block", block}};
  return GridMazeWorld(config);
}

// The fewest moves from S to G in the world itself (its act(), blocks included), or -1.
int moves_to_end(GridMazeWorld& w) {
  std::set<Cell> seen;
  std::deque<std::pair<std::vector<std::uint8_t>, int>> frontier;
  w.reset(0);
  frontier.emplace_back(w.save(), 0);
  seen.insert({w.robot_row(), w.robot_col()});
  while (!frontier.empty()) {
    auto [state, depth] = frontier.front();
    frontier.pop_front();
    for (std::uint32_t r = 0; r < 4; ++r) {
      w.load(state);
      w.act(r);
      if (w.done()) return depth + 1;
      if (seen.insert({w.robot_row(), w.robot_col()}).second) frontier.emplace_back(w.save(), depth + 1);
    }
  }
  return -1;
}

}  // namespace

TEST_CASE("latent-33-detour.maze: latent-33 cell for cell, its routes labelled, blocks A and B", "[maze][routes]") {
  const MazeFile plain = srse::maze::load_maze(kLatentPath);
  const MazeFile detour = srse::maze::load_maze(kDetourPath);
  CHECK(detour.name == "latent-33-detour");
  CHECK(detour.open_cells == plain.open_cells);
  CHECK(detour.routes == std::vector<std::string>{"path1", "path2", "path3"});
  REQUIRE(detour.blocks.size() == 2);
  CHECK(detour.blocks[0].name == "A");
  CHECK(detour.blocks[1].name == "B");
  // The same world to the robot: the same tokens in the same order, the same end.
  srse::WorldConfig a, b;
  a.world_file = kLatentPath, b.world_file = kDetourPath;
  const GridMazeWorld wa(a), wb(b);
  CHECK(wa.info().tokens == wb.info().tokens);
  CHECK(wa.info().end_token == wb.info().end_token);
  CHECK(wb.mask() == srse::maze::Mask::kWalls);
  // Path 1's own cells are column 5 rows 5-9; 4,5 (shared with path 2), the start and the end
  // carry no route.
  for (int r = 5; r <= 9; ++r) CHECK(detour.route_at(r, 5) == 0);
  CHECK(detour.route_at(4, 5) == srse::GridFile::kNoRoute);
  CHECK(detour.route_at(10, 5) == srse::GridFile::kNoRoute);
  CHECK(detour.route_at(1, 5) == srse::GridFile::kNoRoute);
  CHECK(detour.route_at(10, 6) == 1);
  CHECK(detour.route_at(10, 4) == 2);
}

TEST_CASE("grid-maze: a block is invisible: offered, unseen, and the robot stays", "[maze][world][routes]") {
  for (const char* block : {"A", "B"}) {
    INFO("block " << block);
    GridMazeWorld open = detour_world(""), blocked = detour_world(block);
    const int stop_row = block == std::string("A") ? 5 : 4;  // the cell below the barrier
    open.reset(0), blocked.reset(0);
    for (int r = 10; r > stop_row; --r) open.act(GridMazeWorld::kNorth), blocked.act(GridMazeWorld::kNorth);
    REQUIRE(blocked.robot_row() == stop_row);
    // The mask offers the move into the barrier, and the robot sees what it saw without it.
    CHECK(legal(blocked) == legal(open));
    CHECK(std::find(legal(blocked).begin(), legal(blocked).end(), GridMazeWorld::kNorth) != legal(blocked).end());
    CHECK(observed(blocked) == observed(open));
    const std::uint64_t hash = blocked.state_hash();
    blocked.act(GridMazeWorld::kNorth);
    open.act(GridMazeWorld::kNorth);
    CHECK(blocked.robot_row() == stop_row);  // it stays ...
    CHECK(open.robot_row() == stop_row - 1);
    CHECK(blocked.steps() == open.steps());  // ... and the move is a step
    CHECK(blocked.state_hash() != hash);
    CHECK(observed(blocked) == std::vector<std::uint32_t>{blocked.token_at(stop_row, 5)});
    // From the other side the barrier bars the move back.
    GridMazeWorld w = detour_world(block);
    std::vector<std::uint8_t> bytes = w.save();
    const std::uint32_t above = static_cast<std::uint32_t>(stop_row - 1);
    for (int i = 0; i < 4; ++i) bytes[4 + i] = static_cast<std::uint8_t>(i == 0 ? above : 0);
    for (int i = 0; i < 4; ++i) bytes[8 + i] = static_cast<std::uint8_t>(i == 0 ? 5 : 0);
    w.load(bytes);
    w.act(GridMazeWorld::kSouth);
    CHECK(w.robot_row() == stop_row - 1);
  }
}

TEST_CASE("grid-maze: the shortest route with each block: 9, 13 (path 2) and 17 (path 3)", "[maze][world][routes]") {
  GridMazeWorld none = detour_world("none"), a = detour_world("A"), b = detour_world("B");
  CHECK(moves_to_end(none) == 9);
  CHECK(moves_to_end(a) == 13);
  CHECK(moves_to_end(b) == 17);
}

TEST_CASE("grid-maze: the true state's routes are the file's labels", "[maze][world][routes]") {
  GridMazeWorld w = detour_world("");
  std::vector<std::string> names{"x"};
  w.route_names(names);
  CHECK(names == std::vector<std::string>{"path1", "path2", "path3"});
  w.reset(0);
  CHECK(w.route() == srse::TrueState::kNoRoute);  // the start
  w.act(GridMazeWorld::kWest);
  CHECK(w.route() == 2);  // path 3
  w.act(GridMazeWorld::kEast), w.act(GridMazeWorld::kEast);
  CHECK(w.route() == 1);  // path 2
  // A maze without labels has no routes.
  srse::WorldConfig config;
  config.world_file = kLatentPath;
  GridMazeWorld plain(config);
  plain.route_names(names);
  CHECK(names.empty());
}

TEST_CASE("grid-maze: the block is drawn, only while it is on", "[maze][world][routes]") {
  for (const auto& [block, row, text] : {std::tuple{"none", 4, "#.###...##"}, std::tuple{"A", 4, "#.###=..##"},
                                         std::tuple{"B", 3, "#....=####"}}) {
    INFO("block " << block);
    GridMazeWorld w = detour_world(block);
    w.reset(0);
    srse::Canvas canvas(10, 12);
    w.render(canvas, srse::Overlay{});
    CHECK(canvas.row_text(row) == text);
    CHECK(canvas.row_text(5) == "#.###.#.##");  // labels are drawn as open cells
  }
}

TEST_CASE("parse_maze: route labels and blocks, and their errors", "[maze][routes]") {
  const std::string grid = "#####\n#S..#\n#.#.#\n#..G#\n#####\n";
  const MazeFile m = srse::maze::parse_maze("name: r\nblock-c: 1,1 1,2  2,3 3,3\n#####\n#S12#\n#1#2#\n#..G#\n#####\n", "t.maze");
  CHECK(m.routes == std::vector<std::string>{"path1", "path2"});
  REQUIRE(m.blocks.size() == 1);
  CHECK(m.blocks[0].name == "C");
  CHECK(m.blocks[0].barriers.size() == 2);
  CHECK(m.blocks[0].bars(1, 2, 1, 1));
  CHECK(m.blocks[0].bars(3, 3, 2, 3));
  CHECK_FALSE(m.blocks[0].bars(1, 2, 1, 3));
  struct BadCase {
    std::string text, message;
  };
  const std::vector<BadCase> cases = {
      {"name: a\nblock-a: 1,1\n" + grid, "t.maze:2:10: block-a lists 1 cell(s): a block is pairs of neighbouring cells 'ROW,COL ROW,COL ...'"},
      {"name: a\nblock-a:\n" + grid, "t.maze:2:9: block-a lists 0 cell(s): a block is pairs of neighbouring cells 'ROW,COL ROW,COL ...'"},
      {"name: a\nblock-a: 1,1 x,2\n" + grid, "t.maze:2:14: 'x,2' is not a cell ROW,COL (0-based, as in loc:ROW,COL)"},
      {"name: a\nblock-a: 1,1 0,1\n" + grid, "t.maze:2:10: block A: 0,1 is not an open cell of the grid"},
      {"name: a\nblock-a: 1,1 1,3\n" + grid, "t.maze:2:10: block A: 1,1 and 1,3 are not neighbours (a barrier lies between "
                                             "two cells side by side or one above the other)"},
      {"name: a\nblock-b: 1,1 1,2 1,1 2,1\n" + grid, "t.maze:2:10: with block B on, the end location is not reachable from the start"},
      {"name: a\nblock-a: 1,1 1,2\nblock-a: 1,1 2,1\n" + grid, "t.maze:3:1: duplicate header key 'block-a' (first given on line 2)"},
      {"name: a\nblock-1: 1,1 1,2\n" + grid,
       "t.maze:2:1: unknown header key 'block-1' (allowed: name, plugin, description, mask, perception, moves, start, block-a..block-z)"},
      {"name: a\n#S0G#\n", "t.maze:2:3: unexpected character '0' in the grid (expected '#', '.', 'S', 'G' or a route label '1' to '9')"},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK(parse_error(c.text) == c.message);
  }
}

TEST_CASE("grid-maze: the block parameter names a block of the file", "[maze][world][routes]") {
  const auto error = [](const std::string& file, const std::string& block) {
    srse::WorldConfig config;
    config.world_file = file;
    config.params = {{"block", block}};
    try {
      GridMazeWorld w(config);
    } catch (const srse::WorldError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(error(kDetourPath, "C") == "grid-maze: parameter block: 'C' is not none, A or B");
  CHECK(error(kDetourPath, "a") == "grid-maze: parameter block: 'a' is not none, A or B");
  CHECK(error(kLatentPath, "A") == "grid-maze: parameter block: 'A' is not none (latent-33 has no block-X lines)");
  CHECK(error(kLatentPath, "none") == "(no error)");
  CHECK(detour_world("B").block()->name == "B");
  CHECK(detour_world("none").block() == nullptr);
}

// --------------------------------------------------------------------------------------------
// The literature's conventions: eight neighbours perceived, eight moves, a random start
// --------------------------------------------------------------------------------------------

namespace {

// The names of the tokens the world shows now.
std::string observed_name(const srse::World& w) {
  const auto tokens = observed(w);
  REQUIRE(tokens.size() == 1);
  return w.info().tokens.at(tokens[0]);
}

// The mean, over every open cell but the end, of the fewest moves to the end, found by acting in
// the world itself (breadth first over robot cells, each expanded through load()).
double mean_moves_to_end(GridMazeWorld& w) {
  const MazeFile& m = w.maze();
  std::map<Cell, int> dist{{{m.end_row, m.end_col}, 0}};
  // Backwards from the end: a cell is at d+1 if some move takes it to a cell at d. The world's
  // moves are searched forwards from every cell until nothing changes (the mazes are small).
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [r, c] : m.open_cells) {
      if (r == m.end_row && c == m.end_col) continue;
      for (std::uint32_t a = 0; a < w.info().responses.size(); ++a) {
        put_robot(w, r, c);
        w.act(a);
        const auto it = dist.find({w.robot_row(), w.robot_col()});
        if (it == dist.end()) continue;
        auto [mine, is_new] = dist.emplace(Cell{r, c}, it->second + 1);
        if (!is_new && mine->second > it->second + 1) mine->second = it->second + 1, changed = true;
        changed = changed || is_new;
      }
    }
  }
  double sum = 0;
  int n = 0;
  for (const auto& [r, c] : m.open_cells) {
    if (r == m.end_row && c == m.end_col) continue;
    REQUIRE(dist.count({r, c}) == 1);  // every cell can reach the end
    sum += dist[{r, c}];
    ++n;
  }
  return sum / n;
}

GridMazeWorld literature_world(const std::string& file) {
  srse::WorldConfig config;
  config.world_file = std::string(SRSE_SOURCE_DIR) + "/worlds/" + file;
  return GridMazeWorld(config);
}

}  // namespace

TEST_CASE("grid-maze: neigh8 names the eight neighbours N to NW: wall, open or end", "[maze][world][neigh8]") {
  //   #####
  //   #S.G#      (1,1): N # NE # E . SE # S . SW # W # NW #
  //   #.#.#      (1,2): N # NE # E G SE . S # SW . W . NW #
  //   #####
  GridMazeWorld w = world_from_text("name: n8\nperception: neigh8\n#####\n#S.G#\n#.#.#\n#####\n");
  CHECK(w.perception() == srse::maze::Perception::kNeigh8);
  CHECK(observed_name(w) == "n8:##.#.###");
  w.act(GridMazeWorld::kEast);
  CHECK(observed_name(w) == "n8:##G.#..#");
  w.act(GridMazeWorld::kEast);
  CHECK(w.done());
  CHECK(observed_name(w) == "end");
  CHECK(w.info().tokens[w.info().end_token] == "end");
  // Beyond the grid's edge is a wall.
  GridMazeWorld edge = world_from_text("name: e\nperception: neigh8\nSG\n");
  CHECK(observed_name(edge) == "n8:##G#####");
  // The state is the cell, whatever is perceived: the saved bytes and the hash are place's.
  GridMazeWorld place = world_from_text("name: n8\n#####\n#S.G#\n#.#.#\n#####\n");
  GridMazeWorld n8 = world_from_text("name: n8\nperception: neigh8\n#####\n#S.G#\n#.#.#\n#####\n");
  CHECK(place.save() == n8.save());
  CHECK(place.state_hash() == n8.state_hash());
}

TEST_CASE("grid-maze: moves 8 adds NE SE SW NW; a diagonal passes corners, a wall stops it", "[maze][world][moves8]") {
  // S's east and south are walls; the end is its south-east neighbour.
  const std::string diagonal = "name: d\nmoves: 8\nS#\n#G\n";
  GridMazeWorld w = world_from_text(diagonal);
  REQUIRE(w.moves() == 8);
  const std::vector<std::string> names = {"N", "E", "S", "W", "NE", "SE", "SW", "NW"};
  REQUIRE(w.info().responses.size() == 8);
  for (std::size_t i = 0; i < 8; ++i) CHECK(w.info().responses[i].name == names[i]);
  for (const auto r : {GridMazeWorld::kNorthEast, GridMazeWorld::kSouthWest, GridMazeWorld::kNorthWest,
                       GridMazeWorld::kEast, GridMazeWorld::kSouth}) {
    w.act(r);  // off the grid or into a wall: in place, and a step
    CHECK(w.robot_row() == 0);
    CHECK(w.robot_col() == 0);
  }
  CHECK(w.steps() == 5);
  w.act(GridMazeWorld::kSouthEast);  // between the two walls that touch at the corner
  CHECK(w.done());
  CHECK_THROWS_MATCHES(w.act(8), srse::WorldError,
                       Message("grid-maze: response 8 is out of range (0..7: N, E, S, W, NE, SE, SW, NW)"));
  // Under mask walls only the diagonal is listed.
  GridMazeWorld masked = world_from_text("name: d\nmoves: 8\nmask: walls\nS#\n#G\n");
  CHECK(legal(masked) == std::vector<std::uint32_t>{GridMazeWorld::kSouthEast});
  // The file is checked by its moves: by four the end is out of reach.
  CHECK(parse_error("name: d\nS#\n#G\n") == "t.maze:3:2: end location is not reachable from the start");
  CHECK(parse_error(diagonal) == "(no error)");
  // Four moves over a file of eight is four moves, even where they cannot reach the end.
  GridMazeWorld asked(srse::maze::parse_maze(diagonal, "t.maze"), srse::WorldConfig{.params = {{"moves", "4"}}});
  CHECK(asked.info().responses.size() == 4);
  asked.act(GridMazeWorld::kSouth);
  CHECK_FALSE(asked.done());
  // Without the line: four responses, as always.
  GridMazeWorld four = world_from_text("name: f\nS.G\n");
  CHECK(four.info().responses.size() == 4);
  CHECK_THROWS_MATCHES(four.act(4), srse::WorldError,
                       Message("grid-maze: response 4 is out of range (0..3: N, E, S, W)"));
}

TEST_CASE("grid-maze: start random covers every open cell but the end, the same for the same seed", "[maze][world][start]") {
  //   S..#
  //   .#.G
  const std::string text = "name: r\nstart: random\nS..#\n.#.G\n";
  GridMazeWorld w = world_from_text(text), again = world_from_text(text);
  REQUIRE(w.random_start());
  std::map<Cell, int> seen;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    w.reset(seed);
    again.reset(seed);
    const Cell at{w.robot_row(), w.robot_col()};
    CHECK(w.maze().is_open(at.first, at.second));
    CHECK_FALSE(w.done());
    CHECK(at == Cell{again.robot_row(), again.robot_col()});  // a function of the seed
    w.act(GridMazeWorld::kNorth);
    w.reset(seed);  // and of nothing that came before
    CHECK(at == Cell{w.robot_row(), w.robot_col()});
    CHECK(w.steps() == 0);
    ++seen[at];
  }
  CHECK(seen.size() == 5);  // (0,0) (0,1) (0,2) (1,0) (1,2): all five, never the end (1,3)
  for (const auto& [cell, n] : seen) CHECK(n >= 20);  // about 40 each of 200
  // The default start is the 'S' cell, for every seed.
  GridMazeWorld fixed = world_from_text("name: r\nS..#\n.#.G\n");
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    fixed.reset(seed);
    CHECK(Cell{fixed.robot_row(), fixed.robot_col()} == Cell{0, 0});
  }
}

TEST_CASE("literature mazes: each loads as published, and the stated optima hold", "[maze][world][literature]") {
  struct Case {
    const char* file;
    std::size_t open;  // open cells, the end included
    std::size_t tokens;
    double optimum;    // mean fewest moves to the end over the start cells (0: the paper states none)
  };
  // Maze4 3.5 (Butz, Goldberg and Stolzmann's ACS2 papers) and Woods14 9.5 (Cliff and Ross).
  // Eight neighbours tell every cell apart, but for MazeF4's (1,3) and (3,3): one token less.
  for (const Case& c : {Case{"maze4.maze", 27, 27, 3.5}, Case{"woods14.maze", 19, 19, 9.5},
                        Case{"woods1.maze", 9, 9, 0}, Case{"mazef1.maze", 6, 6, 0}, Case{"mazef2.maze", 7, 7, 0},
                        Case{"mazef3.maze", 9, 9, 0}, Case{"mazef4.maze", 11, 10, 0}}) {
    INFO(c.file);
    GridMazeWorld w = literature_world(c.file);
    CHECK(w.perception() == srse::maze::Perception::kNeigh8);
    CHECK(w.moves() == 8);
    CHECK(w.random_start());
    CHECK(w.maze().open_cells.size() == c.open);
    CHECK(w.info().tokens.size() == c.tokens);
    const double mean = mean_moves_to_end(w);
    if (c.optimum > 0) CHECK(mean == c.optimum);
  }
}
