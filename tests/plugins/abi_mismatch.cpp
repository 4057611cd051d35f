// A world plugin that is correct C++ but built with -D_GLIBCXX_USE_CXX11_ABI=0 (tests/meson.build):
// its std::string and std::vector<std::string> in WorldInfo have the old copy-on-write layout,
// which srse, built with the C++11 ABI, would misread (before ABI 3 it was listed as usable and
// failed at run time with std::bad_alloc). The loader must refuse it by its toolchain
// fingerprint before it creates a world (tests/test_loader.cpp, tests/test_sdk.sh, tests/test_check_plugin.sh).
#include <memory>

#include "srse/world.hpp"

#if !defined(_GLIBCXX_USE_CXX11_ABI) || _GLIBCXX_USE_CXX11_ABI != 0
#error "build this file with -D_GLIBCXX_USE_CXX11_ABI=0"
#endif

namespace {

// One cell that is both start and end: every trial is over at once.
class OneCell final : public srse::World {
 public:
  OneCell() {
    info_.name = "bad-cxx11-abi";
    info_.version = srse_world_version;
    info_.world_name = "one-cell";
    info_.tokens = {"here"};
    info_.responses = {{"stay", 1.0}};
  }
  const srse::WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t) override {}
  void observe(std::vector<std::uint32_t>& tokens) const override { tokens.assign(1, 0); }
  void act(std::uint32_t r) override {
    if (r != 0) throw srse::WorldError("no such response");
  }
  void legal_responses(std::vector<std::uint32_t>& responses) const override {
    responses.assign(1, 0);
  }
  bool done() const override { return true; }
  void geometry(srse::Geometry& g) const override { g = srse::Geometry{}; }
  void poses(std::vector<srse::Pose>& p) const override { p.clear(); }
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& c) const override { c.clear(); }
  std::vector<std::uint8_t> save() const override { return {}; }
  void load(const std::vector<std::uint8_t>& bytes) override {
    if (!bytes.empty()) throw srse::WorldError("bad state");
  }
  std::uint64_t state_hash() const override { return 0; }
  void render(srse::Canvas& canvas, const srse::Overlay&) const override {
    canvas.put(0, 0, '@', srse::CellStyle::kRobot);
  }

 private:
  srse::WorldInfo info_;
};

std::unique_ptr<srse::World> create_one_cell(const srse::WorldConfig&) {
  return std::make_unique<OneCell>();
}

}  // namespace

SRSE_WORLD_PLUGIN(create_one_cell, "0.0.1")
