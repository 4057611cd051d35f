// check/conformance.cpp — the properties of the conformance suite (conformance.hpp). Each is a
// function that throws Failed with the reason when the property does not hold; every call into
// the plugin goes through a Probe, which turns whatever the plugin throws into a Failed naming
// the call.
#include "check/conformance.hpp"

#include <algorithm>
#include <barrier>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include "run/world_calls.hpp"
#include "srse/params.hpp"
#include "srse/rng.hpp"
#include "srse/types.hpp"
#include "srse/world.hpp"

namespace srse::check {

namespace {

using Ids = std::vector<std::uint32_t>;
using Bytes = std::vector<std::uint8_t>;
using Counters = std::vector<std::pair<std::string, std::uint64_t>>;

/// The property does not hold; what() is the reason.
struct Failed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The first line of a message, so that every reason stays one line.
std::string one_line(std::string_view s) {
  const auto eol = s.find_first_of("\r\n");
  return std::string(s.substr(0, eol));
}

std::string list(const Ids& ids) {
  std::string s = "{";
  for (std::size_t i = 0; i < ids.size() && i < 8; ++i) s += (i ? "," : "") + std::to_string(ids[i]);
  return s + (ids.size() > 8 ? ",...}" : "}");
}

// What observe() and legal_responses() are handed: they must replace it, not append to it.
constexpr std::uint32_t kSentinel = 0xfffffffeu;

// What counters() is handed: it must replace it, not append to it.
const std::pair<std::string, std::uint64_t> kCounterSentinel{"\x01sentinel", 0xfffffffeu};

// What poses() is handed: it must replace it, not append to it.
constexpr Pose kPoseSentinel{-1, -1, -1, -1};

// A world with every call guarded: anything it throws becomes Failed("call threw: what").
class Probe {
 public:
  explicit Probe(std::shared_ptr<World> world) : world_(std::move(world)) {
    info_ = guard("info()", [&] { return world_->info(); });
    truth_ = guard("capability()", [&] { return find_capability<TrueState>(*world_); });
  }
  /// The info() the world had when it was made.
  const WorldInfo& info() const { return info_; }
  std::uint32_t responses() const { return static_cast<std::uint32_t>(info_.responses.size()); }
  World& raw() const { return *world_; }

  void reset(std::uint64_t seed) { guard("reset(" + std::to_string(seed) + ")", [&] { world_->reset(seed); }); }
  void act(std::uint32_t r) { guard("act(" + std::to_string(r) + ")", [&] { world_->act(r); }); }
  bool done() const { return guard("done()", [&] { return world_->done(); }); }
  Ids observe() const {
    Ids ids{kSentinel};
    guard("observe()", [&] { world_->observe(ids); });
    return ids;
  }
  Ids legal() const {
    Ids ids{kSentinel};
    guard("legal_responses()", [&] { world_->legal_responses(ids); });
    return ids;
  }
  Counters counters() const {
    Counters c{kCounterSentinel};
    guard("counters()", [&] { world_->counters(c); });
    return c;
  }
  Bytes save() const { return guard("save()", [&] { return world_->save(); }); }
  void load(const Bytes& b) { guard("load()", [&] { world_->load(b); }); }
  std::uint64_t hash() const { return guard("state_hash()", [&] { return world_->state_hash(); }); }
  void render(Canvas& c, const Overlay& o) const { guard("render()", [&] { world_->render(c, o); }); }
  /// geometry() into `g` as handed in (which it must replace).
  Geometry geometry(Geometry g = {}) const {
    guard("geometry()", [&] { world_->geometry(g); });
    return g;
  }
  std::vector<Pose> poses() const {
    std::vector<Pose> p{kPoseSentinel};
    guard("poses()", [&] { world_->poses(p); });
    return p;
  }
  WorldInfo info_now() const { return guard("info()", [&] { return world_->info(); }); }
  /// Whether the world offers the true state (srse::TrueState).
  bool has_truth() const { return truth_ != nullptr; }
  /// TrueState::key() into `k` as handed in (which it must replace), or nothing when the world
  /// does not offer it.
  Bytes key(Bytes k = {}) const {
    if (truth_ == nullptr) return {};
    guard("key()", [&] { truth_->key(k); });
    return k;
  }
  std::uint32_t route() const {
    return truth_ == nullptr ? TrueState::kNoRoute : guard("route()", [&] { return truth_->route(); });
  }
  std::vector<std::string> route_names() const {
    std::vector<std::string> names{"\x01sentinel"};
    if (truth_ == nullptr) return {};
    guard("route_names()", [&] { truth_->route_names(names); });
    return names;
  }

  template <class F>
  static auto guard(const std::string& call, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const Failed&) {
      throw;
    } catch (const std::exception& e) {
      throw Failed(call + " threw: " + one_line(e.what()));
    } catch (...) {
      throw Failed(call + " threw an unknown exception");
    }
  }

 private:
  std::shared_ptr<World> world_;
  WorldInfo info_;
  const TrueState* truth_ = nullptr;
};

// What a world shows after a call: compared between worlds that must be in the same state.
// The true state's key and route are part of it when the world offers them.
struct Snapshot {
  std::uint64_t hash = 0;
  Ids observation, mask;
  bool done = false;
  Bytes key;
  std::uint32_t route = TrueState::kNoRoute;
  bool operator==(const Snapshot&) const = default;
};

Snapshot snapshot(const Probe& w) { return {w.hash(), w.observe(), w.legal(), w.done(), w.key(), w.route()}; }

// "{0a,ff,...}" (at most 12 bytes), for a reason line.
std::string hex(const Bytes& b) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s = "{";
  for (std::size_t i = 0; i < b.size() && i < 12; ++i) s += std::string(i ? "," : "") + kHex[b[i] >> 4] + kHex[b[i] & 15];
  return s + (b.size() > 12 ? ",...}" : "}");
}

// Why two snapshots differ, for a reason line.
std::string difference(const Snapshot& got, const Snapshot& want) {
  if (got.hash != want.hash) return "state_hash " + std::to_string(got.hash) + ", not " + std::to_string(want.hash);
  if (got.observation != want.observation)
    return "observation " + list(got.observation) + ", not " + list(want.observation);
  if (got.mask != want.mask) return "legal_responses " + list(got.mask) + ", not " + list(want.mask);
  if (got.key != want.key) return "the true state's key " + hex(got.key) + ", not " + hex(want.key);
  if (got.route != want.route)
    return "the true state's route " + std::to_string(got.route) + ", not " + std::to_string(want.route);
  return std::string("done() ") + (got.done ? "true" : "false") + ", not " + (want.done ? "true" : "false");
}

// `steps` random responses (stopping at done()), a snapshot after each.
std::vector<Snapshot> continuation(Probe& w, Rng rng, int steps) {
  std::vector<Snapshot> out;
  for (int i = 0; i < steps && !w.done(); ++i) {
    w.act(uniform_below(rng, w.responses()));
    out.push_back(snapshot(w));
  }
  return out;
}

