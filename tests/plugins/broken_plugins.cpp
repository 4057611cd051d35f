// World plugins that each break exactly one property of `srse check-plugin`
// (tests/test_check_plugin.sh, srse-check-plugin(1)). Each is built from this file with one
// BROKEN_* macro and BROKEN_NAME (its plugin name) defined; BROKEN_CONTROL breaks nothing, so
// that a failure of the others is the breakage and not the world.
//
// The world: a slippery corridor of `length` cells (parameter length=3..64, default 6), c0 the
// start and the last cell the end. Responses L and R move one cell (the walls stop it), W waits
// (cost 0.5); with slip=on (the default) a move slips with probability 1/4 (the robot stays and
// the token `slip` shows), drawn from the world's own pcg32, which is part of the state. L is
// unavailable on c0 (acting on it there: the robot stays). Its one counter, `steps`, counts the
// responses of the trial. Its parameters are declared (srse/params.hpp); its true state
// (srse::TrueState) is the cell and the slip flag, on the route "corridor" between the start and
// the end. It has no metric geometry, except BROKEN_STALE_POSES's corridor of 1 m cells.
#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "srse/params.hpp"
#include "srse/rng.hpp"
#include "srse/saved_bytes.hpp"
#include "srse/types.hpp"
#include "srse/world.hpp"

#ifndef BROKEN_NAME
#error "define BROKEN_NAME, the plugin name"
#endif

namespace {

using srse::Rng;

constexpr std::array<char, 4> kMagic = {'B', 'R', 'K', '1'};
// Saved state: "BRK1", then position, steps, slipped, the pcg32 state and increment, each a u64
// little-endian.
constexpr std::size_t kFields = 5;
constexpr std::size_t kSavedSize = 4 + 8 * kFields;

#if defined(BROKEN_SHARED_RNG)
// Every world draws from this one generator: state shared between world objects.
Rng g_shared;
#endif

[[maybe_unused]] const srse::ParamSpec& parameters() {
  static const srse::ParamSpec spec(BROKEN_NAME, {
      srse::integer_param("length", 3, 64, "6", "the corridor's cells"),
#if defined(BROKEN_CHOICE_REFUSED)
      srse::choice_param("slip", {"on", "off", "sometimes"}, "on", "whether a move slips one time in four"),
#else
      srse::on_off_param("slip", "on", "whether a move slips one time in four"),
#endif
  });
  return spec;
}

class Corridor final : public srse::World, public srse::TrueState {
 public:
  explicit Corridor(const srse::WorldConfig& config) {
#if defined(BROKEN_IGNORES_PARAMS)
    for (const auto& [key, value] : config.params)  // any other key, or a key twice, is ignored
      if (key == "length") length_ = static_cast<std::uint32_t>(std::stoul(value));
#else
    const srse::ParamValues values = parameters().parse(config.params);
    length_ = static_cast<std::uint32_t>(values.integer("length"));
    slips_ = values.on("slip");
#if defined(BROKEN_CHOICE_REFUSED)
    if (values.text("slip") == "sometimes") fail("slip=sometimes is not supported");  // though declared
#endif
#endif
    info_.name = BROKEN_NAME;
    info_.version = srse_world_version;
    info_.world_name = "corridor";
    for (std::uint32_t i = 0; i < length_; ++i) info_.tokens.push_back("c" + std::to_string(i));
#if defined(BROKEN_TOKEN_NAMES)
    info_.tokens.push_back("c0");  // the slip token, named like the start
#else
    info_.tokens.push_back("slip");
#endif
    info_.responses = {{"L", 1.0}, {"R", 1.0}, {"W", 0.5}};
#if defined(BROKEN_COST)
    info_.responses[2].cost = 0.0;
#endif
    info_.end_token = length_ - 1;
#if defined(BROKEN_END_TOKEN)
    info_.end_token = length_ + 1;  // and the trial never ends
#endif
#if !defined(BROKEN_SHARED_RNG)
    rng_ = Rng(config.seed, srse::kWorldStream);
#endif
  }

  const srse::WorldInfo& info() const override { return info_; }

