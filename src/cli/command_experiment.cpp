// srse experiment — the paper's experiments over many animats (srse-experiment(1)).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "io/results.hpp"
#include "run/experiment.hpp"
#include "run/plugin_loader.hpp"

#ifndef SRSE_INSTALL_WORLD_DIR
#define SRSE_INSTALL_WORLD_DIR ""
#endif
#ifndef SRSE_WORLD_DIR_FROM_BIN
#define SRSE_WORLD_DIR_FROM_BIN ""
#endif

namespace srse::cli {

namespace {

namespace fs = std::filesystem;

// The default world file `worlds/NAME`: relative to the current directory (the source tree), else
// the installed copy, beside this executable's prefix (an installed srse, also relocated or
// staged) or in the configured datadir. Throws when none exists.
std::string default_world_file(const std::string& relative) {
  std::error_code ec;
  if (fs::is_regular_file(relative, ec)) return relative;
  std::vector<fs::path> dirs;
  if (const fs::path from_bin = SRSE_WORLD_DIR_FROM_BIN; !from_bin.empty() && !running_from_build_tree()) {
    const fs::path exe = fs::canonical("/proc/self/exe", ec);
    if (!ec) dirs.push_back((exe.parent_path() / from_bin).lexically_normal());
  }
  if (const fs::path installed = SRSE_INSTALL_WORLD_DIR; !installed.empty()) dirs.push_back(installed);
  for (const auto& dir : dirs) {
    const fs::path file = dir / fs::path(relative).filename();
    if (fs::is_regular_file(file, ec)) return file.string();
  }
  std::string where;  // each directory once: the two are the same in an install at its prefix
  for (std::size_t i = 0; i < dirs.size(); ++i)
    if (std::find(dirs.begin(), dirs.begin() + i, dirs[i]) == dirs.begin() + i)
      where += (where.empty() ? "" : " nor in ") + dirs[i].string();
  throw std::runtime_error("--world: " + relative + " (the default) is not in the current directory" +
                           (where.empty() ? "" : " nor in " + where) + "; give --world FILE");
}

// A progress bar on stderr, only when stderr is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), tty_(::isatty(2) == 1) {}
  void update(std::size_t done, std::size_t total) {
    if (!tty_) return;
    const int width = 40;
    const int filled = total ? int(double(done) / double(total) * width) : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu animat runs", label_.c_str(), filled,
                 "########################################", width - filled, "", done, total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool tty_;
};

struct ExperimentCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = options();
    po::options_description hidden;
    hidden.add_options()("experiment", po::value(&config_.name));
    po::positional_options_description pos;
    pos.add("experiment", 1);
    if (!parse_options("experiment", "latent-learning|vlpb|tolman-honzik [options]", o, pos,
                       hidden, args))
      return false;
    if (config_.name.empty())
      throw UsageError("missing experiment (latent-learning, vlpb or tolman-honzik)");
    const bool tolman_honzik = config_.name == "tolman-honzik";
    if (config_.name != "latent-learning" && config_.name != "vlpb" && !tolman_honzik)
      throw UsageError("unknown experiment '" + config_.name +
                       "' (latent-learning, vlpb or tolman-honzik)");
    // The defaults that depend on the experiment: tolman-honzik's 17 days in its T-maze.
    if (!option_given(args, "trials")) config_.trials = tolman_honzik ? 17 : 20;
    world_given_ = option_given(args, "world");
    if (!world_given_)
      config_.world_file = tolman_honzik ? "worlds/tolman-honzik-14.tmaze" : "worlds/latent-33.maze";
    check_counts(args);
    check_model_options(config_.params);
    if (config_.params.vlpb)
      throw UsageError("--vlpb: each experiment sets VLPB per group (see srse experiment vlpb)");
    check_baselines();
    try {
      config_.protocol = parse_protocol(protocol_);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--reward-protocol: ") + e.what());
    }
    config_.world_params = world_params(params_);
    config_.groups = config_.name == "vlpb" ? vlpb_groups()
                     : tolman_honzik   ? tolman_honzik_groups(reward_trial_)
                                       : latent_learning_groups(reward_trial_);
    return true;
  }

  /// The default world file, looked up (once) where srse finds it.
  void resolve_world() {
    if (!world_given_ && !world_resolved_) config_.world_file = default_world_file(config_.world_file);
    world_resolved_ = true;
  }
  const ExperimentConfig& config() const { return config_; }