// Throws Failed("<what>: after step k, <difference>") unless the two continuations agree.
void same_continuation(const std::vector<Snapshot>& got, const std::vector<Snapshot>& want,
                       const std::string& what, const std::string& unit = "random responses") {
  for (std::size_t i = 0; i < std::min(got.size(), want.size()); ++i)
    if (got[i] != want[i])
      throw Failed(what + ": after " + std::to_string(i + 1) + " " + unit + ", " + difference(got[i], want[i]));
  if (got.size() != want.size())
    throw Failed(what + ": the trial ends after " + std::to_string(got.size()) + " " + unit + ", not " +
                 std::to_string(want.size()));
}

void same_state(const Snapshot& got, const Snapshot& want, const std::string& what) {
  if (got != want) throw Failed(what + ": " + difference(got, want));
}

// Sorted, unique, below `count`: what observe() and legal_responses() both promise. Returns
// why not, or "".
std::string id_set_problem(const Ids& ids, std::size_t count, const char* noun) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == kSentinel && count <= kSentinel) return "did not replace the vector's contents (it appended to it)";
    if (ids[i] >= count)
      return "listed " + std::string(noun) + " " + std::to_string(ids[i]) + ", but the world declares " +
             std::to_string(count);
    if (i > 0 && ids[i] <= ids[i - 1])
      return "listed " + std::string(noun) + "s " + std::to_string(ids[i - 1]) + " and " + std::to_string(ids[i]) +
             " out of order or twice";
  }
  return "";
}

// "{name=value,...}" (at most 8), for a reason line.
std::string list(const Counters& c) {
  std::string s = "{";
  for (std::size_t i = 0; i < c.size() && i < 8; ++i)
    s += (i ? "," : "") + c[i].first + "=" + std::to_string(c[i].second);
  return s + (c.size() > 8 ? ",...}" : "}");
}

// The names of counters() are non-empty, without control characters, unique, and replace what
// the vector held. Returns why not, or "".
std::string counter_problem(const Counters& c) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::string& name = c[i].first;
    if (c[i] == kCounterSentinel) return "did not replace the vector's contents (it appended to it)";
    if (name.empty()) return "listed a counter with an empty name";
    for (const char ch : name)
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) return "listed a counter name with a control character";
    for (std::size_t j = 0; j < i; ++j)
      if (c[j].first == name) return "listed counter '" + name + "' twice";
  }
  return "";
}

// Throws Failed unless `f` throws a WorldError: "<what> did not throw", or "<what> threw an
// exception that is not a WorldError: ...".
template <class F>
void expect_world_error(const std::string& what, F&& f) {
  try {
    f();
  } catch (const WorldError&) {
    return;
  } catch (const std::exception& e) {
    throw Failed(what + " threw an exception that is not a WorldError: " + one_line(e.what()));
  } catch (...) {
    throw Failed(what + " threw something that is not a WorldError");
  }
  throw Failed(what + " did not throw");
}

// The context a property runs in: the plugin, how to make a world, the seed.
struct Context {
  const Plugin& plugin;
  const Target& target;
  /// The properties that failed before this one in the same run (for "declared choices").
  const std::vector<std::string>* failed = nullptr;

  WorldConfig config(std::vector<std::pair<std::string, std::string>> params) const {
    WorldConfig c;
    c.world_file = target.world_file;
    c.params = std::move(params);
    c.seed = target.seed;
    return c;
  }
  Probe make() const {
    return Probe(Probe::guard("the factory", [&] { return plugin.create(config(target.params)); }));
  }
  /// An independent seed for the property's `k`-th random stream.
  std::uint64_t seed(std::uint64_t k) const { return mix_seed(target.seed, k); }
};

// The random walk the state-wise properties share: `episodes` trials, each after
// reset(seed(1000 + e)), of up to `steps` uniformly random responses; visit(world, episode)
// after the reset and after every response.
template <class Visit>
void walk(const Context& cx, Probe& w, int episodes, int steps, Visit visit) {
  Rng rng(cx.seed(17), 1);
  for (int e = 0; e < episodes; ++e) {
    w.reset(cx.seed(1000 + e));
    visit(w, e);
    for (int s = 0; s < steps && !w.done(); ++s) {
      w.act(uniform_below(rng, w.responses()));
      visit(w, e);
    }
  }
}

constexpr int kEpisodes = 20, kSteps = 2000;

// ---- the properties ---------------------------------------------------------------------

std::string info_stable(const Context& cx) {
  Probe w = cx.make();
  const WorldInfo& info = w.info();
  if (info.name != cx.plugin.name())
    throw Failed("info().name is '" + info.name + "', the plugin file says '" + cx.plugin.name() + "'");
  if (info.version != cx.plugin.version())
    throw Failed("info().version is '" + info.version + "', the plugin exports '" + cx.plugin.version() + "'");
  if (info.tokens.empty()) throw Failed("info().tokens is empty");
  if (info.responses.empty()) throw Failed("info().responses is empty");
  auto same = [&](const WorldInfo& now, const std::string& when) {
    auto differs = [&](const std::string& what) { throw Failed("info()." + what + " changed " + when); };
    if (now.name != info.name) differs("name");
    if (now.version != info.version) differs("version");
    if (now.world_name != info.world_name) differs("world_name");
    if (now.tokens != info.tokens) differs("tokens");
    if (now.end_token != info.end_token) differs("end_token");
    if (now.responses.size() != info.responses.size()) differs("responses");
    for (std::size_t i = 0; i < info.responses.size(); ++i)
      if (now.responses[i].name != info.responses[i].name ||
          std::memcmp(&now.responses[i].cost, &info.responses[i].cost, sizeof(double)) != 0)
        differs("responses");
  };
  const Bytes start = w.save();
  Rng rng(cx.seed(1), 1);
  for (int e = 0; e < 5; ++e) {
    w.reset(cx.seed(100 + e));
    same(w.info_now(), "after reset()");
    for (int s = 0; s < 100 && !w.done(); ++s) {
      w.act(uniform_below(rng, w.responses()));
      same(w.info_now(), "after act()");
    }
    Canvas c(80, 24);
    w.render(c, {});
    same(w.info_now(), "after render()");
  }
  w.load(start);
  same(w.info_now(), "after load()");
  same(cx.make().info(), "between two worlds made alike");
  return "name " + info.name + ", version " + info.version + ", " + std::to_string(info.tokens.size()) +
         " tokens, " + std::to_string(info.responses.size()) +
         " responses; the same after reset, act, render and load, and in another world";
}

// The host's own rule (check_world_info, which refuses such a world for a run), so that the
// check and the host can never disagree.
std::string token_names_unique(const Context& cx) {
  const Probe w = cx.make();
  try {
    check_world_info(w.raw(), w.info().name);
  } catch (const PluginError& e) {
    throw Failed(std::string(e.what()) + " (srse refuses such a world)");
  }
  return std::to_string(w.info().tokens.size()) + " distinct names";
}

std::string end_token_in_range(const Context& cx) {
  const Probe w = cx.make();
  const auto& info = w.info();
  if (info.end_token >= info.tokens.size())
    throw Failed("end_token is " + std::to_string(info.end_token) + ", but the world declares " +
                 std::to_string(info.tokens.size()) + " tokens");
  return "token " + std::to_string(info.end_token) + " '" + info.tokens[info.end_token] + "'";
}

