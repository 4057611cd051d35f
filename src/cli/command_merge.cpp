// srse merge — the shards of one sweep joined into the CSV and plots that the unsharded
// `srse sweep` writes, byte for byte (srse-merge(1)).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "io/frame.hpp"
#include "io/results.hpp"
#include "run/sweep.hpp"

namespace srse::cli {

namespace {

namespace fs = std::filesystem;

/// A shard holds at most this many bytes: a bigger file is not one srse sweep wrote.
constexpr std::uintmax_t kMaxShardBytes = std::uintmax_t(1) << 32;

// The rows of a shard hold srse experiment's columns after the point and the axes, and the
// numbers the plot reads are numbers: a forged shard is refused by name here, not by the plot.
void check_columns(const Shard& shard) {
  const auto header = csv_fields(shard.header);
  const auto experiment = csv_fields(kResultsCsvHeader);
  std::size_t axes = 1;
  while (axes < header.size() && header[axes].compare(0, 2, "--") == 0) ++axes;
  if (header.size() != axes + experiment.size() ||
      !std::equal(experiment.begin(), experiment.end(), header.begin() + std::ptrdiff_t(axes)))
    throw std::runtime_error("line 6: the header is not that of srse sweep (point, the axes, then srse experiment's columns)");
  auto column = [&](const char* name) {
    return axes + std::size_t(std::find(experiment.begin(), experiment.end(), name) - experiment.begin());
  };
  const std::size_t trial = column("trial"), mean = column("mean");
  std::size_t line = 7;
  for (const auto& rows : shard.rows)
    for (const auto& row : text_lines(rows)) {
      const auto f = csv_fields(row);
      if (f[trial].empty() || f[trial].size() > 9 || f[trial].find_first_not_of("0123456789") != std::string::npos)
        throw std::runtime_error("line " + std::to_string(line) + ": trial '" + f[trial] + "' is not a trial number");
      if (f[mean].empty() || f[mean].find_first_not_of("0123456789.") != std::string::npos)
        throw std::runtime_error("line " + std::to_string(line) + ": mean '" + f[mean] + "' is not a number");
      ++line;
    }
}

Shard load_shard(const std::string& file) {
  // The first line is checked before the rest is read: a large file that is no shard is not read.
  const std::string text = read_sweep_file(file, kMaxShardBytes, "a shard of srse sweep", "# srse sweep shard ",
                                           "not a shard of srse sweep (no '# srse sweep shard K/N' line)");
  try {
    Shard shard = parse_shard_file(text, fnv1a);
    check_columns(shard);
    return shard;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
}

struct MergeCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
      ("out", po::value(&out_)->default_value(out_), "directory for the CSV and the plots")
      ("no-plot", po::bool_switch(&no_plot_), "write the CSV only (no gnuplot)");
    po::options_description hidden;
    hidden.add_options()("shard", po::value(&files_));
    po::positional_options_description pos;
    pos.add("shard", -1);
    if (!parse_options("merge", "SHARD... [options]", o, pos, hidden, args)) return false;
    if (files_.empty()) throw UsageError("missing SHARD files (srse sweep --shard K/N writes them)");
    require_nonempty(args, "out", out_);
    if (out_.empty()) throw UsageError("--out: must not be empty");
    return true;
  }

  int run() override {
    FileRoles roles;
    for (const auto& f : files_) roles.input("SHARD", f);
    // Every file of the results is checked: --no-plot removes older plots.
    check_sweep_outputs(out_, sweep_files(out_, true), !no_plot_, roles);
    std::vector<Shard> shards;
    for (const auto& f : files_) shards.push_back(load_shard(f));
    const std::string csv = merge_shards(shards, files_);
    for (const auto& f : write_sweep(csv, out_, !no_plot_)) std::printf("wrote %s\n", f.c_str());
    return 0;
  }

 private:
  std::vector<std::string> files_;
  std::string out_ = "results";
  bool no_plot_ = false;
};

}  // namespace

std::unique_ptr<Command> make_merge_command() { return std::make_unique<MergeCommand>(); }

}  // namespace srse::cli
