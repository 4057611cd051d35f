// The state's field lists (core/fields.hpp) drive the hash, the payload and inspect: every field
// of every struct changes both the state hash and the saved bytes when it changes; every field
// a saved agent gives reaches the loaded agent (or is refused by its checks); and a field added
// to a component's list, in place in its owner, is hashed, saved, loaded and shown with no other
// code (a test-only component stands for the agent's).
#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <type_traits>

#include "cli/state_json.hpp"
#include "io/checkpoint.hpp"
#include "io/payload_codec.hpp"
#include "io/replay.hpp"
#include "run/animat.hpp"
#include "state_support.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

// Changes the `target`-th leaf of a value (counting in saved order) and records its path. A
// vector is a leaf of its own (an element is appended) and, when it has elements, its first
// element's leaves follow. A Saved field's leaves are those of what it was loaded into.
struct Perturb {
  std::size_t target;
  std::size_t seen = 0;
  std::string path = {}, at = {};
  bool done = false;

  template <class T>
  void operator()(const char* name, T& x, std::uint32_t = 1) {
    if (done) return;
    const std::string outer = path;
    path += std::string(path.empty() ? "" : ".") + name;
    visit(x);
    path = outer;
  }
  bool leaf() {
    if (seen++ != target) return false;
    at = path;
    done = true;
    return true;
  }
  template <class T>
  void visit(T& x) {
    if (done) return;
    if constexpr (std::is_same_v<T, bool>) {
      if (leaf()) x = !x;
    } else if constexpr (std::is_enum_v<T>) {
      if (leaf()) x = static_cast<T>(static_cast<std::underlying_type_t<T>>(x) + 1);
    } else if constexpr (std::is_arithmetic_v<T>) {
      if (leaf()) x = static_cast<T>(x + 1);
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (leaf()) x += "x";
    } else if constexpr (IsVector<T>::value) {
      if (leaf()) {
        x.emplace_back();
        return;
      }
      if (!x.empty()) {
        path += "[0]";
        visit(x[0]);
        path.resize(path.size() - 3);
      }
    } else if constexpr (IsArray<T>::value) {
      path += "[0]";
      visit(x[0]);
      path.resize(path.size() - 3);
    } else if constexpr (IsPair<T>::value) {
      visit(x.first);
      visit(x.second);
    } else if constexpr (IsSaved<T>::value) {
      if constexpr (!IsSetter<std::remove_cvref_t<decltype(x.into)>>::value) visit(x.into);
    } else {
      for_each_saved_field(x, *this);
    }
  }
};

// Every leaf of a plain listed struct changes its hash and its bytes.
template <class T>
std::size_t check_every_leaf(const T& base) {
  const std::uint64_t hash = hash_fields(base);
  const std::string bytes = payload::encode(base);
  std::size_t leaves = 0;
  for (std::size_t k = 0;; ++k) {
    T changed = base;
    Perturb p{k};
    p.visit(changed);
    if (!p.done) break;
    ++leaves;
    INFO(field_list_label(static_cast<const T*>(nullptr)) << " field " << p.at);
    CHECK(hash_fields(changed) != hash);
    CHECK(payload::encode(changed) != bytes);
  }
  return leaves;
}

// A rich agent: hypothesis management with the response-conditioned rate and a cap on an
// aliased world (free ids, temporal tokens, studies, removals, response statistics), the
// fallback on, a behaviour rule, stopped in the middle of a rewarded trial.
Animat rich_animat() {
  Params p;
  p.differentiation = true;
  p.max_hypotheses = 60;
  p.trace_length = 8;
  p.chance_rate = ChanceRate::kResponse;
  p.fallback = true;
  Animat a(WorldSource::open(test::source_dir() / "worlds" / "aliased-corridors.maze"), {}, p, 3);
  for (int t = 0; t < 12; ++t) a.run_trial(TrialSpec{});
  a.agent().add_behaviour_rule(BehaviourRule{0, 0});
  TrialSpec rewarded;
  rewarded.rewarded = true;
  a.begin_trial(rewarded);
  for (int i = 0; i < 3 && !a.trial_over(); ++i) a.step();
  return a;
}

// Reads `good` back with the `target`-th leaf of its loaded fields changed before they are
// checked (a Setter's value changed before it is handed on).
struct PerturbingLoad {
  Perturb& perturb;
  state_archive::FieldLoader<CheckedInputArchive>& loader;
  template <class F, class S>
  void operator()(const char* name, F& f, const S& since) {
    if constexpr (IsSaved<F>::value) {
      using Into = std::remove_cvref_t<decltype(f.into)>;
      if constexpr (IsSetter<Into>::value) {
        typename Into::value_type v{};
        loader.get(v);
        perturb(name, v);
        f.into.fn(std::move(v));
        return;
      }
    }
    loader(name, f, since);
    perturb(name, f);
  }
};

}  // namespace