  void reset(std::uint64_t seed) override {
#if defined(BROKEN_RESET_AFTER_MANY)
    if (++resets_ <= 300) pos_ = 0;  // from the 301st reset of the object on, it keeps the cell
#elif !defined(BROKEN_RESET_KEEPS_POSITION)
    pos_ = 0;
#endif
    steps_ = 0;
    slipped_ = false;
    rng() = Rng(seed, srse::kWorldStream);
    track();
  }

  void observe(std::vector<std::uint32_t>& tokens) const override {
    tokens = {pos_};
    if (slipped_) tokens.push_back(slip_token());
#if defined(BROKEN_OBSERVE_UNSORTED)
    if (slipped_ && pos_ >= 2) tokens = {slip_token(), pos_};
#endif
  }

  void legal_responses(std::vector<std::uint32_t>& responses) const override {
    responses = pos_ == 0 ? std::vector<std::uint32_t>{1, 2} : std::vector<std::uint32_t>{0, 1, 2};
#if defined(BROKEN_MASK_UNSORTED)
    if (pos_ >= 2) responses = {2, 0, 1};
#endif
  }

  void act(std::uint32_t r) override {
#if defined(BROKEN_OUT_OF_RANGE_ACT)
    if (r > 2) r = 2;  // anything else waits
#endif
    if (r > 2) fail("no response " + std::to_string(r));
    ++steps_;
    ++lifetime_steps_;
#if defined(BROKEN_INFO)
    info_.world_name = "corridor after " + std::to_string(steps_) + " steps";
#endif
    slipped_ = false;
    move(r);
    track();
  }

  bool done() const override {
#if defined(BROKEN_END_TOKEN)
    return false;
#elif defined(BROKEN_DONE_ELSEWHERE)
    return pos_ + 2 == length_;  // one cell before the end token
#else
    return pos_ + 1 == length_;
#endif
  }

#if defined(BROKEN_STALE_POSES)
  // A corridor of 1 m cells, a pose per response at t = steps seconds; but load() leaves the
  // poses of the world's last reset() or act() in place of the one it was loaded at.
  void geometry(srse::Geometry& g) const override {
    g = srse::Geometry{};
    g.width = length_, g.height = 1, g.robot_radius = 0.25;
  }
  void poses(std::vector<srse::Pose>& p) const override { p = poses_; }
  void track() { poses_ = {srse::Pose{double(steps_), pos_ + 0.5, 0.5, 0}}; }
#else
  void geometry(srse::Geometry& g) const override { g = srse::Geometry{}; }
  void poses(std::vector<srse::Pose>& p) const override { p.clear(); }
  void track() {}
#endif
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& out) const override {
#if defined(BROKEN_COUNTERS_UNRESET)
    out = {{"steps", lifetime_steps_}};  // every response of the object's life: not the state
#else
    out = {{"steps", steps_}};
#endif
  }

