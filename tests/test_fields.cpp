// The state's one field list (core/fields.hpp) drives the hash and the payload: every field,
// down to each member of each nested struct, changes both the state hash and the saved bytes
// when it changes. A field that were saved but not hashed (or hashed but not saved) fails here.
#include <catch2/catch.hpp>

#include <string>
#include <type_traits>

#include "io/checkpoint.hpp"
#include "io/payload_codec.hpp"
#include "run/animat.hpp"
#include "test_support.hpp"

using namespace srse;

namespace {

// Changes the `target`-th leaf of a value (counting in field-list order) and records its path.
// A vector is a leaf of its own (an element is appended) and, when it has elements, its first
// element's leaves follow.
struct Perturb {
  std::size_t target;
  std::size_t seen = 0;
  std::string path, at;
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
    } else {
      for_each_saved_field(x, *this);
    }
  }
};

// A state in which every vector of the agent has elements: a valenced trial after learning,
// stopped in the middle of a step.
AnimatState rich_state() {
  Animat a(test::open_latent(3), Params{}, 3);
  for (int t = 0; t < 10; ++t) a.run_trial(TrialSpec{});
  TrialSpec rewarded;
  rewarded.rewarded = true;
  a.begin_trial(rewarded);
  for (int i = 0; i < 3 && !a.trial_over(); ++i) a.step();
  return a.snapshot();
}

// Every vector of a value that is empty, by path: a leaf inside an empty vector is never
// perturbed, so the fixture must leave none.
struct EmptyVectors {
  std::vector<std::string> found;
  std::string path;
  template <class T>
  void operator()(const char* name, const T& x, std::uint32_t = 1) {
    const std::string outer = path;
    path += std::string(path.empty() ? "" : ".") + name;
    visit(x);
    path = outer;
  }
  template <class T>
  void visit(const T& x) {
    if constexpr (IsVector<T>::value) {
      if (x.empty()) found.push_back(path);
      else visit(x[0]);
    } else if constexpr (IsArray<T>::value) {
      visit(x[0]);
    } else if constexpr (IsPair<T>::value) {
      visit(x.first);
      visit(x.second);
    } else if constexpr (HasFields<T>) {
      for_each_saved_field(x, *this);
    }
  }
};

// The rich state, with one element in each vector the run left empty (what the elements hold
// does not matter: only their bytes and hash are compared).
AnimatState full_state() {
  AnimatState s = rich_state();
  AgentState& a = s.agent;
  if (a.rules.empty()) a.rules.push_back(BehaviourRule{1, 0});
  if (a.pending.empty()) a.pending.emplace_back(a.step + 1, 0);
  if (a.novel.empty()) a.novel.push_back(0);
  if (a.corroborations.empty()) a.corroborations.push_back(Corroboration{0, true, 0.5, 0.75});
  if (a.created.empty()) a.created.push_back(0);
  if (a.predicted_now.empty()) a.predicted_now.push_back(0);
  if (a.params.creation_delays.empty()) a.params.creation_delays.push_back(1);
  if (a.dpm.frontier.empty()) a.dpm.frontier.push_back(DynamicPolicyMap::Node{0, 1.0, 1, 0});
  if (s.spec.goal.empty()) s.spec.goal = "end";
  if (a.temporal_tokens.empty()) a.temporal_tokens.push_back(TemporalToken{1, 0, 1});
  if (a.free_hypotheses.empty()) a.free_hypotheses.push_back(0);
  if (a.active_count.empty()) a.active_count.push_back(3);
  if (a.studies.empty()) a.studies.push_back(Study{0, 1, 1, {Candidate{0, 1, 1, 0}}});
  if (a.study_marks.empty()) a.study_marks.emplace_back(0, 40);
  if (a.differentiated_now.empty()) a.differentiated_now.push_back(0);
  if (a.removed_now.empty()) a.removed_now.push_back(Removal{0, Hypothesis{}, true});
  if (a.kept_arcs.empty()) a.kept_arcs.push_back(0);
  return s;
}

}  // namespace

TEST_CASE("every field of the saved state is hashed and saved") {
  const AnimatState base = full_state();
  EmptyVectors empty;
  empty.visit(base);
  INFO("empty vectors in the fixture: " << Catch::Detail::stringify(empty.found));
  REQUIRE(empty.found.empty());
  const std::uint64_t hash = hash_fields(base);
  const std::string bytes = payload::encode(base);
  std::size_t leaves = 0;
  for (std::size_t k = 0;; ++k) {
    AnimatState changed = base;
    Perturb p{k};
    p.visit(changed);
    if (!p.done) break;
    ++leaves;
    INFO("field " << p.at);
    CHECK(hash_fields(changed) != hash);
    CHECK(payload::encode(changed) != bytes);
  }
  // The agent, its nested structs and the protocol: far more leaves than top-level fields.
  CHECK(leaves > 100);
}

TEST_CASE("the agent's and the animat's state hashes are those of their field lists") {
  Animat a(test::open_latent(5), Params{}, 5);
  a.run_trial(TrialSpec{});
  CHECK(a.agent().state_hash() == hash_fields(a.agent().snapshot()));
  CHECK(a.state_hash() == hash_fields(a.snapshot()));
  // And a saved state loads back to the same hash.
  const AnimatState s = a.snapshot();
  CHECK(hash_fields(payload::decode<AnimatState>(payload::encode(s), "animat")) == hash_fields(s));
}

// A struct that gained a field in its class version 2: files of version 1 load with the default.
// (In namespace srse, where the generic save and load are found for it.)
namespace srse {
struct EvolvingV1 {
  std::uint32_t a = 0;
  double b = 0;
};
struct Evolving {
  std::uint32_t a = 0;
  double b = 0;
  std::vector<std::uint32_t> c{7};
};
SRSE_FIELDS(EvolvingV1, "evolving") { v("a", s.a), v("b", s.b); }
SRSE_FIELDS(Evolving, "evolving") { v("a", s.a), v("b", s.b), v("c", s.c, 2, std::vector<std::uint32_t>{7}); }
}  // namespace srse
CEREAL_CLASS_VERSION(srse::EvolvingV1, 1)
CEREAL_CLASS_VERSION(srse::Evolving, 2)

TEST_CASE("a field added in a later class version loads from older files with its before value") {
  const std::string v1 = payload::encode(EvolvingV1{3, 0.5});
  const auto old = payload::decode<Evolving>(v1, "evolving");
  CHECK(old.a == 3);
  CHECK(old.b == 0.5);
  CHECK(old.c == std::vector<std::uint32_t>{7});
  const auto now = payload::decode<Evolving>(payload::encode(Evolving{4, 1.5, {1, 2}}), "evolving");
  CHECK(now.c == std::vector<std::uint32_t>{1, 2});
  // A version newer than the class's is refused by name.
  CHECK_THROWS_WITH(payload::decode<EvolvingV1>(payload::encode(Evolving{}), "evolving"),
                    Catch::Matchers::Contains("evolving state version 2 is newer than this srse (reads 1)"));
}
