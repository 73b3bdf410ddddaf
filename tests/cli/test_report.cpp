// End-to-end tests of the per-run pictures and report: `sightline plan` draws view PNGs and
// report.html, `sightline render` draws a stored plan again with the same bytes, and hostile
// input names inject nothing. Small pictures (320 x 240) keep these fast.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <stb/stb_image.h>
#include <nlohmann/json.hpp>

#include "render/palette.hpp"
#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
namespace fs = std::filesystem;

namespace {

// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian).
std::pair<unsigned, unsigned> png_size(const std::string& png) {
  REQUIRE(png.size() > 24);
  REQUIRE(png.compare(12, 4, "IHDR") == 0);
  const auto be = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  return {be(16), be(20)};
}

// "Not seen" red after any shading: red clearly dominant over green and blue.
bool not_seen_family(const unsigned char* c) { return c[0] > 60 && c[0] > 2 * c[1] && c[0] > 2 * c[2]; }

long count_not_seen(const fs::path& png) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(png.c_str(), &w, &h, &n, 3);
  REQUIRE(data != nullptr);
  long red = 0;
  for (long i = 0; i < long(w) * h; ++i) red += not_seen_family(data + 3 * i) ? 1 : 0;
  stbi_image_free(data);
  return red;
}

std::string cd_and(const fs::path& dir) { return "cd " + test::shell_quote(dir.string()) + " && "; }

// The CLI through the shell, from `dir` (so relative mesh names behave as a user's would).
test::CliResult cli_in(const fs::path& dir, const std::string& args) {
  const std::string cmd = cd_and(dir) + "timeout 120 " + test::shell_quote(SIGHTLINE_CLI) + " " +
                          args + " 2>&1";
  test::CliResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, got);
  const int status = ::pclose(pipe);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

}  // namespace

TEST_CASE("plan draws its views and report, render redraws the same bytes", "[report][cli]") {
  test::TempDir tmp;
  tmp.write("cube.obj", test::kCubeTrianglesObj);
  auto r = cli_in(tmp.path(), "plan cube.obj -o out --coverage 1 --max-incidence 90 --size 320x240");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const fs::path out = tmp.path() / "out";
  for (const char* v : {"iso", "top", "front", "side"}) {
    const fs::path png = out / (std::string("view_") + v + ".png");
    REQUIRE(fs::exists(png));
    CHECK(png_size(test::read_text(png)) == std::pair<unsigned, unsigned>{320, 240});
    // Fully covered cube: nothing drawn in the "not seen" colour.
    CHECK(count_not_seen(png) == 0);
  }
  const std::string html = test::read_text(out / "report.html");
  for (const char* f : {"view_iso.png", "plan.json", "guards.csv", "path.csv", "path.ply",
                        "path.gltf", "config.toml"}) {
    CHECK(html.find(std::string("\"") + f + "\"") != std::string::npos);
  }
  CHECK(html.find("lower bound") != std::string::npos);
  // The gap is taken against the any-placement bound only; the pool LP is named apart, with
  // what it means, and is never called a gap.
  {
    const auto pj = nlohmann::json::parse(test::read_text(out / "plan.json"));
    const auto& gb = pj["guard_bound"];
    CHECK_FALSE(gb.contains("lp_pool"));
    CHECK(gb["pool_lp"].contains("bound"));
    CHECK((gb["method"] == "witness" || gb["method"] == "fractional_witness"));
    CHECK(gb["lower"].get<std::size_t>() ==
          std::max(gb["witness"].get<std::size_t>(),
                   gb["fractional_witness"]["bound"].get<std::size_t>()));
    REQUIRE(gb["lower"].get<double>() > 0);
    CHECK(gb["gap"].get<double>() ==
          Approx(static_cast<double>(pj["guards"].size()) / gb["lower"].get<double>()));
    CHECK(gb["fractional_witness"].contains("boxes"));
    CHECK(gb["fractional_witness"].contains("witnesses"));
    CHECK(pj["timings_ms"].contains("guard_bound_fractional"));
    CHECK(html.find("guard gap (guards / any-placement bound)") != std::string::npos);
    CHECK((html.find("pool LP (this plan&#39;s candidates only)") != std::string::npos ||
           html.find("pool LP (this plan's candidates only)") != std::string::npos));
    CHECK(html.find("not a bound on other placements") != std::string::npos);
  }
  CHECK(test::read_text(out / "plan.json").find("\"render\"") != std::string::npos);

  // Re-render from the plan alone: identical PNG bytes.
  r = cli_in(tmp.path(), "render out/plan.json -o again --size 320x240");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* v : {"iso", "top", "front", "side"}) {
    const std::string name = std::string("view_") + v + ".png";
    CHECK(test::read_text(out / name) == test::read_text(tmp.path() / "again" / name));
  }
  // The report beside the re-rendered pictures links the plan's files in their folder.
  CHECK(test::read_text(tmp.path() / "again" / "report.html").find("href=\"../out/plan.json\"") !=
        std::string::npos);

  // Flags: chosen views only, heat colouring, bad values refused before any work.
  r = cli_in(tmp.path(), "render out/plan.json -o heat --views top --colour-by count --size 200x100");
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(tmp.path() / "heat" / "view_top.png"));
  CHECK_FALSE(fs::exists(tmp.path() / "heat" / "view_iso.png"));
  CHECK(png_size(test::read_text(tmp.path() / "heat" / "view_top.png")) ==
        std::pair<unsigned, unsigned>{200, 100});
  CHECK(cli_in(tmp.path(), "plan cube.obj -o bad --views iso,diagonal").exit_code == 2);
  CHECK(cli_in(tmp.path(), "plan cube.obj -o bad --size 320").exit_code == 2);
  CHECK(cli_in(tmp.path(), "plan cube.obj -o bad --guard-bound-time -1").exit_code == 2);
  CHECK_FALSE(fs::exists(tmp.path() / "bad"));
  // --no-render: no pictures, no report.
  REQUIRE(cli_in(tmp.path(), "plan cube.obj -o plain --no-render --coverage 0.5").exit_code == 0);
  CHECK_FALSE(fs::exists(tmp.path() / "plain" / "view_iso.png"));
  CHECK_FALSE(fs::exists(tmp.path() / "plain" / "report.html"));
}

