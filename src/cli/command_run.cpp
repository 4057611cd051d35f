// srse run — one animat in one world for N trials (srse-run(1)).
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "cli/run_loop.hpp"
#include "io/atomic_file.hpp"
#include "io/results.hpp"
#include "io/scripts.hpp"
#include "run/animat.hpp"
#include "run/plugin_loader.hpp"
#include "run/protocol.hpp"

namespace srse::cli {

namespace {

struct RunCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    RunConfig& run = loop_.run;
    auto o = command_options();
    o.add(run_options(run, world_params_, "Run"));
    o.add_options()
      ("quiet,q", po::bool_switch(&loop_.quiet), "print only the summary")
      ("record", po::value(&loop_.record_path), "record the run as a replay file (.srr)")
      ("record-from-trial", po::value(&loop_.record_from_trial)->default_value(1),
       "start recording at the beginning of this trial")
      ("checkpoint", po::value(&run.checkpoint_path), "checkpoint file (.srck) to write")
      ("checkpoint-every", po::value(&run.checkpoint_every)->default_value(0),
       "also write the checkpoint every N agent steps (it is always written at the end)")
      ("stop-at", po::value(&loop_.stop_at)->default_value(0),
       "stop once the agent's step counter reaches N, writing the checkpoint (0: never)")
      ("trajectory", po::value(&loop_.trajectory_path),
       "write the robot's pose at every tick to FILE.csv, and its path over the map's walls to "
       "FILE.png (and FILE.gp); the world must have metric geometry")
      ("no-plot", po::bool_switch(&no_plot_), "with --trajectory, write the CSV only (no gnuplot)")
      ("protocol", po::value(&protocol_),
       "follow a group of this protocol (srse-protocol(5); a file, or a shipped experiment's name): "
       "its world, trials and phases")
      ("group", po::value(&group_), "with --protocol: the group to follow (default: its first)")
      ("animat", po::value(&animat_),
       "with --protocol: run the experiment's animat I of the group (its seed), not --seed's")
      ("knowledge", po::bool_switch(&knowledge_),
       "print the knowledge measure at each trial's end: the share of the world's transitions a "
       "reliable hypothesis predicts (srse-model(7), KNOWLEDGE)");
    o.add(model_options(params_));
    if (!parse_with_file("run", "WORLD-FILE", o, run.world_file, args)) return false;
    if (protocol_.empty()) {
      for (const char* option : {"group", "animat"})
        if (option_given(args, option)) throw UsageError(std::string("--") + option + ": needs --protocol FILE");
      if (run.world_file.empty()) throw UsageError("missing WORLD-FILE (see srse run --help)");
    }
    check_run_options(run, world_params_, args);
    if (!protocol_.empty()) follow_protocol(args);
    require_nonempty(args, "checkpoint", run.checkpoint_path);
    require_nonempty(args, "record", loop_.record_path);
    require_nonempty(args, "trajectory", loop_.trajectory_path);
    if (no_plot_ && loop_.trajectory_path.empty())
      throw UsageError("--no-plot: needs --trajectory FILE.csv (nothing else is plotted)");
    loop_.plot = !no_plot_;
    check_model_options(params_);
    if (run.checkpoint_every != 0 && run.checkpoint_path.empty())
      throw UsageError("--checkpoint-every: needs --checkpoint FILE");
    if (loop_.record_from_trial < 1 || loop_.record_from_trial > run.trials)
      throw UsageError("--record-from-trial: must be in 1.." + std::to_string(run.trials) +
                       " (--trials)");
    if (loop_.stop_at != 0 && run.checkpoint_path.empty())
      throw UsageError("--stop-at: needs --checkpoint FILE to stop into");
    return true;
  }

  int run() override {
    RunConfig& run = loop_.run;
    // Every output is checked before any work: not an input, not a device, and writable.
    FileRoles files;
    files.input("the world file", run.world_file);
    if (run.plugin.find('/') != std::string::npos) files.input("--plugin", run.plugin);
    files.output("--checkpoint", run.checkpoint_path);
    files.output("--record", loop_.record_path);
    if (!run.checkpoint_path.empty()) check_output_file(run.checkpoint_path, "--checkpoint");
    if (!loop_.record_path.empty()) check_output_file(loop_.record_path, "--record");
    if (!loop_.trajectory_path.empty()) {
      // Every file of the trajectory is checked: --no-plot removes an older plot beside the CSV.
      for (const auto& f : trajectory_files(loop_.trajectory_path, true)) {
        files.output("--trajectory", f);
        if (loop_.plot || f == loop_.trajectory_path) check_output_file(f, "--trajectory");
        else check_existing_output(f, "--trajectory");
        if (loop_.plot) check_gnuplot_name(f, "--trajectory");  // the .gp names its files
      }
      if (loop_.plot) check_plotter();
    }
    files.check();
    std::unique_ptr<Animat> owned;
    if (run.phases.empty()) {
      owned = std::make_unique<Animat>(WorldSource::open(run.world_file, run.plugin), run.world_params, params_, run.seed);
    } else {  // each phase's world as srse experiment makes it, checked before the run
      owned = std::make_unique<Animat>(
          std::make_shared<PhasedWorlds>(PhasedWorlds{check_experiment_world(protocol_config_).source, run.seed, run.phases}),
          run.phases.front().params);
    }
    Animat& animat = *owned;
    // The knowledge measure works on a world of its own, so that the animat's is never touched.
    if (knowledge_) loop_.knowledge_world = animat.source().create(run.seed, run.world_params);
    if (!loop_.trajectory_path.empty()) check_trajectory(animat, run.world_file);
    const auto& info = animat.world().info();
    check_goal(info);
    run.plugin = info.name;  // from here on, the plugin's name (what files store)
    if (!loop_.quiet) {
      const std::string goal = !run.phases.empty() ? ", protocol " + run.protocol + ", " + run.group
                               : run.goal.empty()  ? ", no goal"
                                                   : ", goal " + run.goal + " from trial " + std::to_string(run.goal_from_trial);
      std::printf("# srse run %s (%s %s), seed %llu, %llu trials%s\n", info.world_name.c_str(),
                  info.name.c_str(), info.version.c_str(), static_cast<unsigned long long>(run.seed),
                  static_cast<unsigned long long>(run.trials), goal.c_str());
      print_trial_header(params_.keeps_statistics(), knowledge_);
    }
    return run_loop(animat, loop_);
  }

