// bench/soak.cpp — srse-soak: a long run on a large maze, printing memory and time per step
// as it goes, so that a leak or a step cost that creeps up with the run's age shows.
//
//   srse-soak [--steps=N] [--every=K] [--size=W] [--seed=S]
//             [--world=FILE] [--differentiation=on|off] [--max-hypotheses=N]
//             [--goal-from-trial=T] [--trial-steps=N] [--aliased] [--csv=FILE] [--png=FILE]
//
// By default it generates a W×W grid maze (default 256, the grid-maze limit; carved by a
// depth-first search on the odd cells, then braided, start top-left, end bottom-right) into a
// temporary world file, opens it through the real grid-maze plugin, and runs one Animat for N
// steps (default 10^7) of exploratory trials of at most 10^6 steps (the paper's default
// exploration: no goal is asserted, so no DPM is built; λ, β and the rest are Params'
// defaults). --world runs on that world file instead (any plugin). Hypothesis management
// (paper §2.3) is off unless --differentiation=on or --max-hypotheses (the cap; 0 = none) say
// otherwise, and --goal-from-trial=T asserts the goal `end` in trial T and every later one (0,
// the default: never), as `srse run --goal end --goal-from-trial T` does. --trial-steps is the
// trial cap. --aliased is the management soak: --world=worlds/aliased-corridors.maze
// --differentiation=on --max-hypotheses=5000 --goal-from-trial=11 --trial-steps=5000 (options
// after it override each).
// Every K steps (default 10^6) it prints one line: steps so far, seconds, ns per step over the
// last K steps (wall clock, and CPU time, which a shared machine does not inflate), the
// resident set size and its peak (/proc/self/status VmRSS, VmHWM), the heap in use
// (mallinfo2), the live hypotheses, one past their largest id, signs, tokens (temporal ones
// included), the hypothesis store's memory_bytes(), the running totals of hypotheses
// differentiated, discarded and evicted, and the trials ended. --csv writes the same lines as
// CSV and --png plots RSS, heap and store over the steps with gnuplot (both written to a
// temporary name and renamed). Not part of the test suite (it takes minutes): build with
// -Dbenchmarks=enabled and run build-release/bench/srse-soak.
// Every random choice comes from srse::Rng, so two runs do exactly the same work.
#include <malloc.h>
#include <unistd.h>

#include <time.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "core/agent.hpp"
#include "run/animat.hpp"
#include "run/plugin_loader.hpp"
#include "srse/rng.hpp"

namespace {

using namespace srse;

struct Options {
  std::uint64_t steps = 10'000'000;
  std::uint64_t every = 1'000'000;
  std::uint32_t size = 256;
  std::uint64_t seed = 1;
  std::string world;  // empty: the generated maze
  bool differentiation = false;
  std::uint64_t max_hypotheses = 0;
  std::uint64_t goal_from_trial = 0;  // 0: never
  std::uint64_t trial_steps = 1'000'000;
  std::string csv, png;
};

/// Reads `--name=value` for a non-empty text; false if `arg` is not that option.
bool text_option(std::string_view arg, std::string_view name, std::string& out) {
  const std::string prefix = "--" + std::string(name) + "=";
  if (arg.substr(0, prefix.size()) != prefix) return false;
  out = std::string(arg.substr(prefix.size()));
  if (out.empty()) throw std::invalid_argument(std::string(name) + ": empty");
  return true;
}

/// Reads `--name=value` for an unsigned value in [lo, hi]; false if `arg` is not that option.
bool unsigned_option(std::string_view arg, std::string_view name, std::uint64_t lo,
                     std::uint64_t hi, std::uint64_t& out) {
  const std::string prefix = "--" + std::string(name) + "=";
  if (arg.substr(0, prefix.size()) != prefix) return false;
  const std::string_view text = arg.substr(prefix.size());
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
    throw std::invalid_argument(std::string(name) + ": '" + std::string(text) + "' is not in " +
                                std::to_string(lo) + ".." + std::to_string(hi));
  out = v;
  return true;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    std::uint64_t size = 0;
    std::string text;
    if (arg == "--help") {
      std::puts("usage: srse-soak [--steps=N] [--every=K] [--size=W] [--seed=S]\n"
                "                 [--world=FILE] [--differentiation=on|off] [--max-hypotheses=N]\n"
                "                 [--goal-from-trial=T] [--trial-steps=N] [--aliased]\n"
                "                 [--csv=FILE] [--png=FILE]");
      std::exit(0);
    }
    if (arg == "--aliased") {
      o.world = std::string(SRSE_SOURCE_DIR) + "/worlds/aliased-corridors.maze";
      o.differentiation = true;
      o.max_hypotheses = 5000;
      o.goal_from_trial = 11;
      o.trial_steps = 5000;
      continue;
    }
    if (text_option(arg, "differentiation", text)) {
      if (text != "on" && text != "off")
        throw std::invalid_argument("differentiation: '" + text + "' is not on or off");
      o.differentiation = text == "on";
      continue;
    }
    if (text_option(arg, "world", o.world)) continue;
    if (text_option(arg, "csv", o.csv)) continue;
    if (text_option(arg, "png", o.png)) continue;
    if (unsigned_option(arg, "max-hypotheses", 0, UINT64_MAX, o.max_hypotheses)) continue;
    if (unsigned_option(arg, "goal-from-trial", 0, UINT64_MAX, o.goal_from_trial)) continue;
    if (unsigned_option(arg, "trial-steps", 1, UINT64_MAX, o.trial_steps)) continue;
    if (unsigned_option(arg, "steps", 1, UINT64_MAX, o.steps)) continue;
    if (unsigned_option(arg, "every", 1, UINT64_MAX, o.every)) continue;
    if (unsigned_option(arg, "seed", 0, UINT64_MAX, o.seed)) continue;
    if (unsigned_option(arg, "size", 5, 256, size)) {
      o.size = static_cast<std::uint32_t>(size);
      continue;
    }
    throw std::invalid_argument("unknown option '" + std::string(arg) + "'");
  }
  if (!o.png.empty() && o.csv.empty())
    throw std::invalid_argument("png: needs --csv (gnuplot plots the CSV)");
  return o;
}

