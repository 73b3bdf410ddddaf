// The report's 3D scene: the GLB container and base64 round trips, the scene's counts against
// the plan, each guard's seen triangles against its seen area, and display simplification
// within its budget with the palette's colours only.
#include <catch2/catch.hpp>

#include <cstring>
#include <set>

#include "core/error.hpp"
#include "core/geometry/patches.hpp"
#include "core/planner.hpp"
#include "io/base64.hpp"
#include "io/glb.hpp"
#include "render/palette.hpp"
#include "render/report_html.hpp"
#include "render/viewer_scene.hpp"
#include "tests/scenes.hpp"

using namespace sightline;
using namespace sightline::render;

namespace {

// The typed contents of accessor `a` of a parsed GLB, as doubles (indices, positions, colours).
std::vector<double> accessor_values(const io::GlbContent& g, std::size_t a) {
  const auto& acc = g.json["accessors"][a];
  const auto& view = g.json["bufferViews"][acc["bufferView"].get<std::size_t>()];
  const std::size_t offset = view["byteOffset"], count = acc["count"];
  const std::string type = acc["type"];
  const std::size_t width = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : 4;
  const int ct = acc["componentType"];
  std::vector<double> out;
  const std::uint8_t* p = g.bin.data() + offset;
  for (std::size_t i = 0; i < count * width; ++i) {
    if (ct == io::GltfBuilder::kFloat) {
      float f;
      std::memcpy(&f, p + 4 * i, 4);
      out.push_back(f);
    } else if (ct == io::GltfBuilder::kUnsignedInt) {
      std::uint32_t u;
      std::memcpy(&u, p + 4 * i, 4);
      out.push_back(u);
    } else if (ct == io::GltfBuilder::kUnsignedShort) {
      std::uint16_t u;
      std::memcpy(&u, p + 2 * i, 2);
      out.push_back(u);
    } else {
      out.push_back(p[i]);
    }
  }
  return out;
}

const nlohmann::json* node_named(const io::GlbContent& g, const std::string& name) {
  for (const auto& n : g.json["nodes"])
    if (n.value("name", "") == name) return &n;
  return nullptr;
}

const nlohmann::json& primitive_of(const io::GlbContent& g, const nlohmann::json& node) {
  return g.json["meshes"][node["mesh"].get<std::size_t>()]["primitives"][0];
}

CameraModel viewer_camera(double h, double v) {
  CameraModel c;
  c.fov_h_deg = h;
  c.fov_v_deg = v;
  return c;
}

}  // namespace

