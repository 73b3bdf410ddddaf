#include "tools/plan_worker.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

namespace sightline::cli {
namespace {

using Clock = std::chrono::steady_clock;

bool send_all(int fd, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    // MSG_NOSIGNAL: a worker that died makes this fail with EPIPE instead of killing the batch.
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

// Why a worker that stopped by itself stopped, as a row's note reads it.
std::string loss_reason(const ChildOutcome& c) {
  using Kind = ChildOutcome::Kind;
  if (c.kind == Kind::Signaled) return "the reused worker crashed (" + signal_name(c.code) + ")";
  if (c.kind == Kind::Exited) {
    return "the reused worker exited with status " + std::to_string(c.code);
  }
  if (c.kind == Kind::TimedOut) return "the reused worker closed its channel and hung";
  return "the reused worker was lost: " + c.error;
}

}  // namespace

PlanWorker::PlanWorker(std::size_t files_per_worker)
    : files_per_worker_(std::max<std::size_t>(files_per_worker, 1)) {}

PlanWorker::~PlanWorker() {
  (void)stop(/*polite=*/true, 2.0, /*warn=*/true);
}

bool PlanWorker::start(std::string& error) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    error = std::string("cannot start a worker: ") + std::strerror(errno);
    return false;
  }
  std::string why;
  const int pid = spawn_self({"batch-worker"}, fds[1], fds[1], STDERR_FILENO, why);
  ::close(fds[1]);
  if (pid < 0) {
    ::close(fds[0]);
    error = "cannot start a worker: " + why;
    return false;
  }
  pid_ = pid;
  socket_ = fds[0];
  files_ = 0;
  buffer_.clear();
  return true;
}

ChildOutcome PlanWorker::stop(bool polite, double grace_s, bool warn) {
  ChildOutcome out;
  if (pid_ < 0) return out;
  if (polite) {
    ::shutdown(socket_, SHUT_WR);  // end of jobs: the worker's loop ends and it exits
    out = wait_for_child(pid_, Clock::now(), grace_s, grace_s);
    // Its jobs are answered; an unclean end after them (a leak report under sanitizers, a
    // crash in exit) is still worth a word.
    if (warn && (out.kind != ChildOutcome::Kind::Exited || out.code != 0)) {
      std::fprintf(stderr, "warning: %s after its last job\n", loss_reason(out).c_str());
    }
  } else {
    out = wait_for_child(pid_, Clock::now(), 1e-9, grace_s);  // SIGTERM now
  }
  ::close(socket_);
  socket_ = -1;
  pid_ = -1;
  files_ = 0;
  buffer_.clear();
  return out;
}

std::optional<ChildOutcome> PlanWorker::run(const std::vector<std::string>& args,
                                            const std::filesystem::path& log, double time_limit_s,
                                            double grace_s, std::string& lost) {
  if (pid_ < 0 && !start(lost)) return std::nullopt;
  const auto t0 = Clock::now();
  const nlohmann::json job = {{"args", args}, {"log", log.string()}};
  if (!send_all(socket_,
                job.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n")) {
    lost = loss_reason(stop(/*polite=*/false, grace_s, /*warn=*/false));
    return std::nullopt;
  }
  const bool limited = time_limit_s > 0;
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(std::max(time_limit_s, 0.0)));
  std::size_t newline;
  while ((newline = buffer_.find('\n')) == std::string::npos) {
    int wait_ms = -1;
    if (limited) {
      const auto left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) {
        (void)stop(/*polite=*/false, grace_s, /*warn=*/false);
        char text[120];
        std::snprintf(text, sizeof text,
                      "the reused worker gave no answer within the time limit (%g s) and was "
                      "killed",
                      time_limit_s);
        lost = text;
        return std::nullopt;
      }
      wait_ms = static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
    }
    pollfd p{socket_, POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0 && errno != EINTR) {
      lost = std::string("lost the reused worker: ") + std::strerror(errno);
      (void)stop(/*polite=*/false, grace_s, /*warn=*/false);
      return std::nullopt;
    }
    if (ready <= 0) continue;
    char chunk[4096];
    const ssize_t n = ::recv(socket_, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // End of the channel before an answer: the worker died (or is dying) mid-job.
      lost = loss_reason(stop(/*polite=*/true, grace_s, /*warn=*/false));
      return std::nullopt;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
  const std::string line = buffer_.substr(0, newline);
  buffer_.erase(0, newline + 1);
  ChildOutcome out;
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  try {
    const nlohmann::json answer = nlohmann::json::parse(line);
    out.kind = ChildOutcome::Kind::Exited;
    out.code = answer.at("exit").get<int>();
    out.cpu_seconds = answer.at("cpu_seconds").get<double>();
    out.peak_rss_bytes = answer.at("peak_rss_bytes").get<std::size_t>();
  } catch (const nlohmann::json::exception&) {
    (void)stop(/*polite=*/false, grace_s, /*warn=*/false);
    lost = "the reused worker gave a malformed answer";
    return std::nullopt;
  }
  if (++files_ >= files_per_worker_) (void)stop(/*polite=*/true, grace_s, /*warn=*/true);
  return out;
}

}  // namespace sightline::cli
