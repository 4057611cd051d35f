// io/cleanup.hpp — what srse leaves behind when it is interrupted: nothing.
//
// Every temporary file (and directory) srse writes and every child process it starts (gnuplot)
// is registered here for as long as it exists. install_signal_cleanup() makes SIGINT, SIGTERM and SIGHUP stop
// the children (SIGKILL, then wait for them, so none goes on writing after srse has gone),
// remove the registered temporaries, print "srse: interrupted by SIGINT" and exit 128 + the
// signal number (130, 143, 129). It also ignores SIGXFSZ, so that a write over a file-size limit
// fails with EFBIG and takes the ordinary error path instead of killing srse silently.
//
// The registry is a fixed table of slots driven by atomics only: the signal handler may run on
// any thread, at any moment, and touches nothing that a lock or an allocation could be holding.
#pragma once

#include <sys/types.h>

#include <string>

namespace srse {

/// Installs the handlers described above. Call once, early in main().
void install_signal_cleanup();

/// While it lives, one thing srse must not leave behind if it is interrupted: a temporary file
/// (removed), a temporary directory (removed once the temporary files in it are; it holds
/// nothing else) or a child process (killed and reaped). Registering throws std::runtime_error only
/// when every slot is taken (a child is then killed at once) or a path is too long.
class CleanupGuard {
 public:
  struct TemporaryFile {};
  struct TemporaryDirectory {};
  struct ChildProcess {};
  CleanupGuard(TemporaryFile, const std::string& path);
  CleanupGuard(TemporaryDirectory, const std::string& path) : CleanupGuard(TemporaryFile{}, path) {}
  CleanupGuard(ChildProcess, pid_t pid);
  ~CleanupGuard();
  CleanupGuard(const CleanupGuard&) = delete;
  CleanupGuard& operator=(const CleanupGuard&) = delete;

 private:
  bool child_;
  int slot_;
};

/// Blocks SIGINT, SIGTERM and SIGHUP in this thread for its lifetime: a group of renames done
/// under it completes as a whole before an interruption is acted on.
class SignalBlock {
 public:
  SignalBlock();
  ~SignalBlock();
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  unsigned long long saved_[16];  // a sigset_t, without including <signal.h> here
};

}  // namespace srse