 private:
  void check_goal(const WorldInfo& info) const {
    if (const std::string why = check_run_goal(loop_.run, info.tokens, info.world_name); !why.empty())
      throw UsageError("--" + why);
  }

  // --protocol: the protocol's values where the command line gives none, as srse experiment
  // takes them (srse-protocol(5), PRECEDENCE), and the group's schedule resolved into the run.
  void follow_protocol(const std::vector<std::string>& args) {
    RunConfig& run = loop_.run;
    if (knowledge_)  // its world of its own is made once, with the run's parameters
      throw UsageError("--knowledge: not with --protocol (the measure's world would not follow the phases)");
    for (const char* option : {"goal", "goal-from-trial"})
      if (option_given(args, option))
        throw UsageError(std::string("--") + option + ": with --protocol, its phases give the goals");
    if (option_given(args, "animat") && option_given(args, "seed"))
      throw UsageError("--animat: the seed is then the experiment's animat's; give --seed or --animat");
    std::filesystem::path file;
    const ProtocolSpec spec = read_protocol(protocol_, file);
    ExperimentConfig& c = protocol_config_;
    c.name = spec.name;
    c.trials = option_given(args, "trials") ? static_cast<std::uint32_t>(run.trials) : spec.trials.value_or(20);
    c.animats = spec.animats.value_or(100);
    c.seed = spec.seed.value_or(1);
    c.protocol = spec.reward.value_or(RewardProtocol::kFound);
    c.params = params_;
    c.world_params = layered(spec.world_params, run.world_params);  // --param over world.KEY
    c.world_file = run.world_file.empty() ? protocol_world(spec, file) : run.world_file;
    c.plugin = option_given(args, "plugin") ? run.plugin : spec.plugin;
    for (const auto& [name, values] : spec.variants) c.variants.push_back(name);
    if (spec.reward_trial && *spec.reward_trial > c.trials)
      throw UsageError("--trials: " + std::to_string(c.trials) + " ends before the protocol's reward-trial, " +
                       std::to_string(*spec.reward_trial) + " (" + spec.file + ":" + std::to_string(spec.reward_trial_line) + ")");
    const std::vector<Group> groups = protocol_groups(spec, c.trials, c.animats, spec.reward_trial);
    std::string names;
    for (const Group& g : groups) {
      names += (names.empty() ? "" : ", ") + std::string("'") + g.shown_name(c.variants) + "'";
      if (c.groups.empty() && (group_.empty() || g.shown_name(c.variants) == group_)) c.groups = {g};
    }
    if (c.groups.empty()) throw UsageError("--group: no group '" + group_ + "' in " + spec.file + " (" + names + ")");
    if (option_given(args, "animat") && animat_ >= c.animats_of(0))
      throw UsageError("--animat: " + spec.file + "'s group has animats 0.." + std::to_string(c.animats_of(0) - 1));
    try {
      run.phases = resolve_phases(c, c.groups.front());
    } catch (const std::invalid_argument& e) {
      throw ProtocolError(e.what());
    }
    run.trials = c.trials;
    if (!option_given(args, "max-steps")) run.max_steps = spec.max_steps.value_or(10000);
    if (option_given(args, "animat")) run.seed = c.animat_seed(0, animat_);
    run.world_file = c.world_file;
    run.plugin = c.plugin;
    run.world_params = c.world_params;
    run.protocol = file.string();
    run.protocol_hash = file_hash(file);
    run.group = c.groups.front().shown_name(c.variants);
  }

  std::vector<std::string> world_params_;
  std::string protocol_, group_;
  std::uint64_t animat_ = 0;
  ExperimentConfig protocol_config_;  // with --protocol: the experiment of the one group followed
  Params params_;
  RunLoopOptions loop_;
  bool no_plot_ = false;
  bool knowledge_ = false;
};

}  // namespace

std::unique_ptr<Command> make_run_command() { return std::make_unique<RunCommand>(); }

}  // namespace srse::cli
