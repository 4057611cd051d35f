// Deliberately broken world plugins, one per loader or run-time error (tests/test_loader.cpp,
// tests/test_cli.sh). Each is built from this file with one BAD_* macro defined.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "srse/world.hpp"

#if defined(BAD_MARKER)
// Code that runs the moment the library is loaded, before any ABI check: the marker file it
// leaves proves that srse loaded it.
__attribute__((constructor)) static void leave_marker() {
  if (const char* path = std::getenv("SRSE_TEST_MARKER"))
    if (std::FILE* f = std::fopen(path, "w")) std::fclose(f);
}
#endif

namespace {

#if defined(BAD_THROWS_IN_ACT) || defined(BAD_UNKNOWN_TOKEN) || defined(BAD_MASK_OUT_OF_RANGE) || \
    defined(BAD_MASK_EMPTY) || defined(BAD_VERSION_DIFFERS) || defined(BAD_COUNTERS_TWICE) || \
    defined(BAD_POSE_OUTSIDE) || defined(BAD_TIME_BACKWARDS) || defined(BAD_WALL_INVERTED) || \
    defined(BAD_ABI1_NO_VERSION) || defined(BAD_TRUE_STATE) || defined(BAD_RENDER_THROWS)
#define BAD_CORRIDOR 1
// A corridor of three cells, c0 (start) to c2 (end); L and R move. It misbehaves on the third
// response: act() throws, observe() reports a token the world never declared, or
// legal_responses() lists a response it does not have or none at all. Or its WorldInfo::version
// is not the version it exports, or counters() names a counter twice. The BAD_POSE_* and
// BAD_TIME_* ones have metric geometry (a 3 m by 1 m map, a pose per response at t = acts
// seconds) and on the third response report a pose outside the map or earlier than the one
// before; BAD_WALL_INVERTED's map has a wall with x0 > x1. BAD_TRUE_STATE offers a true state
// (srse::TrueState) whose route() is out of range after two responses, and whose key() is empty
// after three. BAD_RENDER_THROWS's render() throws once it has taken a response.
class BadCorridor final : public srse::World, public srse::TrueState {
 public:
  BadCorridor() {
    info_.name = "bad-corridor";
#if defined(BAD_VERSION_DIFFERS)
    info_.version = "0.0.2";
#elif defined(BAD_ABI1_NO_VERSION)
    info_.version = "0.0.1";  // it exports none
#else
    info_.version = srse_world_version;
#endif
    info_.world_name = "bad-corridor";
    info_.tokens = {"c0", "c1", "c2"};
    info_.responses = {{"L", 1.0}, {"R", 1.0}};
    info_.end_token = 2;
  }
  const srse::WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t) override { at_ = 0, acts_ = 0; }
  void observe(std::vector<std::uint32_t>& tokens) const override {
    tokens.clear();
#if defined(BAD_UNKNOWN_TOKEN)
    if (acts_ >= 3) {
      tokens.push_back(7);
      return;
    }
#endif
    tokens.push_back(at_);
  }
  void legal_responses(std::vector<std::uint32_t>& responses) const override {
    responses = {0, 1};
#if defined(BAD_MASK_OUT_OF_RANGE)
    if (acts_ >= 3) responses = {0, 5};
#elif defined(BAD_MASK_EMPTY)
    if (acts_ >= 3) responses.clear();
#endif
  }
  void act(std::uint32_t r) override {
    if (r > 1) throw srse::WorldError(std::string("no such response"));  // refers to std::string
    ++acts_;
#if defined(BAD_THROWS_IN_ACT)
    if (acts_ == 3) throw srse::WorldError("the robot fell over");
#endif
    // It never reaches the end: the trial runs until the plugin misbehaves.
    at_ = r == 0 ? 0 : 1;
  }
  bool done() const override { return at_ == 2; }
#if defined(BAD_POSE_OUTSIDE) || defined(BAD_TIME_BACKWARDS) || defined(BAD_WALL_INVERTED)
  void geometry(srse::Geometry& g) const override {
    g = srse::Geometry{};
    g.width = 3, g.height = 1, g.robot_radius = 0.25;
#if defined(BAD_WALL_INVERTED)
    g.walls = {{0, 0, 3, 0.1}, {2.5, 0.1, 2.4, 1}};
#endif
  }
  void poses(std::vector<srse::Pose>& p) const override {
    p = {srse::Pose{double(acts_), at_ + 0.5, 0.5, 0}};
#if defined(BAD_POSE_OUTSIDE)
    if (acts_ >= 3) p.back().x = 5;
#elif defined(BAD_TIME_BACKWARDS)
    if (acts_ >= 3) p.back().t = 0.5;
#endif
  }
#else
  void geometry(srse::Geometry& g) const override { g = srse::Geometry{}; }
  void poses(std::vector<srse::Pose>& p) const override { p.clear(); }
#endif
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& c) const override {
    c = {{"acts", acts_}};
#if defined(BAD_COUNTERS_TWICE)
    if (acts_ >= 3) c.emplace_back("acts", 0);
#endif
  }
  std::vector<std::uint8_t> save() const override {
    return {static_cast<std::uint8_t>(at_), static_cast<std::uint8_t>(acts_)};
  }
  void load(const std::vector<std::uint8_t>& b) override {
    if (b.size() != 2 || b[0] > 2) throw srse::WorldError("bad state");
    at_ = b[0], acts_ = b[1];
  }
  std::uint64_t state_hash() const override { return at_ * 31u + acts_; }
