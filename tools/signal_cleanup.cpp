#include "tools/signal_cleanup.hpp"

#include <csignal>

#include "io/atomic_file.hpp"

namespace sightline::cli {
namespace {

extern "C" void on_terminating_signal(int sig) {
  sightline::io::remove_pending_temp_files();
  // Back to the default action and re-raise: exit status 128+sig, as without the handler.
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void install_signal_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = on_terminating_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

}  // namespace sightline::cli
