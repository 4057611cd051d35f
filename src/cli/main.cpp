// srse — the command-line entry point: dispatches on the first word to a subcommand.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>

#include "cli/command.hpp"
#include "io/cleanup.hpp"
#include "io/scripts.hpp"
#include "version.hpp"

namespace srse::cli {

const std::vector<Subcommand>& subcommands() {
  static const std::vector<Subcommand> table = {
      {"run", "run one animat in a world for N trials", make_run_command},
      {"worlds", "list the world plugins found", make_worlds_command},
      {"experiment", "run an experiment's protocol over groups of animats", make_experiment_command},
      {"resume", "continue a run from a checkpoint file", make_resume_command},
      {"replay", "re-execute a recorded run, or --verify it", make_replay_command},
      {"inspect", "show a checkpoint's or a replay's contents", make_inspect_command},
      {"view", "step through a run in the terminal", make_view_command},
      {"check-plugin", "check that a world plugin keeps the ABI's contracts", make_check_plugin_command},
      {"sweep", "run a grid of experiments, whole or one shard of it", make_sweep_command},
      {"merge", "join the shards of a sweep into its CSV and plots", make_merge_command},
  };
  return table;
}

}  // namespace srse::cli

namespace {

void usage(std::FILE* out) {
  std::fprintf(out, "Usage: srse <command> [options]\n       srse --help | --version\n\nCommands:\n");
  for (const auto& c : srse::cli::subcommands()) std::fprintf(out, "  %-12s %s\n", c.name, c.summary);
  std::fprintf(out, "\n'srse <command> --help' shows a command's options; see srse(1).\n");
}

// Whatever srse printed must have reached standard output: a full disk or a closed pipe there
// is an error like any other, not a truncated result with exit 0.
int finish(int status) {
  std::cout.flush();
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0;
  int err = flush_failed ? errno : 0;
  if (!flush_failed && !std::ferror(stdout) && std::cout) return status;
  if (status != 0) return status;  // the command already failed, with its own one line
  if (err == 0) {
    // The write that failed was an earlier one, and its errno is gone. The output is already
    // incomplete; one more byte tells why (ENOSPC, EIO, EPIPE, ...).
    if (::write(1, "\n", 1) < 0) err = errno;
  }
  std::fprintf(stderr, "srse: standard output: %s\n", err != 0 ? std::strerror(err) : "write error");
  return status == 0 ? 1 : status;
}

int run_command(const srse::cli::Subcommand& sub, const std::vector<std::string>& args) {
  try {
    const auto cmd = sub.make();
    if (!cmd->setup(args)) return 0;
    return cmd->run();
  } catch (const srse::cli::UsageError& e) {
    // One line, whatever bytes the names in the message hold (io/scripts.hpp, printable).
    std::fprintf(stderr, "srse: %s: %s\n", sub.name, srse::printable(e.what()).c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "srse: %s: out of memory\n", sub.name);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "srse: %s\n", srse::printable(e.what()).c_str());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  srse::install_signal_cleanup();
  // A closed standard output is said at once, not after the work; and no file srse opens may
  // become descriptor 1 or 2 and receive what is printed (a closed stderr gets /dev/null).
  if (::fcntl(1, F_GETFD) < 0) {
    std::fprintf(stderr, "srse: standard output: %s (it is closed)\n", std::strerror(EBADF));
    return 1;
  }
  while (::fcntl(2, F_GETFD) < 0) {  // a closed standard input or error: /dev/null in its place
    const int fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    if (fd < 0) break;
    if (fd > 2) {
      ::close(fd);
      break;
    }
    ::fcntl(fd, F_SETFD, 0);
  }
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string word = argv[1];
  if (word == "--help" || word == "-h" || word == "help") {
    usage(stdout);
    return finish(0);
  }
  if (word == "--version") {
    std::printf("srse %s\n", srse::kVersion);
    return finish(0);
  }
  for (const auto& sub : srse::cli::subcommands())
    if (word == sub.name) return finish(run_command(sub, std::vector<std::string>(argv + 2, argv + argc)));
  std::fprintf(stderr, "srse: %s: unknown command (see srse --help)\n", word.c_str());
  return 2;
}
