// A world plugin that counts errors (World::counters(), ABI 4), for the experiments' errors
// statistic until a real T-maze world exists (tests/test_experiment.cpp, tests/test_cli.sh).
//
// A corridor of cells c0 (start) .. c<n-1> (end), `length: N` in the world file, with a dead-end
// side cell (a cul) beside each cell listed in `culs: i j ...`, token cul<i>. Responses: F
// (forward), B (back) and S (side: into the cul beside this cell, or out of the cul back to its
// cell), all of cost 1 and always available; a move that has nowhere to go leaves the robot
// where it is, and F or B in a cul does too. Every entry into a cul is an error: counters() are
// {"errors", entries this trial} and {"steps", responses this trial}, both reset by reset().
// The parameter `errors-name=NAME` renames the errors counter (a world without one for the
// experiments' refusal); `more-counters=on` adds two more, {"cell", the corridor cell the
// robot is at or beside} and {"in-cul", 1 in a cul, else 0}, for the experiments' summaries of
// every counter a world declares (tests/test_measures.cpp).
#include <algorithm>
#include <array>
#include <charconv>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "srse/types.hpp"
#include "srse/world.hpp"
#include "srse/world_file.hpp"
#include "saved_text.hpp"

namespace {

constexpr std::uint32_t kForward = 0, kBack = 1, kSide = 2;

class Counting final : public srse::World {
 public:
  explicit Counting(const srse::WorldConfig& config) {
    for (const auto& [key, value] : config.params) {
      if (key == "more-counters" && (value == "on" || value == "off")) {
        more_counters_ = value == "on";
        continue;
      }
      if (key != "errors-name" || value.empty())
        throw srse::WorldError("counting: unknown parameter '" + key + "'");
      errors_name_ = value;
    }
    std::ifstream in(config.world_file, std::ios::binary);
    if (!in) throw srse::WorldError("counting: " + config.world_file + ": cannot open");
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    srse::WorldFileReader file(text, config.world_file, {"plugin", "length", "culs"});
    while (file.next_header() != nullptr) {
    }
    const srse::HeaderLine* h = file.find("length");
    if (h == nullptr) file.fail(1, 1, "missing 'length' header");
    length_ = number(file, *h, h->value, 2);
    cul_of_.assign(length_, 0);
    if (const srse::HeaderLine* c = file.find("culs")) {
      std::size_t at = 0;
      while (at < c->value.size()) {
        const std::size_t end = std::min(c->value.find(' ', at), c->value.size());
        if (end > at) {
          const std::uint32_t cell = number(file, *c, c->value.substr(at, end - at), 0);
          if (cell + 1 >= length_) file.fail_value(*c, "a cul must be beside a cell before the end");
          cul_of_[cell] = 1;
        }
        at = end + 1;
      }
    }
    info_.name = "counting";
    info_.version = srse_world_version;
    info_.world_name = "counting-" + std::to_string(length_);
    for (std::uint32_t i = 0; i < length_; ++i) info_.tokens.push_back("c" + std::to_string(i));
    for (std::uint32_t i = 0; i < length_; ++i) {
      if (cul_of_[i] == 0) continue;
      cul_of_[i] = static_cast<std::uint32_t>(info_.tokens.size());  // the cul's token
      info_.tokens.push_back("cul" + std::to_string(i));
    }
    info_.responses = {{"F", 1.0}, {"B", 1.0}, {"S", 1.0}};
    info_.end_token = length_ - 1;
  }

  const srse::WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t) override { pos_ = 0, in_cul_ = 0, errors_ = 0, steps_ = 0; }
  void observe(std::vector<std::uint32_t>& tokens) const override {
    tokens.assign(1, in_cul_ != 0 ? cul_of_[pos_] : pos_);
  }
  void act(std::uint32_t r) override {
    if (r >= info_.responses.size()) throw srse::WorldError("counting: no response " + std::to_string(r));
    ++steps_;
    if (r == kSide) {
      if (in_cul_ != 0) {
        in_cul_ = 0;
      } else if (cul_of_[pos_] != 0) {
        in_cul_ = 1;
        ++errors_;
      }
    } else if (in_cul_ == 0) {
      if (r == kForward && pos_ + 1 < length_) ++pos_;
      if (r == kBack && pos_ > 0) --pos_;
    }
  }
  void legal_responses(std::vector<std::uint32_t>& responses) const override {
    responses = {kForward, kBack, kSide};
  }
  bool done() const override { return pos_ + 1 == length_ && in_cul_ == 0; }
  void geometry(srse::Geometry& g) const override { g = srse::Geometry{}; }
  void poses(std::vector<srse::Pose>& p) const override { p.clear(); }
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& c) const override {
    c = {{errors_name_, errors_}, {"steps", steps_}};
    if (more_counters_) c.insert(c.end(), {{"cell", pos_}, {"in-cul", in_cul_}});
  }
  // Saved as text (saved_text.hpp), "counting POS IN-CUL ERRORS STEPS.".
  std::vector<std::uint8_t> save() const override { return srse_test::saved_text("counting", fields()); }
  void load(const std::vector<std::uint8_t>& b) override {
    std::array<std::uint64_t, 4> f{};
    if (!srse_test::load_saved_text("counting", b, f))
      throw srse::WorldError("counting: saved state: not 'counting POS IN-CUL ERRORS STEPS.'");
    if (f[0] >= length_ || f[1] > 1 || (f[1] == 1 && cul_of_[f[0]] == 0))
      throw srse::WorldError("counting: saved state: out of range");
    pos_ = static_cast<std::uint32_t>(f[0]), in_cul_ = static_cast<std::uint32_t>(f[1]);
    errors_ = f[2], steps_ = f[3];
  }
  std::uint64_t state_hash() const override {
    srse::StateHasher h;
    for (const std::uint64_t v : fields()) h.u64(v);
    return h.value();
  }
  // Row 0 the corridor ('G' the end), row 1 the culs ('x'); '@' the robot.
  void render(srse::Canvas& c, const srse::Overlay&) const override {
    for (std::uint32_t i = 0; i < length_; ++i) {
      c.put(int(i), 0, i + 1 == length_ ? 'G' : '.', i + 1 == length_ ? srse::CellStyle::kEnd : srse::CellStyle::kOpen);
      if (cul_of_[i] != 0) c.put(int(i), 1, 'x', srse::CellStyle::kOpen);
    }
    c.put(int(pos_), in_cul_ != 0 ? 1 : 0, '@', srse::CellStyle::kRobot);
  }

 private:
  static std::uint32_t number(const srse::WorldFileReader& file, const srse::HeaderLine& h,
                              const std::string& text, std::uint32_t low) {
    std::uint32_t n = 0;
    const char* end = text.data() + text.size();
    if (std::from_chars(text.data(), end, n).ptr != end || n < low || n > 1000)
      file.fail_value(h, "'" + text + "' is not a number in " + std::to_string(low) + "..1000");
    return n;
  }
  std::array<std::uint64_t, 4> fields() const { return {pos_, in_cul_, errors_, steps_}; }

  srse::WorldInfo info_;
  std::string errors_name_ = "errors";
  bool more_counters_ = false;
  std::uint32_t length_ = 2;
  std::vector<std::uint32_t> cul_of_;  // per cell: its cul's token, 0 for none
  std::uint32_t pos_ = 0, in_cul_ = 0;
  std::uint64_t errors_ = 0, steps_ = 0;
};

std::unique_ptr<srse::World> create_counting(const srse::WorldConfig& config) {
  return std::make_unique<Counting>(config);
}

}  // namespace

SRSE_WORLD_PLUGIN(create_counting, "0.0.1")
