// srse merge — the shards of one sweep joined into the CSV and plots that the unsharded
// `srse sweep` writes, byte for byte (srse-merge(1)).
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

Shard load_shard(const std::string& file) {
  const std::string text = read_sweep_file(file, kMaxShardBytes, "a shard of srse sweep");
  try {
    return parse_shard_file(text, fnv1a);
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
    check_sweep_outputs(out_, sweep_files(out_, !no_plot_), !no_plot_, roles);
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
