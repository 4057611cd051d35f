// bench/bench_view.cpp — srse-bench-view: what stepping back costs in the viewer on a long run.
//
//   BM_ViewerBack
//       a live viewer (srse view's defaults: differentiation on, seed 1) on the aliased T-maze,
//       taken to step 55000 with g, then `b` pressed 40 (and 4000) times in a row, the screen drawn at
//       100x30 after each press as the terminal does; a press that starts a seek counts until
//       the seek has landed (the ticks that take it there included). Reported per press:
//       mean_ms, max_ms and first_ms (the first press after the jump), in wall time.
//       Target (issue 21, item 15): at most 100 ms per press.
//   BM_ViewerForward
//       the same viewer stepping forward (space, drawn) at the newest event, for comparison: what
//       a step that runs the model costs with the drawing.
// Every random choice comes from the model's srse::Rng, so each run does the same work. Not part
// of the test suite: `meson test --benchmark view` or build/bench/srse-bench-view.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <vector>

#include "run/animat.hpp"
#include "viewer/session.hpp"
#include "viewer/viewer.hpp"

namespace {

using namespace srse;
using Clock = std::chrono::steady_clock;

constexpr int kWidth = 100, kHeight = 30;

std::unique_ptr<viewer::Session> aliased_tmaze() {
  RunConfig run;
  run.world_file = (std::filesystem::path(SRSE_SOURCE_DIR) / "worlds" / "tolman-honzik-14-aliased.tmaze").string();
  run.trials = 1000;  // srse view's default
  run.seed = 1;
  Params params;
  params.differentiation = true;  // srse view's command-line default
  return viewer::Session::live(run, params);
}

void press(viewer::Viewer& v, int key) {
  v.handle_key(key);
  while (v.seeking()) v.tick();  // a seek goes on between keys until it lands
  Canvas screen(kWidth, kHeight);
  v.draw(screen);
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A viewer on the aliased T-maze at step 55000 (reached with g, as a user would).
struct AtStep55000 {
  std::unique_ptr<viewer::Session> session = aliased_tmaze();
  viewer::Viewer view{*session};
  AtStep55000() {
    view.resize(kWidth, kHeight);
    view.handle_key('g');
    for (const char* c = "55000"; *c; ++c) view.handle_key(*c);
    press(view, viewer::kKeyEnter);
  }
};

void BM_ViewerBack(benchmark::State& state) {
  const auto presses = static_cast<int>(state.range(0));
  std::vector<double> times;
  for (auto _ : state) {
    state.PauseTiming();
    AtStep55000 at;
    state.ResumeTiming();
    for (int i = 0; i < presses; ++i) {
      const auto t0 = Clock::now();
      press(at.view, 'b');
      times.push_back(ms_since(t0));
    }
  }
  double sum = 0;
  for (double t : times) sum += t;
  state.counters["mean_ms"] = sum / static_cast<double>(times.size());
  state.counters["max_ms"] = *std::max_element(times.begin(), times.end());
  state.counters["first_ms"] = times.front();
}
BENCHMARK(BM_ViewerBack)->ArgName("presses")->Arg(40)->Arg(4000)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ViewerForward(benchmark::State& state) {
  AtStep55000 at;
  for (auto _ : state) press(at.view, ' ');
}
BENCHMARK(BM_ViewerForward)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
