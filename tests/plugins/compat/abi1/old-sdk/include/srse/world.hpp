// srse/world.hpp — the world plugin ABI (srse-plugin(7)).
//
// A world plugin is a shared module that exports
//   extern "C" const std::uint32_t srse_world_abi;        (must equal kWorldAbi)
//   extern "C" const char srse_world_version[];          (optional: the plugin's version)
//   a BOOST_DLL_ALIAS named srse_create_world            (a WorldFactory)
// Use SRSE_WORLD_PLUGIN(factory, "1.0.0") once in the plugin to define all three. The host checks the ABI
// number before it touches anything else, loads with rtld_now | rtld_local, and keeps the library
// loaded while any World object from it lives.
//
// The interface is small and entirely pure virtual: a plugin author implements every function;
// nothing defaults to "not implemented".
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <boost/dll/alias.hpp>

namespace srse {

/// Bumped whenever anything in this header changes layout or meaning.
inline constexpr std::uint32_t kWorldAbi = 1;

struct ResponseInfo {
  std::string name;   ///< e.g. "N"
  double cost = 1.0;  ///< response_cost(r1) of eqn 4; must be > 0
};

/// What a world is. Immutable for the life of the world object.
struct WorldInfo {
  std::string name;                     ///< plugin name, e.g. "grid-maze"
  std::string version;                  ///< plugin version, e.g. "1.0.0"
  std::string world_name;               ///< the world file's own name (e.g. "latent-33")
  std::vector<std::string> tokens;      ///< every token the world can report; index = world token
  std::vector<ResponseInfo> responses;  ///< index = ResponseId
  std::uint32_t end_token = 0;          ///< the end location's token (index into tokens)
};

/// How to make a world: its file, key=value parameters, and the seed of its own pcg32 stream.
struct WorldConfig {
  std::string world_file;
  std::vector<std::pair<std::string, std::string>> params;
  std::uint64_t seed = 0;
};

/// A cell of the character canvas worlds render into. `style` lets the viewer colour cells.
enum class CellStyle : std::uint8_t { kPlain, kWall, kOpen, kRobot, kEnd, kGoal, kPath, kText };

struct Cell {
  char ch = ' ';
  CellStyle style = CellStyle::kPlain;
};

class Canvas {
 public:
  Canvas(int width, int height)
      : width_(width < 0 ? 0 : width), height_(height < 0 ? 0 : height),
        cells_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)) {}
  int width() const { return width_; }
  int height() const { return height_; }
  /// Out-of-range writes are ignored: a world never has to clip.
  void put(int x, int y, char ch, CellStyle style) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    cells_[static_cast<std::size_t>(y) * width_ + x] = Cell{ch, style};
  }
  const Cell& at(int x, int y) const { return cells_[static_cast<std::size_t>(y) * width_ + x]; }
  /// Row y as plain text (for screen dumps and tests).
  std::string row_text(int y) const {
    std::string s;
    for (int x = 0; x < width_; ++x) s += at(x, y).ch;
    return s;
  }

 private:
  int width_, height_;
  std::vector<Cell> cells_;
};

/// What the host asks the world to draw over itself.
struct Overlay {
  std::vector<std::uint32_t> goal_tokens;  ///< tokens of the current top goal
  std::vector<std::uint32_t> path_tokens;  ///< tokens along the valenced path, robot first
};

/// Thrown by plugins for bad world files, parameters or saved state. what() is one line.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A world's mutable state plus its immutable description. Not copyable; one per animat.
class World {
 public:
  virtual ~World() = default;
  virtual const WorldInfo& info() const = 0;
  /// Starts a trial: the robot is placed at the start; `seed` reseeds the world's own stream.
  virtual void reset(std::uint64_t seed) = 0;
  /// The tokens active now, sorted ascending, no duplicates (indices into info().tokens).
  virtual void observe(std::vector<std::uint32_t>& tokens) const = 0;
  /// Performs a response (index into info().responses). Out-of-range responses throw WorldError.
  virtual void act(std::uint32_t response) = 0;
  /// True once the trial is over (the robot is at the end location).
  virtual bool done() const = 0;
  /// The full mutable state as bytes, and back. load() throws WorldError on bad bytes and then
  /// leaves the state unchanged.
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void load(const std::vector<std::uint8_t>& bytes) = 0;
  /// FNV-1a 64 (srse::StateHasher) over the canonical mutable state.
  virtual std::uint64_t state_hash() const = 0;
  /// Draws the world, the robot and the overlay into the canvas (the viewer's map panel).
  virtual void render(Canvas& canvas, const Overlay& overlay) const = 0;
};

using WorldFactory = std::unique_ptr<World>(const WorldConfig&);

}  // namespace srse

/// Defines the exported symbols of a plugin. `factory` is a function with the signature
/// srse::WorldFactory at namespace scope; `version` a string literal, the plugin's version (the
/// same as WorldInfo::version), which `srse worlds` shows without creating a world.
#define SRSE_WORLD_PLUGIN(factory, version)                                                \
  extern "C" BOOST_SYMBOL_EXPORT const std::uint32_t srse_world_abi = ::srse::kWorldAbi; \
  extern "C" BOOST_SYMBOL_EXPORT const char srse_world_version[] = version;              \
  BOOST_DLL_ALIAS(factory, srse_create_world)
