// Faults: an interrupted plan leaves no partial output, and a full disk is a clear error.
// SIGINT/SIGTERM arrive at several moments of a long plan; afterwards no `.NAME.tmp-XXXXXX`
// may remain and plan.json is either absent or complete JSON. The full disk is /dev/full, reached
// through a symlink in the output folder (writing there fails with ENOSPC, no mount needed).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

extern char** environ;

using namespace sightline;
namespace fs = std::filesystem;

namespace {

// Starts `sightline ARGS` (no shell, so the signal reaches the CLI itself); stdio discarded.
pid_t spawn_cli(std::vector<std::string> args) {
  args.insert(args.begin(), SIGHTLINE_CLI);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, SIGHTLINE_CLI, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

std::vector<fs::path> temp_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path());
  }
  return out;
}

}  // namespace

TEST_CASE("SIGINT or SIGTERM during a plan leaves no partial file", "[cli][faults]") {
  // A fine patch size makes the plan run for many seconds; the delays land in loading,
  // patching and guard selection.
  for (int sig : {SIGINT, SIGTERM}) {
    for (int delay_ms : {300, 700}) {
      INFO("signal " << sig << " after " << delay_ms << " ms");
      test::TempDir dir;
      const fs::path out = dir.path() / "out";
      const pid_t pid = spawn_cli({"plan", test::kTwoCubesObj, "-o", out.string(), "--no-render",
                                   "--patch-size", "0.004", "--coverage", "1"});
      REQUIRE(pid > 0);
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      REQUIRE(::kill(pid, sig) == 0);
      int status = 0;
      REQUIRE(::waitpid(pid, &status, 0) == pid);
      // Killed by the signal (the handler re-raises it), or it finished first.
      CHECK((WIFSIGNALED(status) ? WTERMSIG(status) == sig : WEXITSTATUS(status) == 0));
      CHECK(temp_files(out).empty());
      if (fs::exists(out / "plan.json")) {
        std::ifstream in(out / "plan.json");
        CHECK_NOTHROW(nlohmann::json::parse(in));
      }
    }
  }
}

TEST_CASE("a full disk is an InputError naming the file, exit 1", "[cli][faults]") {
  SECTION("write_file_atomically to /dev/full") {
    try {
      io::write_file_atomically("/dev/full", "some content\n");
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(e.file() == "/dev/full");
      CHECK(e.reason().find("No space left on device") != std::string::npos);
    }
  }
  SECTION("the CLI writing an output file that is on a full disk") {
    test::TempDir dir;
    const fs::path out = dir.path() / "out";
    fs::create_directories(out);
    fs::create_symlink("/dev/full", out / "guards.csv");
    const auto r = test::run_cli("plan " + test::shell_quote(test::kTwoCubesObj) + " -o " +
                                     test::shell_quote(out.string()) +
                                     " --no-render --max-range 3 --patch-size 0.25",
                                 true, 120);
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find((out / "guards.csv").string()) != std::string::npos);
    CHECK(r.output.find("No space left on device") != std::string::npos);
    CHECK(temp_files(out).empty());
    CHECK_FALSE(fs::exists(out / "plan.json"));
  }
}
