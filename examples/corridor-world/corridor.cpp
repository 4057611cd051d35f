// corridor.cpp: a complete srse world plugin built out of tree (srse-plugin(7), EXAMPLES).
// A corridor of cells 0 .. n-1, tokens pos:0 .. pos:n-1, responses L and R of cost 1; the robot
// starts at cell 0 and the trial ends at cell n-1. The world file says `length: N`.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <srse/params.hpp>
#include <srse/saved_bytes.hpp>
#include <srse/types.hpp>
#include <srse/world.hpp>
#include <srse/world_file.hpp>

namespace {

// Declared once: the SDK reads the header line with its messages, and srse lists it.
const srse::ParamSpec& parameters() {
  static const srse::ParamSpec spec("corridor", {srse::integer_param(
      "length", 2, 1000, "", "the corridor's cells (the file's 'length:' line)", srse::ParamInfo::kHeader)});
  return spec;
}

class Corridor final : public srse::World, public srse::TrueState {
 public:
  explicit Corridor(const srse::WorldConfig& config) {
    srse::ParamValues values = parameters().defaults();
    const std::string text = srse::read_world_text(config.world_file);
    // The SDK's header reader: `key: value` lines, `;` comments, file:line:col errors.
    srse::WorldFileReader file(text, config.world_file, {"plugin", "length"});
    while (const srse::HeaderLine* h = file.next_header()) parameters().read_header(values, *h, file);
    if (!values.given("length")) file.fail(1, 1, "missing 'length' header");
    parameters().read_params(values, config.params);  // it has no --param: any is refused
    const auto length = static_cast<std::uint32_t>(values.integer("length"));
    info_.name = "corridor";              // the plugin name: the file is corridor.so
    info_.version = srse_world_version;   // written once, in SRSE_WORLD_PLUGIN below
    info_.world_name = "corridor-" + std::to_string(length);
    for (std::uint32_t i = 0; i < length; ++i) info_.tokens.push_back("pos:" + std::to_string(i));
    info_.responses = {{"L", 1.0}, {"R", 1.0}};
    info_.end_token = length - 1;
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
  bool done() const override { return pos_ == info_.end_token; }
  // The optional functions keep the host's defaults: both responses always available (L at cell
  // 0 stays there), nothing counted, no metric geometry.
  std::vector<std::uint8_t> save() const override { return srse::ByteWriter("COR1").u32(pos_).bytes(); }
  void load(const std::vector<std::uint8_t>& b) override {
    srse::ByteReader in(b, "corridor: saved state");
    in.size(8);
    in.magic("COR1");
    const std::uint32_t p = in.u32();
    if (p > info_.end_token) in.fail("puts the robot past the end");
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
  // A capability: the true state, for analysis (the cell; no routes).
  void* capability(std::string_view name) override { return srse::offer<srse::TrueState>(this, name); }
  void key(std::vector<std::uint8_t>& key) const override { key = srse::ByteWriter().u32(pos_).bytes(); }
  void route_names(std::vector<std::string>& names) const override { names.clear(); }
  std::uint32_t route() const override { return kNoRoute; }

 private:
  srse::WorldInfo info_;
  std::uint32_t pos_ = 0;
};

std::unique_ptr<srse::World> create_corridor(const srse::WorldConfig& config) {
  return std::make_unique<Corridor>(config);
}

}  // namespace

SRSE_WORLD_PLUGIN(create_corridor, "1.1.0")
SRSE_WORLD_PARAMETERS(parameters)
