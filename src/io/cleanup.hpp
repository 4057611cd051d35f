// io/cleanup.hpp — what srse leaves behind when it is interrupted: nothing.
//
// Every temporary file srse writes and every child process it starts (gnuplot) is registered
// here for as long as it exists. install_signal_cleanup() makes SIGINT, SIGTERM and SIGHUP stop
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

/// A temporary file to remove if srse is interrupted while it exists. Registering fails
/// (throws std::runtime_error) only when every slot is taken or the path is too long.
class TemporaryGuard {
 public:
  explicit TemporaryGuard(const std::string& path);
  ~TemporaryGuard();
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;

 private:
  int slot_;
};

/// A child process to kill (and reap) if srse is interrupted while it runs.
class ChildGuard {
 public:
  explicit ChildGuard(pid_t pid);
  ~ChildGuard();
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;

 private:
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
