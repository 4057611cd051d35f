// srse sweep — a grid of `srse experiment` runs, whole or one shard of it, or the Slurm job
// script that runs its shards (srse-sweep(1)).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <tuple>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "io/frame.hpp"
#include "io/results.hpp"
#include "io/scripts.hpp"
#include "run/sweep.hpp"
#include "run/world_calls.hpp"
#include "version.hpp"

namespace srse::cli {

namespace fs = std::filesystem;

namespace {

/// A sweep spec is a few lines: a bigger file is not one.
constexpr std::uintmax_t kMaxSpecBytes = std::uintmax_t(1) << 20;

// While it lives, standard output goes to /dev/null: what a point's `srse experiment` prints.
class QuietStdout {
 public:
  QuietStdout() {
    std::cout.flush();
    std::fflush(stdout);
    saved_ = ::dup(1);
    if (saved_ < 0) throw std::runtime_error(std::string("standard output: ") + std::strerror(errno));
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null < 0) throw std::runtime_error(std::string("/dev/null: ") + std::strerror(errno));
    ::dup2(null, 1);
    ::close(null);
  }
  ~QuietStdout() {
    std::cout.flush();
    std::fflush(stdout);
    ::dup2(saved_, 1);
    ::close(saved_);
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};

// The private directory the points write their CSV into: made anew, with a unique name, by
// exclusive creation (mkdtemp: mode 0700, never an existing directory or a link planted under
// its name), and removed with what is in it (remove_all follows no link), also when srse is
// interrupted (io/cleanup.hpp).
class ScratchDirectory {
 public:
  explicit ScratchDirectory(const fs::path& dir) {
    std::string name = (dir / ".sweep-points.XXXXXX").string();
    if (::mkdtemp(name.data()) == nullptr)
      throw std::runtime_error("--out " + dir.string() + ": cannot make a scratch directory in it: " +
                               std::strerror(errno));
    path_ = name;
    guard_ = std::make_unique<CleanupGuard>(CleanupGuard::TemporaryDirectory{}, name);
  }
  ~ScratchDirectory() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  std::unique_ptr<CleanupGuard> guard_;
};

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// Whether Slurm takes `dir` literally in an #SBATCH line (which has no quoting of its own).
bool slurm_plain(const std::string& dir) {
  if (dir.empty()) return false;
  for (const char c : dir)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
          std::string_view("/._+,=@:-").find(c) != std::string_view::npos))
      return false;
  return true;
}

