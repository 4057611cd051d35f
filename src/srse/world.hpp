// srse/world.hpp — the world plugin ABI (srse-plugin(7)).
//
// A world plugin is a shared module that exports these symbols (the ABI symbols):
//   extern "C" const std::uint32_t srse_world_abi;          (kWorldAbi when it was built)
//   extern "C" const char srse_world_toolchain[];          (SRSE_WORLD_TOOLCHAIN, checked next)
//   extern "C" const char srse_world_version[];            (the plugin's version)
//   extern "C" srse::WorldFactory* const srse_create_world;  (the factory)
// and, optionally, the parameters it declares (SRSE_WORLD_PARAMETERS, <srse/params.hpp>).
// Use SRSE_WORLD_PLUGIN(factory, "1.0.0") once in the plugin to define the four, and fill
// WorldInfo::version from srse_world_version, so the version is written once. The host checks
// the ABI number before it touches anything else, then the toolchain fingerprint, loads with
// rtld_now | rtld_local, and keeps the library loaded while any World object from it lives.
// Building with `pkg-config --cflags --libs srse-world` hides every other symbol.
//
// Compatibility (srse-plugin(7), COMPATIBILITY): a plugin built for any ABI from 1 on loads, and
// its source builds unchanged against this header. The core of World, the nine functions of
// ABI 1, is pure virtual and frozen. Everything added since is optional: legal_responses()
// (ABI 2), counters() (ABI 4), geometry() and poses() (ABI 5) are virtual functions with the
// host's default, in the places of the vtable their ABI gave them; and from ABI 6 on, every new
// capability is a separately named and versioned interface that a world offers through
// capability() (CAPABILITIES below), so World itself never changes again. The host calls a
// plugin of an earlier ABI through an adapter that knows that ABI's vtable.
//
// History. ABI 2 added legal_responses() (between act and done); ABI 3 the toolchain fingerprint,
// the factory as a plain pointer (no Boost in this header), default visibility of World and
// WorldError; ABI 4 counters() (after done); ABI 5 geometry() and poses() (after render) and
// Overlay's view window; ABI 6 made those four non-pure and appended capability().
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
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

/// The ABI this header declares. It was bumped whenever World's virtual functions, a type's
/// layout or an ABI symbol changed (1 to 6); from ABI 6 on, World and the types below are frozen
/// and new capabilities do not bump it (srse-plugin(7), COMPATIBILITY).
inline constexpr std::uint32_t kWorldAbi = 6;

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
  /// The window of the canvas the viewer shows when it shows only a part of the drawing (ABI 5):
  /// its top-left cell and size; view_w == 0 when the whole drawing is shown or nothing is known.
  /// A world may keep a small panel of its own (sensor readings) inside it. The map itself must
  /// not depend on it: the host finds the window from a drawing made without it.
  int view_x = 0, view_y = 0, view_w = 0, view_h = 0;
};

/// Where a robot that moves in the plane is (ABI 5). Metres in the world frame: x east, y north,
/// from the south-west corner of the map; heading in radians, 0 east, counter-clockwise.
struct Pose {
  double t = 0;        ///< simulated seconds since the trial's reset()
  double x = 0, y = 0;
  double heading = 0;
};

/// An obstacle: an axis-aligned rectangle, metres, x0 < x1 and y0 < y1.
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// A world's map in metres (ABI 5). Immutable for the life of the world object. A world without
/// metric geometry leaves it as constructed: extent 0, radius 0, no walls.
struct Geometry {
  double width = 0, height = 0;  ///< the map's extent: every wall and pose lies in [0,w]x[0,h]
  double robot_radius = 0;       ///< the robot is a disc of this radius
  std::vector<Box> walls;
};