std::string costs_positive(const Context& cx) {
  const Probe w = cx.make();
  const auto& rs = w.info().responses;
  double low = 0, high = 0;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const double c = rs[i].cost;
    if (!(std::isfinite(c) && c > 0)) {
      char cost[32];
      std::snprintf(cost, sizeof cost, "%g", c);
      throw Failed("response " + std::to_string(i) + " '" + rs[i].name + "' costs " + cost +
                   " (each cost must be finite and > 0)");
    }
    low = i == 0 ? c : std::min(low, c);
    high = i == 0 ? c : std::max(high, c);
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%zu responses, costs %g to %g", rs.size(), low, high);
  return buf;
}

std::string parameters_passed_through(const Context& cx) {
  const std::string key = "srse-check-no-such-parameter";
  auto refused = [&](std::vector<std::pair<std::string, std::string>> params, const std::string& when) {
    std::string why;
    try {
      (void)cx.plugin.create(cx.config(std::move(params)));
    } catch (const std::exception& e) {
      why = e.what();
    } catch (...) {
      why = "?";
    }
    if (why.empty()) throw Failed("a world was made with the unknown parameter '" + key + "=1'" + when);
    if (why.find(key) == std::string::npos)
      throw Failed("the unknown parameter '" + key + "'" + when + " was refused with '" + one_line(why) +
                   "', which does not name it");
  };
  refused({{key, "1"}}, "");
  if (!cx.target.params.empty()) {
    auto after = cx.target.params;
    after.emplace_back(key, "1");
    refused(after, " after the given ones");
    auto before = cx.target.params;
    before.insert(before.begin(), {key, "1"});
    refused(before, " before the given ones");
    // A known key given twice is refused too, naming it: which of the two would win is a guess.
    auto twice = cx.target.params;
    twice.push_back(cx.target.params.front());
    const std::string& known = cx.target.params.front().first;
    std::string why;
    try {
      (void)cx.plugin.create(cx.config(twice));
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (why.empty()) throw Failed("a world was made with '" + known + "' given twice");
    if (why.find(known) == std::string::npos)
      throw Failed("'" + known + "' given twice was refused with '" + one_line(why) +
                   "', which does not name it");
  }
  (void)cx.make();  // the given ones are accepted (Checker made one already, so this holds)
  return "an unknown key is refused, naming it" +
         std::string(cx.target.params.empty() ? "" : ", alone and among the " +
                                                          std::to_string(cx.target.params.size()) +
                                                          " given; the given ones are accepted, "
                                                          "a given one twice is refused");
}

std::string observe_valid(const Context& cx) {
  Probe w = cx.make();
  std::size_t n = 0;
  walk(cx, w, kEpisodes, kSteps, [&](Probe& p, int) {
    const Ids obs = p.observe();
    if (auto why = id_set_problem(obs, p.info().tokens.size(), "token"); !why.empty())
      throw Failed("observe() " + why);
    if (p.observe() != obs) throw Failed("two observe() calls in a row gave " + list(obs) + " and then another set");
    ++n;
  });
  return std::to_string(n) + " observations in " + std::to_string(kEpisodes) + " random trials";
}

std::string end_observed_when_done(const Context& cx) {
  Probe w = cx.make();
  std::size_t dones = 0;
  walk(cx, w, kEpisodes, kSteps, [&](Probe& p, int) {
    if (!p.done()) return;
    const Ids obs = p.observe();
    if (std::find(obs.begin(), obs.end(), p.info().end_token) == obs.end())
      throw Failed("done() is true but the observation " + list(obs) + " lacks end_token " +
                   std::to_string(p.info().end_token));
    ++dones;
  });
  if (dones == 0)
    return "done() never became true in " + std::to_string(kEpisodes) + " trials of up to " +
           std::to_string(kSteps) + " random responses (nothing to check)";
  return "done() true " + std::to_string(dones) + " times, each with the end token observed";
}

// At every 97th of a walk's states (`n` counts them), the same in another world in the same
// state: `twin`, loaded with `p`'s save(), must give `ask(twin) == got`, else Failed("<what> X in
// one world and Y in another loaded with its save()"). Returns whether it compared.
template <class T, class Ask>
bool twin_agrees(std::size_t n, const Probe& p, Probe& twin, const T& got, Ask ask, const std::string& what) {
  if (n % 97 != 0) return false;
  twin.load(p.save());
  if (const T other = ask(twin); other != got)
    throw Failed(what + " " + list(got) + " in one world and " + list(other) + " in another loaded with its save()");
  return true;
}

std::string mask_consistent(const Context& cx) {
  Probe w = cx.make();
  Probe twin = cx.make();
  const std::size_t count = w.info().responses.size();
  std::size_t masks = 0, unavailable = 0, compared = 0;
  auto check = [&](const Probe& p, const std::string& when) {
    const Ids mask = p.legal();
    if (auto why = id_set_problem(mask, count, "response"); !why.empty())
      throw Failed("legal_responses() " + why + when);
    if (mask.empty() && !p.done()) throw Failed("legal_responses() listed nothing, but done() is false" + when);
    if (p.legal() != mask) throw Failed("two legal_responses() calls in a row differ" + when);
    ++masks;
    return mask;
  };
  walk(cx, w, kEpisodes, kSteps, [&](Probe& p, int episode) {
    const Ids mask = check(p, "");
    compared += twin_agrees(masks, p, twin, mask, [](const Probe& t) { return t.legal(); }, "legal_responses() is");
    if (episode >= 3 || p.done()) return;
    // Acting on what the mask leaves out is defined: no throw, a valid observation and mask.
    const Bytes saved = p.save();
    for (std::uint32_t r = 0; r < count; ++r) {
      if (std::binary_search(mask.begin(), mask.end(), r)) continue;
      const std::string when = " after act(" + std::to_string(r) + ") on an unavailable response";
      p.act(r);
      if (auto why = id_set_problem(p.observe(), p.info().tokens.size(), "token"); !why.empty())
        throw Failed("observe() " + why + when);
      check(p, when);
      p.load(saved);
      ++unavailable;
    }
  });
  return std::to_string(masks) + " masks, " + std::to_string(unavailable) + " unavailable responses acted on, " +
         std::to_string(compared) + " compared with a loaded twin";
}

std::string counters_consistent(const Context& cx) {
  Probe w = cx.make();
  Probe twin = cx.make();
  std::optional<std::vector<std::string>> first;  // the names at the first reset
  auto names = [](const Counters& c) {
    std::vector<std::string> out;
    for (const auto& [name, value] : c) out.push_back(name);
    return out;
  };
  std::size_t states = 0, compared = 0;
  walk(cx, w, kEpisodes, kSteps, [&](Probe& p, int) {
    const Counters c = p.counters();
    if (auto why = counter_problem(c); !why.empty()) throw Failed("counters() " + why);
    if (p.counters() != c) throw Failed("two counters() calls in a row differ");
    if (!first) first = names(c);
    if (names(c) != *first)
      throw Failed("counters() lists " + list(c) + " after " + std::to_string(states) +
                   " calls, other names than at the first reset (a world lists the same names in every state)");
    compared += twin_agrees(states, p, twin, c, [](const Probe& t) { return t.counters(); }, "counters() are");
    ++states;
  });
  for (int k = 0; k < 3; ++k) {  // reset(seed) sets them whatever came before
    const std::uint64_t seed = cx.seed(800 + k);
    w.reset(seed);
    Probe fresh = cx.make();
    fresh.reset(seed);
    if (w.counters() != fresh.counters())
      throw Failed("after reset(" + std::to_string(seed) + ") counters() are " + list(w.counters()) +
                   " in a used world and " + list(fresh.counters()) + " in a new one");
  }
  const std::string what = first->empty() ? "no counters" : std::to_string(first->size()) + " counter(s) " +
                                                                 list(w.counters());
  return what + " at " + std::to_string(states) + " states, " + std::to_string(compared) +
         " compared with a loaded twin, 3 resets like a new world's";
}

// Exact equality (every number is finite once checked): what "the same" means for ABI 5's types.
bool same(const Pose& a, const Pose& b) { return a.t == b.t && a.x == b.x && a.y == b.y && a.heading == b.heading; }
bool same(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Pose& p, const Pose& q) { return same(p, q); });
}
bool same(const Geometry& a, const Geometry& b) {
  return a.width == b.width && a.height == b.height && a.robot_radius == b.robot_radius &&
         std::equal(a.walls.begin(), a.walls.end(), b.walls.begin(), b.walls.end(), [](const Box& p, const Box& q) {
           return p.x0 == q.x0 && p.y0 == q.y0 && p.x1 == q.x1 && p.y1 == q.y1;
         });
}

