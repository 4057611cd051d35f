// srse run — one animat in one world for N trials (srse-run(1)).
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "cli/run_loop.hpp"
#include "io/atomic_file.hpp"
#include "run/animat.hpp"
#include "run/plugin_loader.hpp"

namespace po = boost::program_options;

namespace srse::cli {

namespace {

class RunCommand final : public Command {
 public:
  const char* name() const override { return "run"; }
  const char* summary() const override { return "run one animat in a world for N trials"; }

  bool setup(const std::vector<std::string>& args) override {
    po::options_description o("Options");
    o.add_options()
      ("help,h", "show this help")
      ("plugin", po::value(&plugin_), "world plugin name or path (default: from the world file)")
      ("trials", po::value(&trials_)->default_value(trials_), "number of trials")
      ("goal", po::value(&goal_), "assert this goal at the start of each rewarded trial: "
                                  "'end' (the end location) or a sign 'tok&tok'")
      ("goal-from-trial", po::value(&goal_from_)->default_value(goal_from_),
       "first trial in which the goal is asserted (earlier trials are unrewarded)")
      ("seed", po::value(&seed_)->default_value(seed_), "seed of the animat and the world")
      ("max-steps", po::value(&max_steps_)->default_value(max_steps_), "cap on steps per trial")
      ("param", po::value(&world_params_)->composing(), "world parameter key=value (repeatable)")
      ("quiet,q", po::bool_switch(&loop_.quiet), "print only the summary")
      ("record", po::value(&loop_.record_path), "record the run as a replay file (.srr)")
      ("record-from-trial", po::value(&loop_.record_from_trial)->default_value(1),
       "start recording at the beginning of this trial")
      ("checkpoint", po::value(&checkpoint_), "checkpoint file (.srck) to write")
      ("checkpoint-every", po::value(&checkpoint_every_)->default_value(0),
       "also write the checkpoint every N agent steps (it is always written at the end)")
      ("stop-at", po::value(&loop_.stop_at)->default_value(0),
       "stop once the agent's step counter reaches N, writing the checkpoint (0: never)");
    o.add(model_options(params_));
    po::options_description hidden;
    hidden.add_options()("world", po::value(&world_file_));
    po::positional_options_description pos;
    pos.add("world", 1);
    if (!parse_options("run", "WORLD-FILE [options]", o, pos, hidden, args)) return false;
    if (world_file_.empty()) throw UsageError("missing WORLD-FILE (see srse run --help)");
    require_range("trials", trials_, 1, kMaxTrials);
    require_range("max-steps", max_steps_, 1, kMaxStepsPerTrial);
    if (goal_from_ < 1) throw UsageError("--goal-from-trial: must be at least 1");
    for (const auto& [name, value] : {std::pair<const char*, const std::string&>{"goal", goal_},
                                      {"checkpoint", checkpoint_},
                                      {"record", loop_.record_path},
                                      {"plugin", plugin_}})
      require_nonempty(args, name, value);
    check_model_options(params_);
    if (checkpoint_every_ != 0 && checkpoint_.empty())
      throw UsageError("--checkpoint-every: needs --checkpoint FILE");
    if (loop_.record_from_trial < 1 || loop_.record_from_trial > trials_)
      throw UsageError("--record-from-trial: must be in 1.." + std::to_string(trials_) + " (--trials)");
    if (loop_.stop_at != 0 && checkpoint_.empty())
      throw UsageError("--stop-at: needs --checkpoint FILE to stop into");
    for (const auto& kv : world_params_) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--param: expected key=value, got '" + kv + "'");
      params_kv_.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    return true;
  }

  int run() override {
    // Every output is checked before any work: not an input, not a device, and writable.
    FileRoles files;
    files.input("the world file", world_file_);
    if (plugin_.find('/') != std::string::npos) files.input("--plugin", plugin_);
    files.output("--checkpoint", checkpoint_);
    files.output("--record", loop_.record_path);
    if (!checkpoint_.empty()) check_output_file(checkpoint_, "--checkpoint");
    if (!loop_.record_path.empty()) check_output_file(loop_.record_path, "--record");
    files.check();
    auto world = open_world(world_file_, plugin_, seed_, params_kv_);
    if (!goal_.empty()) check_goal(world->info());
    Animat animat(world, params_, seed_);
    const auto& info = world->info();
    RunConfig& run = loop_.run;
    run.world_file = world_file_;
    run.plugin = info.name;
    run.world_params = params_kv_;
    run.seed = seed_;
    run.trials = trials_;
    run.goal = goal_;
    run.goal_from_trial = goal_from_;
    run.max_steps = max_steps_;
    run.checkpoint_every = checkpoint_every_;
    run.checkpoint_path = checkpoint_;
    if (!loop_.quiet) {
      std::printf("# srse run %s (%s %s), seed %llu, %llu trials%s\n", info.world_name.c_str(),
                  info.name.c_str(), info.version.c_str(), static_cast<unsigned long long>(seed_),
                  static_cast<unsigned long long>(trials_),
                  goal_.empty() ? ", no goal" : (", goal " + goal_ + " from trial " +
                                                 std::to_string(goal_from_)).c_str());
      print_trial_header();
    }
    return run_loop(animat, loop_);
  }

 private:
  void check_goal(const WorldInfo& info) const {
    if (goal_ == "end") return;
    for (const std::string& part : split_sign_text(goal_)) {
      bool known = false;
      for (const auto& t : info.tokens) known = known || t == part;
      if (!known) throw UsageError("--goal: '" + part + "' is not a token of " + info.world_name);
    }
  }

  std::string world_file_, plugin_, goal_;
  std::uint64_t trials_ = 10, goal_from_ = 1, seed_ = 1, max_steps_ = 100000;
  std::vector<std::string> world_params_;
  std::vector<std::pair<std::string, std::string>> params_kv_;
  Params params_;
  std::string checkpoint_;
  std::uint64_t checkpoint_every_ = 0;
  RunLoopOptions loop_;
};

}  // namespace

std::unique_ptr<Command> make_run_command() { return std::make_unique<RunCommand>(); }

}  // namespace srse::cli