/// Thrown by plugins for bad world files, parameters or saved state. what() is one line.
class SRSE_WORLD_EXPORT WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A world's mutable state plus its immutable description. Not copyable; one per animat.
///
/// The nine pure virtual functions are ABI 1's, the frozen core every world implements. The
/// other virtual functions are optional: each has the host's default, which is exactly what a
/// world of an ABI without it did. The order of the virtual functions is the vtable of ABI 5 and
/// 6 and never changes: nothing is inserted, removed or reordered, and nothing is appended
/// either — a new capability is an interface offered through capability().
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
  /// Optional (ABI 2): replaces the contents of `responses` with the responses available now:
  /// ascending, unique, each < info().responses.size(), and not empty while !done(). A function
  /// of the state alone (the same after load() of a save(), and for two worlds in the same
  /// state). The default, a world with no notion of availability, lists every response
  /// (0 .. n-1). The host's default exploration draws only among these; see srse-plugin(7).
  virtual void legal_responses(std::vector<std::uint32_t>& responses) const {
    responses.clear();
    const auto n = static_cast<std::uint32_t>(info().responses.size());
    for (std::uint32_t r = 0; r < n; ++r) responses.push_back(r);
  }
  /// True once the trial is over (the robot is at the end location).
  virtual bool done() const = 0;
  /// Optional (ABI 4): replaces the contents of `counters` with the world's named counts of the
  /// current trial: measures of the robot's behaviour that the agent does not perceive, such as
  /// "errors" (entries into culs; srse experiment tolman-honzik reads it at the end of every
  /// trial). Names are non-empty, unique and without control characters, and a world always
  /// lists the same names in the same order. Values are a function of the state alone (the same
  /// after load() of a save()); reset(seed) sets them to the start of a trial (for a count, 0).
  /// Does not throw. The default, a world with nothing to count, clears the vector.
  virtual void counters(std::vector<std::pair<std::string, std::uint64_t>>& counters) const {
    counters.clear();
  }
  /// The full mutable state as bytes, and back. load() throws WorldError on bad bytes and then
  /// leaves the state unchanged.
  virtual std::vector<std::uint8_t> save() const = 0;
  virtual void load(const std::vector<std::uint8_t>& bytes) = 0;
  /// FNV-1a 64 (srse::StateHasher) over the canonical mutable state.
  virtual std::uint64_t state_hash() const = 0;
  /// Draws the world, the robot and the overlay into the canvas (the viewer's map panel).
  virtual void render(Canvas& canvas, const Overlay& overlay) const = 0;
  /// Optional (ABI 5): replaces `geometry` with the world's map in metres. The same on every
  /// call. Does not throw. The default, a world without metric geometry, assigns Geometry{}.
  virtual void geometry(Geometry& geometry) const { geometry = Geometry{}; }
  /// Optional (ABI 5): replaces the contents of `poses` with where the robot was since the last
  /// reset(), act() or load(): after reset() or load(), the one pose it is at; after act(), one
  /// pose per integration tick of that response, oldest first, the last where it stopped. t
  /// never decreases within a trial, and every pose lies in the geometry's extent. Does not
  /// throw. The default, a world without metric geometry, clears the vector.
  virtual void poses(std::vector<Pose>& poses) const { poses.clear(); }
  /// Optional (ABI 6): the capability interface named `name` (a capability's kName, e.g.
  /// TrueState::kName) if this world offers it, else nullptr; see CAPABILITIES below. A query:
  /// it changes nothing, and gives the same answer for the life of the object. Implement it
  /// with srse::offer. The default offers nothing.
  virtual void* capability(std::string_view name) {
    (void)name;
    return nullptr;
  }
};

// ---- Capabilities (srse-plugin(7), CAPABILITIES) -------------------------------------------
//
// A capability is an interface a world may offer beside World: an abstract class with a
// static constexpr std::string_view kName that carries its version ("srse.true-state/1"), whose
// virtual functions never change once released. A new version of a capability is a new
// interface with a new name; a world may offer the old beside it. A world that does not offer
// one gets the host's documented default for it. The world derives from the interface and
// answers capability() with srse::offer:
//
//   class Maze final : public srse::World, public srse::TrueState {
//     void* capability(std::string_view name) override { return srse::offer<srse::TrueState>(this, name); }
//     ...
//   };
//
// The host asks with srse::find_capability<srse::TrueState>(world), nullptr when absent.

/// The capability `name` of `world` if it is one of `Capabilities`, each of which `world`
/// derives from; nullptr otherwise.
template <class... Capabilities, class Self>
void* offer(Self* world, std::string_view name) {
  void* found = nullptr;
  (void)((name == Capabilities::kName && (found = static_cast<Capabilities*>(world)) != nullptr) || ...);
  return found;
}

/// The capability C of a world (C::kName), or nullptr if the world does not offer it.
template <class C>
C* find_capability(World& world) {
  return static_cast<C*>(world.capability(C::kName));
}
template <class C>
const C* find_capability(const World& world) {
  return static_cast<const C*>(const_cast<World&>(world).capability(C::kName));  // a query
}

/// The true state (capability "srse.true-state/1"): what the world's state is, for analysis
/// only — the agent never sees it. Experiments search the shortest route through the world's
/// states by it, and count which route an animat took, on worlds whose perception is aliased
/// (several states, one observation); a host may enumerate the world's states from the start
/// with save(), load(), act() and key() (srse-plugin(7), TRUE STATE). Every function is a
/// function of the state alone (the same after load() of a save(), and for two worlds in the
/// same state), const, and does not throw.
class SRSE_WORLD_EXPORT TrueState {
 public:
  static constexpr std::string_view kName = "srse.true-state/1";
  /// Replaces the contents of `key` with the key of the state: two states with equal keys give
  /// the same observation, mask, done() and route(), and a response takes both to states with
  /// equal keys. The key leaves out counts that decide none of that (steps, errors, time). A
  /// world that draws from its random stream leaves the stream out too: a response then takes
  /// two states of one key to states whose keys are drawn alike; a world whose observation is
  /// itself a draw (sensor noise) cannot meet the contract and does not offer the capability.
  /// Not empty.
  virtual void key(std::vector<std::uint8_t>& key) const = 0;
  /// Replaces the contents of `names` with the names of the routes of the world (the labels of
  /// its world file), in a fixed order, the same in every state; empty for a world without
  /// routes. Names are non-empty, unique and without control characters.
  virtual void route_names(std::vector<std::string>& names) const = 0;
  /// The route the state lies on: an index into route_names(), or kNoRoute (0xffffffff) where
  /// it lies on none (the start, a shared alley, the end).
  virtual std::uint32_t route() const = 0;
  static constexpr std::uint32_t kNoRoute = 0xffffffffu;

 protected:
  ~TrueState() = default;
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
