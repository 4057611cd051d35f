// tmaze/tmaze_file.hpp — the `.tmaze` world file format (srse-tmaze(5)) and the maze it lays out.
//
// A .tmaze file is a `key: value` header (read with the SDK's srse::WorldFileReader) followed by
// one line per T unit, from the start to the end:
//
//   ; the 14-unit maze (comment lines start with ';' anywhere)
//   name: tolman-honzik-14     (required)
//   plugin: tmaze              (optional; if present it must say tmaze)
//   description: free text     (optional)
//   perception: distinct       (optional: distinct, the default, or aliased; tmaze.hpp)
//   start-alley: 2             (optional, 0..32, default 0: alley places before unit 1)
//   end-alley: 1               (optional, 0..32, default 0: alley places before the end)
//   stem: 1                    (optional, 0..32, default 1: each unit's stem, unless it says)
//   arm: 2                     (optional, 1..32, default 1: each unit's open arm)
//   cul: 2                     (optional, 1..32, default 1: each unit's cul, the end included)
//   door: junction             (optional: junction, the default, arm-end or none)
//   R
//   L cul=3
//   R stem=0 door=none
//
// A unit line is the side of its open arm, `L` or `R` (as the animal meets the junction coming
// up the stem), then optional `key=value` fields separated by spaces: stem, arm, cul, door, each
// at most once, overriding the header's value for that unit. Blank lines may come anywhere.
// Every failure is a WorldError whose what() is one line `file:line:col: reason` (1-based), at
// the first offending character: header keys, tabs and control characters are checked by the
// reader; the header's values by their declaration (parameters(), the SDK's srse/params.hpp),
// which a unit's fields share; unit lines, at most kMaxUnits units, at least one, a drawing of
// at most kMaxDrawing x kMaxDrawing cells (reported at the unit that makes it larger) here.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <srse/params.hpp>

namespace srse::tmaze {

inline constexpr int kMaxUnits = 64;
inline constexpr int kMaxLength = 32;
inline constexpr int kMaxDrawing = 256;  // the viewer's canvas (and check-plugin's) is 256 x 256
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  // 1 MiB

enum class Side { kLeft, kRight };
/// Where a unit's one-way door is: between its junction and its open arm's first place, between
/// the open arm's last place and what follows the unit, or nowhere.
enum class Door { kJunction, kArmEnd, kNone };
enum class Perception { kDistinct, kAliased };

/// tmaze's parameters: perception (a --param and a header key) and the header keys start-alley,
/// end-alley, stem, arm, cul and door.
const ParamSpec& parameters();

std::optional<Perception> parse_perception(std::string_view text);
std::optional<Door> parse_door(std::string_view text);

struct Unit {
  Side open = Side::kRight;
  int stem = 1, arm = 1, cul = 1;
  Door door = Door::kJunction;
  int line = 0;  ///< 1-based line of the unit in the file
};

/// Directions in the drawing's frame (north is up); the animal's heading is one of them.
inline constexpr int kNorth = 0, kEast = 1, kSouth = 2, kWest = 3;
inline constexpr int opposite(int d) { return (d + 2) & 3; }

enum class Kind { kStartAlley, kStem, kJunction, kArm, kCul, kCulEnd, kEndAlley, kEnd };

/// One place of the maze: where the animal can be. Exits are indexed by direction.
struct Place {
  Kind kind = Kind::kStem;
  int unit = 0;   ///< 1-based unit, 0 for the start and end alleys and the end
  int index = 0;  ///< position within its alley (start:0 first; stem, arm and cul count from 1)
  int gx = 0, gy = 0;  ///< grid position; the canvas cell is (2 (gx - min) + 1, 2 (gy - min) + 1)
  std::array<int, 4> exit{-1, -1, -1, -1};  ///< the neighbouring place that way, or -1
  std::array<bool, 4> door_blocks{};        ///< a one-way door forbids leaving that way
  std::array<bool, 4> door{};               ///< a one-way door is on the passage that way
  std::string name;                         ///< u3:stem:1, u3:junction, start:0, end, ...
  int exits() const {
    int n = 0;
    for (int e : exit) n += e >= 0;
    return n;
  }
};

/// The maze as places and passages, with its drawing's size. Places are in route order, each
/// unit's cul after its junction.
struct Layout {
  std::vector<Place> places;
  int start = 0, end = 0;
  std::vector<int> cul_first;  ///< per unit (index unit - 1): its cul's first place
  int min_gx = 0, min_gy = 0, max_gx = 0, max_gy = 0;
  int width() const { return 2 * (max_gx - min_gx) + 3; }
  int height() const { return 2 * (max_gy - min_gy) + 3; }
  int canvas_x(const Place& p) const { return 2 * (p.gx - min_gx) + 1; }
  int canvas_y(const Place& p) const { return 2 * (p.gy - min_gy) + 1; }
};

struct TMazeFile {
  std::string name;
  std::vector<std::pair<std::string, std::string>> header;  ///< all header lines, file order
  ParamValues values;                                       ///< of parameters(), as the header sets them
  Perception perception = Perception::kDistinct;  ///< the `perception` header, distinct if absent
  int start_alley = 0, end_alley = 0;
  std::vector<Unit> units;
  Layout layout;
};

/// Lays out the places of a start alley, `units` and an end alley (no checks of size).
Layout build_layout(int start_alley, const std::vector<Unit>& units, int end_alley);

/// Parses the text of a .tmaze file; `filename` is used only in messages. Throws srse::WorldError
/// (`filename:line:col: reason`) if the text breaks a rule above.
TMazeFile parse_tmaze(std::string_view text, const std::string& filename);

/// Reads and parses the file at `path`: `path: cannot open: <reason>` if it cannot be read.
TMazeFile load_tmaze(const std::string& path);

}  // namespace srse::tmaze