std::string geometry_consistent(const Context& cx) {
  Probe w = cx.make();
  Probe twin = cx.make();
  const Geometry g = w.geometry();
  if (auto why = geometry_problem(g); !why.empty()) throw Failed("geometry(): " + why);
  Geometry filled;  // what a world that appends instead of assigning would keep
  filled.width = filled.height = 7;
  filled.walls = {{1, 1, 2, 2}};
  if (!same(w.geometry(filled), g)) throw Failed("geometry() did not replace what it was handed (it kept some of it)");
  const bool metric = is_metric(g);
  const auto same_geometry = [&](const Probe& p, const std::string& when) {
    if (!same(p.geometry(), g)) throw Failed("geometry() changed " + when + " (it is the same on every call)");
  };
  std::size_t states = 0, poses = 0, compared = 0;
  int episode_seen = -1;
  std::optional<double> last_t;
  walk(cx, w, kEpisodes, kSteps, [&](Probe& p, int episode) {
    const bool after_reset = episode != episode_seen;
    episode_seen = episode;
    const std::string when = after_reset ? " after reset()" : " after act()";
    if (after_reset) last_t.reset();
    if (states % 97 == 0) same_geometry(p, when);
    const std::vector<Pose> now = p.poses();
    if (!now.empty() && same(now.front(), kPoseSentinel)) throw Failed("poses() did not replace the vector's contents (it appended to it)");
    if (!same(p.poses(), now)) throw Failed("two poses() calls in a row differ" + when);
    if (!metric) {
      if (!now.empty())
        throw Failed("poses() listed " + std::to_string(now.size()) + " pose(s)" + when +
                     ", but geometry() has no extent (a world without metric geometry clears them)");
    } else {
      if (now.empty()) throw Failed("poses() listed no pose" + when);
      if (after_reset && now.size() != 1)
        throw Failed("poses() listed " + std::to_string(now.size()) + " poses after reset(), not the one it is at");
      for (const Pose& pose : now) {
        if (auto why = pose_problem(pose, g, last_t); !why.empty())
          throw Failed("poses()" + when + ": " + why);
        last_t = pose.t;
      }
      // Loaded into another world, this state's poses are the one pose the robot is at now.
      if (states % 13 == 0) {
        twin.load(p.save());
        const std::vector<Pose> loaded = twin.poses();
        if (loaded.size() != 1 || !same(loaded.front(), now.back()))
          throw Failed("poses() after load() of a save() lists " + std::to_string(loaded.size()) +
                       " pose(s)" + (loaded.empty() ? "" : ", the last " + pose_text(loaded.back())) +
                       ", not the one pose " + pose_text(now.back()) + " the saved world was at");
        same_geometry(twin, "after load()");
        ++compared;
      }
      poses += now.size();
    }
    ++states;
  });
  Canvas c(80, 24);
  w.render(c, {});
  same_geometry(w, "after render()");
  same_geometry(cx.make(), "between two worlds made alike");
  if (!metric)
    return "no metric geometry, and no poses at " + std::to_string(states) + " states";
  return number_text(g.width) + " x " + number_text(g.height) + " m, " + std::to_string(g.walls.size()) +
         " walls, robot radius " + number_text(g.robot_radius) + "; " + std::to_string(poses) + " poses at " +
         std::to_string(states) + " states, " + std::to_string(compared) + " loads giving the one current pose";
}

// A name of a route or a counter: non-empty, no control character. Returns why not, or "".
std::string name_problem(const std::string& name) {
  if (name.empty()) return "an empty name";
  for (const char ch : name)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) return "a name with a control character";
  return "";
}

std::string true_state_consistent(const Context& cx) {
  Probe w = cx.make();
  Probe twin = cx.make();
  if (!w.has_truth()) return "no true state (the world does not offer srse.true-state/1)";
  const std::vector<std::string> names = w.route_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "\x01sentinel") throw Failed("route_names() did not replace the vector's contents (it appended to it)");
    if (auto why = name_problem(names[i]); !why.empty()) throw Failed("route_names() lists " + why);
    for (std::size_t j = 0; j < i; ++j)
      if (names[j] == names[i]) throw Failed("route_names() lists '" + names[i] + "' twice");
  }
  // What a state of each key shows: states with one key must show the same.
  struct Shown {
    Ids observation, mask;
    bool done;
    std::uint32_t route;
    bool operator==(const Shown&) const = default;
  };
  std::map<Bytes, Shown> seen;
  std::size_t states = 0, compared = 0, on_route = 0;
  walk(cx, w, kEpisodes, kSteps, [&](Probe& p, int) {
    const Bytes key = p.key();
    if (key.empty()) throw Failed("key() is empty");
    if (p.key(Bytes{0x5a, 0xa5, 0x5a}) != key) throw Failed("key() did not replace the vector's contents (it appended to it)");
    if (p.key() != key) throw Failed("two key() calls in a row differ");
    const std::uint32_t route = p.route();
    if (route != TrueState::kNoRoute && route >= names.size())
      throw Failed("route() is " + std::to_string(route) + ", but route_names() lists " + std::to_string(names.size()));
    on_route += route != TrueState::kNoRoute;
    if (states % 97 == 0) {
      if (p.route_names() != names) throw Failed("route_names() changed after " + std::to_string(states) + " states");
      twin.load(p.save());
      if (twin.key() != key || twin.route() != route)
        throw Failed("key() or route() is " + hex(key) + "/" + std::to_string(route) + " in one world and " + hex(twin.key()) +
                     "/" + std::to_string(twin.route()) + " in another loaded with its save()");
      ++compared;
    }
    const Shown shown{p.observe(), p.legal(), p.done(), route};
    const auto [it, fresh] = seen.emplace(key, shown);
    if (!fresh && !(it->second == shown)) {
      const Shown& a = it->second;
      const std::string why = a.observation != shown.observation ? "observation " + list(a.observation) + " and " + list(shown.observation)
                              : a.mask != shown.mask ? "legal_responses " + list(a.mask) + " and " + list(shown.mask)
                              : a.done != shown.done ? std::string("done() false and true")
                                                     : "route " + std::to_string(a.route) + " and " + std::to_string(shown.route);
      throw Failed("two states with the key " + hex(key) + " show " + why + " (a key identifies the state)");
    }
    ++states;
  });
  return std::to_string(seen.size()) + " keys at " + std::to_string(states) + " states, each showing one observation, mask, done() and route; " +
         std::to_string(names.size()) + " route(s), " + std::to_string(on_route) + " states on one; " + std::to_string(compared) +
         " compared with a loaded twin";
}

