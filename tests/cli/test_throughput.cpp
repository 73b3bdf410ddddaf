// Throughput (issue 29): `sightline bench plan` over a small corpus with a broken file, and the
// renderer's module loaded only by runs that draw. No timings are asserted.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using sightline::test::run_cli;
using sightline::test::shell_quote;
using sightline::test::TempDir;
namespace fs = std::filesystem;

namespace {

// Runs `env sightline ARGS` through the shell; stdout and stderr are discarded.
int run_with_env(const std::string& env, const std::string& args) {
  const std::string cmd =
      "timeout 120 env " + env + " " + shell_quote(SIGHTLINE_CLI) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// Every file the dynamic loader opened in the runs that wrote LD_DEBUG_OUTPUT=prefix.
std::string loader_log(const fs::path& dir, const std::string& prefix) {
  std::string all;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind(prefix, 0) != 0) continue;
    std::ifstream in(e.path());
    std::stringstream s;
    s << in.rdbuf();
    all += s.str();
  }
  return all;
}

}  // namespace

TEST_CASE("bench plan: counts, a failure row with its reason and every documented key",
          "[cli][bench]") {
  TempDir t;
  fs::create_directories(t.path() / "corpus");
  t.write("corpus/a.obj", sightline::test::cube_obj(0.0));
  t.write("corpus/b.obj", sightline::test::cube_obj(3.0));
  t.write("corpus/broken.obj", "this is not a mesh\n\x01\x02 f 9 9 9\n");
  const auto r = run_cli("bench plan " + shell_quote((t.path() / "corpus").string()) +
                             " --no-render --jobs 2 --startup-runs 1 --json",
                         false, 120);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key :
       {"files", "planned", "failed", "files_per_minute", "seconds_per_file", "rays_per_cpu_second",
        "stage_share", "peak_rss_bytes", "startup_seconds", "seconds_per_file_over_startup",
        "failures_by_reason", "failures", "cpu_seconds_per_file"}) {
    INFO(key);
    CHECK(j.contains(key));
  }
  CHECK(j["schema"] == "sightline.bench-plan/1");
  CHECK(j["files"] == 3);
  CHECK(j["planned"] == 2);
  CHECK(j["failed"] == 1);
  REQUIRE(j["failures"].size() == 1);
  const auto& row = j["failures"][0];
  CHECK(fs::path(row["input"].get<std::string>()).filename() == "broken.obj");
  CHECK(row["status"] == "failed");
  const std::string reason = row["reason"];
  CHECK_FALSE(reason.empty());
  CHECK(reason.find("broken.obj") == std::string::npos);  // the path is taken out of the reason
  CHECK(j["failures_by_reason"][reason] == 1);
  const double median = j["seconds_per_file"]["median"], p90 = j["seconds_per_file"]["p90"];
  CHECK(median > 0.0);
  CHECK(p90 >= median);
  CHECK(j["files_per_minute"].get<double>() > 0.0);
  CHECK(j["rays_per_cpu_second"].get<double>() > 0.0);
  CHECK(j["peak_rss_bytes"].get<double>() > 1e6);
  // The shares of the children's wall time add up to one, "other" (start-up, output) included.
  double sum = 0.0;
  for (const auto& [stage, share] : j["stage_share"].items()) {
    INFO(stage);
    CHECK(share.get<double>() >= 0.0);
    sum += share.get<double>();
  }
  CHECK(sum == Approx(1.0).margin(1e-9));
  CHECK(j["stage_share"]["guards"].get<double>() > 0.0);
  CHECK(j["startup_seconds"]["wall"].get<double>() > 0.0);
}

TEST_CASE("renderer module: loaded by a run that draws, never by one that does not",
          "[cli][render]") {
  TempDir t;
  const fs::path mesh = t.write("cube.obj", sightline::test::cube_obj(0.0));
  const std::string log =
      "LD_DEBUG=files LD_DEBUG_OUTPUT=" + shell_quote((t.path() / "ld").string());
  REQUIRE(run_with_env(log + "-plan", "plan " + shell_quote(mesh.string()) + " -o " +
                                          shell_quote((t.path() / "out").string()) +
                                          " --no-render --quiet") == 0);
  const std::string plan_log = loader_log(t.path(), "ld-plan");
  REQUIRE(plan_log.find("libc.so") != std::string::npos);  // the log is the loader's
  CHECK(plan_log.find("sightline_osmesa") == std::string::npos);
  CHECK(plan_log.find("libOSMesa") == std::string::npos);

  // Drawing the same plan loads the module, and OSMesa with it.
  REQUIRE(run_with_env(log + "-render", "render " +
                                            shell_quote((t.path() / "out" / "plan.json").string()) +
                                            " -o " + shell_quote((t.path() / "pics").string()) +
                                            " --views iso --size 64x48") == 0);
  const std::string render_log = loader_log(t.path(), "ld-render");
  CHECK(render_log.find("sightline_osmesa") != std::string::npos);
  CHECK(render_log.find("libOSMesa") != std::string::npos);
  CHECK(fs::exists(t.path() / "pics" / "view_iso.png"));

  // Without the module a drawing run fails and says what is missing.
  const std::string cmd =
      "SIGHTLINE_RENDER_MODULE=" + shell_quote((t.path() / "none.so").string()) + " " +
      shell_quote(SIGHTLINE_CLI) + " render " +
      shell_quote((t.path() / "out" / "plan.json").string()) + " -o " +
      shell_quote((t.path() / "pics3").string()) + " --views iso --size 64x48 2>&1 >/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string said;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) said.append(buf, n);
  const int status = ::pclose(pipe);
  CHECK(WEXITSTATUS(status) != 0);
  CHECK(said.find("sightline_osmesa.so") != std::string::npos);
  CHECK(said.find("not installed") != std::string::npos);
}
