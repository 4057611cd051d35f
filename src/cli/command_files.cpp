// srse resume, srse replay, srse inspect — the commands that read checkpoint (.srck) and replay
// (.srr) files (srse-resume(1), srse-replay(1), srse-inspect(1), srse-files(5)).
#include <cstdio>
#include <string>

#include "cli/command.hpp"
#include "cli/run_loop.hpp"
#include "io/atomic_file.hpp"
#include "io/replay.hpp"

namespace po = boost::program_options;

namespace srse::cli {

namespace {

class ResumeCommand final : public Command {
 public:
  const char* name() const override { return "resume"; }
  const char* summary() const override { return "continue a run from a checkpoint file"; }
  bool setup(const std::vector<std::string>& args) override {
    po::options_description o("Options");
    o.add_options()("help,h", "show this help")
        ("trials", po::value(&trials_)->default_value(0), "run until this many trials are done in all "
                                        "(0: the run's own number)")
        ("world", po::value(&world_), "the world file, if it has moved (its hash must match)")
        ("record", po::value(&loop_.record_path), "record the rest of the run as a replay")
        ("stop-at", po::value(&loop_.stop_at)->default_value(0),
         "stop again once the agent's step counter reaches N")
        ("quiet,q", po::bool_switch(&loop_.quiet), "print only the summary");
    po::options_description hidden;
    hidden.add_options()("file", po::value(&file_));
    po::positional_options_description pos;
    pos.add("file", 1);
    if (!parse_options("resume", "FILE.srck [options]", o, pos, hidden, args)) return false;
    if (file_.empty()) throw UsageError("missing FILE.srck (see srse resume --help)");
    require_nonempty(args, "record", loop_.record_path);
    require_nonempty(args, "world", world_);
    if (trials_ != 0) require_range("trials", trials_, 1, kMaxTrials);
    return true;
  }
  int run() override {
    const Checkpoint c = read_checkpoint(file_);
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
    if (trials_ != 0) loop_.run.trials = trials_;
    if (!loop_.quiet) {
      std::printf("# srse resume %s: trial %llu, agent step %llu, state hash %016llx\n",
                  file_.c_str(),
                  static_cast<unsigned long long>(animat->trials_done() + (animat->in_trial() ? 1 : 0)),
                  static_cast<unsigned long long>(animat->agent().step()),
                  static_cast<unsigned long long>(animat->state_hash()));
      print_trial_header();
    }
    return run_loop(*animat, loop_);
  }

 private:
  std::string file_, world_;
  std::uint64_t trials_ = 0;
  RunLoopOptions loop_;
};

class ReplayCommand final : public Command {
 public:
  const char* name() const override { return "replay"; }
  const char* summary() const override { return "re-execute a recorded run, or --verify it"; }
  bool setup(const std::vector<std::string>& args) override {
    po::options_description o("Options");
    o.add_options()("help,h", "show this help")
        ("verify", po::bool_switch(&verify_),
         "check every event's hashes; exit 0 when all match, 1 at the first divergence")
        ("world", po::value(&world_), "the world file, if it has moved (its hash must match)")
        ("quiet,q", po::bool_switch(&quiet_), "print only the summary");
    po::options_description hidden;
    hidden.add_options()("file", po::value(&file_));
    po::positional_options_description pos;
    pos.add("file", 1);
    if (!parse_options("replay", "FILE.srr [options]", o, pos, hidden, args)) return false;
    if (file_.empty()) throw UsageError("missing FILE.srr (see srse replay --help)");
    require_nonempty(args, "world", world_);
    return true;
  }
  int run() override {
    auto player = ReplayPlayer::open(file_, world_);
    const std::size_t n = player->size();
    if (!quiet_ && !verify_) print_trial_header();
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
        if (!quiet_ && !verify_) print_trial_line(player->animat().trial_result());
      }
    }
    std::printf("%s %zu events (%llu steps, %llu trials): every hash matches; final state hash "
                "%016llx\n",
                verify_ ? "verified" : "replayed", n, static_cast<unsigned long long>(steps),
                static_cast<unsigned long long>(trials),
                static_cast<unsigned long long>(player->animat().state_hash()));
    return 0;
  }

 private:
  std::string file_, world_;
  bool verify_ = false, quiet_ = false;
};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

