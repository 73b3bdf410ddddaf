// report.html's 3D view end to end: the page embeds a GLB whose counts match plan.json, stays
// within its size, and (test names starting "browser:", CTest label `browser`) loads in
// headless Chromium with software WebGL: no console message, no request, the model drawn where
// the page without scripts shows only its message. Small pictures keep the plans fast; each
// browser run is a few seconds.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <stb/stb_image.h>
#include <nlohmann/json.hpp>

#include "io/base64.hpp"
#include "io/glb.hpp"
#include "render/palette.hpp"
#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
namespace fs = std::filesystem;

namespace {

// Plans the cube with a camera into DIR/out (report with its 3D view unless `extra` says).
fs::path plan_cube(const test::TempDir& tmp, const std::string& extra = "") {
  tmp.write("cube.obj", test::kCubeTrianglesObj);
  const auto r =
      test::run_cli("plan " + test::shell_quote((tmp.path() / "cube.obj").string()) + " -o " +
                        test::shell_quote((tmp.path() / "out").string()) +
                        " --coverage 0.9 --fov 70,55 --views iso --size 320x240 " + extra,
                    true, 120);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  return tmp.path() / "out";
}

io::GlbContent embedded_scene(const std::string& html) {
  const std::string open = "<script type=\"application/octet-stream\" id=\"sl-scene\">";
  const auto at = html.find(open);
  REQUIRE(at != std::string::npos);
  const auto end = html.find("</script>", at);
  REQUIRE(end != std::string::npos);
  const auto bytes =
      io::base64_decode(std::string_view(html).substr(at + open.size(), end - at - open.size()));
  return io::parse_glb({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, "report scene");
}

bool have_chromium() {
  return std::system("command -v chromium >/dev/null 2>&1") == 0;
}

// Headless Chromium with software WebGL on `url`; stderr (the page's console) into `log`.
// `args`: --dump-dom or --screenshot=FILE, and more.
int chromium(const fs::path& dir, const std::string& url, const std::string& args,
             const fs::path& out, const fs::path& log) {
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --use-angle=swiftshader --use-gl=angle "
      "--enable-unsafe-swiftshader --disable-background-networking --disable-component-update "
      "--disable-sync --no-first-run --disable-quic --enable-logging=stderr --v=0 "
      "--virtual-time-budget=4000 --window-size=1200,900 --user-data-dir=" +
      test::shell_quote((dir / "profile").string()) + " " + args + " " + test::shell_quote(url) +
      " >" + test::shell_quote(out.string()) + " 2>" + test::shell_quote(log.string());
  return std::system(cmd.c_str());
}

// The page's console lines, less the GPU driver's performance notes (not the page's).
std::vector<std::string> console_lines(const fs::path& log) {
  std::vector<std::string> out;
  std::istringstream in(test::read_text(log));
  for (std::string line; std::getline(in, line);) {
    if (line.find("CONSOLE") == std::string::npos) continue;
    if (line.find("GL Driver Message") != std::string::npos) continue;
    out.push_back(line);
  }
  return out;
}

struct Shot {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return rgb.data() + 3 * (std::size_t(y) * w + x); }
};

Shot load_shot(const fs::path& png) {
  Shot s;
  int n = 0;
  unsigned char* data = stbi_load(png.c_str(), &s.w, &s.h, &n, 3);
  REQUIRE(data != nullptr);
  s.rgb.assign(data, data + 3 * std::size_t(s.w) * s.h);
  stbi_image_free(data);
  return s;
}

}  // namespace

