// `info` and plan.json report a file that lost most of its faces in reading, with the numbers
// (io/face_account.hpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli_run.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
namespace fs = std::filesystem;

TEST_CASE("info and plan.json name the numbers of a file that lost most of itself",
          "[io][ply][cli]") {
  test::TempDir dir;
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 10000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 10000; ++i) {
    s += std::to_string(i % 100) + " " + std::to_string(i / 100) + " 0\n";
  }
  s += "3 0 1 100\n";
  const fs::path p = dir.write("one_face.ply", s);
  const auto info = test::run_cli("info --json " + test::shell_quote(p.string()), false);
  REQUIRE(info.exit_code == 0);
  const auto j = nlohmann::json::parse(info.output);
  CHECK(j["declared"]["source"] == "PLY header");
  CHECK(j["declared"]["faces"] == 1);
  CHECK(j["declared"]["triangles"] == 1);
  CHECK(j["declared"]["vertices"] == 10000);
  CHECK(j["declared"]["used_vertices"] == 3);
  bool warned = false;
  for (const auto& w : j["warnings"]) {
    warned = warned || w.get<std::string>().rfind("only 3 of the file's 10000 vertices", 0) == 0;
  }
  CHECK(warned);
  const auto text = test::run_cli("info " + test::shell_quote(p.string()), false);
  CHECK_THAT(text.output,
             Catch::Contains("declared:             PLY header: 1 faces, 1 triangles"));
  const fs::path out = dir.path() / "plan";
  const auto plan =
      test::run_cli("plan " + test::shell_quote(p.string()) + " -o " +
                        test::shell_quote(out.string()) + " --no-render --quiet --time-limit 20",
                    true, 120);
  REQUIRE(plan.exit_code == 0);
  std::ifstream in(out / "plan.json");
  const auto pj = nlohmann::json::parse(in);
  REQUIRE(pj["warnings"].is_array());
  REQUIRE_FALSE(pj["warnings"].empty());
  CHECK(pj["warnings"][0].get<std::string>().rfind("only 3 of the file's 10000 vertices", 0) == 0);
}
