#include "tools/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <string_view>
#include <thread>

extern char** environ;

namespace sightline::cli {

namespace {

// The child's environment: this process's, with glibc's malloc asked to back its large blocks
// with transparent huge pages (GLIBC_TUNABLES glibc.malloc.hugetlb=1) unless the caller already
// chose a hugetlb setting. Small inputs pay mostly for zero-filling fixed buffers of the
// importers (assimp's OBJ reader clears two 16 MiB buffers per file), and one 2 MiB page fault
// instead of 512 small ones makes that several times cheaper (benchmarks/RESULTS.md,
// "Throughput"). A tunable is read only at process start, so it can only be given to children.
std::vector<std::string> child_environment() {
  static constexpr std::string_view kName = "GLIBC_TUNABLES=";
  static constexpr std::string_view kHugePages = "glibc.malloc.hugetlb=1";
  std::vector<std::string> env;
  bool tunables = false;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    std::string entry(*e);
    if (entry.starts_with(kName)) {
      tunables = true;
      if (entry.find("glibc.malloc.hugetlb") == std::string::npos) {
        if (entry.size() > kName.size()) entry += ':';
        entry += kHugePages;
      }
    }
    env.push_back(std::move(entry));
  }
  if (!tunables) env.push_back(std::string(kName) + std::string(kHugePages));
  return env;
}

}  // namespace

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    default: return "signal " + std::to_string(sig);
  }
}

int spawn_self(const std::vector<std::string>& args, int in, int out, int err, std::string& error) {
  // Everything the child needs is built before fork: between fork and exec a child of a
  // multi-threaded process may only make async-signal-safe calls (no allocation).
  static const char kSelf[] = "/proc/self/exe";
  std::vector<std::string> argv_text{"sightline"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text = child_environment();
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) {
    error = std::string("cannot start a child process: ") + std::strerror(errno);
    return -1;
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    // dup2 clears close-on-exec on the copies; a descriptor already in place keeps its flag.
    const int fds[3] = {in, out, err};
    for (int target = 0; target < 3; ++target) {
      if (fds[target] == target) {
        if (::fcntl(target, F_SETFD, 0) < 0) ::_exit(127);
      } else if (::dup2(fds[target], target) < 0) {
        ::_exit(127);
      }
    }
    ::execve(kSelf, argv.data(), envp.data());
    ::_exit(127);
  }
  return pid;
}

ChildOutcome run_self(const std::vector<std::string>& args, const std::filesystem::path& log,
                      double time_limit_s, double grace_s) {
  ChildOutcome out;
  const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (in < 0 || fd < 0) {
    out.error = "cannot open " + (in < 0 ? std::string("/dev/null") : log.string()) + ": " +
                std::strerror(errno);
    if (in >= 0) ::close(in);
    if (fd >= 0) ::close(fd);
    return out;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int pid = spawn_self(args, in, fd, fd, out.error);
  ::close(in);
  ::close(fd);
  if (pid < 0) return out;
  return wait_for_child(pid, t0, time_limit_s, grace_s);
}

ChildOutcome wait_for_child(int pid, std::chrono::steady_clock::time_point t0, double time_limit_s,
                            double grace_s) {
  using clock = std::chrono::steady_clock;
  ChildOutcome out;
  const bool limited = time_limit_s > 0;
  const auto term_at = t0 + std::chrono::duration_cast<clock::duration>(
                                std::chrono::duration<double>(std::max(time_limit_s, 0.0)));
  const auto kill_at = term_at + std::chrono::duration_cast<clock::duration>(
                                     std::chrono::duration<double>(std::max(grace_s, 0.0)));
  bool termed = false, killed = false;
  int status = 0;
  struct rusage usage {};
  // Polling with a short, growing sleep: waitpid cannot time out, and a SIGCHLD handler would
  // be process-global state that a library-like command should not install.
  auto nap = std::chrono::milliseconds(1);
  for (;;) {
    const pid_t r = ::wait4(pid, &status, WNOHANG, &usage);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      out.error = std::string("lost the child process: ") + std::strerror(errno);
      return out;
    }
    const auto now = clock::now();
    if (limited && !termed && now >= term_at) {
      ::kill(pid, SIGTERM);
      termed = true;
    }
    if (limited && !killed && now >= kill_at) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(nap);
    nap = std::min(nap * 2, std::chrono::milliseconds(20));
  }
  out.seconds = std::chrono::duration<double>(clock::now() - t0).count();
  const auto secs = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec;
  };
  out.cpu_seconds = secs(usage.ru_utime) + secs(usage.ru_stime);
  out.peak_rss_bytes = static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // Linux: kilobytes
  if (WIFEXITED(status)) {
    out.kind = ChildOutcome::Kind::Exited;
    out.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    out.code = WTERMSIG(status);
    out.kind = termed ? ChildOutcome::Kind::TimedOut : ChildOutcome::Kind::Signaled;
  }
  // A child that exited on its own in the instant after SIGTERM still counts as finished.
  if (termed && out.kind == ChildOutcome::Kind::Exited && out.code != 0) {
    out.kind = ChildOutcome::Kind::TimedOut;
    out.code = SIGTERM;
  }
  return out;
}

}  // namespace sightline::cli
