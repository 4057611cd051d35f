// tmaze/tmaze_file.cpp — the `.tmaze` parser and the layout of its places (tmaze_file.hpp).
#include "tmaze_file.hpp"

#include <algorithm>
#include <cstdint>

#include <srse/world.hpp>
#include <srse/world_file.hpp>

namespace srse::tmaze {
namespace {

constexpr std::string_view kPluginName = "tmaze";

class TMazeParser {
 public:
  explicit TMazeParser(const WorldFileReader& reader) : reader_(reader) { file_.values = parameters().defaults(); }
  void read_header_line(const HeaderLine& h);
  void read_line(std::string_view line, int line_no);
  TMazeFile finish();

 private:
  void read_field(Unit& unit, std::string_view field, int line_no, int col, std::vector<std::string>& seen);
  void check_drawing(const Unit& unit);
  void take_header();
  [[noreturn]] void fail(int line, int col, const std::string& reason) const { reader_.fail(line, col, reason); }

  const WorldFileReader& reader_;
  TMazeFile file_;
  Unit defaults_;
  bool header_taken_ = false;
};

// Keys, duplicates and control characters were checked by the reader, the parameters' values by
// their declaration (parameters()).
void TMazeParser::read_header_line(const HeaderLine& h) {
  if (h.key == "name" && h.value.empty()) reader_.fail_value(h, "empty value for header key 'name'");
  if (h.key == "name") file_.name = h.value;
  if (h.key == "plugin" && h.value != kPluginName) reader_.fail_value(h, "plugin must be 'tmaze', not '" + h.value + "'");
  parameters().read_header(file_.values, h, reader_);
  file_.header.emplace_back(h.key, h.value);
}

// The header is over: its values become the defaults of every unit.
void TMazeParser::take_header() {
  if (header_taken_) return;
  header_taken_ = true;
  const ParamValues& v = file_.values;
  file_.perception = v.text("perception") == "aliased" ? Perception::kAliased : Perception::kDistinct;
  file_.start_alley = static_cast<int>(v.integer("start-alley"));
  file_.end_alley = static_cast<int>(v.integer("end-alley"));
  defaults_.stem = static_cast<int>(v.integer("stem"));
  defaults_.arm = static_cast<int>(v.integer("arm"));
  defaults_.cul = static_cast<int>(v.integer("cul"));
  defaults_.door = *parse_door(v.text("door"));
}

void TMazeParser::read_field(Unit& unit, std::string_view field, int line_no, int col,
                             std::vector<std::string>& seen) {
  const auto eq = field.find('=');
  if (eq == std::string_view::npos || eq == 0)
    fail(line_no, col, "expected a field KEY=VALUE (stem, arm, cul or door), not '" + std::string(field) + "'");
  const std::string key(field.substr(0, eq));
  const std::string_view value = field.substr(eq + 1);
  if (key != "stem" && key != "arm" && key != "cul" && key != "door")
    fail(line_no, col, "unknown unit field '" + key + "' (allowed: stem, arm, cul, door)");
  if (std::find(seen.begin(), seen.end(), key) != seen.end())
    fail(line_no, col, "unit field '" + key + "' given twice");
  seen.push_back(key);
  const int value_col = col + static_cast<int>(eq) + 1;
  // A unit's field takes the values its header key does, with the same message.
  if (const std::string why = params::header_problem(*parameters().find(key), value); !why.empty())
    fail(line_no, value_col, why);
  if (key == "door") {
    unit.door = *parse_door(value);
    return;
  }
  std::int64_t n = 0;
  params::parse_integer(value, n);
  (key == "stem" ? unit.stem : key == "arm" ? unit.arm : unit.cul) = static_cast<int>(n);
}

void TMazeParser::read_line(std::string_view line, int line_no) {
  if (world_file::is_blank(line)) return;
  if (const auto tab = line.find('\t'); tab != std::string_view::npos)
    fail(line_no, static_cast<int>(tab) + 1, "tab characters are not allowed");
  if (world_file::header_key_length(line) > 0) fail(line_no, 1, "header line after the units (header lines come first)");
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 || c >= 0x7f)
      fail(line_no, static_cast<int>(i) + 1, "unexpected character " + world_file::describe_char(c) + " in a unit line");
  }
  take_header();
  if (static_cast<int>(file_.units.size()) >= kMaxUnits)
    fail(line_no, 1, "more than " + std::to_string(kMaxUnits) + " units");
  Unit unit = defaults_;
  unit.line = line_no;
  std::vector<std::string> seen;
  bool first = true;
  for (std::size_t i = 0; i < line.size();) {
    if (line[i] == ' ') {
      ++i;
      continue;
    }
    const std::size_t end = std::min(line.find(' ', i), line.size());
    const std::string_view word = line.substr(i, end - i);
    const int col = static_cast<int>(i) + 1;
    if (first) {
      if (word != "L" && word != "R")
        fail(line_no, col, "expected the open side of a unit, 'L' or 'R', not '" + std::string(word) + "'");
      unit.open = word == "L" ? Side::kLeft : Side::kRight;
      first = false;
    } else {
      read_field(unit, word, line_no, col, seen);
    }
    i = end;
  }
  file_.units.push_back(unit);
  check_drawing(unit);
}