struct SweepCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
      ("out", po::value(&out_)->default_value(out_), "directory for the CSV and the plots, or the shard's file")
      ("shard", po::value(&shard_), "run only shard K of N (K/N, 0 <= K < N): the points i with i mod N == K")
      ("no-plot", po::bool_switch(&no_plot_), "write the CSV only (no gnuplot)")
      ("emit", po::value(&emit_), "print a job script instead of running: 'slurm' (a job array)")
      ("shards", po::value(&shards_), "with --emit: the number of shards (default: one per point)");
    po::variables_map vm;
    if (!parse_with_file("sweep", "SPEC", o, spec_file_, args, &vm)) return false;
    if (spec_file_.empty()) throw UsageError("missing SPEC (a sweep spec file, see srse-sweep(1))");
    require_nonempty(args, "out", out_);
    if (out_.empty()) throw UsageError("--out: must not be empty");
    if (vm.count("shard")) {
      try {
        shard_id_ = parse_shard(shard_, kMaxSweepPoints);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--shard: ") + e.what());
      }
      sharded_ = true;
    }
    if (vm.count("emit") && emit_ != "slurm") throw UsageError("--emit: unknown '" + emit_ + "' (slurm)");
    if (vm.count("emit") && sharded_) throw UsageError("--emit: the job script runs every shard; give no --shard");
    if (vm.count("shards") && !vm.count("emit")) throw UsageError("--shards: only with --emit (a run takes --shard K/N)");
    if (vm.count("shards")) require_range("shards", shards_, 1, kMaxSweepPoints);
    return true;
  }

  int run() override {
    const SweepSpec spec = parse_sweep_spec(read_sweep_file(spec_file_, kMaxSpecBytes, "a sweep spec"), spec_file_);
    FileRoles roles;
    roles.input("SPEC", spec_file_);
    std::string experiment_header;  // every point's CSV header, the same
    const std::uint64_t spec_hash = check_points(spec, roles, experiment_header);
    if (!emit_.empty()) return emit_slurm(spec);

    const ShardId id = sharded_ ? shard_id_ : ShardId{0, 1};
    const fs::path dir = out_;
    // Without --shard, every file of the sweep's results is checked: --no-plot removes older plots.
    const std::vector<fs::path> outputs =
        sharded_ ? std::vector<fs::path>{dir / shard_file_name(id)} : sweep_files(dir, true);
    check_sweep_outputs(dir, outputs, !sharded_ && !no_plot_, roles);

    Shard shard;
    shard.version = kVersion;
    shard.spec_hash = spec_hash;
    shard.id = id;
    shard.points = spec.points();
    shard.indices = shard_points(id, spec.points());
    std::vector<std::string> axes;
    for (const auto& a : spec.axes) axes.push_back(a.name);
    shard.header = sweep_header(axes, experiment_header);
    check_output_directory(dir, "--out");
    const ScratchDirectory scratch(dir);
    std::size_t done = 0;
    for (const std::uint64_t i : shard.indices) {
      const auto start = std::chrono::steady_clock::now();  // reported only
      shard.rows.push_back(sweep_rows(i, spec.values(i), run_point(spec, i, scratch.path(), experiment_header)));
      const std::string what = spec.axes.empty() ? "" : " " + spec.describe(i) + ":";
      std::printf("point %llu (%zu of %zu%s):%s %.2f s\n", static_cast<unsigned long long>(i), ++done,
                  shard.indices.size(), sharded_ ? (" in shard " + shard_).c_str() : "", what.c_str(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::fflush(stdout);
    }
    std::vector<fs::path> written = outputs;
    if (sharded_) {
      write_file_atomically(outputs[0], format_shard(shard, fnv1a));
    } else {
      // The unsharded sweep is the merge of its one shard: the same bytes by construction.
      written = write_sweep(merge_shards({shard}, {spec_file_}), dir, !no_plot_);
    }
    for (const auto& f : written) std::printf("wrote %s\n", f.c_str());
    return 0;
  }

 private:
  static std::string shard_file_name(ShardId id) {
    return "sweep-shard-" + std::to_string(id.k) + "-of-" + std::to_string(id.n) + ".csv";
  }

  // "FILE:LINE: point I (AXES): " for a failure of point i, about the options `about` when the
  // message names none.
  static std::string at_point(const SweepSpec& spec, std::uint64_t i, const std::string& message,
                              const std::vector<std::string>& about = {}) {
    return spec.where(message, i, about) + "point " + std::to_string(i) +
           (spec.axes.empty() ? "" : " (" + spec.describe(i) + ")") + ": ";
  }

  // Every point of the grid is checked before any runs, and every shard checks all of them, so
  // that a bad value fails each shard at once, not one shard after hours: its options (parsed
  // by srse experiment itself), its world file and plugin (opened), its world parameters (a
  // world made with them), each distinct world once. Each world file and plugin file a point
  // reads is an input the outputs must not be. Returns the sweep's identity, hashed into every
  // shard: the grid (the spec's canonical text) and the bytes of the world files and the name
  // and version of the plugins the points read, so that shards run on other worlds or plugins
  // are not merged.
  // `header` is set to the experiment's CSV header, which must be the same at every point (a
  // world's routes are columns).
  static std::uint64_t check_points(const SweepSpec& spec, FileRoles& roles, std::string& header) {
    std::string identity = spec.canonical();
    try {  // the protocol's bytes: a shipped experiment's or a file's, wherever it is found
      fs::path protocol;
      (void)read_protocol(spec.experiment, protocol);
      identity += "protocol " + hex(file_hash(protocol)) + "\n";
    } catch (const std::exception& e) {
      throw std::runtime_error(spec.file + ":" + std::to_string(spec.experiment_line) + ": " + e.what());
    }
    using WorldKey = std::tuple<std::string, std::string, std::string,
                                std::vector<std::pair<std::string, std::string>>>;
    std::set<WorldKey> checked;
    std::set<std::string> inputs;
    for (std::uint64_t i = 0; i < spec.points(); ++i) {
      ExperimentConfig c;
      try {
        c = parse_experiment(spec.arguments(i));
      } catch (const UsageError& e) {
        throw std::runtime_error(spec.where(e.what(), i) + e.what() +
                                 (spec.axes.empty() ? "" : " (point " + std::to_string(i) + ": " + spec.describe(i) + ")"));
      } catch (const std::exception& e) {
        throw std::runtime_error(at_point(spec, i, e.what()) + e.what());
      }
      if (!c.variants.empty())  // a point's CSV is the experiment's header and rows, no more
        throw std::runtime_error(at_point(spec, i, "") + c.name + ": a protocol with variants (vary." +
                                 c.variants.front() + ") cannot be swept (its CSV has a column for each variant)");
      if (inputs.insert("w" + c.world_file).second) roles.input("the world file of point " + std::to_string(i), c.world_file);
      if (c.plugin.find('/') != std::string::npos && inputs.insert("p" + c.plugin).second)
        roles.input("the --plugin of point " + std::to_string(i), c.plugin);
      if (!checked.insert({c.name, c.world_file, c.plugin, c.world_params}).second) continue;
      try {
        const CheckedWorld world = check_experiment_world(c);
        // The bytes, not the path: a default world found elsewhere on another machine is the same.
        identity += "world " + hex(world.source->hash()) + " plugin " + world.source->plugin().name() + " " +
                    world.source->plugin().version() + "\n";
        const std::string point_header = results_csv_header(world.counters, world.routes, c.variants, c.knowledge);
        if (!header.empty() && point_header != header)
          throw std::runtime_error("its world's counters or routes are not those of the points before it "
                                   "(the CSV's columns differ)");
        header = point_header;
      } catch (const std::exception& e) {  // about the world, its plugin or its parameters
        throw std::runtime_error(at_point(spec, i, e.what(), {"world", "plugin", "param"}) + e.what());
      }
    }
    return fnv1a(identity);
  }

  // Runs point i as `srse experiment` with its CSV in `scratch`; returns the CSV's rows.
  std::string run_point(const SweepSpec& spec, std::uint64_t i, const fs::path& scratch,
                        const std::string& experiment_header) const {
    auto args = spec.arguments(i);
    args.push_back("--out=" + scratch.string());
    args.push_back("--no-plot");
    const fs::path csv = results_files(parse_experiment(args).name, scratch, false).at(0);  // a protocol's name
    const CleanupGuard remove_if_interrupted(CleanupGuard::TemporaryFile{}, csv.string());
    try {
      auto cmd = make_experiment_command();
      (void)cmd->setup(args);
      QuietStdout quiet;
      if (cmd->run() != 0) throw std::runtime_error("the experiment failed");
    } catch (const std::exception& e) {
      throw std::runtime_error(at_point(spec, i, e.what()) + e.what());
    }
    std::string text = read_sweep_file(csv, std::uintmax_t(1) << 32, "a point's results");
    fs::remove(csv);
    const std::string header = experiment_header + "\n";
    if (text.compare(0, header.size(), header) != 0)
      throw std::runtime_error(csv.string() + ": not the CSV of srse experiment");
    return text.substr(header.size());
  }

  // The job script follows the rule of io/scripts.hpp: every path in it is a shell_quote word,
  // comments too (one line each whatever the bytes); #SBATCH lines have no quoting, so the
  // directory is given to --chdir only when Slurm takes it literally, and the job changes to it
  // itself in any case.
  int emit_slurm(const SweepSpec& spec) const {
    const std::uint64_t n = shards_ ? std::min<std::uint64_t>(shards_, spec.points()) : spec.points();
    std::error_code ec;
    const fs::path exe = fs::canonical("/proc/self/exe", ec);
    const std::string cwd = fs::current_path().string();
    const fs::path spec_path = fs::absolute(spec_file_), out = fs::absolute(out_);
    const std::string srse = shell_quote(exe.string());
    const std::string merge = srse + " merge " + shell_quote(out.string()) + "/sweep-shard-*-of-" +
                              std::to_string(n) + ".csv --out " + shell_quote(out.string());
    std::string s = "#!/bin/bash\n";
    s += "# srse sweep " + shell_quote(spec_file_) + " as a Slurm job array: " + std::to_string(spec.points()) +
         " grid points of " + spec.experiment + " in " + std::to_string(n) + " shards (srse-sweep(1)).\n";
    s += "# Submit it with: sbatch FILE (sbatch --wait FILE to wait for every task); then merge with\n";
    s += "#   " + merge + "\n";
    s += "#SBATCH --job-name=srse-sweep\n";
    s += "#SBATCH --array=0-" + std::to_string(n - 1) + "\n";
    s += "#SBATCH --ntasks=1\n";
    if (slurm_plain(cwd)) s += "#SBATCH --chdir=" + cwd + "\n";
    s += "set -eu\n";
    s += "cd -- " + shell_quote(cwd) + "\n";
    s += "exec " + srse + " sweep " + shell_quote(spec_path.string()) + " --shard \"$SLURM_ARRAY_TASK_ID/" +
         std::to_string(n) + "\" --out " + shell_quote(out.string()) + "\n";
    std::fputs(s.c_str(), stdout);
    return 0;
  }

  std::string spec_file_, out_ = "results", shard_, emit_;
  std::uint64_t shards_ = 0;
  ShardId shard_id_;
  bool sharded_ = false, no_plot_ = false;
};

}  // namespace

