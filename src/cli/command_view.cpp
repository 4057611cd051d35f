// srse view — step through a run in the terminal, live or recorded, and shape behaviour as the
// operator (srse-view(1)).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "viewer/display.hpp"

namespace po = boost::program_options;

namespace srse::cli {

namespace {

class ViewCommand final : public Command {
 public:
  const char* name() const override { return "view"; }
  const char* summary() const override { return "step through a run in the terminal"; }

  bool setup(const std::vector<std::string>& args) override {
    po::options_description o("Options");
    o.add_options()
      ("help,h", "show this help")
      ("seed", po::value(&run_.seed)->default_value(run_.seed), "live: seed of the animat and world")
      ("goal", po::value(&run_.goal), "live: goal asserted in rewarded trials ('end' or a sign)")
      ("goal-from-trial", po::value(&run_.goal_from_trial)->default_value(run_.goal_from_trial),
       "live: first rewarded trial")
      ("trials", po::value(&run_.trials)->default_value(1000), "live: number of trials")
      ("max-steps", po::value(&run_.max_steps)->default_value(run_.max_steps), "live: cap on steps per trial")
      ("plugin", po::value(&run_.plugin), "live: world plugin (default: from the world file)")
      ("keys", po::value(&keys_), "headless: run this key script instead of the terminal")
      ("dump-screen", po::value(&dump_), "headless: write the final screen to this file")
      ("size", po::value(&size_)->default_value("100x30"), "headless: screen size WxH")
      ("list-keys", po::bool_switch(&list_keys_), "print the key table (roff, for srse-view(1))");
    o.add(model_options(params_));
    po::options_description hidden;
    hidden.add_options()("file", po::value(&file_));
    po::positional_options_description pos;
    pos.add("file", 1);
    if (!parse_options("view", "WORLD-FILE|FILE.srr|FILE.srck [options]", o, pos, hidden, args))
      return false;
    if (list_keys_) return true;
    if (file_.empty()) throw UsageError("missing WORLD-FILE, FILE.srr or FILE.srck (see srse view --help)");
    check_model_options(params_);
    if (run_.trials < 1) throw UsageError("--trials: must be at least 1");
    if (std::sscanf(size_.c_str(), "%dx%d", &width_, &height_) != 2 || width_ < 1 || height_ < 1 ||
        width_ > 1000 || height_ > 1000)
      throw UsageError("--size: expected WxH, e.g. 100x30");
    if (!dump_.empty() && keys_.empty()) throw UsageError("--dump-screen: needs --keys SCRIPT");
    require_nonempty(args, "dump-screen", dump_);
    return true;
  }

  int run() override {
    if (list_keys_) {
      for (const auto& c : viewer::command_table()) {
        std::string keys = viewer::key_name(c.key);
        if (c.alt_key != viewer::kKeyNone) keys += ", " + viewer::key_name(c.alt_key);
        std::printf(".TP\n.B %s\n%s (%s).\n", keys.c_str(), c.help, c.name);
      }
      return 0;
    }
    // Outputs are checked before any work: not an input, not a device, and writable.
    FileRoles files;
    files.input("the viewed file", file_);
    if (!keys_.empty() && keys_ != "-") files.input("--keys", keys_);
    files.output("--dump-screen", dump_);
    if (!dump_.empty()) check_output_file(dump_, "--dump-screen");
    files.check();
    std::unique_ptr<viewer::Session> session;
    const std::string ext = std::filesystem::path(file_).extension().string();
    if (ext == ".srr") {
      session = viewer::Session::recorded(file_);
    } else if (ext == ".srck") {
      session = viewer::Session::from_checkpoint(file_);
    } else {
      run_.world_file = file_;
      session = viewer::Session::live(run_, params_);
    }
    viewer::Viewer v(*session);
    if (keys_.empty()) {
      viewer::run_on_terminal(v);
      return 0;
    }
    std::string script;
    if (keys_ == "-") {
      std::ostringstream ss;
      ss << std::cin.rdbuf();
      script = ss.str();
    } else {
      std::ifstream in(keys_);
      if (!in) throw std::runtime_error(keys_ + ": cannot open the key script");
      std::ostringstream ss;
      ss << in.rdbuf();
      script = ss.str();
    }
    std::string screen;
    try {
      screen = viewer::run_script(v, script, width_, height_);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(keys_ + ": " + e.what());
    }
    if (dump_.empty()) std::fputs(screen.c_str(), stdout);
    else write_file_atomically(dump_, screen);
    return 0;
  }

 private:
  std::string file_, keys_, dump_, size_;
  int width_ = 100, height_ = 30;
  bool list_keys_ = false;
  RunConfig run_;
  Params params_;
};

}  // namespace

std::unique_ptr<Command> make_view_command() { return std::make_unique<ViewCommand>(); }

}  // namespace srse::cli
