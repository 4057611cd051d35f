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
      ("no-plot", po::bool_switch(&no_plot_), "with --trajectory, write the CSV only (no gnuplot)");
    o.add(model_options(params_));
    if (!parse_with_file("run", "WORLD-FILE", o, run.world_file, args)) return false;
    if (run.world_file.empty()) throw UsageError("missing WORLD-FILE (see srse run --help)");
    check_run_options(run, world_params_, args);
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
    Animat animat(WorldSource::open(run.world_file, run.plugin), run.world_params, params_, run.seed);
    if (!loop_.trajectory_path.empty()) check_trajectory(animat, run.world_file);
    const auto& info = animat.world().info();
    check_goal(info);
    run.plugin = info.name;  // from here on, the plugin's name (what files store)
    if (!loop_.quiet) {
      std::printf("# srse run %s (%s %s), seed %llu, %llu trials%s\n", info.world_name.c_str(),
                  info.name.c_str(), info.version.c_str(), static_cast<unsigned long long>(run.seed),
                  static_cast<unsigned long long>(run.trials),
                  run.goal.empty() ? ", no goal" : (", goal " + run.goal + " from trial " +
                                                    std::to_string(run.goal_from_trial)).c_str());
      print_trial_header(params_.keeps_statistics());
    }
    return run_loop(animat, loop_);
  }

 private:
  void check_goal(const WorldInfo& info) const {
    if (const std::string why = check_run_goal(loop_.run, info.tokens, info.world_name); !why.empty())
      throw UsageError("--" + why);
  }

  std::vector<std::string> world_params_;
  Params params_;
  RunLoopOptions loop_;
  bool no_plot_ = false;
};

}  // namespace

std::unique_ptr<Command> make_run_command() { return std::make_unique<RunCommand>(); }

}  // namespace srse::cli
