// Known-answer tests for the off-screen renderer, the PNG writer and the HTML report.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

#include "core/error.hpp"
#include "core/geometry/mesh.hpp"
#include "render/camera.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/palette.hpp"
#include "render/png_writer.hpp"
#include "render/render_error.hpp"
#include "render/render_scene.hpp"
#include "render/report_html.hpp"
#include "tests/scenes.hpp"

using namespace sightline;
using namespace sightline::render;
namespace fs = std::filesystem;

namespace {

// One renderer for the whole test binary: context creation is the slow part.
OffscreenRenderer& renderer() {
  static OffscreenRenderer r;
  return r;
}

bool near(const Rgb& a, const Rgb& b, int tol) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(int(a[i]) - int(b[i])) > tol) return false;
  }
  return true;
}

// "Not seen" red after any shading: red clearly dominant over green and blue.
bool not_seen_family(const Rgb& c) { return c[0] > 60 && c[0] > 2 * c[1] && c[0] > 2 * c[2]; }

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("sightline_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct PlaneScene {
  Mesh mesh = build_mesh(test::plane_raw(1.0, 0.0, 4));
  RenderScene scene;
  PlaneScene() {
    scene.mesh = &mesh;
    scene.triangle_colours.assign(mesh.triangle_count(), coverage_colour(CoverageState::Seen));
    scene.path = {{-0.8, -0.5, 0.05}, {0.8, 0.5, 0.05}};
    scene.caption = {"plane.stl", "coverage 100.0 %"};
    scene.legend = {{coverage_colour(CoverageState::Seen), "seen"}};
  }
};

}  // namespace

TEST_CASE("top view: the path's midpoint shows the path colour, an empty corner the background",
          "[render]") {
  PlaneScene s;
  RenderOptions opt;
  opt.width = 320;
  opt.height = 240;
  opt.view = View::Top;
  const RenderResult r = renderer().render(s.scene, opt);
  REQUIRE(r.image.width == 320);
  REQUIRE(r.image.height == 240);

  if (const char* dump = std::getenv("SIGHTLINE_TEST_DUMP")) write_png(fs::path(dump) / "top_plane.png", r.image);
  const ScreenPoint mid = r.camera.project(Vec3(0.0, 0.0, 0.05));
  const Rgb at_mid = r.image.at(int(mid.x), int(mid.y));
  INFO("midpoint pixel " << int(at_mid[0]) << "," << int(at_mid[1]) << "," << int(at_mid[2]));
  CHECK(near(at_mid, path_colour(0.5), 10));
  CHECK(at_mid[2] >= 200);

  // Top right: outside the plane (it is square, the frame wide) and away from legend/caption.
  CHECK(r.image.at(319, 0) == kBackground);
  CHECK(r.image.at(317, 3) == kBackground);

  // Off the path on the plane: the seen colour, shaded (green dominant).
  const ScreenPoint on_plane = r.camera.project(Vec3(0.5, -0.6, 0.0));
  const Rgb plane_px = r.image.at(int(on_plane.x), int(on_plane.y));
  CHECK(plane_px[1] > plane_px[0] + 40);
  CHECK(plane_px[1] > plane_px[2] + 40);

  // Orientation: +x is to the right and +y up the picture in the top view.
  CHECK(r.camera.project(Vec3(1, 0, 0)).x > r.camera.project(Vec3(-1, 0, 0)).x);
  CHECK(r.camera.project(Vec3(0, 1, 0)).y < r.camera.project(Vec3(0, -1, 0)).y);
  // The gradient runs from start to end.
  const ScreenPoint near_start = r.camera.project(Vec3(-0.7, -0.4375, 0.05));
  CHECK(near(r.image.at(int(near_start.x), int(near_start.y)), path_colour(0.0625), 12));
}

TEST_CASE("every view frames the whole scene inside the model area", "[render][camera]") {
  PlaneScene s;
  s.scene.guards = {{1.5, 0.0, 0.5}, {-1.2, 1.1, 0.8}};
  s.scene.start = Vec3(0.0, -1.4, 0.2);
  for (View v : {View::Iso, View::Top, View::Front, View::Side}) {
    RenderOptions opt;
    opt.width = 400;
    opt.height = 300;
    opt.view = v;
    const Camera cam = scene_camera(s.scene, opt);
    std::vector<Vec3> pts = s.scene.path;
    pts.insert(pts.end(), s.scene.guards.begin(), s.scene.guards.end());
    pts.push_back(*s.scene.start);
    pts.push_back(s.mesh.bbox.min);
    pts.push_back(s.mesh.bbox.max);
    for (const auto& p : pts) {
      const ScreenPoint q = cam.project(p);
      INFO("view " << view_name(v) << " point " << p.transpose());
      CHECK(q.x > 0);
      CHECK(q.x < 400);
      CHECK(q.y > 0);
      CHECK(q.y < 300);
      CHECK(std::abs(q.depth) <= 1.0);
    }
    CHECK(parse_view(view_name(v)) == v);
  }
  CHECK_THROWS_AS(parse_view("diagonal"), ParameterError);
}