TEST_CASE("a partly seen cube shows the not-seen colour", "[report][cli]") {
  test::TempDir tmp;
  tmp.write("cube.obj", test::kCubeTrianglesObj);
  const auto r = cli_in(tmp.path(), "plan cube.obj -o out --coverage 0.6 --max-incidence 50 "
                                    "--max-range 1.5 --views iso --size 320x240");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // Holes inside large faces are drawn at patch level, not averaged away per triangle.
  CHECK(count_not_seen(tmp.path() / "out" / "view_iso.png") > 200);
}

TEST_CASE("a hostile mesh name injects nothing into report.html", "[report][cli][chromium]") {
  test::TempDir tmp;
  {
    std::ofstream stl(tmp.path() / "<script>x.stl");
    stl << "solid x\n";
    const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : f) {
      stl << "facet normal 0 0 0\nouter loop\n";
      for (int k : t) stl << "vertex " << v[k][0] << " " << v[k][1] << " " << v[k][2] << "\n";
      stl << "endloop\nendfacet\n";
    }
    stl << "endsolid x\n";
  }
  const auto r = cli_in(tmp.path(), "plan '<script>x.stl' -o out --coverage 0.9 --max-incidence 90 "
                                    "--size 320x240");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string html = test::read_text(tmp.path() / "out" / "report.html");
  // The only scripts are the 3D view's: its scene data block and four inline scripts.
  std::size_t scripts = 0;
  for (auto at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1))
    ++scripts;
  CHECK(scripts == 5);
  CHECK(html.find("<script>x") == std::string::npos);
  CHECK(html.find("&lt;script&gt;x.stl") != std::string::npos);

  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    WARN("chromium is not installed; skipping the browser check of report.html");
    return;
  }
  const fs::path dir = tmp.path();
  fs::create_directories(dir / "profile");
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --disable-quic --user-data-dir=" +
      test::shell_quote((dir / "profile").string()) +
      " --screenshot=" + test::shell_quote((dir / "shot.png").string()) +
      " --window-size=1024,768 " + test::shell_quote("file://" + (dir / "out" / "report.html").string()) +
      " >" + test::shell_quote((dir / "chromium.log").string()) + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load((dir / "shot.png").c_str(), &w, &h, &n, 3);
  REQUIRE(data != nullptr);
  std::set<std::uint32_t> colours;
  long seen_green = 0;
  const render::Rgb seen = render::coverage_colour(render::CoverageState::Seen);
  for (long i = 0; i < long(w) * h; ++i) {
    const unsigned char* c = data + 3 * i;
    colours.insert(std::uint32_t(c[0]) << 16 | std::uint32_t(c[1]) << 8 | c[2]);
    // Shaded "seen" green: green channel dominant, as the cube's faces in the pictures.
    seen_green += (c[1] > c[0] + 30 && c[1] > c[2] + 20 && seen[1] > seen[0]) ? 1 : 0;
  }
  stbi_image_free(data);
  CHECK(colours.size() >= 8);  // not blank
  CHECK(seen_green > 1000);    // the pictures are shown
}
