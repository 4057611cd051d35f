#include "io/cleanup.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <stdexcept>

namespace srse {

namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

// A slot is free (0), being filled (1) or holds a live path (2). Paths are copied into fixed
// buffers, never freed: the handler may read one while the owner releases it.
std::atomic<int> g_temp_state[kSlots];
char g_temp_path[kSlots][kPathMax];
std::atomic<pid_t> g_child[kSlots];

static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

void put(const char* s) {
  const ssize_t n = ::write(2, s, std::strlen(s));
  (void)n;
}

extern "C" void on_fatal_signal(int sig) {
  for (auto& c : g_child) {
    const pid_t pid = c.load();
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      int status;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
  for (int i = 0; i < kSlots; ++i)
    if (g_temp_state[i].load() == 2) ::unlink(g_temp_path[i]);
  // Then the temporary directories, emptied by the pass above (rmdir fails on anything else).
  for (int i = 0; i < kSlots; ++i)
    if (g_temp_state[i].load() == 2) ::rmdir(g_temp_path[i]);
  put(sig == SIGINT ? "srse: interrupted by SIGINT\n"
                    : sig == SIGTERM ? "srse: interrupted by SIGTERM\n" : "srse: interrupted by SIGHUP\n");
  ::_exit(128 + sig);
}

void fill_set(sigset_t& set) {
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
}

}  // namespace

void install_signal_cleanup() {
  ::signal(SIGXFSZ, SIG_IGN);
  struct sigaction sa {};
  sa.sa_handler = on_fatal_signal;
  fill_set(sa.sa_mask);  // one handler at a time
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    // A signal ignored by whoever started srse (nohup, a shell's background job) stays ignored.
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler != SIG_IGN) ::sigaction(sig, &sa, nullptr);
  }
}

CleanupGuard::CleanupGuard(TemporaryFile, const std::string& path) : child_(false), slot_(-1) {
  if (path.size() >= kPathMax) throw std::runtime_error(path + ": path too long");
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_temp_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_temp_path[i], path.c_str(), path.size() + 1);
      g_temp_state[i].store(2);
      slot_ = i;
      return;
    }
  }
  throw std::runtime_error(path + ": too many temporary files at once");
}

CleanupGuard::CleanupGuard(ChildProcess, pid_t pid) : child_(true), slot_(-1) {
  for (int i = 0; i < kSlots; ++i) {
    pid_t expected = 0;
    if (g_child[i].compare_exchange_strong(expected, pid)) {
      slot_ = i;
      return;
    }
  }
  ::kill(pid, SIGKILL);  // not trackable: do not leave it running unseen
  throw std::runtime_error("too many child processes at once");
}

CleanupGuard::~CleanupGuard() {
  if (child_) g_child[slot_].store(0);
  else g_temp_state[slot_].store(0);
}

SignalBlock::SignalBlock() {
  static_assert(sizeof(saved_) >= sizeof(sigset_t));
  sigset_t set;
  fill_set(set);
  ::pthread_sigmask(SIG_BLOCK, &set, reinterpret_cast<sigset_t*>(saved_));
}

SignalBlock::~SignalBlock() {
  ::pthread_sigmask(SIG_SETMASK, reinterpret_cast<sigset_t*>(saved_), nullptr);
}

}  // namespace srse
