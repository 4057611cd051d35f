// tmaze/tmaze.cpp — the tmaze world plugin. Behaviour is documented in tmaze.hpp and srse-tmaze(5).
#include "tmaze.hpp"

#include <array>
#include <deque>
#include <string_view>
#include <utility>

#include <srse/saved_bytes.hpp>

namespace srse {
namespace {

using tmaze::Kind;
using tmaze::Place;

constexpr std::array<const char*, 4> kResponseNames = {"forward", "left", "right", "turn-about"};
constexpr std::string_view kMagic = "TMZ1";
constexpr char kHeadingLetter[] = "NESW";
constexpr char kRobotGlyph[] = "^>v<";
constexpr int kDx[] = {0, 1, 0, -1};
constexpr int kDy[] = {-1, 0, 1, 0};

// The aliased tokens, in index order (observe() lists them in this order).
enum Aliased : std::uint32_t {
  kAlley, kJunction, kCulEnd, kDoor, kOpenAhead, kBlockedAhead, kOpenLeft, kBlockedLeft, kOpenRight,
  kBlockedRight, kEnd, kAliasedCount
};
constexpr std::array<const char*, kAliasedCount> kAliasedNames = {
    "alley", "junction", "cul-end", "door", "open-ahead", "blocked-ahead", "open-left", "blocked-left",
    "open-right", "blocked-right", "end"};

[[noreturn]] void fail(const std::string& reason) {
  throw WorldError(std::string(TMazeWorld::kPluginName) + ": " + reason);
}

bool is_cul(Kind k) { return k == Kind::kCul || k == Kind::kCulEnd; }

}  // namespace

TMazeWorld::TMazeWorld(const WorldConfig& config) : TMazeWorld(tmaze::load_tmaze(config.world_file), config) {}

TMazeWorld::TMazeWorld(tmaze::TMazeFile file, const WorldConfig& config)
    : file_(std::move(file)), perception_(file_.perception), seed_(config.seed) {
  // One parameter, perception, over the file's line; a misspelt key must not silently run
  // another experiment.
  ParamValues values = file_.values;
  tmaze::parameters().read_params(values, config.params);
  perception_ = *tmaze::parse_perception(values.text("perception"));
  info_.name = kPluginName;
  info_.version = srse_world_version;  // SRSE_WORLD_PLUGIN below: the version, written once
  info_.world_name = file_.name;
  for (const char* r : kResponseNames) info_.responses.push_back(ResponseInfo{r, 1.0});
  for (const Place& p : layout().places) {
    bool door = false;
    for (bool d : p.door) door = door || d;
    has_door_.push_back(door);
  }
  build_tokens();
  place_ = layout().start;
}

// The states the animal can be in (every place and heading reached from the start by any
// responses) are the distinct tokens, in place order, and the states load() accepts.
void TMazeWorld::build_tokens() {
  const auto& places = layout().places;
  std::vector<bool> seen(places.size() * 4);
  std::deque<std::pair<int, int>> frontier{{layout().start, tmaze::kNorth}};
  seen[static_cast<std::size_t>(layout().start) * 4 + tmaze::kNorth] = true;
  while (!frontier.empty()) {
    const auto [p, h] = frontier.front();
    frontier.pop_front();
    for (std::uint32_t r = 0; r < kResponseNames.size(); ++r) {
      const Move m = next(p, h, r);
      const auto at = static_cast<std::size_t>(m.place) * 4 + static_cast<std::size_t>(m.heading);
      if (!seen[at]) seen[at] = true, frontier.emplace_back(m.place, m.heading);
    }
  }
  token_of_state_.assign(places.size() * 4, kNone);
  for (std::size_t p = 0; p < places.size(); ++p)
    for (int h = 0; h < 4; ++h) {
      if (!seen[p * 4 + static_cast<std::size_t>(h)]) continue;
      const auto token = static_cast<std::uint32_t>(place_of_token_.size());
      token_of_state_[p * 4 + static_cast<std::size_t>(h)] = token;
      place_of_token_.push_back(static_cast<int>(p));
      if (perception_ == tmaze::Perception::kDistinct)
        info_.tokens.push_back(static_cast<int>(p) == layout().end ? places[p].name
                                                                   : places[p].name + "/" + kHeadingLetter[h]);
    }
  if (perception_ == tmaze::Perception::kDistinct) {
    info_.end_token = token_of_state_[static_cast<std::size_t>(layout().end) * 4 + tmaze::kNorth];
    return;
  }
  info_.tokens.assign(kAliasedNames.begin(), kAliasedNames.end());
  info_.end_token = kEnd;
  place_of_token_.assign(kAliasedCount, -1);  // an aliased token names no place, but the end
  place_of_token_[kEnd] = layout().end;
}

bool TMazeWorld::passable(int place, int dir) const {
  const Place& p = layout().places[static_cast<std::size_t>(place)];
  return p.exit[static_cast<std::size_t>(dir)] >= 0 && !p.door_blocks[static_cast<std::size_t>(dir)];
}

TMazeWorld::Move TMazeWorld::next(int place, int heading, std::uint32_t response) const {
  const auto& places = layout().places;
  const Place& p = places[static_cast<std::size_t>(place)];
  const Move stay{place, heading, false};
  if (place == layout().end) return stay;  // nothing leaves the end location
  if (response == kTurnAbout) {
    // Along an alley (two exits, facing one), back along it: round a bend that is the other exit.
    if (p.kind != Kind::kJunction && p.exits() == 2 && p.exit[static_cast<std::size_t>(heading)] >= 0)
      for (int d = 0; d < 4; ++d)
        if (d != heading && p.exit[static_cast<std::size_t>(d)] >= 0) return {place, d, false};
    return {place, tmaze::opposite(heading), false};
  }
  if (response != kForward && p.kind != Kind::kJunction) return stay;  // left and right: junctions only
  const int dir = response == kForward ? heading : response == kLeft ? (heading + 3) & 3 : (heading + 1) & 3;
  if (!passable(place, dir)) return stay;
  const int to = p.exit[static_cast<std::size_t>(dir)];
  const Place& q = places[static_cast<std::size_t>(to)];
  // Arriving, the animal faces on the way it went; in an alley that bends here, round the bend.
  int facing = dir;
  if (q.exit[static_cast<std::size_t>(dir)] < 0 && q.kind != Kind::kJunction && q.exits() == 2)
    for (int d = 0; d < 4; ++d)
      if (d != tmaze::opposite(dir) && q.exit[static_cast<std::size_t>(d)] >= 0) facing = d;
  const bool entry = p.kind == Kind::kJunction && to == layout().cul_first[static_cast<std::size_t>(p.unit - 1)];
  return {to, facing, entry};
}

bool TMazeWorld::available(std::uint32_t response) const {
  if (response == kTurnAbout) return true;
  return next(place_, heading_, response).place != place_;
}

void TMazeWorld::reset(std::uint64_t seed) {
  seed_ = seed;
  place_ = layout().start;
  heading_ = tmaze::kNorth;
  steps_ = 0;
  cul_entries_ = 0;
}

void TMazeWorld::observe(std::vector<std::uint32_t>& tokens) const {
  tokens.clear();
  if (perception_ == tmaze::Perception::kDistinct) {
    tokens.push_back(place_token(place_, heading_));
    return;
  }
  if (done()) {
    tokens.push_back(kEnd);
    return;
  }
  const Kind kind = layout().places[static_cast<std::size_t>(place_)].kind;
  tokens.push_back(kind == Kind::kJunction ? kJunction : kind == Kind::kCulEnd ? kCulEnd : kAlley);
  if (has_door_[static_cast<std::size_t>(place_)]) tokens.push_back(kDoor);
  tokens.push_back(available(kForward) ? kOpenAhead : kBlockedAhead);
  tokens.push_back(available(kLeft) ? kOpenLeft : kBlockedLeft);
  tokens.push_back(available(kRight) ? kOpenRight : kBlockedRight);
}

std::uint32_t TMazeWorld::place_token(int place, int heading) const {
  return token_of_state_[static_cast<std::size_t>(place) * 4 + static_cast<std::size_t>(heading)];
}

void TMazeWorld::act(std::uint32_t response) {
  if (response >= kResponseNames.size())
    fail("response " + std::to_string(response) + " is out of range (0..3: forward, left, right, turn-about)");
  const Move m = next(place_, heading_, response);
  place_ = m.place;
  heading_ = m.heading;
  cul_entries_ += m.cul_entry ? 1 : 0;
  ++steps_;
}

void TMazeWorld::legal_responses(std::vector<std::uint32_t>& responses) const {
  responses.clear();
  for (std::uint32_t r = 0; r < kResponseNames.size(); ++r)
    if (available(r)) responses.push_back(r);
}

std::vector<std::uint8_t> TMazeWorld::save() const {
  return ByteWriter(kMagic)
      .u32(static_cast<std::uint32_t>(place_))
      .u32(static_cast<std::uint32_t>(heading_))
      .u64(steps_)
      .u64(cul_entries_)
      .bytes();
}

void TMazeWorld::load(const std::vector<std::uint8_t>& bytes) {
  // Everything is checked before anything is assigned: a refused image leaves the state as it was.
  ByteReader in(bytes, std::string(kPluginName) + ": saved state");
  in.size(kSavedSize);
  in.magic(kMagic);
  const std::uint32_t place = in.u32(), heading = in.u32();
  const std::uint64_t steps = in.u64(), entries = in.u64();
  if (place >= layout().places.size() || heading >= 4 ||
      place_token(static_cast<int>(place), static_cast<int>(heading)) == kNone)
    in.fail("puts the animal at place " + std::to_string(place) + " heading " + std::to_string(heading) +
            ", where it cannot be in maze '" + file_.name + "'");
  if (entries > steps)
    in.fail("counts " + std::to_string(entries) + " cul entries in " + std::to_string(steps) + " steps");
  place_ = static_cast<int>(place);
  heading_ = static_cast<int>(heading);
  steps_ = steps;
  cul_entries_ = entries;
}

void TMazeWorld::key(std::vector<std::uint8_t>& key) const {
  key = ByteWriter().u32(static_cast<std::uint32_t>(place_)).u32(static_cast<std::uint32_t>(heading_)).bytes();
}

std::uint64_t TMazeWorld::state_hash() const {
  StateHasher h;
  h.u64(static_cast<std::uint64_t>(place_));
  h.u64(static_cast<std::uint64_t>(heading_));
  h.u64(steps_);
  h.u64(cul_entries_);
  return h.value();
}

void TMazeWorld::render(Canvas& canvas, const Overlay& overlay) const {
  const tmaze::Layout& l = layout();
  const int w = l.width(), h = l.height();
  std::vector<bool> open(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const auto draw = [&](int x, int y, char ch, CellStyle style) {
    open[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = true;
    canvas.put(x, y, ch, style);
  };
  for (std::size_t i = 0; i < l.places.size(); ++i) {
    const Place& p = l.places[i];
    const int x = l.canvas_x(p), y = l.canvas_y(p);
    // The passages east and south of each place (the others are drawn from their other end).
    for (const int d : {tmaze::kEast, tmaze::kSouth}) {
      const int to = p.exit[static_cast<std::size_t>(d)];
      if (to < 0) continue;
      const bool cul = is_cul(p.kind) || is_cul(l.places[static_cast<std::size_t>(to)].kind);
      if (p.door[static_cast<std::size_t>(d)])
        draw(x + kDx[d], y + kDy[d], d == tmaze::kEast ? '|' : '-', CellStyle::kWall);
      else
        draw(x + kDx[d], y + kDy[d], cul ? ':' : '.', CellStyle::kOpen);
    }
    const char ch = static_cast<int>(i) == l.start      ? 'S'
                    : p.kind == Kind::kJunction         ? '+'
                    : p.kind == Kind::kCul              ? ':'
                    : p.kind == Kind::kCulEnd           ? 'x'
                    : p.kind == Kind::kEnd              ? 'G'
                                                        : '.';
    draw(x, y, ch, p.kind == Kind::kEnd ? CellStyle::kEnd : CellStyle::kOpen);
  }
  // Walls around the passages, leaving the space between them empty.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (open[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)]) continue;
      bool near = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          near = near || (nx >= 0 && ny >= 0 && nx < w && ny < h &&
                          open[static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx)]);
        }
      if (near) canvas.put(x, y, '#', CellStyle::kWall);
    }
  // The overlay comes from the host and may name tokens this world never reported: skipped.
  const auto mark = [&](const std::vector<std::uint32_t>& tokens, char ch, CellStyle style) {
    for (const std::uint32_t t : tokens) {
      if (t >= place_of_token_.size() || place_of_token_[t] < 0) continue;
      const Place& p = l.places[static_cast<std::size_t>(place_of_token_[t])];
      canvas.put(l.canvas_x(p), l.canvas_y(p), ch, style);
    }
  };
  mark(overlay.path_tokens, '*', CellStyle::kPath);
  mark(overlay.goal_tokens, 'g', CellStyle::kGoal);
  const Place& at = l.places[static_cast<std::size_t>(place_)];
  canvas.put(l.canvas_x(at), l.canvas_y(at), kRobotGlyph[heading_], CellStyle::kRobot);
}

std::unique_ptr<World> create_tmaze(const WorldConfig& config) { return std::make_unique<TMazeWorld>(config); }

}  // namespace srse

SRSE_WORLD_PLUGIN(srse::create_tmaze, "1.0.0")
SRSE_WORLD_PARAMETERS(srse::tmaze::parameters)