TEST_CASE("a fully seen cube shows no not-seen pixel, one unseen face does", "[render]") {
  const Mesh cube = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  RenderScene scene;
  scene.mesh = &cube;
  scene.triangle_colours.assign(cube.triangle_count(), coverage_colour(CoverageState::Seen));
  scene.path = {{-0.2, -0.2, 1.2}, {1.2, -0.2, 1.2}, {1.2, 1.2, 1.2}};
  scene.guards = {{-0.2, -0.2, 1.2}, {1.2, 1.2, 1.2}};
  scene.start = Vec3(-0.2, -0.2, 1.2);
  scene.caption = {"cube", "coverage 100 %"};
  scene.legend = {{coverage_colour(CoverageState::Seen), "seen"}};
  RenderOptions opt;
  opt.width = 320;
  opt.height = 240;
  const auto count_red = [&](const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += not_seen_family(img.at(x, y)) ? 1 : 0;
    return n;
  };
  CHECK(count_red(renderer().render(scene, opt).image) == 0);
  // The top face (z = 1, triangles 2 and 3 of box_raw) is visible in the iso view.
  scene.triangle_colours[2] = scene.triangle_colours[3] = coverage_colour(CoverageState::NotSeen);
  CHECK(count_red(renderer().render(scene, opt).image) > 500);
}

TEST_CASE("the image has the requested size", "[render]") {
  PlaneScene s;
  for (auto [w, h] : {std::pair{320, 240}, std::pair{1600, 1200}, std::pair{97, 333}}) {
    RenderOptions opt;
    opt.width = w;
    opt.height = h;
    const Image img = renderer().render(s.scene, opt).image;
    CHECK(img.width == w);
    CHECK(img.height == h);
    CHECK(img.pixels.size() == std::size_t(w) * std::size_t(h) * 3);
  }
  RenderOptions bad;
  bad.width = 0;
  CHECK_THROWS_AS(renderer().render(s.scene, bad), ParameterError);
  s.scene.triangle_colours.pop_back();
  CHECK_THROWS_AS(renderer().render(s.scene, RenderOptions{320, 240, View::Iso, 4}),
                  ParameterError);
}

TEST_CASE("the same input renders identical bytes", "[render]") {
  const Mesh cube = build_mesh(test::box_raw({0, 0, 0}, {2, 1, 1}));
  RenderScene scene;
  scene.mesh = &cube;  // neutral grey
  scene.path = {{-0.5, -0.5, 1.5}, {2.5, -0.5, 1.5}, {2.5, 1.5, -0.5}};
  scene.guards = {{-0.5, -0.5, 1.5}, {2.5, 1.5, -0.5}};
  scene.caption = {"box", "guards 2"};
  scene.legend = coverage_legend();
  RenderOptions opt;
  opt.width = 480;
  opt.height = 360;
  const Image a = renderer().render(scene, opt).image;
  if (const char* dump = std::getenv("SIGHTLINE_TEST_DUMP")) write_png(fs::path(dump) / "box_iso.png", a);
  const Image b = renderer().render(scene, opt).image;
  OffscreenRenderer other;
  const Image c = other.render(scene, opt).image;
  CHECK(a.pixels == b.pixels);
  CHECK(a.pixels == c.pixels);
  CHECK(encode_png(a) == encode_png(b));
}

TEST_CASE("PNG files are written atomically and decode to the same pixels", "[render][png]") {
  PlaneScene s;
  const Image img = renderer().render(s.scene, RenderOptions{200, 150, View::Top, 4}).image;
  const fs::path dir = fresh_dir("png");
  const fs::path file = dir / "view.png";
  write_png(file, img);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(file.c_str(), &w, &h, &n, 3);
  REQUIRE(data != nullptr);
  CHECK(w == 200);
  CHECK(h == 150);
  CHECK(std::equal(img.pixels.begin(), img.pixels.end(), data));
  stbi_image_free(data);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  CHECK(files == 1);  // no temporary left behind
  CHECK_THROWS_AS(write_png(dir / "missing" / "x.png", img), InputError);
  CHECK_THROWS_AS(encode_png(Image{2, 2, {}}), ParameterError);
  fs::remove_all(dir);
}

