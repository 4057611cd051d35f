// srse view — step through a run in the terminal, live or recorded, and shape behaviour as the
// operator (srse-view(1)).
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "viewer/display.hpp"

namespace srse::cli {

namespace {

struct ViewCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    run_.trials = 1000;  // a viewer's run goes on as long as someone watches
    po::options_description live = run_options(run_, world_params_, "Live run (a WORLD-FILE) options");
    live.add(model_options(params_));
    auto o = command_options();
    o.add_options()
      ("world", po::value(&world_), "FILE.srr/.srck: the world file, if it has moved (its hash must match)")
      ("keys", po::value(&keys_), "headless: run this key script instead of the terminal")
      ("dump-screen", po::value(&dump_), "headless: write the final screen to this file")
      ("size", po::value(&size_)->default_value("100x30"), "headless: screen size WxH")
      ("list-keys", po::bool_switch(&list_keys_), "print the key table (roff, for srse-view(1))");
    o.add(live);
    po::variables_map given;
    if (!parse_with_file("view", "WORLD-FILE|FILE.srr|FILE.srck", o, file_, args, &given)) return false;
    if (list_keys_) return true;
    if (file_.empty()) throw UsageError("missing WORLD-FILE, FILE.srr or FILE.srck (see srse view --help)");
    const std::string ext = std::filesystem::path(file_).extension().string();
    kind_ = ext == ".srr" ? Kind::kReplay : ext == ".srck" ? Kind::kCheckpoint : Kind::kWorld;
    // A recording or checkpoint brings its own run: a live-only option given with one would be
    // ignored, so it is refused.
    if (kind_ != Kind::kWorld) {
      for (const auto& opt : live.options())
        if (const std::string& n = opt->long_name(); given.count(n) && !given[n].defaulted())
          throw UsageError("--" + n + ": only for a live run (a WORLD-FILE), not for " + file_);
    } else if (!world_.empty()) {
      throw UsageError("--world: only for FILE.srr or FILE.srck, not for a WORLD-FILE (" + file_ + ")");
    }
    check_model_options(params_);
    check_run_options(run_, world_params_, args);
    int used = 0;  // all of it: "80x24junk" is not a size either
    if (std::sscanf(size_.c_str(), "%dx%d%n", &width_, &height_, &used) != 2 ||
        used != static_cast<int>(size_.size()) || width_ < 1 || height_ < 1 || width_ > 1000 ||
        height_ > 1000)
      throw UsageError("--size: expected WxH, e.g. 100x30");
    if (!dump_.empty() && keys_.empty()) throw UsageError("--dump-screen: needs --keys SCRIPT");
    require_nonempty(args, "dump-screen", dump_);
    require_nonempty(args, "keys", keys_);
    require_nonempty(args, "world", world_);
    return true;
  }

  int run() override {
    if (list_keys_) return print_key_table();
    // Outputs are checked before any work: not a device, writable, and (once the session knows
    // its world file) not any file the session reads.
    if (!dump_.empty()) check_output_file(dump_, "--dump-screen");
    check_roles(world_);
    std::unique_ptr<viewer::Session> session = open_session();
    check_roles(session->run().world_file);
    // The viewer's w and c are refused these too.
    session->protect("--keys", keys_file());
    session->protect("--plugin", plugin_file());
    session->protect("--dump-screen", dump_);
    viewer::Viewer v(*session);
    return keys_.empty() ? on_terminal(v) : headless(v);
  }

 private:
  // The KEYS section of srse-view(1): the command table, then the prompt table (the same rows
  // as the help screen).
  static int print_key_table() {
    for (const auto& c : viewer::command_table()) {
      std::string keys = viewer::key_name(c.key);
      if (c.alt_key != viewer::kKeyNone) keys += ", " + viewer::key_name(c.alt_key);
      std::printf(".TP\n.B %s\n%s (%s).\n", keys.c_str(), c.help, c.name);
    }
    for (const auto& p : viewer::prompt_table())
      std::printf(".TP\n.B %s \\(em %s\n%s.\n", p.opened_by, p.text, p.answer);
    return 0;
  }

  std::string keys_file() const { return keys_ == "-" ? "" : keys_; }
  std::string plugin_file() const { return run_.plugin.find('/') != std::string::npos ? run_.plugin : ""; }

  void check_roles(const std::string& world_file) const {
    FileRoles files;
    files.input("the viewed file", file_);
    files.input("the world file", world_file);
    files.input("--keys", keys_file());
    files.input("--plugin", plugin_file());
    files.output("--dump-screen", dump_);
    files.check();
  }

  std::unique_ptr<viewer::Session> open_session() {
    if (kind_ == Kind::kReplay) return viewer::Session::recorded(file_, world_);
    if (kind_ == Kind::kCheckpoint) return viewer::Session::from_checkpoint(file_, world_);
    run_.world_file = file_;
    return viewer::Session::live(run_, params_);
  }

  static int on_terminal(viewer::Viewer& v) {
    const int sig = viewer::run_on_terminal(v);
    if (sig == 0) return 0;
    // The screen is restored; say why the viewer ended, as any interrupted command does.
    std::fprintf(stderr, "srse: interrupted by %s\n",
                 sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP");
    return 128 + sig;
  }

  int headless(viewer::Viewer& v) const {
    std::ostringstream ss;
    if (keys_ == "-") {
      ss << std::cin.rdbuf();
    } else {
      std::ifstream in(keys_);
      if (!in) throw std::runtime_error(keys_ + ": cannot open the key script");
      ss << in.rdbuf();
    }
    std::string screen;
    try {
      screen = viewer::run_script(v, ss.str(), width_, height_);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(keys_ + ": " + e.what());
    }
    if (dump_.empty()) std::fputs(screen.c_str(), stdout);
    else write_file_atomically(dump_, screen);
    return 0;
  }

  enum class Kind { kWorld, kReplay, kCheckpoint };
  std::string file_, world_, keys_, dump_, size_;
  Kind kind_ = Kind::kWorld;
  int width_ = 100, height_ = 30;
  bool list_keys_ = false;
  RunConfig run_;
  std::vector<std::string> world_params_;
  Params params_;
};

}  // namespace

std::unique_ptr<Command> make_view_command() { return std::make_unique<ViewCommand>(); }

}  // namespace srse::cli