// "name=value" pairs without the key `name`.
std::vector<std::pair<std::string, std::string>> without(std::vector<std::pair<std::string, std::string>> params,
                                                         const std::string& name) {
  std::erase_if(params, [&](const auto& kv) { return kv.first == name; });
  return params;
}

// What the factory says to `params`: "" when it makes a world, else its message.
std::string refusal(const Context& cx, const std::vector<std::pair<std::string, std::string>>& params) {
  try {
    (void)cx.plugin.create(cx.config(params));
    return "";
  } catch (const std::exception& e) {
    return one_line(e.what());
  } catch (...) {
    return "an unknown exception";
  }
}

// The values of a declared parameter to try, each alone: every choice; a range's ends (and the
// default); for text, its default.
std::vector<std::string> values_to_try(const ParamInfo& p) {
  if (p.type == ParamInfo::Type::kChoice) return p.choices;
  std::vector<std::string> out;
  if (p.type != ParamInfo::Type::kText) out = {params::number_text(p.min), params::number_text(p.max)};
  if (!p.default_value.empty()) out.push_back(p.default_value);
  return out;
}

// Values of a declared parameter that must be refused: not a choice; not a number; past a range.
std::vector<std::string> values_to_refuse(const ParamInfo& p) {
  if (p.type == ParamInfo::Type::kChoice) return {"srse-check-not-a-choice"};
  if (p.type == ParamInfo::Type::kText) return {};
  return {"srse-check-not-a-number", params::number_text(p.max + (p.max - p.min) + 1), params::number_text(p.min - 1)};
}

// Whether `p`=`v` is accepted together with some choice of another declared parameter: a value
// the world file's header makes impossible alone (ir-robot's ir=off where the file turns place
// off) is still a value the world supports.
bool accepted_with_another(const Context& cx, const ParamInfo& p, const std::string& v) {
  for (const ParamInfo& q : cx.plugin.parameters()) {
    if (&q == &p || q.type != ParamInfo::Type::kChoice || !(q.where & ParamInfo::kParam)) continue;
    for (const std::string& c : q.choices)
      if (refusal(cx, {{p.name, v}, {q.name, c}}).empty()) return true;
  }
  return false;
}

std::string parameters_declared(const Context& cx) {
  if (!cx.plugin.declares_parameters()) return "the plugin declares no parameters (it exports no srse_world_parameters)";
  if (!cx.plugin.parameters_problem().empty()) throw Failed("srse_world_parameters(): " + cx.plugin.parameters_problem());
  std::string listed;
  std::size_t tried = 0, refused = 0, declared = 0;
  for (const ParamInfo& p : cx.plugin.parameters()) {
    if (!(p.where & ParamInfo::kParam)) continue;  // a header key: the world file's business
    ++declared;
    listed += (listed.empty() ? "" : ", ") + p.name;
    for (const std::string& v : values_to_try(p)) {
      if (const std::string why = refusal(cx, {{p.name, v}}); !why.empty() && !accepted_with_another(cx, p, v))
        throw Failed("the declared value " + p.name + "=" + v + " was refused, alone and with each other declared choice: " + why);
      ++tried;
    }
    for (const std::string& v : values_to_refuse(p)) {
      const std::string why = refusal(cx, {{p.name, v}});
      if (why.empty()) throw Failed("a world was made with " + p.name + "=" + v + ", which its declaration does not allow");
      if (why.find(p.name) == std::string::npos)
        throw Failed(p.name + "=" + v + " was refused with '" + why + "', which does not name it");
      ++refused;
    }
  }
  return std::to_string(declared) + " declared (" + (listed.empty() ? "none as --param" : listed) + "): " + std::to_string(tried) +
         " declared values accepted, each alone, and " + std::to_string(refused) + " bad ones refused, naming the key";
}

std::string out_of_range_rejected(const Context& cx) {
  Probe w = cx.make();
  w.reset(cx.seed(1));
  for (const std::uint32_t r : {w.responses(), w.responses() + 1, 0xffffffffu})
    expect_world_error("act(" + std::to_string(r) + ") of a world with " + std::to_string(w.responses()) + " responses",
                       [&] { w.raw().act(r); });
  return "act(" + std::to_string(w.responses()) + "), act(" + std::to_string(w.responses() + 1) +
         ") and act(4294967295) throw WorldError";
}

// One world through a long random history: kResets resets, and between them random responses,
// saves, and loads of states saved earlier by it or by another world; after each reset(seed) its
// state (hash, bytes, observation, mask, true state) must be a new world's after reset(seed), and
// every 25th the next 100 random responses too. A reset that depends on how many resets, steps or
// loads came before fails here, at any depth below kResets.
std::string reset_after_long_history(const Context& cx) {
  constexpr int kResets = 500, kAfter = 100;
  Probe used = cx.make(), other = cx.make();
  Rng rng(cx.seed(250), 4);
  std::vector<Bytes> pool;  // states saved along the way, by `used` and `other`
  std::uint64_t responses = 0, loads = 0;
  auto random_steps = [&](Probe& p, std::uint32_t n) {
    for (std::uint32_t s = 0; s < n && !p.done(); ++s, ++responses) p.act(uniform_below(rng, p.responses()));
  };
  other.reset(cx.seed(251));
  for (int i = 0; i < kResets; ++i) {
    switch (uniform_below(rng, 4)) {
      case 0: break;  // reset twice in a row
      case 1: random_steps(used, uniform_below(rng, 40)); break;
      case 2:
        random_steps(used, uniform_below(rng, 20));
        if (pool.size() < 16) pool.push_back(used.save());
        else pool[uniform_below(rng, 16)] = used.save();
        break;
      default:
        random_steps(other, uniform_below(rng, 20));
        if (other.done()) other.reset(cx.seed(252 + i));
        pool.push_back(other.save());
        used.load(pool[uniform_below(rng, static_cast<std::uint32_t>(pool.size()))]);
        ++loads;
        random_steps(used, uniform_below(rng, 10));
        break;
    }
    // The world under test first, then a new one: each runs its whole sequence alone.
    const std::uint64_t seed = cx.seed(10000 + i);
    used.reset(seed);
    const Snapshot got = snapshot(used);
    const Bytes bytes = used.save();
    const bool follow = i % 25 == 24;
    const auto got_after = follow ? continuation(used, Rng(seed, 2), kAfter) : std::vector<Snapshot>{};
    Probe fresh = cx.make();
    fresh.reset(seed);
    const std::string what = "reset(" + std::to_string(seed) + ") number " + std::to_string(i + 1) + " of a long random history (" +
                             std::to_string(responses) + " responses and " + std::to_string(loads) + " loads before it)";
    same_state(got, snapshot(fresh), what);
    if (bytes != fresh.save()) throw Failed(what + ": save() gives other bytes than a new world's");
    if (follow) same_continuation(got_after, continuation(fresh, Rng(seed, 2), kAfter), what);
  }
  return std::to_string(kResets) + " resets in one world among " + std::to_string(responses) + " random responses and " +
         std::to_string(loads) + " loads match a new world's";
}

