// corridor.cpp: a complete srse world plugin built out of tree (srse-plugin(7), EXAMPLES).
// A corridor of cells 0 .. n-1, tokens pos:0 .. pos:n-1, responses L and R of cost 1; the robot
// starts at cell 0 and the trial ends at cell n-1. The world file says `length: N`.
#include <charconv>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <srse/types.hpp>
#include <srse/world.hpp>
#include <srse/world_file.hpp>

namespace {

class Corridor final : public srse::World {
 public:
  explicit Corridor(const srse::WorldConfig& config) {
    for (const auto& [key, value] : config.params)
      throw srse::WorldError("corridor: unknown parameter '" + key + "'");
    std::ifstream in(config.world_file, std::ios::binary);
    if (!in) throw srse::WorldError("corridor: " + config.world_file + ": cannot open");
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    // The SDK's header reader: `key: value` lines, `;` comments, file:line:col errors.
    srse::WorldFileReader file(text, config.world_file, {"plugin", "length"});
    while (file.next_header() != nullptr) {
    }
    const srse::HeaderLine* h = file.find("length");
    if (h == nullptr) file.fail(1, 1, "missing 'length' header");
    int length = 0;
    const char* end = h->value.data() + h->value.size();
    if (std::from_chars(h->value.data(), end, length).ptr != end || length < 2 || length > 1000)
      file.fail_value(*h, "length must be a number in 2..1000, not '" + h->value + "'");
    info_.name = "corridor";              // the plugin name: the file is corridor.so
    info_.version = srse_world_version;   // written once, in SRSE_WORLD_PLUGIN below
    info_.world_name = "corridor-" + std::to_string(length);
    for (int i = 0; i < length; ++i) info_.tokens.push_back("pos:" + std::to_string(i));
    info_.responses = {{"L", 1.0}, {"R", 1.0}};
    info_.end_token = static_cast<std::uint32_t>(length - 1);
  }

  const srse::WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t /*seed*/) override { pos_ = 0; }  // no randomness
  void observe(std::vector<std::uint32_t>& tokens) const override { tokens.assign(1, pos_); }
  void act(std::uint32_t r) override {
    if (r >= info_.responses.size())
      throw srse::WorldError("corridor: no response " + std::to_string(r));
    if (r == 0 && pos_ > 0) --pos_;
    if (r == 1 && pos_ < info_.end_token) ++pos_;
  }
  // No notion of availability: both responses, always (L at cell 0 stays there).
  void legal_responses(std::vector<std::uint32_t>& responses) const override {
    responses = {0, 1};
  }
  bool done() const override { return pos_ == info_.end_token; }
  std::vector<std::uint8_t> save() const override {  // 4 bytes, little-endian
    return {std::uint8_t(pos_), std::uint8_t(pos_ >> 8), std::uint8_t(pos_ >> 16),
            std::uint8_t(pos_ >> 24)};
  }
  void load(const std::vector<std::uint8_t>& b) override {
    if (b.size() != 4) throw srse::WorldError("corridor: saved state must be 4 bytes");
    const std::uint32_t p = b[0] | b[1] << 8 | b[2] << 16 | std::uint32_t{b[3]} << 24;
    if (p > info_.end_token) throw srse::WorldError("corridor: saved position out of range");
    pos_ = p;  // only after every check: a rejected state changes nothing
  }
  std::uint64_t state_hash() const override {
    srse::StateHasher h;
    h.u64(pos_);
    return h.value();
  }
  void render(srse::Canvas& canvas, const srse::Overlay& overlay) const override {
    using srse::CellStyle;
    for (std::uint32_t i = 0; i < info_.end_token; ++i)
      canvas.put(int(i), 0, '.', CellStyle::kOpen);
    canvas.put(int(info_.end_token), 0, 'G', CellStyle::kEnd);
    for (std::uint32_t t : overlay.path_tokens)
      if (t <= info_.end_token) canvas.put(int(t), 0, '*', CellStyle::kPath);
    for (std::uint32_t t : overlay.goal_tokens)
      if (t <= info_.end_token) canvas.put(int(t), 0, 'g', CellStyle::kGoal);
    canvas.put(int(pos_), 0, '@', CellStyle::kRobot);
  }

 private:
  srse::WorldInfo info_;
  std::uint32_t pos_ = 0;
};

std::unique_ptr<srse::World> create_corridor(const srse::WorldConfig& config) {
  return std::make_unique<Corridor>(config);
}

}  // namespace

SRSE_WORLD_PLUGIN(create_corridor, "1.0.0")
