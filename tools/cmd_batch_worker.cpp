// `sightline batch-worker` (hidden): the reused worker of `sightline batch` and `sightline bench
// plan` (tools/plan_worker.hpp has the protocol). It reads one job per line on stdin and runs
// each as `sightline plan` would run in a process of its own: a fresh command line
// (tools/command_line.hpp: new flag values, the same error-to-exit-code mapping), stdout and
// stderr into the job's log, the SSE control word of a fresh process; then it answers on stdout
// with the exit code, the job's CPU time and its peak resident set. The plan folder is written
// by the same code (app/plan_folder.hpp: staged, then committed), so its files are the same.
#include <fcntl.h>
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>
#include <xmmintrin.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/command_line.hpp"
#include "tools/commands.hpp"
#include "tools/worker_fault.hpp"

namespace sightline::cli {
namespace {

double cpu_seconds_now() {
  struct rusage u {};
  ::getrusage(RUSAGE_SELF, &u);  // every thread of the process
  const auto secs = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return secs(u.ru_utime) + secs(u.ru_stime);
}

// The resident-set high-water mark restarts at the current size ("5" to clear_refs, Linux
// 4.0+), so each job reports its own peak (the worker's resident libraries and retained heap
// included, as a process of its own includes its libraries).
void reset_peak_rss() {
  std::ofstream("/proc/self/clear_refs") << "5";
}

std::size_t peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;  // kB
  }
  return 0;
}

bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// One line from `fd` (without its newline); false at the end of input.
bool read_line(int fd, std::string& buffer, std::string& line) {
  for (;;) {
    const auto newline = buffer.find('\n');
    if (newline != std::string::npos) {
      line = buffer.substr(0, newline);
      buffer.erase(0, newline + 1);
      return true;
    }
    char chunk[4096];
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    buffer.append(chunk, static_cast<std::size_t>(n));
  }
}

void flush_streams() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(stdout);
  std::fflush(stderr);
}

// Runs one job; returns its exit code (127 when its log cannot be opened, as run_self's child).
int run_job(const std::vector<std::string>& args, const std::string& log, int quiet, int between,
            unsigned fresh_csr) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return 127;
  flush_streams();
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
  // A previous job's stream state (precision, flags) must not reach this job's log.
  std::ios out_format(nullptr), err_format(nullptr);
  out_format.copyfmt(std::cout);
  err_format.copyfmt(std::cerr);
  // Flush-to-zero and the rounding mode as a fresh process has them: the ray caster sets FTZ on
  // the threads it runs on, and this thread ran the previous job.
  _mm_setcsr(fresh_csr);
  inject_worker_fault(args.back());
  std::vector<std::string> argv{"sightline"};
  argv.insert(argv.end(), args.begin(), args.end());
  const int code = run_command_line(std::move(argv));
  flush_streams();
  std::cout.copyfmt(out_format);
  std::cerr.copyfmt(err_format);
  std::cout.clear();
  std::cerr.clear();
  ::dup2(quiet, STDOUT_FILENO);
  ::dup2(between, STDERR_FILENO);
  return code;
}

int run_batch_worker() {
  // The channel moves off fds 0 and 1: a job sees /dev/null as stdin, as a child of its own
  // does, and its output goes to its log.
  const int jobs = ::fcntl(STDIN_FILENO, F_DUPFD_CLOEXEC, 3);
  const int answers = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  const int between = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);
  const int quiet = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  if (jobs < 0 || answers < 0 || between < 0 || quiet < 0) {
    std::cerr << "error: batch-worker: cannot set up its channel\n";
    return kExitInputFailure;
  }
  ::dup2(quiet, STDIN_FILENO);
  ::dup2(quiet, STDOUT_FILENO);
  const unsigned fresh_csr = _mm_getcsr();
  std::string buffer, line;
  while (read_line(jobs, buffer, line)) {
    std::vector<std::string> args;
    std::string log;
    try {
      const nlohmann::json job = nlohmann::json::parse(line);
      args = job.at("args").get<std::vector<std::string>>();
      log = job.at("log").get<std::string>();
    } catch (const nlohmann::json::exception& e) {
      std::cerr << "error: batch-worker: malformed job: " << e.what() << "\n";
      return kExitUsage;
    }
    // Only plan jobs: the worker exists for batch, and other commands were never checked for
    // state left behind between runs.
    if (args.empty() || args.front() != "plan") {
      std::cerr << "error: batch-worker: not a plan job\n";
      return kExitUsage;
    }
    reset_peak_rss();
    const double cpu0 = cpu_seconds_now();
    const int code = run_job(args, log, quiet, between, fresh_csr);
    const double cpu = cpu_seconds_now() - cpu0;
    const std::size_t peak = peak_rss_bytes();
    ::malloc_trim(0);  // hand the job's freed heap back before the next one
    const nlohmann::json answer = {{"exit", code}, {"cpu_seconds", cpu}, {"peak_rss_bytes", peak}};
    if (!write_all(answers, answer.dump() + "\n")) return kExitInputFailure;
  }
  return kExitOk;
}

}  // namespace

void register_batch_worker(CLI::App& app, CommandRunner& runner) {
  CLI::App* sub = app.add_subcommand(
      "batch-worker", "Internal: plans batch jobs sent on stdin (one JSON line each)");
  sub->group("");  // hidden from --help: only batch and bench plan start it
  sub->callback([&runner] { runner = [] { return run_batch_worker(); }; });
}

}  // namespace sightline::cli