TEST_CASE("every field of the plain structs of the saved state is hashed and saved") {
  Params params;
  params.creation_delays = {1, 2};
  CHECK(check_every_leaf(params) == 23);
  CHECK(check_every_leaf(Hypothesis{1, 2, 3, 1, 0.5, 4, 2, 9, 0}) == 9);
  CHECK(check_every_leaf(Goal{1, 2.0, 3, true}) == 4);
  CHECK(check_every_leaf(TraceEntry{5, {1, 2}, {3}, 1}) == 6);
  CHECK(check_every_leaf(TemporalToken{3, 1, 2}) == 3);
  CHECK(check_every_leaf(Study{4, 1, 2, {Candidate{1, 0, 1, 0}}}) == 10);
  CHECK(check_every_leaf(Removal{2, Hypothesis{1, 0, 2}, true}) == 11);
  CHECK(check_every_leaf(Corroboration{1, true, 0.5, 0.75}) == 4);
  CHECK(check_every_leaf(ValencedAttempt{1, 2, 3, 4}) == 4);
  CHECK(check_every_leaf(Suspension{{1, 2}, 3}) == 3);
  CHECK(check_every_leaf(DynamicPolicyMap::Node{1, 2.0, 3, 4}) == 5);
  TrialResult r;
  CHECK(check_every_leaf(r) == 13);
  CHECK(check_every_leaf(TrialSpec{}) == 3);
}

TEST_CASE("every field a saved agent gives reaches the loaded agent, or is refused") {
  const Animat a = rich_animat();
  const Agent& good = a.agent();
  REQUIRE(good.hypotheses().free_ids().size() > 0);
  REQUIRE(good.signs().temporal_tokens().size() > 0);
  REQUIRE_FALSE(cli::state_json(good)["response_taken"].empty());
  const std::uint64_t hash = good.state_hash();
  const std::string bytes = payload::encode(good);
  std::size_t leaves = 0, refused = 0;
  for (std::size_t k = 0;; ++k) {
    Perturb p{k};
    std::istringstream in(bytes, std::ios::binary);
    CheckedInputArchive ar(in, bytes.size());
    std::uint32_t version = 0;
    ar(version);
    state_archive::FieldLoader<CheckedInputArchive> loader{ar, version};
    Agent changed;
    bool ok = true;
    try {
      for_each_saved_field(changed, PerturbingLoad{p, loader});
      loaded(changed);
    } catch (const std::invalid_argument&) {
      ok = false;
    } catch (const FormatError&) {  // a nested class's check (the DPM's)
      ok = false;
    }
    if (!p.done) break;
    ++leaves;
    if (!ok) {
      ++refused;
      continue;
    }
    INFO("agent field " << p.at);
    CHECK(changed.state_hash() != hash);
    CHECK(payload::encode(changed) != bytes);
  }
  INFO(leaves << " leaves, " << refused << " refused");
  CHECK(leaves > 100);
  // Most changes make a state no agent could have had; many others must still be accepted
  // (this is not a test that every change is refused).
  CHECK(leaves - refused > 40);
}

TEST_CASE("the agent's and the animat's state hashes are those of their field lists") {
  const Animat a = rich_animat();
  CHECK(a.agent().state_hash() == hash_fields(a.agent()));
  CHECK(a.state_hash() == hash_fields(a.snapshot()));
  // A saved state loads back to the same hash and bytes, and a stored copy is the same state.
  const AnimatState s = a.copy_state();
  CHECK(hash_fields(s) == a.state_hash());
  CHECK(payload::encode(s) == payload::encode(a.snapshot()));
  const AnimatState back = test::round_trip(s);
  CHECK(hash_fields(back) == a.state_hash());
  CHECK(payload::encode(back) == payload::encode(s));
}

// A struct that gained a field in its class version 2: files of version 1 load with the value
// a state of before it holds. (In namespace srse, where the generic save and load are found.)
namespace srse {
struct EvolvingV1 {
  std::uint32_t a = 0;
  double b = 0;
};
struct Evolving {
  std::uint32_t a = 0;
  double b = 0;
  std::vector<std::uint32_t> c{7};
  std::uint32_t d = 5;
};
SRSE_FIELDS(EvolvingV1, "evolving") { v("a", s.a), v("b", s.b); }
SRSE_FIELDS(Evolving, "evolving") {
  v("a", s.a), v("b", s.b), v("c", s.c, 2, std::vector<std::uint32_t>{7}), v("d", s.d, 2);
}

// A test-only component (private state, a member saved as a view and loaded through a setter,
// a field of version 2) and the owner that names it in place, like the Agent its components.
class Gauge {
 public:
  void read(std::uint32_t x) { readings_.push_back(x); }
  std::uint32_t level() const { return level_; }
  void set_level(std::uint32_t l) { level_ = l; }
  std::uint32_t added() const { return added_; }
  void set_added(std::uint32_t a) { added_ = a; }
  const std::vector<std::uint32_t>& readings() const { return readings_; }