  std::vector<std::uint8_t> save() const override {
    std::vector<std::uint8_t> out(kMagic.begin(), kMagic.end());
    for (const std::uint64_t v : fields())
      for (int shift = 0; shift < 64; shift += 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
    return out;
  }

  void load(const std::vector<std::uint8_t>& b) override {
    std::array<std::uint64_t, kFields> f{};
    for (std::size_t i = 0; i < std::min(kFields * 8, b.size() < 4 ? 0 : b.size() - 4); ++i)
      f[i / 8] |= std::uint64_t{b[4 + i]} << (8 * (i % 8));
#if defined(BROKEN_LOAD_PARTIAL)
    if (b.size() >= 12) pos_ = static_cast<std::uint32_t>(f[0] % length_);  // before the checks
#endif
    if (b.size() != kSavedSize || !std::equal(kMagic.begin(), kMagic.end(), b.begin()))
      fail("saved state: not " + std::to_string(kSavedSize) + " bytes starting BRK1");
    if (f[0] >= length_ || f[2] > 1) fail("saved state: out of range");
    pos_ = static_cast<std::uint32_t>(f[0]);
    steps_ = f[1];
    slipped_ = f[2] == 1;
#if !defined(BROKEN_LOAD_SKIPS_RNG)
    rng().set_raw(f[3], f[4]);
#endif
  }

  std::uint64_t state_hash() const override {
    srse::StateHasher h;
    for (const std::uint64_t v : fields()) h.u64(v);
    return h.value();
  }

  void* capability(std::string_view name) override { return srse::offer<srse::TrueState>(this, name); }
  void key(std::vector<std::uint8_t>& key) const override {
#if defined(BROKEN_TRUE_STATE_PARTIAL)
    key = srse::ByteWriter().u32(pos_).bytes();  // without the slip flag, which the robot perceives
#else
    key = srse::ByteWriter().u32(pos_).boolean(slipped_).bytes();
#endif
  }
  void route_names(std::vector<std::string>& names) const override { names = {"corridor"}; }
  std::uint32_t route() const override { return pos_ > 0 && pos_ + 1 < length_ ? 0 : kNoRoute; }

  // One row: a wall, the cells, a wall; 'G' the end, '*' path and 'g' goal tokens, '@' the robot.
  void render(srse::Canvas& c, const srse::Overlay& overlay) const override {
    int x0 = 0;
#if defined(BROKEN_RENDER_BY_SIZE)
    const bool centred = true;
#elif defined(BROKEN_CHOICE_BREAKS)
    const bool centred = !slips_;  // only with slip=off, which the default does not show
#else
    const bool centred = false;
#endif
    if (centred) x0 = std::max(0, (c.width() - static_cast<int>(length_) - 2) / 2);  // depends on the canvas
    c.put(x0, 0, '#', srse::CellStyle::kWall);
    c.put(x0 + static_cast<int>(length_) + 1, 0, '#', srse::CellStyle::kWall);
    for (std::uint32_t i = 0; i < length_; ++i)
      c.put(x0 + 1 + static_cast<int>(i), 0, i + 1 == length_ ? 'G' : '.',
            i + 1 == length_ ? srse::CellStyle::kEnd : srse::CellStyle::kOpen);
    auto mark = [&](const std::vector<std::uint32_t>& tokens, char ch, srse::CellStyle style) {
      for (const std::uint32_t t : tokens) {
#if defined(BROKEN_RENDER_THROWS)
        (void)info_.tokens.at(t);  // throws for a token the world does not have
#endif
        if (t < length_) c.put(x0 + 1 + static_cast<int>(t), 0, ch, style);
      }
    };
    mark(overlay.path_tokens, '*', srse::CellStyle::kPath);
    mark(overlay.goal_tokens, 'g', srse::CellStyle::kGoal);
    c.put(x0 + 1 + static_cast<int>(pos_), 0, '@', srse::CellStyle::kRobot);
  }

 private:
  void move(std::uint32_t r) {
    if (r == 2) return;
    if (slips_ && srse::uniform_below(rng(), 4) == 0) {
      slipped_ = true;
      return;
    }
    if (r == 0 && pos_ > 0) --pos_;
    if (r == 1 && pos_ + 1 < length_) ++pos_;
  }
  [[noreturn]] static void fail(const std::string& why) { throw srse::WorldError(std::string(BROKEN_NAME) + ": " + why); }
  std::uint32_t slip_token() const { return length_; }
  std::array<std::uint64_t, kFields> fields() const {
    return {pos_, steps_, slipped_ ? 1u : 0u, rng().raw_state(), rng().raw_increment()};
  }
#if defined(BROKEN_SHARED_RNG)
  Rng& rng() const { return g_shared; }
#else
  Rng& rng() const { return rng_; }
  mutable Rng rng_;
#endif

  srse::WorldInfo info_;
  std::uint32_t length_ = 6;
  std::uint32_t pos_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t lifetime_steps_ = 0;  // BROKEN_COUNTERS_UNRESET's counter, in no other variant
  std::uint64_t resets_ = 0;          // BROKEN_RESET_AFTER_MANY's count, in no other variant
  bool slips_ = true;
  bool slipped_ = false;
  std::vector<srse::Pose> poses_;  // BROKEN_STALE_POSES: since the last reset() or act()
};

std::unique_ptr<srse::World> create_corridor(const srse::WorldConfig& config) {
  return std::make_unique<Corridor>(config);
}

}  // namespace

SRSE_WORLD_PLUGIN(create_corridor, "0.0.1")
#if !defined(BROKEN_IGNORES_PARAMS)
SRSE_WORLD_PARAMETERS(parameters)
#endif
