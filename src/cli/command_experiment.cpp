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
#include "run/protocol.hpp"

#ifndef SRSE_INSTALL_WORLD_DIR
#define SRSE_INSTALL_WORLD_DIR ""
#endif
#ifndef SRSE_WORLD_DIR_FROM_BIN
#define SRSE_WORLD_DIR_FROM_BIN ""
#endif
#ifndef SRSE_SOURCE_ROOT
#define SRSE_SOURCE_ROOT ""
#endif

namespace srse::cli {

namespace {

namespace fs = std::filesystem;

// The directories of srse's data files (worlds/, experiments/) besides the current directory:
// the source tree's for an srse run from its build tree; else beside this executable's prefix
// (an installed srse, also relocated or staged), then the configured datadir.
std::vector<fs::path> installed_data_dirs() {
  std::error_code ec;
  std::vector<fs::path> dirs;
  if (running_from_build_tree()) return {fs::path(SRSE_SOURCE_ROOT)};
  if (const fs::path from_bin = SRSE_WORLD_DIR_FROM_BIN; !from_bin.empty() && !running_from_build_tree()) {
    const fs::path exe = fs::canonical("/proc/self/exe", ec);
    if (!ec) dirs.push_back((exe.parent_path() / from_bin).lexically_normal().parent_path());
  }
  if (const fs::path installed = SRSE_INSTALL_WORLD_DIR; !installed.empty()) dirs.push_back(installed.parent_path());
  std::vector<fs::path> unique;  // each directory once: the two are the same in an install at its prefix
  for (const auto& d : dirs)
    if (std::find(unique.begin(), unique.end(), d) == unique.end()) unique.push_back(d);
  return unique;
}

// The data file `relative` (worlds/NAME, experiments/NAME): relative to the current directory
// (the source tree), else the installed copy. Empty when none exists; `where` then says where
// it was looked for.
fs::path find_data_file(const fs::path& relative, std::string* where = nullptr) {
  std::error_code ec;
  if (fs::is_regular_file(relative, ec)) return relative;
  const std::vector<fs::path> dirs = installed_data_dirs();
  for (const auto& dir : dirs)
    if (const fs::path file = dir / relative; fs::is_regular_file(file, ec)) return file;
  if (where != nullptr) {
    *where = "not in the current directory";
    for (const auto& dir : dirs) *where += " nor in " + (dir / relative.parent_path()).string();
  }
  return {};
}

// The shipped protocols, by name: experiments/*.protocol where srse finds them (the current
// directory's first), sorted. This list is the one table of srse's built-in experiments.
std::vector<std::string> shipped_experiments() {
  std::vector<std::string> names;
  std::vector<fs::path> dirs = {"experiments"};
  for (const auto& d : installed_data_dirs()) dirs.push_back(d / "experiments");
  for (const auto& dir : dirs) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".protocol" && it->is_regular_file(ec))
        names.push_back(it->path().stem().string());
    if (!names.empty()) break;
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out.empty() ? "none is installed" : out;
}

// The protocol file of `experiment`: a path (it holds a '/' or ends in .protocol), else the
// shipped experiments/NAME.protocol. Throws UsageError for a name that is neither.
fs::path protocol_file(const std::string& experiment) {
  if (experiment.find('/') != std::string::npos || fs::path(experiment).extension() == ".protocol")
    return experiment;
  if (fs::path file = find_data_file(fs::path("experiments") / (experiment + ".protocol")); !file.empty()) return file;
  throw UsageError("unknown experiment '" + experiment + "' (" + listed(shipped_experiments()) +
                   ", or a protocol file, srse-protocol(5))");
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
    hidden.add_options()("experiment", po::value(&experiment_));
    po::positional_options_description pos;
    pos.add("experiment", 1);
    if (!parse_options("experiment", "NAME|FILE [options]", o, pos, hidden, args)) return false;
    if (experiment_.empty())
      throw UsageError("missing experiment (" + listed(shipped_experiments()) + ", or a protocol file)");
    fs::path file;
    const ProtocolSpec spec = read_protocol(experiment_, file);
    protocol_path_ = file;
    apply_protocol(spec, file, args);
    check_counts(args, spec);
    check_model_options(config_.params);
    if (config_.params.vlpb)
      throw UsageError("--vlpb: each experiment sets VLPB per group (see srse experiment vlpb)");
    check_baselines(args, spec);
    if (option_given(args, "reward-protocol")) {
      try {
        config_.protocol = parse_protocol(protocol_);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--reward-protocol: ") + e.what());
      }
    }
    config_.groups = protocol_groups(spec, config_.trials, config_.animats, reward_trial_);
    for (std::size_t g = 0; g < config_.groups.size(); ++g)  // a group's own count, as --animats'
      if (config_.animats_of(g) > kMaxAnimats || std::uint64_t(config_.animats_of(g)) * config_.trials > kMaxAnimatTrials)
        throw UsageError(config_.groups[g].name + ": " + std::to_string(config_.animats_of(g)) + " animats x " +
                         std::to_string(config_.trials) + " trials: at most " + std::to_string(kMaxAnimats) +
                         " animats and " + std::to_string(kMaxAnimatTrials) + " animat-trials per group");
    for (const Group& g : config_.groups) {
      try {
        (void)resolve_phases(config_, g);  // each phase's model parameters, before any run
      } catch (const std::invalid_argument& e) {
        throw ProtocolError(e.what());
      }
    }
    return true;
  }

