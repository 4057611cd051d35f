// A world plugin that declares one token name twice (tokens 1 and 3 are both "mid"), for the
// host's refusal of it (tests/test_world_open.cpp). Otherwise a working corridor: a0 .. end.
#include <memory>

#include "srse/world.hpp"

namespace {

class DupTokens final : public srse::World {
 public:
  DupTokens() {
    info_.name = "dup-tokens";
    info_.version = srse_world_version;
    info_.world_name = "dup-tokens";
    info_.tokens = {"a0", "mid", "end", "mid", "a0"};
    info_.responses = {{"R", 1.0}};
    info_.end_token = 2;
  }
  const srse::WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t) override { at_ = 0; }
  void observe(std::vector<std::uint32_t>& tokens) const override { tokens.assign(1, at_); }
  void legal_responses(std::vector<std::uint32_t>& responses) const override { responses = {0}; }
  void act(std::uint32_t r) override {
    if (r != 0) throw srse::WorldError("no such response");
    if (at_ < 2) ++at_;
  }
  bool done() const override { return at_ == 2; }
  void geometry(srse::Geometry& g) const override { g = srse::Geometry{}; }
  void poses(std::vector<srse::Pose>& p) const override { p.clear(); }
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& c) const override { c.clear(); }
  std::vector<std::uint8_t> save() const override { return {static_cast<std::uint8_t>(at_)}; }
  void load(const std::vector<std::uint8_t>& b) override {
    if (b.size() != 1 || b[0] > 2) throw srse::WorldError("bad state");
    at_ = b[0];
  }
  std::uint64_t state_hash() const override { return at_; }
  void render(srse::Canvas& c, const srse::Overlay&) const override { c.put(int(at_), 0, '@', srse::CellStyle::kRobot); }

 private:
  srse::WorldInfo info_;
  std::uint32_t at_ = 0;
};

std::unique_ptr<srse::World> create(const srse::WorldConfig&) { return std::make_unique<DupTokens>(); }

}  // namespace

SRSE_WORLD_PLUGIN(create, "0.0.1")