TEST_CASE("report.html embeds the plan's 3D scene, counts as in plan.json, within 4 MB",
          "[report][viewer][cli]") {
  test::TempDir tmp;
  const fs::path out = plan_cube(tmp);
  const std::string html = test::read_text(out / "report.html");
  const auto plan = nlohmann::json::parse(test::read_text(out / "plan.json"));
  CHECK(fs::file_size(out / "report.html") <= 4u * 1024 * 1024);
  // Nothing may be fetched: the policy forbids it, and no element names an address.
  CHECK(html.find("content=\"default-src 'none';") != std::string::npos);
  CHECK_FALSE(std::regex_search(html, std::regex("(src|href)\\s*=\\s*[\"']?(https?:)?//")));
  CHECK(plan["timings_ms"].contains("report_viewer"));

  const io::GlbContent g = embedded_scene(html);
  const auto& meta = g.json["nodes"][0]["extras"]["sightline"];
  CHECK(meta["guards"] == plan["guards"].size());
  CHECK(meta["path_points"] == plan["path"].size());
  CHECK(meta["source_triangles"] == plan["input"]["triangles"]);
  std::vector<std::size_t> ids;
  for (const auto& n : g.json["nodes"]) {
    const std::string name = n.value("name", "");
    if (name.rfind("guard ", 0) != 0) continue;
    CHECK(name == "guard " + std::to_string(ids.size() + 1));
    ids.push_back(n["extras"]["id"]);
    const auto& pj = plan["guards"][ids.back()];
    CHECK(n["extras"]["yaw_deg"] == pj["yaw_deg"]);
    CHECK(n["extras"]["position"] == pj["position"]);
  }
  CHECK(ids == plan["tour"].get<std::vector<std::size_t>>());
  std::size_t path_points = 0, surface_triangles = 0;
  for (const auto& n : g.json["nodes"]) {
    if (!n.contains("mesh")) continue;
    const auto& prim = g.json["meshes"][n["mesh"].get<std::size_t>()]["primitives"][0];
    const std::string name = n["name"];
    if (name == "path")
      path_points = g.json["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()]["count"];
    if (name == "surface" || name == "unreachable surface")
      surface_triangles +=
          g.json["accessors"][prim["indices"].get<std::size_t>()]["count"].get<std::size_t>() / 3;
  }
  CHECK(path_points == plan["path"].size());
  CHECK(surface_triangles == meta["display_triangles"]);
  CHECK(surface_triangles >= 12);
}

TEST_CASE("report-viewer off leaves the 3D view out, and config.toml repeats it",
          "[report][viewer][cli]") {
  test::TempDir tmp;
  const fs::path out = plan_cube(tmp, "--report-viewer off");
  const std::string html = test::read_text(out / "report.html");
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("sl-view") == std::string::npos);       // nor its styles
  CHECK(html.find("view_iso.png") != std::string::npos);  // the pictures stay
  CHECK(fs::file_size(out / "report.html") < 100'000);
  CHECK(test::read_text(out / "config.toml").find("report_viewer = \"off\"") != std::string::npos);
  CHECK_FALSE(nlohmann::json::parse(test::read_text(out / "plan.json"))["timings_ms"].contains(
      "report_viewer"));
  // `render` takes the flag too; the default draws the view again.
  auto r = test::run_cli("render " + test::shell_quote((out / "plan.json").string()) + " -o " +
                             test::shell_quote((tmp.path() / "again").string()) +
                             " --size 320x240 --views iso",
                         true, 120);
  REQUIRE(r.exit_code == 0);
  CHECK(test::read_text(tmp.path() / "again" / "report.html").find("id=\"sl-scene\"") !=
        std::string::npos);
  r = test::run_cli("plan " + test::shell_quote((tmp.path() / "cube.obj").string()) + " -o " +
                        test::shell_quote((tmp.path() / "bad").string()) + " --report-viewer maybe",
                    true);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--report-viewer") != std::string::npos);
  CHECK_FALSE(fs::exists(tmp.path() / "bad"));
}

TEST_CASE("the batch index links each report in plain rows that need no script",
          "[report][viewer][cli][batch]") {
  test::TempDir tmp;
  fs::create_directories(tmp.path() / "in");
  tmp.write("in/cube.obj", test::kCubeTrianglesObj);
  const auto r = test::run_cli("batch " + test::shell_quote((tmp.path() / "in").string()) + " -o " +
                                   test::shell_quote((tmp.path() / "out").string()) +
                                   " --jobs 1 --views iso --size 320x240 --fov 70,55",
                               true, 180);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string index = test::read_text(tmp.path() / "out" / "index.html");
  const auto link = index.find("<a href=\"cube.obj/report.html\">");
  REQUIRE(link != std::string::npos);
  // The row is static HTML: the link comes before the (sorting) script, and the report it
  // opens carries the 3D view.
  CHECK(link < index.find("<script"));
  CHECK(test::read_text(tmp.path() / "out" / "cube.obj" / "report.html").find("id=\"sl-scene\"") !=
        std::string::npos);
}

TEST_CASE("browser: the 3D view loads offline with no console message and selects a guard",
          "[report][viewer][cli][browser]") {
  if (!have_chromium()) {
    WARN("chromium is not installed; skipping the browser check of the 3D view");
    return;
  }
  test::TempDir tmp;
  const fs::path out = plan_cube(tmp);
  const auto plan = nlohmann::json::parse(test::read_text(out / "plan.json"));
  // #guard=1 selects guard 1 as a click would: its number, plan.json id and view are shown.
  const std::string url = "file://" + (out / "report.html").string() + "#guard=1";
  const int rc =
      chromium(tmp.path(), url, "--dump-dom", tmp.path() / "dom.html", tmp.path() / "log.txt");
  INFO("chromium log: " << test::read_text(tmp.path() / "log.txt"));
  REQUIRE(rc == 0);
  const std::string dom = test::read_text(tmp.path() / "dom.html");
  CHECK(dom.find("data-viewer=\"ready\"") != std::string::npos);
  CHECK(dom.find("Guard 1 (plan.json guards[" + std::to_string(plan["tour"][0].get<int>()) +
                 "]) at") != std::string::npos);
  CHECK(dom.find("yaw ") != std::string::npos);
  // No console line at all: no error, no warning, no refused request (the policy reports each).
  const auto lines = console_lines(tmp.path() / "log.txt");
  for (const auto& l : lines) UNSCOPED_INFO(l);
  CHECK(lines.empty());
}

TEST_CASE("browser: with scripts the 3D view draws the model, without it shows its message",
          "[report][viewer][cli][browser]") {
  if (!have_chromium()) {
    WARN("chromium is not installed; skipping the browser check of the 3D view");
    return;
  }
  test::TempDir tmp;
  const fs::path out = plan_cube(tmp, "--coverage 1 --max-incidence 90");
  const std::string url = "file://" + (out / "report.html").string();
  REQUIRE(chromium(tmp.path(), url,
                   "--screenshot=" + test::shell_quote((tmp.path() / "on.png").string()),
                   tmp.path() / "o1", tmp.path() / "l1") == 0);
  // Scripts off: the same page with its policy's script permission taken out, so the browser
  // runs none (headless Chromium takes no screenshot with scripts disabled in its settings).
  {
    std::string html = test::read_text(out / "report.html");
    const std::string allow = "; script-src 'unsafe-inline'";
    const auto at = html.find(allow);
    REQUIRE(at != std::string::npos);
    html.erase(at, allow.size());
    std::ofstream(out / "noscript.html", std::ios::binary) << html;
  }
  REQUIRE(chromium(tmp.path(), "file://" + (out / "noscript.html").string(),
                   "--screenshot=" + test::shell_quote((tmp.path() / "off.png").string()),
                   tmp.path() / "o2", tmp.path() / "l2") == 0);
  const Shot on = load_shot(tmp.path() / "on.png"), off = load_shot(tmp.path() / "off.png");
  REQUIRE(on.w == off.w);
  REQUIRE(on.h == off.h);
  // The view's area: below the header and the toggle bar, 600 px tall.
  const render::Rgb seen = render::coverage_colour(render::CoverageState::Seen);
  long differ = 0, green_on = 0, green_off = 0, total = 0;
  const auto greenish = [&](const unsigned char* c) {
    return c[1] > c[0] + 30 && c[1] > c[2] + 20 && seen[1] > seen[0];
  };
  for (int y = 140; y < 680 && y < on.h; ++y) {
    for (int x = 60; x < on.w - 60; ++x) {
      const unsigned char *a = on.at(x, y), *b = off.at(x, y);
      differ +=
          (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 30) ? 1 : 0;
      green_on += greenish(a) ? 1 : 0;
      green_off += greenish(b) ? 1 : 0;
      ++total;
    }
  }
  INFO("differing " << differ << " of " << total << ", green " << green_on << " / " << green_off);
  CHECK(differ > total / 50);  // the model covers part of the area
  CHECK(green_on > 5000);      // in the coverage colours
  CHECK(green_off == 0);       // the page without scripts draws no model there
}
