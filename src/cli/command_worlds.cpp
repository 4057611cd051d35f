// srse worlds — list the world plugins found, with their versions (srse-worlds(1)).
#include <cstdio>

#include "cli/command.hpp"
#include "run/plugin_loader.hpp"
#include "srse/world.hpp"

namespace srse::cli {

namespace {

struct WorldsCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
        ("path", po::bool_switch(&show_path_), "also print the directories searched");
    return parse_options("worlds", "[options]", o, {}, {}, args);
  }

  int run() override {
    if (show_path_)
      for (const auto& d : plugin_search_dirs())
        std::printf("# searched: %s (%s)\n", d.path.c_str(), d.origin.c_str());
    const auto files = plugin_files();
    int bad = 0;
    for (const auto& file : files) {
      try {
        auto plugin = Plugin::load(file);
        std::printf("%-16s %-10s abi %u  %s\n", plugin->name().c_str(),
                    plugin->version().c_str(), plugin->abi(), file.c_str());
      } catch (const PluginError& e) {
        ++bad;
        std::fprintf(stderr, "srse: %s\n", e.what());
      }
    }
    if (files.empty()) std::printf("no world plugins found (see srse worlds --path)\n");
    return bad == 0 ? 0 : 1;
  }

 private:
  bool show_path_ = false;
};

}  // namespace

std::unique_ptr<Command> make_worlds_command() { return std::make_unique<WorldsCommand>(); }

}  // namespace srse::cli
