// srse run — one animat in one world for N trials (srse-run(1)).
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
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
      ("quiet,q", po::bool_switch(&quiet_), "print only the summary");
    o.add(model_options(params_));
    po::options_description hidden;
    hidden.add_options()("world", po::value(&world_file_));
    po::positional_options_description pos;
    pos.add("world", 1);
    if (!parse_options("run", "WORLD-FILE [options]", o, pos, hidden, args)) return false;
    if (world_file_.empty()) throw UsageError("missing WORLD-FILE (see srse run --help)");
    if (trials_ < 1) throw UsageError("--trials: must be at least 1");
    if (max_steps_ < 1) throw UsageError("--max-steps: must be at least 1");
    if (goal_from_ < 1) throw UsageError("--goal-from-trial: must be at least 1");
    if (vm_has_goal(args) && goal_.empty()) throw UsageError("--goal: must not be empty");
    check_model_options(params_);
    for (const auto& kv : world_params_) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--param: expected key=value, got '" + kv + "'");
      params_kv_.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    return true;
  }

  int run() override {
    auto world = open_world(world_file_, plugin_, seed_, params_kv_);
    if (!goal_.empty()) check_goal(world->info());
    Animat animat(world, params_, seed_);
    const auto& info = world->info();
    if (!quiet_) {
      std::printf("# srse run %s (%s %s), seed %llu, %llu trials%s\n", info.world_name.c_str(),
                  info.name.c_str(), info.version.c_str(), static_cast<unsigned long long>(seed_),
                  static_cast<unsigned long long>(trials_),
                  goal_.empty() ? ", no goal" : (", goal " + goal_ + " from trial " +
                                                 std::to_string(goal_from_)).c_str());
      std::printf("%6s %8s %11s %6s %-10s %9s\n", "trial", "steps", "hypotheses", "signs", "mode",
                  "valenced");
    }
    double sum_all = 0, sum_goal = 0, sum_free = 0;
    std::uint64_t n_goal = 0, n_free = 0, capped = 0;
    for (std::uint64_t t = 1; t <= trials_; ++t) {
      TrialSpec spec;
      spec.rewarded = !goal_.empty() && t >= goal_from_;
      spec.goal = goal_.empty() ? "end" : goal_;
      spec.max_steps = max_steps_;
      const TrialResult r = animat.run_trial(spec);
      sum_all += static_cast<double>(r.steps);
      (spec.rewarded ? sum_goal : sum_free) += static_cast<double>(r.steps);
      ++(spec.rewarded ? n_goal : n_free);
      if (!r.reached_end) ++capped;
      if (!quiet_)
        std::printf("%6llu %8llu %11zu %6zu %-10s %9llu%s\n",
                    static_cast<unsigned long long>(r.trial),
                    static_cast<unsigned long long>(r.steps), r.hypotheses, r.signs,
                    r.mode_summary().c_str(),
                    static_cast<unsigned long long>(r.steps_by_mode[int(Mode::kValenced)]),
                    r.reached_end ? "" : "  (step cap)");
    }
    std::printf("mean steps per trial: %.2f over %llu trials", sum_all / double(trials_),
                static_cast<unsigned long long>(trials_));
    if (n_free > 0 && n_goal > 0)
      std::printf("; without goal %.2f (%llu), with goal %.2f (%llu)", sum_free / double(n_free),
                  static_cast<unsigned long long>(n_free), sum_goal / double(n_goal),
                  static_cast<unsigned long long>(n_goal));
    if (capped > 0) std::printf("; %llu trial(s) hit --max-steps", static_cast<unsigned long long>(capped));
    std::printf("\nhypotheses: %zu, signs: %zu, final state hash: %016llx\n",
                animat.agent().hypotheses().size(), animat.agent().signs().size(),
                static_cast<unsigned long long>(animat.state_hash()));
    return 0;
  }

 private:
  static bool vm_has_goal(const std::vector<std::string>& args) {
    for (const auto& a : args)
      if (a == "--goal" || a.rfind("--goal=", 0) == 0) return true;
    return false;
  }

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
  bool quiet_ = false;
  Params params_;
};

}  // namespace

std::unique_ptr<Command> make_run_command() { return std::make_unique<RunCommand>(); }

}  // namespace srse::cli