class InspectCommand final : public Command {
 public:
  const char* name() const override { return "inspect"; }
  const char* summary() const override { return "show a checkpoint's or a replay's contents"; }
  bool setup(const std::vector<std::string>& args) override {
    po::options_description o("Options");
    o.add_options()("help,h", "show this help")
        ("json", po::bool_switch(&json_), "print JSON: header, counts and every hypothesis");
    po::options_description hidden;
    hidden.add_options()("file", po::value(&file_));
    po::positional_options_description pos;
    pos.add("file", 1);
    if (!parse_options("inspect", "FILE.srck|FILE.srr [options]", o, pos, hidden, args)) return false;
    if (file_.empty()) throw UsageError("missing FILE (see srse inspect --help)");
    return true;
  }
  int run() override {
    std::string image;
    try {
      image = read_file(file_);
    } catch (const FormatError& e) {
      throw FormatError(file_ + ": " + e.what());
    }
    const bool replay = image.compare(0, 8, kReplayMagic) == 0;
    FrameHeader h;
    AnimatState state;  // the checkpoint's, or the replay's last stored state
    RunConfig run;
    std::size_t events = 0, checkpoints = 0;
    try {
      if (replay) {
        const ReplayData d = decode_replay(image, &h);
        events = d.events.size();
        checkpoints = d.checkpoints.size();
        state = d.checkpoints.empty() ? d.initial : d.checkpoints.back().second;
        run = d.run;
      } else {
        Checkpoint c = decode_checkpoint(image);
        h = c.header;
        state = std::move(c.animat);
        run = c.run;
      }
      (void)Agent::from_state(state.agent);  // every id below is checked before it is used
    } catch (const FormatError& e) {
      throw FormatError(file_ + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw FormatError(file_ + ": payload: " + e.what());
    }
    const AgentState& a = state.agent;
    auto sign_name = [&](SignId s) {
      std::string n;
      for (TokenId t : a.signs.at(s)) n += (n.empty() ? "" : "&") + a.tokens.at(t);
      return n;
    };
    if (!json_) {
      std::printf("file:            %s (%s, %zu bytes)\n", file_.c_str(), replay ? "replay" : "checkpoint",
                  image.size());
      std::printf("format version:  %u\nsrse version:    %s\nplugin:          %s %s\n",
                  h.format_version, h.srse_version.c_str(), h.plugin_name.c_str(),
                  h.plugin_version.c_str());
      std::printf("world:           %s (hash %016llx)\nseed:            %llu\n", run.world_file.c_str(),
                  static_cast<unsigned long long>(h.world_hash), static_cast<unsigned long long>(run.seed));
      std::printf("payload:         %llu bytes, checksum %016llx\n",
                  static_cast<unsigned long long>(h.payload_length),
                  static_cast<unsigned long long>(h.payload_checksum));
      if (replay) std::printf("events:          %zu (%zu seeking checkpoints)\n", events, checkpoints);
      std::printf("%s trials done %llu, agent step %llu, signs %zu, hypotheses %zu, goals %zu\n",
                  replay ? "last stored state:" : "state:", static_cast<unsigned long long>(state.trials_done),
                  static_cast<unsigned long long>(a.step), a.signs.size(), a.hypotheses.size(),
                  a.goals.size());
      return 0;
    }
    std::printf("{\n  \"file\": %s,\n  \"kind\": \"%s\",\n  \"bytes\": %zu,\n", json_string(file_).c_str(),
                replay ? "replay" : "checkpoint", image.size());
    std::printf("  \"header\": {\"format_version\": %u, \"srse_version\": %s, \"plugin\": %s, "
                "\"plugin_version\": %s, \"world_hash\": \"%016llx\", \"payload_length\": %llu, "
                "\"payload_checksum\": \"%016llx\"},\n",
                h.format_version, json_string(h.srse_version).c_str(), json_string(h.plugin_name).c_str(),
                json_string(h.plugin_version).c_str(), static_cast<unsigned long long>(h.world_hash),
                static_cast<unsigned long long>(h.payload_length),
                static_cast<unsigned long long>(h.payload_checksum));
    std::printf("  \"run\": {\"world_file\": %s, \"seed\": %llu, \"trials\": %llu, \"goal\": %s, "
                "\"goal_from_trial\": %llu, \"max_steps\": %llu},\n",
                json_string(run.world_file).c_str(), static_cast<unsigned long long>(run.seed),
                static_cast<unsigned long long>(run.trials), json_string(run.goal).c_str(),
                static_cast<unsigned long long>(run.goal_from_trial),
                static_cast<unsigned long long>(run.max_steps));
    std::printf("  \"counts\": {\"events\": %zu, \"checkpoints\": %zu, \"trials_done\": %llu, "
                "\"agent_step\": %llu, \"tokens\": %zu, \"signs\": %zu, \"hypotheses\": %zu, "
                "\"goals\": %zu, \"pending\": %zu},\n",
                events, checkpoints, static_cast<unsigned long long>(state.trials_done),
                static_cast<unsigned long long>(a.step), a.tokens.size(), a.signs.size(),
                a.hypotheses.size(), a.goals.size(), a.pending.size());
    std::printf("  \"hypotheses\": [");
    for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
      const Hypothesis& x = a.hypotheses[i];
      std::printf("%s\n    {\"id\": %zu, \"s1\": %s, \"r1\": %u, \"s2\": %s, \"t\": %u, \"cm\": %.17g, "
                  "\"activations\": %u, \"successes\": %u, \"created\": %llu}",
                  i ? "," : "", i, json_string(sign_name(x.s1)).c_str(), x.r1,
                  json_string(sign_name(x.s2)).c_str(), x.delay, x.cm, x.activations, x.successes,
                  static_cast<unsigned long long>(x.created));
    }
    std::printf("\n  ]\n}\n");
    return 0;
  }

 private:
  std::string file_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_resume_command() { return std::make_unique<ResumeCommand>(); }
std::unique_ptr<Command> make_replay_command() { return std::make_unique<ReplayCommand>(); }
std::unique_ptr<Command> make_inspect_command() { return std::make_unique<InspectCommand>(); }

}  // namespace srse::cli