std::string reset_independence(const Context& cx) {
  constexpr int kAfter = 300;
  Probe used = cx.make();
  int checks = 0;
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t seed = cx.seed(200 + k);
    // The world under test first, then a new one: each runs its whole sequence alone.
    auto expect = [&](Probe& p, const std::string& history) {
      const std::string what = "reset(" + std::to_string(seed) + ") " + history;
      p.reset(seed);
      const Snapshot got = snapshot(p);
      const Bytes bytes = p.save();
      const auto got_after = continuation(p, Rng(seed, 2), kAfter);
      Probe fresh = cx.make();
      fresh.reset(seed);
      same_state(got, snapshot(fresh), what);
      if (bytes != fresh.save()) throw Failed(what + ": save() gives other bytes");
      same_continuation(got_after, continuation(fresh, Rng(seed, 2), kAfter), what);
      ++checks;
    };
    Probe other = cx.make();
    expect(other, "in another new world");
    Rng rng(seed, 3);
    used.reset(cx.seed(300 + k));
    for (int s = 0; s < 50 + 40 * k && !used.done(); ++s) used.act(uniform_below(rng, used.responses()));
    expect(used, "after a trial of random responses");
    const Bytes mid = used.save();
    expect(used, "twice in a row");
    used.load(mid);
    expect(used, "after load()");
  }
  const std::string history = reset_after_long_history(cx);
  return std::to_string(checks) + " resets after other histories match a new world's, and " +
         std::to_string(kAfter) + " random responses after each; " + history;
}

std::string save_load_round_trip(const Context& cx) {
  constexpr int kStates = 200;
  Probe w = cx.make(), used = cx.make();
  Rng rng(cx.seed(400), 1);
  int episode = 0;
  w.reset(cx.seed(500));
  for (int i = 0; i < kStates; ++i) {
    // Walk to a random state (a new trial when this one is over).
    for (std::uint32_t s = uniform_below(rng, 12); s > 0; --s) {
      if (w.done()) w.reset(cx.seed(501 + episode++));
      w.act(uniform_below(rng, w.responses()));
    }
    if (w.done() && uniform_below(rng, 2) == 0) w.reset(cx.seed(501 + episode++));
    const Bytes bytes = w.save();
    const Snapshot at = snapshot(w);
    const int steps = i % 50 == 0 ? 200 : 20;
    const std::uint64_t cseed = cx.seed(600 + i);
    const auto want = continuation(w, Rng(cseed, 1), steps);
    // Into a world that is new, new and reset, or used for the previous states.
    const int kind = i % 3;
    std::optional<Probe> fresh;
    if (kind != 2) fresh.emplace(cx.make());
    if (kind == 1) fresh->reset(12345);
    Probe& into = kind == 2 ? used : *fresh;
    const std::string what = "state " + std::to_string(i + 1) + " loaded into a " +
                             (kind == 0 ? "new world" : kind == 1 ? "new world after reset(12345)" : "used world");
    into.load(bytes);
    same_state(snapshot(into), at, what);
    if (into.save() != bytes) throw Failed(what + ": save() gives other bytes than the ones loaded");
    same_continuation(continuation(into, Rng(cseed, 1), steps), want, what);
  }
  return std::to_string(kStates) +
         " random states: the same hash, bytes, observation and mask, and the same next 20 (or 200) steps";
}

std::string bad_bytes_rejected(const Context& cx) {
  Probe w = cx.make(), source = cx.make();
  Rng rng(cx.seed(700), 1);
  int tries = 0;
  for (int k = 0; k < 5; ++k) {
    w.reset(cx.seed(710 + k));
    for (int s = 0; s < 3 + 11 * k && !w.done(); ++s) w.act(uniform_below(rng, w.responses()));
    source.reset(cx.seed(720 + k));
    for (int s = 0; s < 7 * k && !source.done(); ++s) source.act(uniform_below(rng, source.responses()));
    const Bytes good = source.save();
    if (good.empty()) throw Failed("save() gave no bytes, so no state could be told from none");
    std::vector<Bytes> bad{{}, Bytes(good.begin(), good.begin() + good.size() / 2),
                           Bytes(good.begin(), good.end() - 1)};
    const Snapshot before = snapshot(w);
    const Bytes before_bytes = w.save();
    for (const Bytes& b : bad) {
      const std::string what = "load() of " + std::to_string(b.size()) + " of " + std::to_string(good.size()) +
                               " saved bytes";
      expect_world_error(what, [&] { w.raw().load(b); });
      same_state(snapshot(w), before, what + " changed the state");
      if (w.save() != before_bytes) throw Failed(what + " changed the state: save() gives other bytes");
      ++tries;
    }
  }
  return std::to_string(tries) + " truncated saves (none, half, all but one byte) throw WorldError and change nothing";
}

// One world's script for the concurrency property: a fixed number of calls, the same for every
// way of running it, with a snapshot after each.
struct Script {
  explicit Script(std::uint64_t s) : seed(s), rng(s, 5) {}
  static constexpr int kCalls = 1500;
  std::uint64_t seed;
  Rng rng;
  int calls = 0, episode = 0;
  std::vector<Snapshot> seen;

  void step(Probe& w) {
    if (calls == 0 || w.done() || calls % 400 == 0) w.reset(mix_seed(seed, episode++));
    else w.act(uniform_below(rng, w.responses()));
    seen.push_back(snapshot(w));
    ++calls;
  }
};

