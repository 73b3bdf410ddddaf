#include "tools/worker_fault.hpp"

#ifdef SIGHTLINE_WORKER_TEST_HOOKS
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#endif

namespace sightline::cli {

#ifdef SIGHTLINE_WORKER_TEST_HOOKS
void inject_worker_fault(const std::string& input) {
  const char* fault = std::getenv("SIGHTLINE_TEST_WORKER_FAULT");
  if (fault == nullptr) return;
  const std::string text(fault);
  const auto colon = text.find(':');
  if (colon == std::string::npos) return;
  if (std::filesystem::path(input).filename().string() != text.substr(colon + 1)) return;
  const std::string kind = text.substr(0, colon);
  if (kind == "crash") {
    std::signal(SIGSEGV, SIG_DFL);  // past a sanitizer's handler: die of the signal itself
    std::raise(SIGSEGV);
  }
  if (kind == "hang") {
    for (;;) ::pause();
  }
}
#else
void inject_worker_fault(const std::string&) {}
#endif

}  // namespace sightline::cli
