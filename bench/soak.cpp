// bench/soak.cpp — srse-soak: a long run on a large maze, printing memory and time per step
// as it goes, so that a leak or a step cost that creeps up with the run's age shows.
//
//   srse-soak [--steps=N] [--every=K] [--size=W] [--seed=S]
//
// Generates a W×W grid maze (default 256, the grid-maze limit; carved by a depth-first search
// on the odd cells, then braided, start top-left, end bottom-right) into a temporary world
// file, opens it through the real grid-maze plugin, and runs one Animat for N steps
// (default 10^7) of exploratory trials of at most 10^6 steps (the paper's default
// exploration: no goal is asserted, so no DPM is built; λ, β and the rest are Params'
// defaults). Every K steps (default 10^6) it prints one line: steps so far, seconds, ns per
// step over the last K steps (wall clock, and CPU time, which a shared machine does not
// inflate), the resident set size (/proc/self/statm) and the heap in use (mallinfo2),
// hypotheses, signs and trials ended. Not part of the test suite (it takes
// minutes): build with -Dbenchmarks=enabled and run build-release/bench/srse-soak.
// Every random choice comes from srse::Rng, so two runs do exactly the same work.
#include <malloc.h>
#include <unistd.h>

#include <time.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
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
};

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
    if (arg == "--help") {
      std::puts("usage: srse-soak [--steps=N] [--every=K] [--size=W] [--seed=S]");
      std::exit(0);
    }
    if (unsigned_option(arg, "steps", 1, UINT64_MAX, o.steps)) continue;
    if (unsigned_option(arg, "every", 1, UINT64_MAX, o.every)) continue;
    if (unsigned_option(arg, "seed", 0, UINT64_MAX, o.seed)) continue;
    if (unsigned_option(arg, "size", 5, 256, size)) {
      o.size = static_cast<std::uint32_t>(size);
      continue;
    }
    throw std::invalid_argument("unknown option '" + std::string(arg) + "'");
  }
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

double resident_mib() {
  std::ifstream statm("/proc/self/statm");
  std::size_t total_pages = 0, resident_pages = 0;
  statm >> total_pages >> resident_pages;
  return static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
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

int run(const Options& o) {
  // A private directory for the world file, removed at the end.
  char dir_template[] = "/tmp/srse-soak-XXXXXX";
  if (mkdtemp(dir_template) == nullptr) throw std::runtime_error("cannot make a temporary directory");
  const std::filesystem::path dir = dir_template;
  const std::filesystem::path world_file = dir / "soak.maze";
  write_file(world_file, maze_text(o.size, o.seed));
  const auto source = WorldSource::open(world_file);
  Animat animat(source->create(o.seed), Params{}, o.seed);
  std::filesystem::remove_all(dir);  // the world has read its file

  TrialSpec spec;
  spec.max_steps = 1'000'000;
  std::printf("srse-soak: %ux%u maze, %llu steps, a line every %llu\n", o.size, o.size,
              static_cast<unsigned long long>(o.steps), static_cast<unsigned long long>(o.every));
  std::printf("%12s %9s %10s %10s %9s %9s %11s %8s %8s\n", "steps", "seconds", "ns/step",
              "cpu_ns/st", "rss_MiB", "heap_MiB", "hypotheses", "signs", "trials");
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  double last_cpu = cpu_seconds();
  std::uint64_t trials = 0;
  animat.begin_trial(spec);
  for (std::uint64_t step = 1; step <= o.steps; ++step) {
    if (animat.trial_over()) {
      animat.end_trial();
      ++trials;
      animat.begin_trial(spec);
    }
    animat.step();
    if (step % o.every == 0 || step == o.steps) {
      const auto now = std::chrono::steady_clock::now();
      const std::uint64_t span = step % o.every == 0 ? o.every : step % o.every;
      const double ns = std::chrono::duration<double, std::nano>(now - last).count() /
                        static_cast<double>(span);
      const double cpu = cpu_seconds();
      const double cpu_ns = (cpu - last_cpu) * 1e9 / static_cast<double>(span);
      last = now;
      last_cpu = cpu;
      std::printf("%12llu %9.2f %10.1f %10.1f %9.1f %9.1f %11zu %8zu %8llu\n",
                  static_cast<unsigned long long>(step),
                  std::chrono::duration<double>(now - start).count(), ns, cpu_ns, resident_mib(),
                  heap_mib(), animat.agent().hypotheses().size(), animat.agent().signs().size(),
                  static_cast<unsigned long long>(trials));
      std::fflush(stdout);
    }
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
