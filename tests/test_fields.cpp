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
  void operator()(const char* name, T& x) {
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
      for_each_field(x, *this);
    }
  }
};

// A state in which every vector of the agent has elements: a valenced trial after learning,
// stopped in the middle of a step.
AnimatState rich_state() {
  Animat a(test::open_latent(3), Params{}, 3);
  for (int t = 0; t < 4; ++t) a.run_trial(TrialSpec{});
  TrialSpec rewarded;
  rewarded.rewarded = true;
  a.begin_trial(rewarded);
  for (int i = 0; i < 3 && !a.trial_over(); ++i) a.step();
  return a.snapshot();
}

}  // namespace

TEST_CASE("every field of the saved state is hashed and saved") {
  const AnimatState base = rich_state();
  REQUIRE_FALSE(base.agent.hypotheses.empty());
  REQUIRE_FALSE(base.agent.trace.empty());
  REQUIRE_FALSE(base.agent.goals.empty());
  REQUIRE_FALSE(base.agent.dpm.settled.empty());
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
  CHECK(leaves > 80);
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