TEST_CASE("base64 encodes the RFC 4648 vectors and decodes them back", "[viewer][io]") {
  const auto enc = [](std::string s) {
    return io::base64_encode({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  };
  CHECK(enc("") == "");
  CHECK(enc("f") == "Zg==");
  CHECK(enc("fo") == "Zm8=");
  CHECK(enc("foo") == "Zm9v");
  CHECK(enc("foobar") == "Zm9vYmFy");
  const auto dec = io::base64_decode("Zm9v\nYmE=");
  CHECK(std::string(dec.begin(), dec.end()) == "fooba");
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  CHECK(io::base64_decode(io::base64_encode(all)) == all);
  CHECK_THROWS_AS(io::base64_decode("Zm9"), InputError);
  CHECK_THROWS_AS(io::base64_decode("Zm*v"), InputError);
}

TEST_CASE("a GLB holds its JSON and buffer, 4-byte aligned, and parses back", "[viewer][io]") {
  io::GltfBuilder b;
  const std::uint8_t three[3] = {1, 2, 3};
  const float xyz[3] = {1.5f, -2.0f, 0.25f};
  CHECK(b.add_view(three, 3) == 0);
  const std::size_t v = b.add_view(xyz, sizeof xyz, io::GltfBuilder::kArrayBuffer);
  b.add_accessor(v, io::GltfBuilder::kFloat, 1, "VEC3", false, {1.5, -2, 0.25}, {1.5, -2, 0.25});
  b.json["scene"] = 0;
  const std::string glb = b.glb();
  CHECK(glb.size() % 4 == 0);
  CHECK(glb.compare(0, 4, "glTF") == 0);
  const io::GlbContent back = io::parse_glb(glb);
  CHECK(back.json["bufferViews"][1]["byteOffset"] == 4);  // after 3 bytes padded to 4
  CHECK(back.json["buffers"][0]["byteLength"] == back.bin.size());
  CHECK(back.bin.size() == 16);
  CHECK(accessor_values(back, 0) == std::vector<double>{1.5, -2.0, 0.25});
  CHECK_THROWS_AS(io::parse_glb(glb.substr(0, glb.size() - 4)), InputError);
  CHECK_THROWS_AS(io::parse_glb("glTF but not really"), InputError);
}

TEST_CASE("the 3D scene's counts match the plan, and each guard's runs are what it sees",
          "[viewer]") {
  // Triangles smaller than a patch: each shows exactly one patch, so the triangles of a guard's
  // runs must add up to its seen area.
  const Mesh mesh = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  PlanOptions o;
  o.sensor.max_range = 2.5;
  o.sensor.max_incidence_deg = 75;
  o.patches.patch_size = 1.5;
  o.free_space.margin = 1.5;
  o.guards.coverage_target = 1.0;
  o.guards.camera = viewer_camera(70, 55);
  const Plan plan = plan_inspection(mesh, o);
  REQUIRE(plan.guards.guards.size() >= 2);
  REQUIRE(plan.path.size() >= 2);
  const ViewerScene s = viewer_scene(mesh, plan, {});
  CHECK_FALSE(s.simplified);
  CHECK(s.source_triangles == 12);
  const io::GlbContent g = io::parse_glb(s.glb);
  const auto& meta = g.json["nodes"][0]["extras"]["sightline"];
  CHECK(meta["guards"] == plan.guards.guards.size());
  CHECK(meta["path_points"] == plan.path.size());

  // Surface: triangles, all in the palette's coverage colours.
  const auto* surface = node_named(g, "surface");
  REQUIRE(surface != nullptr);
  const auto& sp = primitive_of(g, *surface);
  const auto idx = accessor_values(g, sp["indices"]);
  const auto pos = accessor_values(g, sp["attributes"]["POSITION"]);
  const auto col = accessor_values(g, sp["attributes"]["COLOR_0"]);
  CHECK(idx.size() / 3 == s.display_triangles);
  std::set<std::array<int, 3>> colours;
  for (std::size_t i = 0; i < col.size(); i += 4)
    colours.insert({int(col[i]), int(col[i + 1]), int(col[i + 2])});
  std::set<std::array<int, 3>> palette;
  for (const auto st : {CoverageState::Seen, CoverageState::NotSeen, CoverageState::Unreachable}) {
    const Rgb c = coverage_colour(st);
    palette.insert({c[0], c[1], c[2]});
  }
  for (const auto& c : colours) CHECK(palette.count(c) == 1);
  double area = 0;
  std::vector<double> tri_area;
  for (std::size_t t = 0; t < idx.size(); t += 3) {
    Vec3 c[3];
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(idx[t + k]);
      c[k] = {pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]};
    }
    tri_area.push_back(0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm());
    area += tri_area.back();
  }
  const auto* unreachable = node_named(g, "unreachable surface");
  if (unreachable == nullptr) CHECK(area == Approx(6.0).epsilon(1e-5));

  // Path: every point, start to end; frusta: eight edges per guard.
  const auto* path = node_named(g, "path");
  REQUIRE(path != nullptr);
  CHECK(g.json["accessors"][primitive_of(g, *path)["attributes"]["POSITION"].get<std::size_t>()]
              ["count"] == plan.path.size());
  const auto* frusta = node_named(g, "frusta");
  REQUIRE(frusta != nullptr);
  CHECK(g.json["accessors"][primitive_of(g, *frusta)["indices"].get<std::size_t>()]["count"] ==
        16 * plan.guards.guards.size());

  // Guards in tour order, numbered as in the pictures, each with what it sees.
  const auto runs_view = g.json["bufferViews"][meta["seen_runs_view"].get<std::size_t>()];
  std::vector<std::uint32_t> runs(runs_view["byteLength"].get<std::size_t>() / 4);
  std::memcpy(runs.data(), g.bin.data() + runs_view["byteOffset"].get<std::size_t>(),
              4 * runs.size());
  for (std::size_t n = 0; n < plan.tour.size(); ++n) {
    const auto* node = node_named(g, "guard " + std::to_string(n + 1));
    REQUIRE(node != nullptr);
    const auto& x = (*node)["extras"];
    const Guard& guard = plan.guards.guards[plan.tour[n]];
    CHECK(x["id"] == plan.tour[n]);
    CHECK(x["number"] == n + 1);
    CHECK(x["position"][2].get<double>() == guard.position.z());
    CHECK(x["yaw_deg"].get<double>() == guard.view.yaw_deg);
    double seen_area = 0;
    for (std::size_t q = x["seen_runs"][0];
         q < x["seen_runs"][0].get<std::size_t>() + x["seen_runs"][1].get<std::size_t>(); ++q) {
      REQUIRE(runs[2 * q] + runs[2 * q + 1] <= tri_area.size());
      for (std::uint32_t t = runs[2 * q]; t < runs[2 * q] + runs[2 * q + 1]; ++t)
        seen_area += tri_area[t];
    }
    CHECK(seen_area == Approx(guard.seen_area).epsilon(1e-5));
  }
  CHECK(node_named(g, "guard " + std::to_string(plan.tour.size() + 1)) == nullptr);
}

