// tmaze/tmaze.hpp — the tmaze world plugin: a multiple-T maze of one-way doors and culs, after
// Tolman and Honzik's 1930 apparatus (paper §3.1, figure 1). srse-tmaze(5) is the full account.
//
// The maze is a route of T units read from a `.tmaze` file (tmaze_file.hpp): an optional start
// alley, then per unit a stem, a junction (the choice point) with a cul-de-sac ("cul") on one
// side and the open arm on the other, then an optional end alley and the end location, which
// ends the trial. One-way doors (by default just past each junction on the open arm) let the
// animal through toward the end only.
//
// The animal is at a place and faces a heading (north, east, south or west in the drawing, where
// every junction is met going north, so L opens to the west). Its four responses, each costing
// 1.0, are egocentric, as a rat or the paper's robot meets a T:
//   forward     one place ahead along the alley; an alley's bends are followed (a corner is not
//               a choice); blocked at a junction's wall, a cul end, a door from its far side
//   left/right  at a junction only: into the passage on that side, facing along it
//   turn-about  everywhere: face back along the alley (at a junction or dead end, the opposite)
// legal_responses() lists turn-about always and the others where they move the animal. Acting
// on one that is not listed leaves the animal where and as it is; the step counts. At the end
// location nothing moves (it is entered through the apparatus's last one-way door).
//
// Perception (the `perception` parameter, else the file's header, else distinct):
//   distinct  one token per place and heading, `u3:stem:1/N` (place `/` heading), `end`
//   aliased   place kind `alley` | `junction` | `cul-end`, `door` where a door is on one of the
//             place's passages, and the senses `open-`/`blocked-` `ahead`, `left`, `right`
//             (open exactly when that response is available); `end` alone at the end
// Parameters (tmaze::parameters(), the SDK's srse/params.hpp): `perception=distinct|aliased`, over
// the file's line; a bad value, a repeated key or any other key is refused with the standard
// messages (`tmaze: parameter perception: 'x' is not distinct or aliased`, `tmaze: parameter
// 'perception' given twice`, `tmaze: unknown parameter 'KEY'`). No randomness. True state
// (srse::TrueState): the key is the place and heading (u32 each, little-endian); no routes (the
// maze has one way to the end).
//
// Errors (Tolman and Honzik's measure): cul_entries() counts the steps of this trial that took
// the animal from a junction into its cul's first place; reset() zeroes it. It is part of the
// state (saved and hashed) but not of the ABI: an experiment reads it from this class.
//
// Saved state (little-endian, 28 bytes): "TMZ1", u32 place, u32 heading, u64 steps, u64 cul
// entries. load() refuses a place and heading the animal cannot be in, or more entries than steps.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <srse/types.hpp>
#include <srse/world.hpp>

#include "tmaze_file.hpp"

namespace srse {

class TMazeWorld : public World, public TrueState {
 public:
  static constexpr const char* kPluginName = "tmaze";
  static constexpr std::uint32_t kForward = 0, kLeft = 1, kRight = 2, kTurnAbout = 3;
  static constexpr std::size_t kSavedSize = 28;

  explicit TMazeWorld(const WorldConfig& config);
  TMazeWorld(tmaze::TMazeFile file, const WorldConfig& config);

  const WorldInfo& info() const override { return info_; }
  void reset(std::uint64_t seed) override;
  void observe(std::vector<std::uint32_t>& tokens) const override;
  void act(std::uint32_t response) override;
  bool done() const override { return place_ == layout().end; }
  /// errors: entries into culs in this trial (srse-tmaze(5), ERRORS), what `srse experiment
  /// tolman-honzik` reports; steps: responses since the last reset.
  void counters(std::vector<std::pair<std::string, std::uint64_t>>& c) const override {
    c = {{"errors", cul_entries_}, {"steps", steps_}};
  }
  void legal_responses(std::vector<std::uint32_t>& responses) const override;
  std::vector<std::uint8_t> save() const override;
  void load(const std::vector<std::uint8_t>& bytes) override;
  std::uint64_t state_hash() const override;
  /// The maze with walls '#', alleys '.', junctions '+', culs ':' ending in 'x', doors '|' (on
  /// an east-west passage) or '-', 'S' the start, 'G' the end; then '*' on the places of path
  /// tokens, 'g' on goal tokens, and the animal as '^', '>', 'v' or '<' by its heading.
  void render(Canvas& canvas, const Overlay& overlay) const override;
  void* capability(std::string_view name) override { return offer<TrueState>(this, name); }
  void key(std::vector<std::uint8_t>& key) const override;
  void route_names(std::vector<std::string>& names) const override { names.clear(); }
  std::uint32_t route() const override { return kNoRoute; }

  // Not part of the ABI: for tests and the Tolman-Honzik experiment.
  /// Entries into a cul in this trial (the errors of Tolman and Honzik; srse-tmaze(5)).
  std::uint64_t cul_entries() const { return cul_entries_; }
  std::uint64_t steps() const { return steps_; }
  int place() const { return place_; }
  int heading() const { return heading_; }
  const tmaze::Layout& layout() const { return file_.layout; }
  const tmaze::TMazeFile& file() const { return file_; }
  tmaze::Perception perception() const { return perception_; }
  /// Whether `response` moves the animal now (forward, left, right) or is turn-about.
  bool available(std::uint32_t response) const;

 private:
  struct Move {
    int place, heading;
    bool cul_entry;
  };
  Move next(int place, int heading, std::uint32_t response) const;
  bool passable(int place, int dir) const;
  std::uint32_t place_token(int place, int heading) const;
  void build_tokens();

  tmaze::TMazeFile file_;
  tmaze::Perception perception_;
  WorldInfo info_;
  std::vector<std::uint32_t> token_of_state_;  // place * 4 + heading: distinct token or kNone
  std::vector<int> place_of_token_;            // token -> place (distinct; aliased: end only)
  std::vector<bool> has_door_;                 // per place
  int place_ = 0, heading_ = tmaze::kNorth;
  std::uint64_t steps_ = 0, cul_entries_ = 0, seed_ = 0;
};

std::unique_ptr<World> create_tmaze(const WorldConfig& config);

}  // namespace srse
