// srse — the command-line entry point: dispatches on the first word to a subcommand.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include "cli/command.hpp"
#include "version.hpp"

namespace {

std::vector<std::unique_ptr<srse::cli::Command>> all_commands() {
  std::vector<std::unique_ptr<srse::cli::Command>> cmds;
  cmds.push_back(srse::cli::make_run_command());
  cmds.push_back(srse::cli::make_worlds_command());
  cmds.push_back(srse::cli::make_experiment_command());
  cmds.push_back(srse::cli::make_resume_command());
  cmds.push_back(srse::cli::make_replay_command());
  cmds.push_back(srse::cli::make_inspect_command());
  cmds.push_back(srse::cli::make_view_command());
  return cmds;
}

void usage(std::FILE* out) {
  std::fprintf(out, "Usage: srse <command> [options]\n       srse --help | --version\n\nCommands:\n");
  for (const auto& c : all_commands()) std::fprintf(out, "  %-12s %s\n", c->name(), c->summary());
  std::fprintf(out, "\n'srse <command> --help' shows a command's options; see srse(1).\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string word = argv[1];
  if (word == "--help" || word == "-h" || word == "help") {
    usage(stdout);
    return 0;
  }
  if (word == "--version") {
    std::printf("srse %s\n", srse::kVersion);
    return 0;
  }
  for (auto& cmd : all_commands()) {
    if (word != cmd->name()) continue;
    const std::vector<std::string> args(argv + 2, argv + argc);
    try {
      if (!cmd->setup(args)) return 0;
    } catch (const srse::cli::UsageError& e) {
      std::fprintf(stderr, "srse: %s: %s\n", cmd->name(), e.what());
      return 2;
    }
    try {
      return cmd->run();
    } catch (const srse::cli::UsageError& e) {
      std::fprintf(stderr, "srse: %s: %s\n", cmd->name(), e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "srse: %s\n", e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "srse: %s: unknown command (see srse --help)\n", word.c_str());
  return 2;
}