  int run() override {
    // The outputs are checked before hours of work: the directory can be made and written, no
    // file there is a device or an input, a link there leads into a directory that takes files.
    resolve_world();
    probe_output_directory(out_, "--out");
    if (!no_plot_) check_plotter();
    FileRoles roles;
    roles.input("--world", config_.world_file);
    if (config_.plugin.find('/') != std::string::npos) roles.input("--plugin", config_.plugin);
    // Whether the world reports time_ms (and so gets a seconds plot) is known once it runs, and
    // --no-plot removes older plots: the files of every case are checked.
    for (const auto& f : results_files(config_.name, out_, /*plot=*/true, /*seconds=*/true)) {
      check_existing_output(f, "--out");
      roles.output("--out", f);
    }
    roles.check();
    ProgressBar bar(config_.name);
    const auto start = std::chrono::steady_clock::now();  // reported only, never used by a run
    const ExperimentResult result = run_experiment(
        config_, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fputs(results_table(result).c_str(), stdout);
    const auto files = write_results(result, out_, !no_plot_);
    std::printf("%u animats x %zu groups x %zu agents in %.2f s on %u job(s)\n", config_.animats,
                config_.groups.size(), config_.agents.size(), seconds, config_.jobs);
    for (const auto& f : files) std::printf("wrote %s\n", f.c_str());
    return 0;
  }

 private:
  po::options_description options() {
    auto o = command_options();
    o.add_options()
      ("animats", po::value(&config_.animats)->default_value(config_.animats),
       "animats per group")
      ("trials", po::value(&config_.trials),
       "trials per animat (default 20; tolman-honzik: 17, one a day)")
      ("reward-trial", po::value(&reward_trial_)->default_value(reward_trial_),
       "latent-learning, tolman-honzik: first rewarded trial (day) of group 2")
      ("reward-protocol", po::value(&protocol_)->default_value(protocol_),
       "when the goal is asserted: 'found' (reward found on arrival, goal from the next trial) "
       "or 'asserted' (goal asserted at the start of each rewarded trial)")
      ("agent", po::value(&agent_)->default_value(agent_), "srse, q, dyna-q or all")
      ("world", po::value(&config_.world_file),
       "world file (default worlds/latent-33.maze; tolman-honzik: worlds/tolman-honzik-14.tmaze; "
       "the default, if not in the current directory, from the installed worlds)")
      ("plugin", po::value(&config_.plugin), "world plugin (default: from the world file)")
      ("param", po::value(&params_)->composing(), "world parameter key=value (repeatable)")
      ("seed", po::value(&config_.seed)->default_value(config_.seed),
       "experiment seed; animat i uses mix_seed(seed, i) in every group")
      ("max-steps", po::value(&config_.max_steps)->default_value(config_.max_steps),
       "cap on steps per trial")
      ("out", po::value(&out_)->default_value(out_), "directory for the CSV and the plots")
      ("no-plot", po::bool_switch(&no_plot_), "write the CSV only (no gnuplot)")
      ("jobs,j", po::value(&config_.jobs)->default_value(config_.jobs), "threads to use")
      ("q-alpha", po::value(&config_.q.alpha)->default_value(config_.q.alpha, "0.1"),
       "Q-learning/Dyna-Q learning rate")
      ("q-gamma", po::value(&config_.q.gamma)->default_value(config_.q.gamma, "0.9"), "discount")
      ("q-epsilon", po::value(&config_.q.epsilon)->default_value(config_.q.epsilon, "0.1"),
       "exploration probability")
      ("planning-steps",
       po::value(&config_.q.planning_steps)->default_value(config_.q.planning_steps),
       "Dyna-Q planning updates per real step");
    o.add(model_options(config_.params));
    return o;
  }

  void check_counts(const std::vector<std::string>& args) {
    require_range("animats", config_.animats, 1, kMaxAnimats);
    require_range("trials", config_.trials, 1, kMaxExperimentTrials);
    if (std::uint64_t(config_.animats) * config_.trials > kMaxAnimatTrials)
      throw UsageError("--animats x --trials: at most " + std::to_string(kMaxAnimatTrials) +
                       " animat-trials per group, got " + std::to_string(config_.animats) + " x " +
                       std::to_string(config_.trials));
    require_range("max-steps", config_.max_steps, 1, kMaxStepsPerTrial);
    require_range("jobs", config_.jobs, 1, 256);
    require_nonempty(args, "out", out_);
    if (out_.empty()) throw UsageError("--out: must not be empty");
    require_nonempty(args, "world", config_.world_file);
    require_nonempty(args, "plugin", config_.plugin);
    if (config_.name != "vlpb" && (reward_trial_ < 1 || reward_trial_ > config_.trials)) {
      const bool given = option_given(args, "reward-trial");
      throw UsageError("--reward-trial: " + std::to_string(reward_trial_) +
                       (given ? "" : " (its default)") + " must be in 1.." +
                       std::to_string(config_.trials) + " (--trials)" +
                       (given ? "" : "; give --reward-trial N"));
    }
  }

  void check_baselines() {
    auto unit = [](double v) { return v >= 0.0 && v <= 1.0; };
    if (!unit(config_.q.alpha)) throw UsageError("--q-alpha: must be in [0, 1]");
    if (!unit(config_.q.gamma)) throw UsageError("--q-gamma: must be in [0, 1]");
    if (!unit(config_.q.epsilon)) throw UsageError("--q-epsilon: must be in [0, 1]");
    require_range("planning-steps", config_.q.planning_steps, 0, 100000);
    if (agent_ == "all") {
      config_.agents = {AgentKind::kSrse, AgentKind::kQ, AgentKind::kDynaQ};
      return;
    }
    try {
      config_.agents = {parse_agent(agent_)};
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--agent: ") + e.what());
    }
  }

  std::vector<std::string> params_;
  ExperimentConfig config_;  // --trials and --world default per experiment, in setup()
  std::uint32_t reward_trial_ = 11;
  std::string agent_ = "srse";
  std::string protocol_ = "found";
  std::string out_ = "results";
  bool no_plot_ = false;
  bool world_given_ = false, world_resolved_ = false;
};

}  // namespace

std::unique_ptr<Command> make_experiment_command() { return std::make_unique<ExperimentCommand>(); }

ExperimentConfig parse_experiment(const std::vector<std::string>& args) {
  ExperimentCommand command;
  if (!command.setup(args)) throw UsageError("the options ask for help, not a run");
  command.resolve_world();
  return command.config();
}

}  // namespace srse::cli