 private:
  SRSE_FIELDS_ACCESS(Gauge);
  std::uint32_t level_ = 0;
  std::vector<std::uint32_t> readings_;  // saved newest first
  std::uint32_t added_ = 0;              // the field "added to the component"
};
SRSE_FIELDS(Gauge, "gauge") {
  v("level", s.level_);
  v("readings", saved(sequence(s.readings_.size(),
                               [&s](auto&& f) {
                                 for (std::size_t i = s.readings_.size(); i-- > 0;) f(s.readings_[i]);
                               }),
                      setter<std::vector<std::uint32_t>>([&s](auto newest_first) {
                        s.readings_.assign(newest_first.rbegin(), newest_first.rend());
                      })));
  v("added", s.added_, 2);
}
struct GaugeOwner {
  std::uint32_t first = 1;
  Gauge gauge;
  std::uint32_t last = 2;
};
SRSE_FIELDS(GaugeOwner, "owner") { v("first", s.first), v("gauge", part(s.gauge)), v("last", s.last); }
}  // namespace srse
CEREAL_CLASS_VERSION(srse::EvolvingV1, 1)
CEREAL_CLASS_VERSION(srse::Evolving, 2)
CEREAL_CLASS_VERSION(srse::GaugeOwner, 2)

TEST_CASE("a field added in a later class version loads from older files with its before value") {
  const std::string v1 = payload::encode(EvolvingV1{3, 0.5});
  const auto old = payload::decode<Evolving>(v1, "evolving");
  CHECK(old.a == 3);
  CHECK(old.b == 0.5);
  CHECK(old.c == std::vector<std::uint32_t>{7});  // the before value given
  CHECK(old.d == 0);                              // none given: the value-initialised one
  const auto now = payload::decode<Evolving>(payload::encode(Evolving{4, 1.5, {1, 2}, 6}), "evolving");
  CHECK(now.c == std::vector<std::uint32_t>{1, 2});
  CHECK(now.d == 6);
  // The hash leaves a later field out at its before value only: a state the older version
  // could hold hashes as it did then.
  const auto hash_v1 = [](std::uint32_t a, double b) {
    StateHasher h;
    h.u64(a);
    h.f64(b);
    return h.value();
  };
  CHECK(hash_fields(Evolving{3, 0.5, {7}, 0}) == hash_v1(3, 0.5));
  CHECK(hash_fields(Evolving{3, 0.5, {}, 0}) != hash_v1(3, 0.5));
  CHECK(hash_fields(Evolving{3, 0.5, {7}, 5}) != hash_v1(3, 0.5));
  // A version newer than the class's is refused by name.
  CHECK_THROWS_WITH(payload::decode<EvolvingV1>(payload::encode(Evolving{}), "evolving"),
                    Catch::Matchers::Contains("evolving state version 2 is newer than this srse (reads 1)"));
}

TEST_CASE("a field of a component is hashed, saved, loaded and shown in place, in version order") {
  GaugeOwner o;
  o.gauge.set_level(4);
  o.gauge.read(10);
  o.gauge.read(11);
  o.gauge.set_added(9);
  // Saved in version order: version 1's fields (the component's in place), then version 2's.
  std::vector<std::string> names;
  for_each_saved_field(o, [&names](const char* name, const auto&, auto) { names.emplace_back(name); });
  CHECK(names == std::vector<std::string>{"first", "level", "readings", "last", "added"});
  // inspect --json's "state" shows it, the view in its saved order.
  const auto j = cli::state_json(o);
  CHECK(j.dump() == R"({"first":1,"level":4,"readings":[11,10],"last":2,"added":9})");
  // Hashed and saved: a change to the added field changes both.
  GaugeOwner other = o;
  other.gauge.set_added(8);
  CHECK(hash_fields(other) != hash_fields(o));
  CHECK(payload::encode(other) != payload::encode(o));
  // Loaded: the round trip gives it back, and the view's member through its setter.
  const GaugeOwner back = test::round_trip(o);
  CHECK(back.gauge.added() == 9);
  CHECK(back.gauge.level() == 4);
  CHECK(back.gauge.readings() == std::vector<std::uint32_t>{10, 11});
  CHECK(payload::encode(back) == payload::encode(o));
  // At its before value (0) the version-2 field is left out of the hash.
  other.gauge.set_added(0);
  StateHasher h;
  for (std::uint64_t x : {1, 4, 2, 11, 10, 2}) h.u64(x);
  CHECK(hash_fields(other) == h.value());
}