TEST_CASE("the HTML report escapes every input string", "[render][html]") {
  Report rep;
  rep.title = "<script>x.stl";
  rep.images = {{"<script>alert(1)</script>.png", "view \"iso\" & 'more'"}};
  rep.metrics = {{"coverage <b>", "99 % & <i>"}};
  rep.parameters = {{"range", "</td><script>"}};
  rep.links = {{"plan <json>", "javascript:alert(1)"}, {"csv", "guards.csv"}};
  const std::string html = report_html(rep);
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("<b>") == std::string::npos);
  CHECK(html.find("<i>") == std::string::npos);
  CHECK(html.find("&lt;script&gt;x.stl") != std::string::npos);
  CHECK(html.find("view &quot;iso&quot; &amp; &#39;more&#39;") != std::string::npos);
  CHECK(html.find("href=\"javascript") == std::string::npos);
  CHECK(html.find("href=\"./javascript%3Aalert%281%29\"") != std::string::npos);
  CHECK(html.find("href=\"guards.csv\"") != std::string::npos);
  CHECK(html.find("http:") == std::string::npos);  // nothing fetched from the network
  CHECK(html.find("https:") == std::string::npos);
  CHECK(html.find("src=\"//") == std::string::npos);
  CHECK(html_escape("a<b>&\"'") == "a&lt;b&gt;&amp;&quot;&#39;");
  CHECK(relative_href("/etc/passwd") == ".//etc/passwd");
  CHECK(relative_href("view iso.png") == "view%20iso.png");
}

TEST_CASE("headless Chromium shows the report with its picture", "[render][html][chromium]") {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    WARN("chromium is not installed; skipping the browser check of report.html");
    return;
  }
  // A picture that is mostly one known colour, so it can be found in the screenshot.
  const Mesh mesh = build_mesh(test::plane_raw(1.0, 0.0, 2));
  RenderScene scene;
  scene.mesh = &mesh;
  scene.triangle_colours.assign(mesh.triangle_count(), coverage_colour(CoverageState::NotSeen));
  const Image img = renderer().render(scene, RenderOptions{560, 420, View::Top, 4}).image;
  const Rgb plane_colour = img.at(280, 210);

  const fs::path dir = fresh_dir("chromium");
  write_png(dir / "view_top.png", img);
  Report rep;
  rep.title = "<script>x.stl";
  rep.images = {{"view_top.png", "top view"}};
  rep.metrics = {{"coverage", "0 %"}};
  rep.links = {{"plan", "plan.json"}};
  write_report_html(dir / "report.html", rep);

  const fs::path shot = dir / "shot.png";
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --disable-quic "
      "--user-data-dir='" + (dir / "profile").string() + "' --screenshot='" + shot.string() +
      "' --window-size=1280,900 'file://" + (dir / "report.html").string() + "' >'" +
      (dir / "chromium.log").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO("chromium exit status " << rc << ", log in " << (dir / "chromium.log"));
  REQUIRE(rc == 0);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(shot.c_str(), &w, &h, &n, 3);
  REQUIRE(data != nullptr);
  CHECK(w == 1280);
  CHECK(h == 900);
  std::set<std::uint32_t> colours;
  long plane_pixels = 0;
  for (long i = 0; i < long(w) * h; ++i) {
    const Rgb c = {data[3 * i], data[3 * i + 1], data[3 * i + 2]};
    colours.insert((std::uint32_t(c[0]) << 16) | (std::uint32_t(c[1]) << 8) | c[2]);
    plane_pixels += near(c, plane_colour, 6) ? 1 : 0;
  }
  stbi_image_free(data);
  CHECK(colours.size() >= 8);
  // The picture is shown 560 px wide; the plane covers well over a quarter of it.
  CHECK(plane_pixels > 20000);
  fs::remove_all(dir);
}

TEST_CASE("a path stretch hidden inside a box is drawn faded, not dropped", "[render]") {
  const Mesh box = build_mesh(test::box_raw({-0.5, -0.5, 0}, {0.5, 0.5, 1}));
  RenderScene scene;
  scene.mesh = &box;
  scene.path = {{-1.0, 0.0, 0.5}, {1.0, 0.0, 0.5}};  // passes through the box's interior
  const RenderResult r = renderer().render(scene, RenderOptions{640, 480, View::Top, 4});
  const ScreenPoint mid = r.camera.project(Vec3(0.0, 0.0, 0.5));
  const Rgb full = path_colour(0.5);
  Rgb faded{};
  for (int i = 0; i < 3; ++i) faded[i] = std::uint8_t(std::lround(0.45 * full[i] + 0.55 * kBackground[i]));
  const Rgb px = r.image.at(int(mid.x), int(mid.y));
  INFO("hidden midpoint " << int(px[0]) << "," << int(px[1]) << "," << int(px[2]));
  CHECK(near(px, faded, 6));
  // Outside the box the same path is visible at full strength.
  const ScreenPoint out = r.camera.project(Vec3(-0.8, 0.0, 0.5));
  CHECK(r.image.at(int(out.x), int(out.y))[2] >= 200);
  CHECK(near(r.image.at(int(out.x), int(out.y)), path_colour(0.1), 10));
}
