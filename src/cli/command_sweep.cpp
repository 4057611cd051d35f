// srse sweep — a grid of `srse experiment` runs, whole or one shard of it (srse-sweep(1)); and
// the outputs that srse merge writes the same way (write_sweep).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "io/frame.hpp"
#include "io/results.hpp"
#include "run/sweep.hpp"
#include "version.hpp"

namespace srse::cli {

namespace fs = std::filesystem;

namespace {

/// A sweep spec is a few lines: a bigger file is not one.
constexpr std::uintmax_t kMaxSpecBytes = std::uintmax_t(1) << 20;

// Runs gnuplot on `script` with the variables `vars` (-e) and waits; registered with
// io/cleanup.hpp from before it exists, so an interrupted srse never leaves it running.
void run_gnuplot(const std::string& vars, const std::string& script) {
  const char* argv[] = {"gnuplot", "-e", vars.c_str(), script.c_str(), nullptr};
  std::unique_ptr<CleanupGuard> guard;
  pid_t pid;
  {
    SignalBlock block;  // no interruption between fork and registration
    pid = ::fork();
    if (pid == 0) {
      sigset_t none;
      sigemptyset(&none);
      ::pthread_sigmask(SIG_SETMASK, &none, nullptr);
      const int null = ::open("/dev/null", O_WRONLY);  // srse's one line says what failed
      if (null >= 0) ::dup2(null, 1), ::dup2(null, 2);
      ::execvp(argv[0], const_cast<char* const*>(argv));
      ::_exit(127);
    }
    if (pid < 0) throw std::runtime_error(std::string("gnuplot: cannot start: ") + std::strerror(errno));
    guard = std::make_unique<CleanupGuard>(CleanupGuard::ChildProcess{}, pid);
  }
  siginfo_t info{};  // wait without reaping first, so that the pid cannot be reused meanwhile
  while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("gnuplot: cannot wait: ") + std::strerror(errno));
  guard.reset();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(WIFEXITED(status) && WEXITSTATUS(status) == 127
                                 ? "gnuplot: not found (install gnuplot-nox, or give --no-plot)"
                                 : "gnuplot failed on " + script + " (run it to see why)");
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}


// While it lives, standard output goes to /dev/null: what a point's `srse experiment` prints.
class QuietStdout {
 public:
  QuietStdout() {
    std::cout.flush();
    std::fflush(stdout);
    saved_ = ::dup(1);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ < 0 || null < 0) throw std::runtime_error(std::string("/dev/null: ") + std::strerror(errno));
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

// The directory the points write their CSV into, removed with what is in it.
struct ScratchDirectory {
  fs::path path;
  ~ScratchDirectory() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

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
    // Every point's options are checked before any runs, and every shard checks all of them:
    // a bad value fails each shard at once, not one shard after hours.
    for (std::uint64_t i = 0; i < spec.points(); ++i) {
      try {
        if (!make_experiment_command()->setup(spec.arguments(i)))
          throw std::runtime_error(spec.where("") + "the options ask for help, not a run");
      } catch (const UsageError& e) {
        throw std::runtime_error(spec.where(e.what()) + e.what() +
                                 (spec.axes.empty() ? "" : " (point " + std::to_string(i) + ": " + spec.describe(i) + ")"));
      }
    }
    if (!emit_.empty()) return emit_slurm(spec);

    const ShardId id = sharded_ ? shard_id_ : ShardId{0, 1};
    const fs::path dir = out_;
    const std::vector<fs::path> outputs =
        sharded_ ? std::vector<fs::path>{dir / shard_file_name(id)} : sweep_files(dir, !no_plot_);
    FileRoles roles;
    roles.input("SPEC", spec_file_);
    check_sweep_outputs(dir, outputs, !sharded_ && !no_plot_, roles);