/// A perfect maze on the odd cells of a size × size grid (the last row and column stay walls
/// when size is even), carved by an iterative depth-first search with the project's draws.
std::string maze_text(std::uint32_t size, std::uint64_t seed) {
  const std::uint32_t cells = (size - 1) / 2;  // odd coordinates 1, 3, ..., 2·cells − 1
  std::vector<std::string> grid(size, std::string(size, '#'));
  std::vector<std::uint8_t> seen(std::size_t{cells} * cells, 0);
  Rng rng(seed, 0x6d617a65);  // a stream of its own
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0, 0}};
  seen[0] = 1;
  grid[1][1] = '.';
  while (!stack.empty()) {
    const auto [r, c] = stack.back();
    std::pair<std::uint32_t, std::uint32_t> next[4];
    std::uint32_t n = 0;
    if (r > 0 && !seen[(r - 1) * cells + c]) next[n++] = {r - 1, c};
    if (r + 1 < cells && !seen[(r + 1) * cells + c]) next[n++] = {r + 1, c};
    if (c > 0 && !seen[r * cells + c - 1]) next[n++] = {r, c - 1};
    if (c + 1 < cells && !seen[r * cells + c + 1]) next[n++] = {r, c + 1};
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const auto [nr, nc] = next[uniform_below(rng, n)];
    seen[nr * cells + nc] = 1;
    grid[r + nr + 1][c + nc + 1] = '.';  // the wall between the two cells
    grid[2 * nr + 1][2 * nc + 1] = '.';
    stack.emplace_back(nr, nc);
  }
  // Braided: a quarter of the walls left between neighbouring cells are removed, so that the
  // maze has loops and a random walk spreads through it as through a grid (in a perfect maze
  // it keeps returning to the start's subtree, and 10^7 steps would see a fraction of it).
  for (std::uint32_t r = 1; r + 1 < 2 * cells; ++r)
    for (std::uint32_t c = 1; c + 1 < 2 * cells; ++c)
      if ((r + c) % 2 == 1 && grid[r][c] == '#' && uniform_below(rng, 4) == 0) grid[r][c] = '.';
  grid[1][1] = 'S';
  grid[2 * cells - 1][2 * cells - 1] = 'G';
  std::string text = "; generated by srse-soak: a perfect maze, depth-first search\nname: soak-" +
                     std::to_string(size) + "\nplugin: grid-maze\nmask: walls\n";
  for (const std::string& row : grid) text += row + "\n";
  return text;
}

/// Writes `text` to `path` through a temporary name and a rename.
void write_file(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, path);
}

