// srse/world.hpp — the world plugin ABI (srse-plugin(7)).
//
// A world plugin is a shared module that exports exactly these four symbols (the ABI symbols):
//   extern "C" const std::uint32_t srse_world_abi;          (must equal kWorldAbi)
//   extern "C" const char srse_world_toolchain[];          (SRSE_WORLD_TOOLCHAIN, checked next)
//   extern "C" const char srse_world_version[];            (the plugin's version)
//   extern "C" srse::WorldFactory* const srse_create_world;  (the factory)
// Use SRSE_WORLD_PLUGIN(factory, "1.0.0") once in the plugin to define all four, and fill
// WorldInfo::version from srse_world_version, so the version is written once. The host checks
// the ABI number before it touches anything else, then the toolchain fingerprint, loads with
// rtld_now | rtld_local, and keeps the library loaded while any World object from it lives.
// Building with `pkg-config --cflags --libs srse-world` hides every other symbol.
//
// The interface is small and entirely pure virtual: a plugin author implements every function;
// nothing defaults to "not implemented".
//
// ABI 2 (from 1) added legal_responses(): the responses available now, an action mask like
// Gymnasium's or OpenSpiel's legal actions. A world with no notion of availability lists every
// response, and then behaves exactly as an ABI-1 world did. Acting on a response that is in range
// but not available is defined (the world does what it documents; act() does not throw).
//
// ABI 3 (from 2) added the toolchain fingerprint, made srse_world_version required and the
// factory a plain exported pointer (no Boost in this header), and gave World and WorldError
// default visibility. The World interface itself is unchanged.
//
// ABI 4 (from 3) added counters(): named counts of the current trial that the agent does not
// perceive (Gymnasium's `info`), such as the errors (entries into culs) of Tolman and Honzik's
// maze. It is pure virtual like every other function: a world with nothing to count clears the
// vector, one line, and the compiler tells every plugin author that the function exists.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

/// Default visibility for what crosses the plugin boundary: the exported ABI symbols and the
/// types thrown or called through it (World, WorldError), whatever -fvisibility says.
#define SRSE_WORLD_EXPORT __attribute__((visibility("default")))

// The toolchain fingerprint (srse-plugin(7), COMPATIBILITY): the C++ standard library, its ABI
// flag (and libstdc++'s debug mode), and the compiler family and major version, as
// space-separated key=value fields. The host refuses a plugin whose fields other than
// `compiler` differ from its own.
#define SRSE_WORLD_STR2_(x) #x
#define SRSE_WORLD_STR_(x) SRSE_WORLD_STR2_(x)
#if defined(_LIBCPP_VERSION)
#define SRSE_WORLD_STDLIB_ "stdlib=libc++ abi=" SRSE_WORLD_STR_(_LIBCPP_ABI_VERSION)
#elif defined(__GLIBCXX__)
#if defined(_GLIBCXX_DEBUG)  // debug mode: std::vector and friends are other types
#define SRSE_WORLD_DEBUG_ " debug=1"
#else
#define SRSE_WORLD_DEBUG_ " debug=0"
#endif
#define SRSE_WORLD_STDLIB_ \
  "stdlib=libstdc++ cxx11-abi=" SRSE_WORLD_STR_(_GLIBCXX_USE_CXX11_ABI) SRSE_WORLD_DEBUG_
#else
#define SRSE_WORLD_STDLIB_ "stdlib=unknown"
#endif
#if defined(__clang__)
#define SRSE_WORLD_COMPILER_ "compiler=clang-" SRSE_WORLD_STR_(__clang_major__)
#elif defined(__GNUC__)
#define SRSE_WORLD_COMPILER_ "compiler=gcc-" SRSE_WORLD_STR_(__GNUC__)
#else
#define SRSE_WORLD_COMPILER_ "compiler=unknown"
#endif
/// E.g. "stdlib=libstdc++ cxx11-abi=1 debug=0 compiler=gcc-12".
#define SRSE_WORLD_TOOLCHAIN SRSE_WORLD_STDLIB_ " " SRSE_WORLD_COMPILER_

namespace srse {

/// Bumped whenever anything in this header changes layout or meaning, or the exported symbols
/// change (srse-plugin(7), COMPATIBILITY).
inline constexpr std::uint32_t kWorldAbi = 4;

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
class SRSE_WORLD_EXPORT WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A world's mutable state plus its immutable description. Not copyable; one per animat.
class SRSE_WORLD_EXPORT World {
 public:
  virtual ~World() = default;
  virtual const WorldInfo& info() const = 0;
  /// Starts a trial: the robot is placed at the start; `seed` reseeds the world's own stream.
  virtual void reset(std::uint64_t seed) = 0;
  /// The tokens active now, sorted ascending, no duplicates (indices into info().tokens).
  virtual void observe(std::vector<std::uint32_t>& tokens) const = 0;
  /// Performs a response (index into info().responses). Out-of-range responses throw WorldError.
  /// A response in range that legal_responses() does not list must not throw: the world does
  /// what it documents for it (grid-maze: the robot stays where it is).
  virtual void act(std::uint32_t response) = 0;
  /// Replaces the contents of `responses` with the responses available now: ascending, unique,
  /// each < info().responses.size(), and not empty while !done(). A function of the state alone
  /// (the same after load() of a save(), and for two worlds in the same state). A world with no
  /// notion of availability lists every response (0 .. n-1), and then behaves exactly as an
  /// ABI-1 world did. The host's default exploration draws only among these; see srse-plugin(7).
  virtual void legal_responses(std::vector<std::uint32_t>& responses) const = 0;
  /// True once the trial is over (the robot is at the end location).
  virtual bool done() const = 0;
  /// Replaces the contents of `counters` with the world's named counts of the current trial:
  /// measures of the robot's behaviour that the agent does not perceive, such as "errors"
  /// (entries into culs; srse experiment tolman-honzik reads it at the end of every trial).
  /// Names are non-empty, unique and without control characters, and a world always lists the
  /// same names in the same order. Values are a function of the state alone (the same after
  /// load() of a save()); reset(seed) sets them to the start of a trial (for a count, 0). Does
  /// not throw. A world with nothing to count clears the vector.
  virtual void counters(std::vector<std::pair<std::string, std::uint64_t>>& counters) const = 0;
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

/// The plugin's version, defined by SRSE_WORLD_PLUGIN; a plugin fills WorldInfo::version from it
/// (the host refuses a world whose WorldInfo::version differs). Declared here so that code
/// above the macro can use it; the host itself never refers to it.
extern "C" SRSE_WORLD_EXPORT const char srse_world_version[];

/// Defines the ABI symbols of a plugin. `factory` is a function with the signature
/// srse::WorldFactory at namespace scope; `version` a string literal, the plugin's version, which
/// `srse worlds` shows without creating a world, of at most 64 characters (the loader reads no
/// more). Use it once, at global scope.
#define SRSE_WORLD_PLUGIN(factory, version)                                                   \
  static_assert(sizeof(version) <= 65,                                                    \
                "SRSE_WORLD_PLUGIN: the version is at most 64 characters (srse-plugin(7))"); \
  extern "C" SRSE_WORLD_EXPORT const std::uint32_t srse_world_abi = ::srse::kWorldAbi;    \
  extern "C" SRSE_WORLD_EXPORT const char srse_world_toolchain[] = SRSE_WORLD_TOOLCHAIN;  \
  extern "C" SRSE_WORLD_EXPORT const char srse_world_version[] = version;                 \
  extern "C" SRSE_WORLD_EXPORT ::srse::WorldFactory* const srse_create_world = &(factory);
