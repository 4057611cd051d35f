// srse worlds — list the world plugins found, with their versions; or the parameters one
// declares (srse-worlds(1)).
#include <cstdio>
#include <stdexcept>

#include "cli/command.hpp"
#include "run/plugin_loader.hpp"
#include "srse/params.hpp"
#include "srse/world.hpp"

namespace srse::cli {

namespace {

struct WorldsCommand final : Command {
  bool setup(const std::vector<std::string>& args) override {
    auto o = command_options();
    o.add_options()
        ("path", po::bool_switch(&show_path_), "also print the directories searched")
        ("params", po::value(&params_of_), "list the parameters the plugin NAME (or path) declares, not the plugins");
    const bool go = parse_options("worlds", "[options]", o, {}, {}, args);
    if (go && show_path_ && !params_of_.empty()) throw UsageError("--params and --path cannot be given together");
    if (go) require_nonempty(args, "params", params_of_);
    return go;
  }

  int run() override {
    if (!params_of_.empty()) return list_parameters(*Plugin::load(find_plugin(params_of_)));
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
  // Each declared parameter: `  NAME=VALUES` (a --param) or `  NAME: VALUES` (a world-file header
  // key only), its default and where else it may be given, then its help, indented.
  static int list_parameters(const Plugin& plugin) {
    if (!plugin.parameters_problem().empty())
      throw std::runtime_error("plugin " + plugin.name() + ": srse_world_parameters(): " + plugin.parameters_problem());
    const auto& declared = plugin.parameters();
    std::printf("# %s %s (abi %u): ", plugin.name().c_str(), plugin.version().c_str(), plugin.abi());
    if (declared.empty()) {
      std::printf("%s\n", plugin.declares_parameters() ? "no parameters" : "declares no parameters (it exports no srse_world_parameters)");
      return 0;
    }
    std::printf("%zu parameter%s\n", declared.size(), declared.size() == 1 ? "" : "s");
    for (const ParamInfo& p : declared) {
      std::string values;
      switch (p.type) {
        case ParamInfo::Type::kChoice:
          for (const auto& c : p.choices) values += (values.empty() ? "" : "|") + c;
          break;
        case ParamInfo::Type::kInteger:
        case ParamInfo::Type::kReal:
          values = params::number_text(p.min) + ".." + params::number_text(p.max) + (p.unit.empty() ? "" : " " + p.unit);
          break;
        case ParamInfo::Type::kText: values = "TEXT"; break;
      }
      const bool param = (p.where & ParamInfo::kParam) != 0, header = (p.where & ParamInfo::kHeader) != 0;
      std::string note = p.default_value.empty() ? "no fixed default" : "default " + p.default_value;
      if (param && header) note += "; also the world file's '" + p.name + ":' line";
      if (!param) note += "; a world-file header key only, not a --param";
      std::printf("  %s%s%s  (%s)\n      %s\n", p.name.c_str(), param ? "=" : ": ", values.c_str(), note.c_str(),
                  p.help.c_str());
    }
    return 0;
  }

  bool show_path_ = false;
  std::string params_of_;
};

}  // namespace

std::unique_ptr<Command> make_worlds_command() { return std::make_unique<WorldsCommand>(); }

}  // namespace srse::cli