    Shard shard;
    shard.version = kVersion;
    shard.spec_hash = fnv1a(spec.canonical());
    shard.id = id;
    shard.points = spec.points();
    shard.indices = shard_points(id, spec.points());
    std::vector<std::string> axes;
    for (const auto& a : spec.axes) axes.push_back(a.name);
    shard.header = sweep_header(axes, kResultsCsvHeader);
    check_output_directory(dir, "--out");
    // Named by host and pid: the shards of one sweep may share DIR over a network file system.
    char host[256] = "";
    (void)::gethostname(host, sizeof host - 1);
    ScratchDirectory scratch{dir / (".sweep-points." + std::string(host) + "." + std::to_string(::getpid()))};
    fs::create_directory(scratch.path);
    std::size_t done = 0;
    for (const std::uint64_t i : shard.indices) {
      const auto start = std::chrono::steady_clock::now();  // reported only
      shard.rows.push_back(sweep_rows(i, spec.values(i), run_point(spec, i, scratch.path)));
      const std::string what = spec.axes.empty() ? "" : " " + spec.describe(i) + ":";
      std::printf("point %llu (%zu of %zu%s):%s %.2f s\n", static_cast<unsigned long long>(i), ++done,
                  shard.indices.size(), sharded_ ? (" in shard " + shard_).c_str() : "", what.c_str(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::fflush(stdout);
    }
    if (sharded_) {
      write_file_atomically(outputs[0], format_shard(shard, fnv1a));
    } else {
      // The unsharded sweep is the merge of its one shard: the same bytes by construction.
      (void)write_sweep(merge_shards({shard}, {spec_file_}), dir, !no_plot_);
    }
    for (const auto& f : outputs) std::printf("wrote %s\n", f.c_str());
    return 0;
  }

 private:
  static std::string shard_file_name(ShardId id) {
    return "sweep-shard-" + std::to_string(id.k) + "-of-" + std::to_string(id.n) + ".csv";
  }

  // Runs point i as `srse experiment` with its CSV in `scratch`; returns the CSV's rows.
  std::string run_point(const SweepSpec& spec, std::uint64_t i, const fs::path& scratch) const {
    auto args = spec.arguments(i);
    args.push_back("--out=" + scratch.string());
    args.push_back("--no-plot");
    const fs::path csv = results_files(spec.experiment, scratch, false).at(0);
    const CleanupGuard remove_if_interrupted(CleanupGuard::TemporaryFile{}, csv.string());
    try {
      auto cmd = make_experiment_command();
      (void)cmd->setup(args);
      QuietStdout quiet;
      if (cmd->run() != 0) throw std::runtime_error("the experiment failed");
    } catch (const std::exception& e) {
      const std::string point = spec.axes.empty() ? "" : " (" + spec.describe(i) + ")";
      throw std::runtime_error(spec.where(e.what()) + "point " + std::to_string(i) + point + ": " + e.what());
    }
    std::string text = read_sweep_file(csv, std::uintmax_t(1) << 32, "a point's results");
    fs::remove(csv);
    const std::string header = std::string(kResultsCsvHeader) + "\n";
    if (text.compare(0, header.size(), header) != 0)
      throw std::runtime_error(csv.string() + ": not the CSV of srse experiment");
    return text.substr(header.size());
  }

  int emit_slurm(const SweepSpec& spec) const {
    const std::uint64_t n = shards_ ? std::min<std::uint64_t>(shards_, spec.points()) : spec.points();
    std::error_code ec;
    const fs::path exe = fs::canonical("/proc/self/exe", ec);
    const fs::path cwd = fs::current_path();
    const fs::path spec_path = fs::absolute(spec_file_), out = fs::absolute(out_);
    const std::string merge = shell_quote(exe.string()) + " merge " + shell_quote(out.string()) +
                              "/sweep-shard-*-of-" + std::to_string(n) + ".csv --out " + shell_quote(out.string());
    std::string s = "#!/bin/bash\n";
    s += "# srse sweep " + spec_file_ + " as a Slurm job array: " + std::to_string(spec.points()) +
         " grid points of " + spec.experiment + " in " + std::to_string(n) + " shards (srse-sweep(1)).\n";
    s += "# Submit it with: sbatch FILE (sbatch --wait FILE to wait for every task); then merge with\n";
    s += "#   " + merge + "\n";
    s += "#SBATCH --job-name=srse-sweep\n";
    s += "#SBATCH --array=0-" + std::to_string(n - 1) + "\n";
    s += "#SBATCH --ntasks=1\n";
    s += "#SBATCH --chdir=" + cwd.string() + "\n";
    s += "set -eu\n";
    s += "exec " + shell_quote(exe.string()) + " sweep " + shell_quote(spec_path.string()) + " --shard \"$SLURM_ARRAY_TASK_ID/" +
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

std::string read_sweep_file(const fs::path& path, std::uintmax_t max_bytes, const std::string& what) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) throw std::runtime_error(path.string() + ": no such file");
  if (!fs::is_regular_file(status)) throw std::runtime_error(path.string() + ": not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot read: " + ec.message());
  if (size > max_bytes)
    throw std::runtime_error(path.string() + ": " + std::to_string(size) + " bytes, more than " + what +
                             " has (at most " + std::to_string(max_bytes) + ")");
  std::ifstream in(path, std::ios::binary);
  std::string text(size, '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size)) || in.peek() != std::ifstream::traits_type::eof())
    throw std::runtime_error(path.string() + ": cannot read (it changed while being read?)");
  return text;
}

std::vector<fs::path> sweep_files(const fs::path& dir, bool plot) {
  std::vector<fs::path> files = {dir / "sweep.csv"};
  if (plot)
    for (const char* name : {"sweep.dat", "sweep.gp", "sweep.png", "sweep.svg"}) files.push_back(dir / name);
  return files;
}

void check_sweep_outputs(const fs::path& dir, const std::vector<fs::path>& outputs, bool plot,
                         FileRoles& roles) {
  probe_output_directory(dir, "--out");
  if (plot) check_plotter();
  for (const auto& f : outputs) {
    try {
      (void)output_target(f);  // an existing output must be a regular file
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("--out ") + e.what());
    }
    roles.output("--out", f);
  }
  roles.check();
}

std::vector<fs::path> write_sweep(const std::string& csv, const fs::path& dir, bool plot) {
  check_output_directory(dir, "--out");
  const auto files = sweep_files(dir, plot);
  std::vector<std::unique_ptr<PendingFile>> pending;
  for (const auto& f : files) pending.push_back(std::make_unique<PendingFile>(f));
  pending[0]->write(csv);
  if (plot) {
    std::string data;
    pending[2]->write(sweep_plot(csv, data));
    pending[1]->write(data);
    try {
      run_gnuplot("data=" + gnuplot_string(pending[1]->temporary()) + "; png=" +
                      gnuplot_string(pending[3]->temporary()) + "; svg=" + gnuplot_string(pending[4]->temporary()),
                  pending[2]->temporary());
    } catch (const std::exception& e) {
      // The numbers are kept (the script redraws them); older images are removed.
      commit_all({pending[0].get(), pending[1].get(), pending[2].get()});
      for (std::size_t i = 3; i < files.size(); ++i) {
        std::error_code ec;
        fs::remove(files[i], ec);
      }
      throw std::runtime_error("plot: " + std::string(e.what()) + "; wrote " + files[0].string() +
                               ", sweep.dat and sweep.gp, no images");
    }
  }
  std::vector<PendingFile*> all;
  for (auto& p : pending) all.push_back(p.get());
  commit_all(all);
  return files;
}

std::unique_ptr<Command> make_sweep_command() { return std::make_unique<SweepCommand>(); }

}  // namespace srse::cli
