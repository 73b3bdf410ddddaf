// `sightline bench visibility`: the kernel and bare Embree agree, and both the wall-clock and
// the CPU-second ratios are reported. No timings are asserted (they depend on the machine).
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "tests/cli_run.hpp"

using sightline::test::run_cli;
using sightline::test::shell_quote;

TEST_CASE("bench visibility reports wall and CPU ratios on agreeing answers", "[cli]") {
  const std::string mesh = shell_quote(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/two_cubes.obj");
  const auto r = run_cli(
      "bench visibility " + mesh + " --json --threads 2 --viewpoints 4 --repeats 1 --max-range 3",
      false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  CHECK(j["answers_agree"] == true);
  CHECK(j["rays"].get<long>() > 0);
  for (const char* key : {"ratio", "ratio_cpu", "kernel_rays_per_s", "kernel_rays_per_cpu_s",
                          "embree_rays_per_s", "embree_rays_per_cpu_s"}) {
    INFO(key);
    REQUIRE(j.contains(key));
    const double v = j[key].get<double>();
    CHECK(std::isfinite(v));
    CHECK(v > 0.0);
  }
  for (const char* mode : {"rtcOccluded1", "rtcOccluded1M", "rtcOccluded16"})
    CHECK(j["embree_modes_rays_per_cpu_s"].contains(mode));
}