/// VmRSS and VmHWM of this process in MiB (/proc/self/status, "VmRSS:   1234 kB").
std::pair<double, double> resident_mib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  double rss = 0.0, hwm = 0.0;
  while (std::getline(status, line)) {
    double* out = line.rfind("VmRSS:", 0) == 0 ? &rss : line.rfind("VmHWM:", 0) == 0 ? &hwm : nullptr;
    if (out != nullptr) *out = std::strtod(line.c_str() + 6, nullptr) / 1024.0;
  }
  return {rss, hwm};
}

/// CPU seconds this process has used (on a shared machine, wall time also counts waiting).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double heap_mib() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<double>(mi.uordblks + mi.hblkhd) / (1024.0 * 1024.0);
}

/// One line of the table.
struct Row {
  std::uint64_t step = 0;
  double seconds = 0, ns = 0, cpu_ns = 0, rss = 0, hwm = 0, heap = 0;
  std::size_t hypotheses = 0, id_end = 0, signs = 0, tokens = 0;
  double store_kib = 0;
  std::uint64_t differentiated = 0, discarded = 0, evicted = 0, trials = 0;
};

// The same fields in the same order, as a table line and as a CSV line.
constexpr const char* kTableRow =
    "%11llu %8.1f %8.1f %9.1f %7.1f %7.1f %7.1f %7zu %7zu %6zu %6zu %9.1f %9llu %9llu %9llu %7llu\n";
constexpr const char* kCsvRow =
    "%llu,%.3f,%.1f,%.1f,%.2f,%.2f,%.2f,%zu,%zu,%zu,%zu,%.1f,%llu,%llu,%llu,%llu\n";

std::string format_row(const Row& r, const char* format) {
  char line[512];
  std::snprintf(line, sizeof line, format, static_cast<unsigned long long>(r.step), r.seconds,
                r.ns, r.cpu_ns, r.rss, r.hwm, r.heap, r.hypotheses, r.id_end, r.signs, r.tokens,
                r.store_kib, static_cast<unsigned long long>(r.differentiated),
                static_cast<unsigned long long>(r.discarded),
                static_cast<unsigned long long>(r.evicted),
                static_cast<unsigned long long>(r.trials));
  return line;
}

void write_csv(const std::filesystem::path& path, const std::vector<Row>& rows) {
  std::string text =
      "steps,seconds,ns_per_step,cpu_ns_per_step,rss_mib,hwm_mib,heap_mib,hypotheses,id_end,"
      "signs,tokens,store_kib,differentiated,discarded,evicted,trials\n";
  for (const Row& r : rows) text += format_row(r, kCsvRow);
  write_file(path, text);
}

/// Quotes a path for a gnuplot string ('...' with '' for a quote).
std::string gnuplot_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// RSS, heap and the store's bytes over the steps, and the live hypotheses on the second axis,
/// plotted by gnuplot from `csv` into `png` (a temporary name, then renamed).
void plot(const std::filesystem::path& csv, const std::filesystem::path& png,
          const std::string& title) {
  const std::string tmp = png.string() + ".tmp";
  const std::string script =
      "set terminal png size 900,540\nset output " + gnuplot_quoted(tmp) +
      "\nset datafile separator ','\nset key below\n"
      "set title " + gnuplot_quoted(title) + " noenhanced\nset xlabel 'steps'\n"
      "set ylabel 'MiB'\nset y2label 'live hypotheses'\nset ytics nomirror\nset y2tics\n"
      "set xrange [0:*]\nset yrange [0:*]\nset y2range [0:*]\nset grid\n"
      "plot " + gnuplot_quoted(csv.string()) + " using 1:5 with linespoints title 'VmRSS', "
      "'' using 1:6 with lines title 'VmHWM', '' using 1:7 with linespoints title 'heap', "
      "'' using 1:($12/1024) with linespoints title 'store', "
      "'' using 1:8 axes x1y2 with linespoints title 'hypotheses'\n";
  FILE* gp = popen("gnuplot", "w");
  if (gp == nullptr) throw std::runtime_error("cannot run gnuplot");
  std::fputs(script.c_str(), gp);
  if (pclose(gp) != 0) throw std::runtime_error(png.string() + ": gnuplot failed");
  std::filesystem::rename(tmp, png);
}