  const ExperimentConfig& config() const { return config_; }

  int run() override {
    // The outputs are checked before hours of work: the directory can be made and written, no
    // file there is a device or an input, a link there leads into a directory that takes files.
    probe_output_directory(out_, "--out");
    if (!no_plot_) check_plotter();
    FileRoles roles;
    roles.input("the protocol file", protocol_path_);
    roles.input("--world", config_.world_file);
    if (config_.plugin.find('/') != std::string::npos) roles.input("--plugin", config_.plugin);
    // Whether the world reports time_ms (and so gets a seconds plot) is known once it runs, and
    // --no-plot removes older plots: the files of every case are checked.
    for (const auto& f : results_files(config_.name, out_, /*plot=*/true, /*seconds=*/true, config_.errors_per_day)) {
      check_existing_output(f, "--out");
      roles.output("--out", f);
    }
    if (!per_animat_.empty()) {
      check_output_file(per_animat_, "--per-animat");
      roles.output("--per-animat", per_animat_);
    }
    roles.check();
    ProgressBar bar(config_.name);
    const auto start = std::chrono::steady_clock::now();  // reported only, never used by a run
    const ExperimentResult result = run_experiment(
        config_, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fputs(results_table(result).c_str(), stdout);
    // The animats' own rows first: the raw numbers are kept even if a plot then fails.
    if (!per_animat_.empty()) write_file_atomically(per_animat_, per_animat_csv(result));
    const auto files = write_results(result, out_, !no_plot_);
    std::printf("%u animats x %zu groups x %zu agents in %.2f s on %u job(s)\n", config_.animats,
                config_.groups.size(), config_.agents.size(), seconds, config_.jobs);
    for (const auto& f : files) std::printf("wrote %s\n", f.c_str());
    if (!per_animat_.empty()) std::printf("wrote %s\n", per_animat_.c_str());
    return 0;
  }

 private:
  po::options_description options() {
    auto o = command_options();
    o.add_options()
      ("animats", po::value(&config_.animats),
       "animats per group (default: the protocol's, else 100)")
      ("trials", po::value(&config_.trials),
       "trials per animat (default: the protocol's, else 20; tolman-honzik: 17, one a day)")
      ("reward-trial", po::value(&cli_reward_trial_),
       "the protocol's reward-trial (latent-learning, tolman-honzik: first rewarded trial, or "
       "day, of group 2; default 11)")
      ("reward-protocol", po::value(&protocol_)->default_value(protocol_),
       "when the goal is asserted, in the phases that do not say: 'found' (reward found on "
       "arrival, goal from the next trial) or 'asserted' (goal asserted at the start of each "
       "rewarded trial)")
      ("agent", po::value(&agent_),
       "srse, q, dyna-q or all (default: the protocol's agents, else srse)")
      ("world", po::value(&config_.world_file),
       "world file (default: the protocol's world, relative to the protocol file)")
      ("plugin", po::value(&config_.plugin), "world plugin (default: the protocol's, else from the world file)")
      ("param", po::value(&params_)->composing(),
       "world parameter key=value (repeatable), over the protocol's world.KEY")
      ("seed", po::value(&config_.seed),
       "experiment seed (default: the protocol's, else 1); animat i uses mix_seed(seed, i) in every group")
      ("max-steps", po::value(&config_.max_steps),
       "cap on steps per trial (default: the protocol's, else 10000)")
      ("out", po::value(&out_)->default_value(out_), "directory for the CSV and the plots")
      ("no-plot", po::bool_switch(&no_plot_), "write the CSV only (no gnuplot)")
      ("per-animat", po::value(&per_animat_),
       "also write FILE, a CSV of one row per agent, group, animat and trial: steps, the world's "
       "counters, the routes")
      ("knowledge", po::bool_switch(&config_.knowledge),
       "add the column knowledge_mean to the CSV: the SRS/E animats' mean knowledge at each "
       "trial's end (srse-model(7), KNOWLEDGE)")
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

  // The protocol's [experiment] values where the command line gives none (srse-protocol(5),
  // PRECEDENCE); its world relative to its own directory.
  void apply_protocol(const ProtocolSpec& spec, const fs::path& file, const std::vector<std::string>& args) {
    config_.name = spec.name;
    const auto fill = [&](const char* option, auto& value, const auto& from_file, auto fallback) {
      if (!option_given(args, option)) value = from_file ? *from_file : fallback;
    };
    fill("trials", config_.trials, spec.trials, 20u);
    fill("animats", config_.animats, spec.animats, 100u);
    fill("seed", config_.seed, spec.seed, std::uint64_t{1});
    fill("max-steps", config_.max_steps, spec.max_steps, std::uint64_t{10000});
    config_.protocol = spec.reward.value_or(RewardProtocol::kFound);
    config_.errors_per_day = spec.errors_per_day;
    config_.variants.clear();
    for (const auto& [name, values] : spec.variants) config_.variants.push_back(name);
    if (option_given(args, "reward-trial")) {
      if (!spec.reward_trial)
        throw UsageError("--reward-trial: " + spec.file + " names no reward-trial");
      reward_trial_ = cli_reward_trial_;
    } else {
      reward_trial_ = spec.reward_trial;
    }
    if (!option_given(args, "world")) config_.world_file = protocol_world(spec, file);
    if (!option_given(args, "plugin")) config_.plugin = spec.plugin;
    config_.world_params = layered(spec.world_params, world_params(params_));  // --param over world.KEY
  }

  void check_counts(const std::vector<std::string>& args, const ProtocolSpec& spec) {
    require_range("animats", config_.animats, 1, kMaxAnimats);
    require_range("trials", config_.trials, 1, kMaxExperimentTrials);
    if (std::uint64_t(config_.animats) * config_.trials > kMaxAnimatTrials)
      throw UsageError("--animats x --trials: at most " + std::to_string(kMaxAnimatTrials) +
                       " animat-trials per group, got " + std::to_string(config_.animats) + " x " +
                       std::to_string(config_.trials));
    require_range("max-steps", config_.max_steps, 1, kMaxStepsPerTrial);
    require_range("jobs", config_.jobs, 1, 256);
    require_nonempty(args, "out", out_);
    require_nonempty(args, "per-animat", per_animat_);
    if (out_.empty()) throw UsageError("--out: must not be empty");
    require_nonempty(args, "world", config_.world_file);
    require_nonempty(args, "plugin", config_.plugin);
    if (reward_trial_ && (*reward_trial_ < 1 || *reward_trial_ > config_.trials)) {
      const bool given = option_given(args, "reward-trial");
      throw UsageError("--reward-trial: " + std::to_string(*reward_trial_) +
                       (given ? "" : " (its default)") + " must be in 1.." + std::to_string(config_.trials) +
                       " (--trials)" +
                       (given ? "" : "; give --reward-trial N (the default is " + spec.file + ":" +
                                         std::to_string(spec.reward_trial_line) + ")"));
    }
  }

  void check_baselines(const std::vector<std::string>& args, const ProtocolSpec& spec) {
    auto unit = [](double v) { return v >= 0.0 && v <= 1.0; };
    if (!unit(config_.q.alpha)) throw UsageError("--q-alpha: must be in [0, 1]");
    if (!unit(config_.q.gamma)) throw UsageError("--q-gamma: must be in [0, 1]");
    if (!unit(config_.q.epsilon)) throw UsageError("--q-epsilon: must be in [0, 1]");
    require_range("planning-steps", config_.q.planning_steps, 0, 100000);
    if (!option_given(args, "agent")) {
      config_.agents = spec.agents.value_or(std::vector<AgentKind>{AgentKind::kSrse});
      return;
    }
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
  std::string experiment_;   // NAME or FILE
  ExperimentConfig config_;  // the protocol's values, then the command line's, in setup()
  std::uint32_t cli_reward_trial_ = 11;
  std::optional<std::uint32_t> reward_trial_;
  std::string agent_ = "srse";
  std::string protocol_ = "found";
  std::string out_ = "results";
  std::string per_animat_;   // --per-animat FILE; empty: none
  fs::path protocol_path_;
  bool no_plot_ = false;
};

}  // namespace

ProtocolSpec read_protocol(const std::string& experiment, fs::path& file) {
  constexpr std::uintmax_t kMaxProtocolBytes = 1 << 20;  // the largest protocol file read
  file = protocol_file(experiment);
  return parse_protocol_file(read_sweep_file(file, kMaxProtocolBytes, "a protocol file"), file.string());
}

std::string protocol_world(const ProtocolSpec& spec, const fs::path& file) {
  if (spec.world.empty()) throw ProtocolError(spec.file + ":1: no 'world = FILE' in [experiment], and no --world");
  const std::string world = (file.parent_path() / spec.world).lexically_normal().string();
  std::error_code ec;
  if (!fs::exists(world, ec))
    throw std::runtime_error("--world: " + world + " (the default, " + spec.file + ":" +
                             std::to_string(spec.world_line) + ") does not exist; give --world FILE");
  return world;
}

std::unique_ptr<Command> make_experiment_command() { return std::make_unique<ExperimentCommand>(); }

ExperimentConfig parse_experiment(const std::vector<std::string>& args) {
  ExperimentCommand command;
  if (!command.setup(args)) throw UsageError("the options ask for help, not a run");
  return command.config();
}

}  // namespace srse::cli