std::string read_sweep_file(const fs::path& path, std::uintmax_t max_bytes, const std::string& what,
                            const std::string& first, const std::string& not_first) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) throw std::runtime_error(path.string() + ": no such file");
  if (!fs::is_regular_file(status)) throw std::runtime_error(path.string() + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read: " + std::strerror(errno));
  // What the file must begin with is read and checked first: a large file that is not one is
  // refused before the rest of it is read.
  std::string text(first.size(), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text != first) throw std::runtime_error(path.string() + ": " + not_first);
  const auto size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot read: " + ec.message());
  if (size > max_bytes)
    throw std::runtime_error(path.string() + ": " + std::to_string(size) + " bytes, more than " + what +
                             " has (at most " + std::to_string(max_bytes) + ")");
  if (size < text.size()) throw std::runtime_error(path.string() + ": cannot read (it changed while being read?)");
  const std::size_t start = text.size();
  text.resize(size);
  if (!in.read(text.data() + start, static_cast<std::streamsize>(size - start)) ||
      in.peek() != std::ifstream::traits_type::eof())
    throw std::runtime_error(path.string() + ": cannot read (it changed while being read?)");
  return text;
}

void check_sweep_outputs(const fs::path& dir, const std::vector<fs::path>& outputs, bool plot,
                         FileRoles& roles) {
  probe_output_directory(dir, "--out");
  if (plot) check_plotter();
  for (const auto& f : outputs) {
    check_existing_output(f, "--out");
    roles.output("--out", f);
  }
  roles.check();
}

std::unique_ptr<Command> make_sweep_command() { return std::make_unique<SweepCommand>(); }

}  // namespace srse::cli