TEST_CASE("a large surface is simplified for display within its budget, colours kept", "[viewer]") {
  // A finely split plane, one half seen and one half not: simplification must stay within the
  // budget and keep to the two colours (a boundary is a seam, never blended).
  const Mesh mesh = build_mesh(test::plane_raw(1.0, 0.0, 160));  // 51,200 triangles
  Plan plan;
  plan.patches = make_patches(mesh, 0.05);
  const std::size_t np = plan.patches.count();
  plan.guards.covered.assign(np, 0);
  plan.guards.unreachable.assign(np, 0);
  for (std::size_t i = 0; i < np; ++i)
    plan.guards.covered[i] = plan.patches.patches[i].centre.x() < 0;
  Guard guard;
  guard.position = {-0.5, 0, 1};
  for (std::size_t i = 0; i < np; ++i)
    if (plan.guards.covered[i]) guard.seen.push_back(static_cast<std::uint32_t>(i));
  plan.guards.guards = {guard};
  ViewerSceneOptions opts;
  opts.max_triangles = 5'000;
  const ViewerScene s = viewer_scene(mesh, plan, opts);
  CHECK(s.simplified);
  CHECK(s.source_triangles == 51'200);
  CHECK(s.display_triangles <= 5'000);
  CHECK(s.display_triangles > 0);
  const io::GlbContent g = io::parse_glb(s.glb);
  const auto& sp = primitive_of(g, *node_named(g, "surface"));
  const auto col = accessor_values(g, sp["attributes"]["COLOR_0"]);
  const auto pos = accessor_values(g, sp["attributes"]["POSITION"]);
  const Rgb seen = coverage_colour(CoverageState::Seen),
            not_seen = coverage_colour(CoverageState::NotSeen);
  // Positions are relative to the centre (0, 0, 0 here), so x tells the half.
  std::size_t wrong = 0;
  for (std::size_t v = 0; v < col.size() / 4; ++v) {
    const std::array<int, 3> c = {int(col[4 * v]), int(col[4 * v + 1]), int(col[4 * v + 2])};
    const bool is_seen = c == std::array<int, 3>{seen[0], seen[1], seen[2]};
    const bool is_not = c == std::array<int, 3>{not_seen[0], not_seen[1], not_seen[2]};
    REQUIRE((is_seen || is_not));
    // A vertex away from the boundary has its half's colour.
    if (std::abs(pos[3 * v]) > 0.05 && is_seen != (pos[3 * v] < 0)) ++wrong;
  }
  CHECK(wrong == 0);
}

TEST_CASE("report.html with a 3D view inlines its scripts and scene, without it no script",
          "[viewer][html]") {
  Report rep;
  rep.title = "<script>x.stl";
  CHECK(report_html(rep).find("<script") == std::string::npos);
  CHECK(report_html(rep).find("default-src 'none'") != std::string::npos);
  rep.viewer = ReportViewer{"GLBBYTES", "a <note>"};
  const std::string html = report_html(rep);
  CHECK(html.find("&lt;script&gt;x.stl") != std::string::npos);
  CHECK(html.find("a &lt;note&gt;") != std::string::npos);
  CHECK(html.find("default-src 'none'") != std::string::npos);
  CHECK(html.find("script-src 'unsafe-inline'") != std::string::npos);
  // The scene is base64 in a data block the script decodes; the libraries are inline.
  CHECK(
      html.find(
          "<script type=\"application/octet-stream\" id=\"sl-scene\">\nR0xCQllURVM=\n</script>") !=
      std::string::npos);
  CHECK(html.find("THREE.GLTFLoader") != std::string::npos);
  CHECK(html.find("THREE.OrbitControls") != std::string::npos);
  CHECK(html.find("<script src") == std::string::npos);
  CHECK(html.find("data:model") == std::string::npos);
}
