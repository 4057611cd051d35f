// srse check-plugin — the generic conformance suite against a plugin file (srse-check-plugin(1)):
// one line per property, a verdict, exit 0 when every property holds and 1 when one fails.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "check/conformance.hpp"
#include "cli/command.hpp"

namespace srse::cli {

namespace {

// `text` in lines of at most 78 columns, each indented by 6.
std::string wrapped(std::string_view text) {
  std::string out, line;
  while (!text.empty()) {
    const auto space = text.find(' ');
    const std::string_view word = text.substr(0, space);
    if (!line.empty() && line.size() + 1 + word.size() > 72) out += "      " + line + "\n", line.clear();
    line += (line.empty() ? "" : " ") + std::string(word);
    text.remove_prefix(space == std::string_view::npos ? text.size() : space + 1);
  }
  return out + "      " + line + "\n";
}

struct CheckPluginCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
        ("world", po::value(&target_.world_file), "the world file every world is made from")
        ("param", po::value(&params_)->composing(), "world parameter key=value (repeatable)")
        ("seed", po::value(&target_.seed)->default_value(target_.seed),
         "seed of the check's random choices and WorldConfig::seed")
        ("no-choices", po::bool_switch(&no_choices_),
         "do not run the properties again with each declared choice ('declared choices' holds, not run)");
    std::string file;
    if (!parse_with_file("check-plugin", "FILE.so", o, file, args)) {
      std::cout << "\nProperties checked, in order:\n";
      for (const auto& p : check::properties()) std::cout << "  " << p.name << "\n" << wrapped(p.meaning);
      return false;
    }
    if (file.empty()) throw UsageError("missing FILE.so (see srse check-plugin --help)");
    require_nonempty(args, "world", target_.world_file);
    target_.plugin_file = file;
    target_.params = world_params(params_);
    target_.each_choice = !no_choices_;
    return true;
  }

  int run() override {
    if (const auto& w = target_.world_file; !w.empty()) {
      // Every property makes its own worlds, so the plugin opens the file many times.
      std::error_code ec;
      if (!std::filesystem::exists(w, ec)) throw std::runtime_error(w + ": no such file");
      if (!std::filesystem::is_regular_file(w, ec))
        throw std::runtime_error(w + ": not a regular file (check-plugin opens it once per world)");
    }
    const check::Checker checker = [&] {
      try {
        return check::Checker(target_);
      } catch (const PluginError& e) {
        if (target_.world_file.empty() && std::string(e.what()).rfind("plugin " + target_.plugin_file.string(), 0) != 0)
          throw PluginError(std::string(e.what()) + " (no --world was given)");
        throw;
      }
    }();
    const auto outcomes = checker.run([](const check::Outcome& o) {
      std::printf("%s\n", o.line().c_str());
      std::fflush(stdout);
    });
    std::printf("%s\n", check::verdict(checker.plugin(), outcomes).c_str());
    for (const auto& o : outcomes)
      if (!o.held) return 1;
    return 0;
  }

 private:
  check::Target target_;
  std::vector<std::string> params_;
  bool no_choices_ = false;
};

}  // namespace

std::unique_ptr<Command> make_check_plugin_command() { return std::make_unique<CheckPluginCommand>(); }

}  // namespace srse::cli