#if defined(BAD_TRUE_STATE)
  void* capability(std::string_view name) override { return srse::offer<srse::TrueState>(this, name); }
#endif
  void key(std::vector<std::uint8_t>& key) const override {
    key.clear();
    if (acts_ < 3) key = {static_cast<std::uint8_t>(at_), static_cast<std::uint8_t>(acts_)};
  }
  void route_names(std::vector<std::string>& names) const override { names = {"the corridor"}; }
  std::uint32_t route() const override { return acts_ >= 2 ? 4 : 0; }
  void render(srse::Canvas& c, const srse::Overlay&) const override {
#if defined(BAD_RENDER_THROWS)
    if (acts_ >= 1) throw srse::WorldError("the map is missing");
#endif
    for (int x = 0; x < 3; ++x) c.put(x, 0, std::uint32_t(x) == at_ ? '@' : '.', srse::CellStyle::kOpen);
  }

 private:
  srse::WorldInfo info_;
  std::uint32_t at_ = 0, acts_ = 0;
};
#endif

[[maybe_unused]] std::unique_ptr<srse::World> create_world(const srse::WorldConfig&) {
#if defined(BAD_THROWS)
  throw srse::WorldError("refusing to create a world");
#elif defined(BAD_THROWS_INT)
  throw 42;
#elif defined(BAD_CORRIDOR)
  return std::make_unique<BadCorridor>();
#else
  return nullptr;
#endif
}
}  // namespace

#if defined(BAD_NO_ABI)
extern "C" SRSE_WORLD_EXPORT ::srse::WorldFactory* const srse_create_world = &create_world;
#elif defined(BAD_ABI_MISMATCH)
extern "C" SRSE_WORLD_EXPORT const std::uint32_t srse_world_abi = ::srse::kWorldAbi + 1000;
extern "C" SRSE_WORLD_EXPORT ::srse::WorldFactory* const srse_create_world = &create_world;
#elif defined(BAD_ABI_ZERO)
extern "C" SRSE_WORLD_EXPORT const std::uint32_t srse_world_abi = 0;
extern "C" SRSE_WORLD_EXPORT ::srse::WorldFactory* const srse_create_world = &create_world;
#elif defined(BAD_ABI1_NO_VERSION)
// ABI 1 did not require srse_world_version; a plugin that defined its factory by hand without it
// is refused (srse-plugin(7), COMPATIBILITY). Its symbols tell its toolchain, as ABI 1's must.
extern "C" SRSE_WORLD_EXPORT const std::uint32_t srse_world_abi = 1;
extern "C" SRSE_WORLD_EXPORT ::srse::WorldFactory* const srse_create_world = &create_world;
#elif defined(BAD_ABI1_UNTOLD)
// An ABI-1 plugin whose symbols do not tell which std::string it was built with.
extern "C" SRSE_WORLD_EXPORT const std::uint32_t srse_world_abi = 1;
extern "C" SRSE_WORLD_EXPORT const char srse_world_version[] = "0.0.1";
extern "C" SRSE_WORLD_EXPORT ::srse::WorldFactory* const srse_create_world = &create_world;
#elif defined(BAD_NO_FACTORY)
extern "C" SRSE_WORLD_EXPORT const std::uint32_t srse_world_abi = ::srse::kWorldAbi;
extern "C" SRSE_WORLD_EXPORT const char srse_world_toolchain[] = SRSE_WORLD_TOOLCHAIN;
extern "C" SRSE_WORLD_EXPORT const char srse_world_version[] = "0.0.1";
#else
SRSE_WORLD_PLUGIN(create_world, "0.0.1")
#endif
