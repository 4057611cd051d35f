// srse resume, srse replay — the commands that continue or re-execute checkpoint (.srck) and
// replay (.srr) files (srse-resume(1), srse-replay(1), srse-files(5)).
#include <cstdio>
#include <string>

#include "cli/command.hpp"
#include "cli/run_loop.hpp"
#include "io/atomic_file.hpp"
#include "io/replay.hpp"

namespace srse::cli {

namespace {

struct ResumeCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
        ("trials", po::value(&trials_)->default_value(0), "run until this many trials are done in all "
                                        "(0: the run's own number)")
        ("world", po::value(&world_), "the world file, if it has moved (its hash must match)")
        ("protocol", po::value(&protocol_),
         "a run of a protocol (srse run --protocol): its file, if it has moved (its hash must match)")
        ("record", po::value(&loop_.record_path), "record the rest of the run as a replay")
        ("stop-at", po::value(&loop_.stop_at)->default_value(0),
         "stop again once the agent's step counter reaches N")
        ("quiet,q", po::bool_switch(&loop_.quiet), "print only the summary");
    if (!parse_with_file("resume", "FILE.srck", o, file_, args)) return false;
    if (file_.empty()) throw UsageError("missing FILE.srck (see srse resume --help)");
    require_nonempty(args, "record", loop_.record_path);
    require_nonempty(args, "world", world_);
    require_nonempty(args, "protocol", protocol_);
    if (trials_ != 0) require_range("trials", trials_, 1, kMaxTrials);
    return true;
  }
  int run() override {
    const Checkpoint c = read_checkpoint(file_);
    try {
      check_protocol_file(c.run, protocol_);  // the same protocol, or none
    } catch (const FormatError& e) {
      throw FormatError(file_ + ": " + e.what());
    }
    if (!c.run.phases.empty() && trials_ != 0 && trials_ != c.run.trials)
      throw UsageError("--trials: the run follows " + c.run.protocol + ", whose phases end at trial " +
                       std::to_string(c.run.trials));
    // The checkpoint resumed from is rewritten on purpose; nothing else may be overwritten.
    FileRoles files;
    files.input("the world file", world_.empty() ? c.run.world_file : world_);
    files.rewritten("the checkpoint", file_);
    files.output("--record", loop_.record_path);
    check_output_file(file_, "the checkpoint");
    if (!loop_.record_path.empty()) check_output_file(loop_.record_path, "--record");
    files.check();
    std::unique_ptr<Animat> animat;
    try {
      animat = restore_animat(c, world_);
    } catch (const FormatError& e) {
      throw FormatError(file_ + ": " + e.what());
    }
    loop_.run = c.run;
    loop_.run.checkpoint_path = file_;  // keep the file resumed from up to date
    if (!world_.empty()) loop_.run.world_file = world_;
    if (!protocol_.empty()) loop_.run.protocol = protocol_;
    if (trials_ != 0) loop_.run.trials = trials_;
    if (!loop_.quiet) {
      std::printf("# srse resume %s: trial %llu, agent step %llu, state hash %016llx\n",
                  file_.c_str(),
                  static_cast<unsigned long long>(animat->trials_done() + (animat->in_trial() ? 1 : 0)),
                  static_cast<unsigned long long>(animat->agent().step()),
                  static_cast<unsigned long long>(animat->state_hash()));
      print_trial_header(animat->agent().params().keeps_statistics());
    }
    return run_loop(*animat, loop_);
  }

 private:
  std::string file_, world_, protocol_;
  std::uint64_t trials_ = 0;
  RunLoopOptions loop_;
};

struct ReplayCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
        ("verify", po::bool_switch(&verify_),
         "check every event's hashes; exit 0 when all match, 1 at the first divergence")
        ("world", po::value(&world_), "the world file, if it has moved (its hash must match)")
        ("quiet,q", po::bool_switch(&quiet_), "print only the summary");
    if (!parse_with_file("replay", "FILE.srr", o, file_, args)) return false;
    if (file_.empty()) throw UsageError("missing FILE.srr (see srse replay --help)");
    require_nonempty(args, "world", world_);
    return true;
  }
  int run() override {
    auto player = ReplayPlayer::open(file_, world_);
    const std::size_t n = player->size();
    const bool management = player->animat().agent().params().keeps_statistics();
    if (!quiet_ && !verify_) print_trial_header(management);
    std::uint64_t steps = 0, trials = 0;
    while (player->position() < n) {
      const EventKind kind = player->event(player->position()).kind;
      if (auto d = player->step_forward()) {
        std::fprintf(stderr, "srse: %s: diverged at event %zu (agent step %llu): %s differs\n",
                     file_.c_str(), d->event, static_cast<unsigned long long>(d->step), d->what.c_str());
        return 1;
      }
      if (kind == EventKind::kStep) ++steps;
      if (kind == EventKind::kEndTrial) {
        ++trials;
        if (!quiet_ && !verify_) print_trial_line(player->animat().trial_result(), management, player->animat());
      }
    }
    // The step it ends at is numbered as srse view numbers steps: the newest perception's.
    const std::uint64_t perceptions = player->animat().agent().step();
    const std::string to = perceptions == 0 ? "" : ", to step " + std::to_string(perceptions - 1);
    std::printf("%s %zu events (%llu steps, %llu trial%s%s): every hash matches; final state hash "
                "%016llx\n",
                verify_ ? "verified" : "replayed", n, static_cast<unsigned long long>(steps),
                static_cast<unsigned long long>(trials), trials == 1 ? "" : "s", to.c_str(),
                static_cast<unsigned long long>(player->animat().state_hash()));
    return 0;
  }

 private:
  std::string file_, world_;
  bool verify_ = false, quiet_ = false;
};

}  // namespace

std::unique_ptr<Command> make_resume_command() { return std::make_unique<ResumeCommand>(); }
std::unique_ptr<Command> make_replay_command() { return std::make_unique<ReplayCommand>(); }

}  // namespace srse::cli