std::string concurrent_deterministic(const Context& cx) {
  constexpr int kWorlds = 4;
  auto scripts = [&] {
    std::vector<Script> s;
    for (int i = 0; i < kWorlds; ++i) s.emplace_back(cx.seed(800 + i));
    return s;
  };
  // One after another: the reference.
  auto serial = scripts();
  for (auto& s : serial) {
    Probe w = cx.make();
    while (s.calls < Script::kCalls) s.step(w);
  }
  auto compare = [&](const std::vector<Script>& got, const std::string& how) {
    for (int i = 0; i < kWorlds; ++i)
      same_continuation(got[i].seen, serial[i].seen, "world " + std::to_string(i + 1) + " of " +
                                                         std::to_string(kWorlds) + " " + how, "calls");
  };
  // Interleaved on one thread: a world that shares state with another shows it here.
  {
    auto mixed = scripts();
    std::vector<Probe> ws;
    for (int i = 0; i < kWorlds; ++i) ws.push_back(cx.make());
    for (int c = 0; c < Script::kCalls; ++c)
      for (int i = 0; i < kWorlds; ++i) mixed[i].step(ws[i]);
    compare(mixed, "run interleaved with the others on one thread");
  }
  // On kWorlds threads at once, each making its own world (srse experiment does that).
  auto threaded = scripts();
  std::vector<std::string> errors(kWorlds);
  std::barrier start(kWorlds);
  std::vector<std::thread> threads;
  for (int i = 0; i < kWorlds; ++i)
    threads.emplace_back([&, i] {
      start.arrive_and_wait();
      try {
        Probe w = cx.make();
        while (threaded[i].calls < Script::kCalls) threaded[i].step(w);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      } catch (...) {
        errors[i] = "an unknown exception";
      }
    });
  for (auto& t : threads) t.join();
  for (int i = 0; i < kWorlds; ++i)
    if (!errors[i].empty()) throw Failed("on thread " + std::to_string(i + 1) + ": " + errors[i]);
  compare(threaded, "run on " + std::to_string(kWorlds) + " threads at once");
  return std::to_string(kWorlds) + " worlds of " + std::to_string(Script::kCalls) +
         " calls each: one after another, interleaved on one thread and on " + std::to_string(kWorlds) +
         " threads, the same hashes, observations and masks";
}

// The states the render properties look at: after reset, along a random trial, and the last.
template <class Visit>
int render_states(const Context& cx, Probe& w, Visit visit) {
  int n = 0;
  int step = 0;
  walk(cx, w, 3, 600, [&](Probe& p, int) {
    if (step++ % 15 == 0 || p.done()) visit(p), ++n;
  });
  return n;
}

constexpr std::pair<int, int> kCanvasSizes[] = {{256, 256}, {80, 24}, {3, 2}, {2, 1}, {1, 1}, {0, 0}, {256, 1}, {1, 256}};

std::string render_never_throws(const Context& cx) {
  Probe w = cx.make();
  const auto& info = w.info();
  const auto n = static_cast<std::uint32_t>(info.tokens.size());
  std::vector<Overlay> overlays(4);
  overlays[1].goal_tokens = {info.end_token, 1u << 30};
  overlays[2].path_tokens = {n, n + 1, kNone, 0};
  overlays[3].goal_tokens = {kNone};
  overlays[3].path_tokens = {0, n - 1, n, 0xfffffffeu};
  const int states = render_states(cx, w, [&](Probe& p) {
    for (const auto& [width, height] : kCanvasSizes) {
      for (std::size_t o = 0; o < overlays.size(); ++o) {
        Canvas c(width, height);
        try {
          p.raw().render(c, overlays[o]);
        } catch (const std::exception& e) {
          throw Failed("render() into " + std::to_string(width) + " x " + std::to_string(height) + " with overlay " +
                       std::to_string(o + 1) + " threw: " + one_line(e.what()));
        } catch (...) {
          throw Failed("render() into " + std::to_string(width) + " x " + std::to_string(height) +
                       " threw an unknown exception");
        }
      }
    }
  });
  return "at " + std::to_string(states) + " states, into canvases from 0 x 0 to 256 x 256, with overlays naming tokens out of range";
}

std::string render_size_independent(const Context& cx) {
  Probe w = cx.make();
  const int states = render_states(cx, w, [&](Probe& p) {
    Overlay overlay;
    overlay.goal_tokens = {p.info().end_token};
    overlay.path_tokens = p.observe();
    Canvas whole(256, 256);
    p.render(whole, overlay);
    int robots = 0;
    for (int y = 0; y < whole.height(); ++y)
      for (int x = 0; x < whole.width(); ++x) robots += whole.at(x, y).style == CellStyle::kRobot;
    if (robots != 1) throw Failed(std::to_string(robots) + " robot cells in a 256 x 256 canvas, not 1");
    for (const auto& [width, height] : kCanvasSizes) {
      Canvas part(width, height);
      p.render(part, overlay);
      for (int y = 0; y < part.height(); ++y)
        for (int x = 0; x < part.width(); ++x) {
          const Cell &a = part.at(x, y), &b = whole.at(x, y);
          if (a.ch != b.ch || a.style != b.style)
            throw Failed("cell " + std::to_string(x) + "," + std::to_string(y) + " of a " + std::to_string(width) +
                         " x " + std::to_string(height) + " canvas is '" + a.ch + "' style " +
                         std::to_string(int(a.style)) + ", but '" + b.ch + "' style " +
                         std::to_string(int(b.style)) + " in 256 x 256");
        }
      if (width == 80 && height == 24) {
        bool drew = false;
        for (int y = 0; y < part.height(); ++y) drew = drew || part.row_text(y).find_first_not_of(' ') != std::string::npos;
        if (!drew) throw Failed("nothing drawn into an 80 x 24 canvas");
      }
    }
  });
  return "at " + std::to_string(states) +
         " states: one robot cell, and every canvas from 0 x 0 to 80 x 24 holds the cells of 256 x 256";
}

struct Entry {
  Property property;
  std::string (*check)(const Context&);
};

std::string declared_choices(const Context& cx);