namespace {

// Files written by the srse of ecd4358 (before the components owned their state), with the
// final state hash srse printed when it wrote each (tests/data/ecd4358/README says how).
struct Golden {
  const char* file;
  std::uint64_t hash;
};
const Golden kCheckpoints[] = {{"tests/data/ecd4358/latent.srck", 0xa1e3b48a2af41ba7ull},
                               {"tests/data/ecd4358/aliased.srck", 0x827e6755c8e65f0cull},
                               {"tests/data/ecd4358/tmaze.srck", 0xfed79c86083727beull}};
// Replays written by ecd4358 (aliased.srr) or before it (the shipped replays), with the number
// of states each holds (the initial one first).
struct GoldenReplay {
  const char* file;
  std::size_t states;
};
const GoldenReplay kReplays[] = {
    {"tests/data/ecd4358/aliased.srr", 3}, {"replays/explore.srr", 2}, {"replays/valenced.srr", 2}};

// The lists of the agent's saved state that hold something, by name.
void note_filled(const Agent& agent, std::set<std::string>& filled) {
  const auto j = cli::state_json(agent);
  for (const auto& [key, value] : j.items())
    if (value.is_array() && !value.empty()) filled.insert(key);
  if (!j["dpm"]["frontier"].empty()) filled.insert("dpm.frontier");
  if (!j["dpm"]["settled"].empty()) filled.insert("dpm.settled");
}

}  // namespace

// ecd4358 wrote the agent at class version 3. A later version saves its new fields too, so
// the bytes saved again are not ecd4358's; what must hold is that they hold the same state
// (the same hash), and that the running agent saves what was loaded.
TEST_CASE("states written by ecd4358 load, hash as then, and save again as the same state") {
  std::set<std::string> filled;
  for (const Golden& g : kCheckpoints) {
    INFO(g.file);
    const std::string image = read_file(test::source_dir() / g.file);
    const Checkpoint c = decode_checkpoint(image);
    CHECK(hash_fields(c.animat) == g.hash);
    note_filled(c.animat.agent, filled);
    const std::string again = payload::encode(CheckpointPayload{c.run, c.animat});
    CHECK(hash_fields(payload::decode<CheckpointPayload>(again, "checkpoint").animat) == g.hash);
    // Restored into a running animat, it saves the same bytes again.
    const auto animat = restore_animat(c, test::source_dir() / c.run.world_file);
    CHECK(animat->state_hash() == g.hash);
    CHECK(payload::encode(CheckpointPayloadView{c.run, animat->snapshot()}) == again);
  }
  for (const GoldenReplay& g : kReplays) {
    INFO(g.file);
    const std::string image = read_file(test::source_dir() / g.file);
    FrameHeader header;
    const ReplayData d = decode_replay(image, &header);
    REQUIRE(d.checkpoints.size() + 1 == g.states);
    for (const SeekPoint& s : d.checkpoints) note_filled(s.state.agent, filled);
    // The whole file, re-encoded from what was decoded, holds the same states, and saves as
    // itself from then on.
    ReplayData again = d;
    again.initial_bytes.clear();
    for (SeekPoint& s : again.checkpoints) s.bytes = payload::encode(s.state);
    const std::string saved = encode_replay(again, header);
    FrameHeader header2;
    ReplayData back = decode_replay(saved, &header2);
    CHECK(hash_fields(back.initial) == hash_fields(d.initial));
    REQUIRE(back.checkpoints.size() == d.checkpoints.size());
    for (std::size_t i = 0; i < d.checkpoints.size(); ++i)
      CHECK(hash_fields(back.checkpoints[i].state) == hash_fields(d.checkpoints[i].state));
    back.initial_bytes.clear();
    for (SeekPoint& s : back.checkpoints) s.bytes = payload::encode(s.state);
    CHECK(encode_replay(back, header2) == saved);
  }
  // The files between them exercise every list of the agent's state.
  for (const char* name : {"pending", "corroborations", "temporal_tokens", "free_hypotheses", "studies",
                           "study_marks", "removed_now", "kept_arcs", "goals", "dpm.frontier", "dpm.settled"}) {
    INFO(name);
    CHECK(filled.count(name) == 1);
  }
}
