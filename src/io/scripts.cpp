#include "io/scripts.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "io/cleanup.hpp"

namespace srse {

namespace fs = std::filesystem;

namespace {

std::string hex_byte(unsigned char c) {
  char buf[5];
  std::snprintf(buf, sizeof buf, "\\x%02x", c);
  return buf;
}

bool control(unsigned char c) { return c < 0x20 || c == 0x7f; }

}  // namespace

std::string gnuplot_quote(std::string_view s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\n') throw ScriptTextError("a newline cannot be written into a gnuplot script");
    if (c == '\0') throw ScriptTextError("a NUL byte cannot be written into a gnuplot script");
    out += c == '\'' ? std::string("''") : std::string(1, c);
  }
  return out + "'";
}

std::string gnuplot_text(std::string_view s) { return gnuplot_quote(printable(s)); }

std::string gnuplot_tic_label(std::string_view s) {
  std::string format;
  for (const char c : s) format += c == '%' ? std::string("%%") : std::string(1, c);
  return gnuplot_text(format);
}

std::string gnuplot_preamble() {
  // ARG0 is the script as gnuplot was given it (gnuplot 5: `gnuplot FILE`, `-c FILE`, `load`);
  // its directory is what is left once the last '/' ends it.
  return "here = exists('ARG0') ? ARG0 : ''\n"
         "while (strlen(here) > 0 && here[strlen(here):strlen(here)] ne '/') { here = here[1:strlen(here) - 1] }\n"
         "if (here[1:1] ne '/') { here = './' . here }\n";
}

std::string gnuplot_file_variable(std::string_view var, int arg, std::string_view name) {
  const std::string v(var), a = "ARG" + std::to_string(arg);
  return "if (!exists('" + v + "')) " + v + " = ARGC >= " + std::to_string(arg) + " ? " + a +
         " : here . " + gnuplot_quote(name) + "\n";
}

void check_gnuplot_name(const fs::path& file, const std::string& label) {
  try {
    (void)gnuplot_quote(file.filename().string());
  } catch (const ScriptTextError& e) {
    throw std::runtime_error(label + " " + file.string() + ": " + e.what() +
                             " (the plot's script names it); rename it or give --no-plot");
  }
}

void run_gnuplot(const PendingName& script, const std::vector<PendingName>& files) {
  std::vector<PendingName> named = {script};
  named.insert(named.end(), files.begin(), files.end());
  std::vector<std::string> argv = {"gnuplot", "-c"};
  for (auto& f : named) {
    f.temporary = fs::absolute(f.temporary);
    argv.push_back(f.temporary.string());
  }
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  int err[2];
  if (::pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error(std::string("gnuplot: cannot start: ") + std::strerror(errno));
  std::unique_ptr<CleanupGuard> guard;
  pid_t pid = -1;
  {
    SignalBlock block;  // no interruption between fork and registration
    pid = ::fork();
    if (pid == 0) {
      ::signal(SIGXFSZ, SIG_DFL);
      sigset_t none;
      sigemptyset(&none);
      ::pthread_sigmask(SIG_SETMASK, &none, nullptr);
      // Its standard output is not srse's (a script that prints must not mix into srse's).
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) ::dup2(null, 1);
      ::dup2(err[1], 2);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    const int fork_errno = errno;
    ::close(err[1]);
    if (pid < 0) {
      ::close(err[0]);
      throw std::runtime_error(std::string("gnuplot: cannot start: ") + std::strerror(fork_errno));
    }
    guard = std::make_unique<CleanupGuard>(CleanupGuard::ChildProcess{}, pid);
  }
  std::string messages;  // read to the end first: a child blocked on a full pipe never exits
  char buf[4096];
  for (ssize_t n; (n = ::read(err[0], buf, sizeof buf)) != 0;) {
    if (n > 0 && messages.size() < 65536) messages.append(buf, static_cast<std::size_t>(n));
    if (n < 0 && errno != EINTR) break;
  }
  ::close(err[0]);
  // Wait without reaping first: while the child is a zombie its pid cannot be reused, so the
  // signal handler can never kill an unrelated process that got the same pid.
  siginfo_t info{};
  while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("gnuplot: cannot wait: ") + std::strerror(errno));
  }
  guard.reset();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    throw std::runtime_error("gnuplot: not found (install gnuplot-nox, or give --no-plot)");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string first = messages.substr(0, messages.find('\n'));
    first.erase(0, first.find_first_not_of(" \t"));
    // gnuplot's messages name the files by the names it was given: temporaries, gone by now.
    for (const auto& f : named) {
      const std::string tmp = f.temporary.string();
      for (auto at = first.find(tmp); at != std::string::npos; at = first.find(tmp, at + f.final_name.size()))
        first.replace(at, tmp.size(), f.final_name);
    }
    throw std::runtime_error("gnuplot failed on " + script.final_name + (first.empty() ? std::string() : ": " + first));
  }
}

std::string shell_quote(std::string_view s) {
  bool plain = true;
  for (const char c : s) plain = plain && !control(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 0x80;
  std::string out;
  if (plain) {
    out = "'";
    for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  }
  out = "$'";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'' || c == '\\') out += std::string("\\") + c;
    else if (control(u) || u >= 0x80) out += hex_byte(u);
    else out += c;
  }
  return out + "'";
}

std::string printable(std::string_view s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (control(u)) out += hex_byte(u);
    else out += c;
  }
  return out;
}

}  // namespace srse