// The properties, in the order they are checked and listed (a table, not a function, so that
// a property is a row).
const std::vector<Entry> kEntries = {
    {{"info stable",
      "info().name is the plugin's name (its file name, '_' read as '-'), info().version the exported "
      "srse_world_version, there is a token and a response, and info() does not change after reset, act, "
      "render or load, nor between two worlds made alike"},
     info_stable},
    {{"token names unique", "no two tokens have the same name (srse refuses such a world)"}, token_names_unique},
    {{"end token in range", "info().end_token is an index into info().tokens"}, end_token_in_range},
    {{"response costs > 0", "every response's cost is finite and greater than 0"}, costs_positive},
    {{"parameters passed through",
      "the world is made with the given --param pairs, and refuses an unknown key, alone and before or after "
      "the given ones, and a given key twice, with a message that names it"},
     parameters_passed_through},
    {{"parameters declared",
      "the parameters the plugin declares (srse_world_parameters) are well formed, every declared choice, "
      "range end and default is accepted alone, and a value outside each is refused with a message that names it"},
     parameters_declared},
    {{"observe sorted/unique/in range",
      "in 20 random trials of up to 2000 responses, every observation is sorted, without duplicates, below "
      "the number of tokens, replaces what the vector held, and is the same when asked twice"},
     observe_valid},
    {{"end token observed when done", "whenever done() is true, the observation contains info().end_token"},
     end_observed_when_done},
    {{"availability mask consistent",
      "legal_responses() is sorted, without duplicates, in range, replaces what the vector held, is not "
      "empty while done() is false, is the same when asked twice and in another world loaded with the same "
      "state; acting on each response it leaves out does not throw and gives a valid observation and mask"},
     mask_consistent},
    {{"counters consistent",
      "counters() names are non-empty, unique, replace what the vector held and are the same in every state "
      "of 20 random trials; the values are the same when asked twice, in another world loaded with the same "
      "state, and after reset(seed) in a used world as in a new one"},
     counters_consistent},
    {{"geometry consistent",
      "geometry() is valid (finite, extent and radius >= 0, walls non-empty boxes inside the extent), "
      "replaces what it was handed and is the same on every call and in another world; in 20 random "
      "trials poses() replaces the vector, is the same when asked twice, lists nothing without metric "
      "geometry and otherwise one pose after reset(), at least one after act(), each finite, inside the "
      "extent and no earlier than the one before in the trial; after load() of a save() it lists the one "
      "pose the saved world was at"},
     geometry_consistent},
    {{"true state consistent",
      "where the world offers its true state (srse.true-state/1), in 20 random trials key() is not empty, "
      "replaces what it was handed and is the same when asked twice and in another world loaded with the "
      "same state; states with one key show one observation, mask, done() and route; route_names() are "
      "unique, non-empty, the same in every state, and route() indexes them"},
     true_state_consistent},
    {{"out-of-range response rejected", "act() of a response the world does not declare throws WorldError"},
     out_of_range_rejected},
    {{"reset independence",
      "reset(seed) gives the same state (hash, bytes, observation, mask, true state) and the same next 300 "
      "random steps whatever came before: a new world, a used one, reset twice, after load(); and in one world "
      "through 500 resets among random responses, saves and loads, every reset matches a new world's"},
     reset_independence},
    {{"save/load round trip",
      "at 200 random states, save() loaded into a new, a new and reset, or a used world gives the same hash, "
      "bytes, observation, mask and done(), and the same next random steps"},
     save_load_round_trip},
    {{"bad saved bytes rejected",
      "load() of no bytes, or of a save() cut short (half, all but the last byte), throws WorldError and "
      "leaves the state unchanged"},
     bad_bytes_rejected},
    {{"concurrent worlds deterministic",
      "4 worlds with their own seeds give the same sequence of hashes, observations and masks run one after "
      "another, interleaved on one thread, and on 4 threads at once (each made on its thread)"},
     concurrent_deterministic},
    {{"render never throws",
      "render() does not throw into canvases of 256 x 256 down to 0 x 0, with overlays that name tokens the "
      "world does not have"},
     render_never_throws},
    {{"render independent of canvas size",
      "a 256 x 256 canvas has exactly one robot cell, every smaller canvas holds the same cells, and 80 x 24 "
      "is not blank"},
     render_size_independent},
    {{"declared choices",
      "every property above but 'parameters declared' holds again with each choice of each declared parameter "
      "(the others as given); a combination the world refuses with the given parameters is listed"},
     declared_choices},
};

const std::vector<Entry>& entries() { return kEntries; }

std::string declared_choices(const Context& cx) {
  if (!cx.target.each_choice) return "not run (--no-choices)";
  std::vector<std::pair<std::string, std::string>> choices;
  bool declared = false;
  for (const ParamInfo& p : cx.plugin.parameters()) {
    if (p.type != ParamInfo::Type::kChoice || !(p.where & ParamInfo::kParam)) continue;
    declared = true;
    for (const std::string& c : p.choices)
      if (std::find(cx.target.params.begin(), cx.target.params.end(), std::pair(p.name, c)) == cx.target.params.end())
        choices.emplace_back(p.name, c);
  }
  if (choices.empty())
    return declared ? "no declared choice other than the given ones"
                    : "no choice to try (the plugin declares no --param with choices)";
  std::string ran, refused;
  std::size_t properties = 0;
  for (const auto& [name, value] : choices) {
    Target t = cx.target;
    t.params = without(t.params, name);
    t.params.emplace_back(name, value);
    t.each_choice = false;
    const Context with{cx.plugin, t};
    if (const std::string why = refusal(with, t.params); !why.empty()) {
      refused += (refused.empty() ? "" : ", ") + name + "=" + value + " (" + why + ")";
      continue;
    }
    properties = 0;
    for (const Entry& e : entries()) {
      if (e.check == declared_choices || e.check == parameters_declared) continue;
      // A property that fails as given is reported as such, not again with each choice.
      if (cx.failed != nullptr &&
          std::find(cx.failed->begin(), cx.failed->end(), e.property.name) != cx.failed->end())
        continue;
      const std::string what = "with " + name + "=" + value + ": " + std::string(e.property.name) + ": ";
      try {
        (void)e.check(with);
      } catch (const Failed& f) {
        throw Failed(what + f.what());
      } catch (const std::exception& x) {
        throw Failed(what + one_line(x.what()));
      } catch (...) {
        throw Failed(what + "an unknown exception");
      }
      ++properties;
    }
    ran += (ran.empty() ? "" : ", ") + name + "=" + value;
  }
  std::string out = ran.empty() ? std::string("no declared choice could be tried")
                                : "the other " + std::to_string(properties) + " properties " +
                                      (cx.failed != nullptr && !cx.failed->empty() ? "that hold as given " : "") +
                                      "hold with each of " + ran;
  if (!refused.empty()) out += "; refused with the given parameters: " + refused;
  return out;
}

}  // namespace

const std::vector<Property>& properties() {
  static const std::vector<Property> list = [] {
    std::vector<Property> out;
    for (const auto& e : entries()) out.push_back(e.property);
    return out;
  }();
  return list;
}

std::string Outcome::line() const { return (held ? "ok    " : "FAIL  ") + name + ": " + detail; }

Checker::Checker(Target target) : target_(std::move(target)) {
  plugin_ = Plugin::load(target_.plugin_file);
  WorldConfig config;
  config.world_file = target_.world_file;
  config.params = target_.params;
  config.seed = target_.seed;
  (void)plugin_->create(config);  // throws PluginError "plugin NAME: why"
}

std::vector<Outcome> Checker::run(const std::function<void(const Outcome&)>& each) const {
  std::vector<std::string> failed;
  const Context cx{*plugin_, target_, &failed};
  std::vector<Outcome> out;
  for (const auto& e : entries()) {
    Outcome o;
    o.name = std::string(e.property.name);
    try {
      o.detail = e.check(cx);
      o.held = true;
    } catch (const Failed& f) {
      o.detail = f.what();
    } catch (const std::exception& x) {
      o.detail = one_line(x.what());
    } catch (...) {
      o.detail = "an unknown exception";
    }
    if (!o.held) failed.push_back(o.name);
    if (each) each(o);
    out.push_back(std::move(o));
  }
  return out;
}

std::string verdict(const Plugin& plugin, const std::vector<Outcome>& outcomes) {
  std::string failed;
  std::size_t n = 0;
  for (const auto& o : outcomes)
    if (!o.held) failed += (n++ ? ", " : "") + o.name;
  const std::string who = plugin.name() + " " + plugin.version() + ": ";
  if (n == 0) return who + "all " + std::to_string(outcomes.size()) + " properties hold";
  return who + std::to_string(n) + " of " + std::to_string(outcomes.size()) + " properties " +
         (n == 1 ? "fails: " : "fail: ") + failed;
}

}  // namespace srse::check