// The drawing grows with every unit; the unit that makes it too large is the one reported.
void TMazeParser::check_drawing(const Unit& unit) {
  const Layout l = build_layout(file_.start_alley, file_.units, 0);
  if (l.width() > kMaxDrawing || l.height() > kMaxDrawing)
    fail(unit.line, 1,
         "the maze is drawn " + std::to_string(l.width()) + " x " + std::to_string(l.height()) +
             " cells from this unit on, more than " + std::to_string(kMaxDrawing) + " x " +
             std::to_string(kMaxDrawing) + " (use fewer or shorter units)");
}

TMazeFile TMazeParser::finish() {
  take_header();
  if (!reader_.has_content()) fail(1, 1, "empty file");
  if (file_.name.empty()) fail(1, 1, "missing 'name' header");
  if (file_.units.empty()) fail(1, 1, "the file has no units (one line per T unit: L or R)");
  file_.layout = build_layout(file_.start_alley, file_.units, file_.end_alley);
  const Layout& l = file_.layout;
  if (l.width() > kMaxDrawing || l.height() > kMaxDrawing) {
    const HeaderLine* h = reader_.find("end-alley");
    fail(h ? h->line : 1, h ? h->value_column : 1,
         "the maze is drawn " + std::to_string(l.width()) + " x " + std::to_string(l.height()) +
             " cells with its end alley, more than " + std::to_string(kMaxDrawing) + " x " +
             std::to_string(kMaxDrawing));
  }
  return std::move(file_);
}

}  // namespace

const ParamSpec& parameters() {
  static const ParamSpec spec(std::string(kPluginName), {
      choice_param("perception", {"distinct", "aliased"}, "distinct",
                   "what the animal perceives: distinct, a token per place and heading; aliased, the kind of "
                   "place and what is open",
                   ParamInfo::kBoth),
      integer_param("start-alley", 0, kMaxLength, "0", "alley places before unit 1", ParamInfo::kHeader),
      integer_param("end-alley", 0, kMaxLength, "0", "alley places before the end", ParamInfo::kHeader),
      integer_param("stem", 0, kMaxLength, "1", "each unit's stem, unless its line says", ParamInfo::kHeader),
      integer_param("arm", 1, kMaxLength, "1", "each unit's open arm, unless its line says", ParamInfo::kHeader),
      integer_param("cul", 1, kMaxLength, "1", "each unit's cul, the end included, unless its line says",
                    ParamInfo::kHeader),
      choice_param("door", {"junction", "arm-end", "none"}, "junction",
                   "where each unit's one-way door is, unless its line says", ParamInfo::kHeader),
  });
  return spec;
}

std::optional<Perception> parse_perception(std::string_view text) {
  if (text == "distinct") return Perception::kDistinct;
  if (text == "aliased") return Perception::kAliased;
  return std::nullopt;
}

std::optional<Door> parse_door(std::string_view text) {
  if (text == "junction") return Door::kJunction;
  if (text == "arm-end") return Door::kArmEnd;
  if (text == "none") return Door::kNone;
  return std::nullopt;
}