int run(const Options& o) {
  Params params;
  params.differentiation = o.differentiation;
  params.max_hypotheses = o.max_hypotheses;
  std::unique_ptr<Animat> made;
  std::string what;
  if (o.world.empty()) {
    // A private directory for the world file, removed once the world has read it.
    char dir_template[] = "/tmp/srse-soak-XXXXXX";
    if (mkdtemp(dir_template) == nullptr) throw std::runtime_error("cannot make a temporary directory");
    const std::filesystem::path dir = dir_template;
    const std::filesystem::path world_file = dir / "soak.maze";
    write_file(world_file, maze_text(o.size, o.seed));
    made = std::make_unique<Animat>(WorldSource::open(world_file), WorldParams{}, params, o.seed);
    std::filesystem::remove_all(dir);
    what = std::to_string(o.size) + "x" + std::to_string(o.size) + " maze";
  } else {
    made = std::make_unique<Animat>(WorldSource::open(o.world), WorldParams{}, params, o.seed);
    what = std::filesystem::path(o.world).filename().string();
  }
  Animat& animat = *made;
  const Agent& agent = animat.agent();

  TrialSpec spec;
  spec.max_steps = o.trial_steps;
  spec.goal = "end";
  std::printf("srse-soak: %s, %llu steps, a line every %llu; differentiation %s, "
              "max-hypotheses %llu, goal end from trial %llu%s, trials of at most %llu steps\n",
              what.c_str(), static_cast<unsigned long long>(o.steps),
              static_cast<unsigned long long>(o.every), o.differentiation ? "on" : "off",
              static_cast<unsigned long long>(o.max_hypotheses),
              static_cast<unsigned long long>(o.goal_from_trial),
              o.goal_from_trial == 0 ? " (never)" : "",
              static_cast<unsigned long long>(o.trial_steps));
  std::printf("%11s %8s %8s %9s %7s %7s %7s %7s %7s %6s %6s %9s %9s %9s %9s %7s\n", "steps",
              "seconds", "ns/step", "cpu_ns/st", "rss_MiB", "hwm_MiB", "heap_Mi", "hyps",
              "id_end", "signs", "tokens", "store_KiB", "differ", "discard", "evict", "trials");
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  double last_cpu = cpu_seconds();
  std::uint64_t trials = 0;
  std::vector<Row> rows;
  auto begin = [&] {
    spec.rewarded = o.goal_from_trial != 0 && animat.trials_done() + 1 >= o.goal_from_trial;
    animat.begin_trial(spec);
  };
  begin();
  for (std::uint64_t step = 1; step <= o.steps; ++step) {
    if (animat.trial_over()) {
      animat.end_trial();
      ++trials;
      begin();
    }
    animat.step();
    if (step % o.every == 0 || step == o.steps) {
      const auto now = std::chrono::steady_clock::now();
      const std::uint64_t span = step % o.every == 0 ? o.every : step % o.every;
      Row r;
      r.step = step;
      r.seconds = std::chrono::duration<double>(now - start).count();
      r.ns = std::chrono::duration<double, std::nano>(now - last).count() / static_cast<double>(span);
      const double cpu = cpu_seconds();
      r.cpu_ns = (cpu - last_cpu) * 1e9 / static_cast<double>(span);
      last = now;
      last_cpu = cpu;
      std::tie(r.rss, r.hwm) = resident_mib();
      r.heap = heap_mib();
      r.hypotheses = agent.hypotheses().size();
      r.id_end = agent.hypotheses().id_end();
      r.signs = agent.signs().size();
      r.tokens = agent.signs().token_count();
      r.store_kib = static_cast<double>(agent.hypotheses().memory_bytes()) / 1024.0;
      r.differentiated = agent.differentiated_count();
      r.discarded = agent.discarded_count();
      r.evicted = agent.evicted_count();
      r.trials = trials;
      std::fputs(format_row(r, kTableRow).c_str(), stdout);
      std::fflush(stdout);
      rows.push_back(r);
      if (!o.csv.empty()) write_csv(o.csv, rows);  // after every line: a cut-short run keeps its table
    }
  }
  if (!o.png.empty()) {
    plot(o.csv, o.png, "srse-soak: " + what + (o.differentiation ? ", differentiation on" : "") +
                           (o.max_hypotheses ? ", max-hypotheses " + std::to_string(o.max_hypotheses) : ""));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "srse: soak: %s\n", e.what());
    return 2;
  }
}
