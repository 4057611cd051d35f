// The viewer's Session (src/viewer/session.*), below the screen: what a long live run costs in
// memory, and that stepping back through its cache of recent states lands on exactly the state
// that running forward reached.
//
// This file replaces the global operator new to see the allocations a session makes: a
// timeline that grows by doubling a vector of whole events makes one allocation of hundreds of
// megabytes, and moves every event, as a live run passes 2^21 events (issue 21, item 0).
#include <catch2/catch.hpp>

#include <malloc.h>

#include <cstdlib>
#include <new>

#include "test_support.hpp"
#include "srse/rng.hpp"
#include "viewer/session.hpp"
#include "viewer/viewer.hpp"

namespace {

std::size_t g_largest = 0;     // the largest single allocation since tracking began
std::ptrdiff_t g_live = 0;     // bytes allocated and not freed since tracking began
bool g_tracking = false;

}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  if (g_tracking) {
    g_largest = std::max(g_largest, n);
    g_live += static_cast<std::ptrdiff_t>(malloc_usable_size(p));
  }
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept {
  if (p != nullptr && g_tracking) g_live -= static_cast<std::ptrdiff_t>(malloc_usable_size(p));
  std::free(p);
}
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }
// The nothrow forms too (std::stable_sort's buffer): every form that frees with the delete
// above must allocate with the new above (a sanitizer checks that they match).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return operator new(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { operator delete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { operator delete(p); }

namespace srse {
namespace {

std::unique_ptr<viewer::Session> live_latent(std::uint64_t trials) {
  RunConfig run;
  run.world_file = test::latent_maze().string();
  run.seed = 2;
  run.trials = trials;
  return viewer::Session::live(run, Params{});
}

TEST_CASE("a long live session grows in small pieces, a few bytes an event") {
  auto session = live_latent(1000000);
  for (int i = 0; i < 100000; ++i) REQUIRE(session->forward());
  g_largest = 0;
  g_live = 0;
  g_tracking = true;
  constexpr int kEvents = 300000;
  for (int i = 0; i < kEvents; ++i)
    if (!session->forward()) break;
  g_tracking = false;
  REQUIRE(session->size() == 100000 + kEvents);
  // No single allocation near the size of the timeline (a vector of 400000 whole events would
  // ask for 2^19 of them at once), and what stays allocated is a few bytes an event: the
  // events themselves and the seek points' budget, not a copy of every event's fields.
  INFO("largest allocation " << g_largest << " bytes, " << g_live << " bytes kept for " << kEvents << " events");
  CHECK(g_largest < (1u << 20));
  CHECK(g_live < 32 * kEvents);
}

}  // namespace
}  // namespace srse

namespace srse {
namespace {

// Every state a session passes through, by position, from running it forward once.
std::vector<std::uint64_t> forward_hashes(viewer::Session& s, std::size_t events) {
  std::vector<std::uint64_t> hashes = {s.animat().state_hash()};
  while (s.size() < events && s.forward()) hashes.push_back(s.animat().state_hash());
  return hashes;
}

TEST_CASE("stepping back and seeking through the kept states lands on the state running forward reached") {
  RunConfig run;
  run.world_file = (test::source_dir() / "worlds" / "aliased-corridors.maze").string();
  run.seed = 3;
  run.trials = 1000;
  Params params;
  params.differentiation = true;
  auto session = viewer::Session::live(run, params);
  const std::vector<std::uint64_t> hashes = forward_hashes(*session, 8000);
  REQUIRE(session->position() == hashes.size() - 1);
  // Back one event at a time across the first bands (the cursor moves into denser bands, whose
  // states are made again from their neighbours)...
  for (int i = 0; i < 3000; ++i) {
    REQUIRE(session->back());
    REQUIRE(session->animat().state_hash() == hashes[session->position()]);
  }
  // ... then seeks a chunk at a time to positions all over the timeline, forward and back.
  Rng rng(11, 1);
  for (int i = 0; i < 60; ++i) {
    const std::size_t to = uniform_below(rng, static_cast<std::uint32_t>(hashes.size()));
    for (int chunks = 1; !session->seek_to(to, 1000); ++chunks) REQUIRE(chunks < 100);
    REQUIRE(session->position() == to);
    REQUIRE(session->animat().state_hash() == hashes[to]);
  }
  // The kept states stay few: about kBand / kStride + log2(events / kBand) * kBand / kStride.
  CHECK(session->recent_states().size() <= 80);
}

TEST_CASE("viewing a run never changes it: drawn after every event, it goes as an undrawn one") {
  RunConfig run;
  run.world_file = test::latent_maze().string();
  run.seed = 6;
  run.trials = 6;
  run.goal = "end";
  run.goal_from_trial = 3;  // exploration, then valenced trials
  auto viewed = viewer::Session::live(run, Params{}), plain = viewer::Session::live(run, Params{});
  viewer::Viewer view(*viewed);
  std::size_t valenced = 0;
  while (plain->forward()) {
    REQUIRE(viewed->forward());
    Canvas screen(100, 30);
    view.draw(screen);  // the next decision, the path, the map: everything a screen asks
    REQUIRE(viewed->animat().state_hash() == plain->animat().state_hash());
    valenced += viewed->last_decision().mode == Mode::kValenced ? 1 : 0;
  }
  CHECK(valenced > 0);
  // ... and as the trial protocol runs it without a viewer at all.
  Animat animat(test::latent_source(), {}, Params{}, 6);
  for (std::uint64_t t = 1; t <= run.trials; ++t) animat.run_trial(trial_spec(run, t));
  CHECK(animat.state_hash() == viewed->animat().state_hash());
}

TEST_CASE("acting before the newest event discards the events after it, and says how many") {
  auto session = live_latent(1000);
  for (int i = 0; i < 300; ++i) REQUIRE(session->forward());
  session->seek(120);
  CHECK(session->future() == 180);
  session->set_control(viewer::Control::kOperator);
  const auto available = session->available();
  REQUIRE(!available.empty());
  REQUIRE(session->operator_step(available.front()));
  CHECK(session->size() == 121);
  CHECK(session->future() == 0);
  CHECK(session->message() == "discarded the 180 events after event 120");
}

}  // namespace
}  // namespace srse