Layout build_layout(int start_alley, const std::vector<Unit>& units, int end_alley) {
  static constexpr int kDx[] = {0, 1, 0, -1};
  static constexpr int kDy[] = {-1, 0, 1, 0};
  Layout l;
  l.places.reserve(static_cast<std::size_t>(start_alley + end_alley + 1) + units.size() * 8);
  const auto add = [&](Kind kind, int unit, int index, int gx, int gy, std::string name) {
    Place p;
    p.kind = kind, p.unit = unit, p.index = index, p.gx = gx, p.gy = gy, p.name = std::move(name);
    l.places.push_back(std::move(p));
    l.min_gx = std::min(l.min_gx, gx), l.max_gx = std::max(l.max_gx, gx);
    l.min_gy = std::min(l.min_gy, gy), l.max_gy = std::max(l.max_gy, gy);
    return static_cast<int>(l.places.size()) - 1;
  };
  // A passage from a (going `dir`) to b; a one-way door on it lets the animal through only so.
  const auto link = [&](int a, int dir, int b, bool door) {
    auto &pa = l.places[static_cast<std::size_t>(a)], &pb = l.places[static_cast<std::size_t>(b)];
    pa.exit[dir] = b, pb.exit[opposite(dir)] = a;
    pa.door[dir] = pb.door[opposite(dir)] = door;
    pb.door_blocks[opposite(dir)] = door;
  };
  // The route: each place after the one before, going `dir` (north but along an arm).
  int x = 0, y = 0, prev = -1, dir = kNorth;
  bool door_next = false;
  const auto route = [&](Kind kind, int unit, int index, std::string name) {
    const int p = add(kind, unit, index, x, y, std::move(name));
    if (prev >= 0) link(prev, dir, p, door_next);
    door_next = false;
    prev = p;
    x += kDx[dir], y += kDy[dir];
    return p;
  };
  for (int i = 0; i < start_alley; ++i) route(Kind::kStartAlley, 0, i, "start:" + std::to_string(i));
  for (std::size_t k = 0; k < units.size(); ++k) {
    const Unit& u = units[k];
    const int n = static_cast<int>(k) + 1;
    const std::string unit = "u" + std::to_string(n) + ":";
    for (int i = 1; i <= u.stem; ++i) route(Kind::kStem, n, i, unit + "stem:" + std::to_string(i));
    const int jx = x, jy = y;
    const int junction = route(Kind::kJunction, n, 0, unit + "junction");
    const int open = u.open == Side::kLeft ? kWest : kEast, cul = opposite(open);
    int at = junction;
    for (int i = 1; i <= u.cul; ++i) {
      const int c = add(i == u.cul ? Kind::kCulEnd : Kind::kCul, n, i, jx + kDx[cul] * i, jy,
                        unit + "cul:" + std::to_string(i));
      if (i == 1) l.cul_first.push_back(c);
      link(at, cul, c, false);
      at = c;
    }
    dir = open, x = jx + kDx[open], y = jy;
    door_next = u.door == Door::kJunction;
    for (int i = 1; i <= u.arm; ++i) route(Kind::kArm, n, i, unit + "arm:" + std::to_string(i));
    // The arm's last place turns north, to what follows the unit.
    x -= kDx[open], y = jy - 1, dir = kNorth;
    door_next = u.door == Door::kArmEnd;
  }
  for (int i = 1; i <= end_alley; ++i) route(Kind::kEndAlley, 0, i, "end-alley:" + std::to_string(i));
  l.end = route(Kind::kEnd, 0, 0, "end");
  l.start = 0;
  return l;
}

TMazeFile parse_tmaze(std::string_view text, const std::string& filename) {
  try {
    if (text.size() > kMaxFileBytes)
      throw WorldFileError(filename, 1, 1, "file is larger than " + size_text(kMaxFileBytes));
    std::vector<std::string> keys = {"name", "plugin", "description"};
    for (const auto& k : parameters().header_keys()) keys.push_back(k);
    WorldFileReader reader(text, filename, std::move(keys));
    TMazeParser parser(reader);
    while (const HeaderLine* h = reader.next_header()) parser.read_header_line(*h);
    for (std::string_view line; reader.next_line(line);) parser.read_line(line, reader.line_number());
    return parser.finish();
  } catch (const WorldFileError& e) {
    throw WorldError(e.what());
  }
}

TMazeFile load_tmaze(const std::string& path) { return parse_tmaze(read_world_text(path, kMaxFileBytes), path); }

}  // namespace srse::tmaze
