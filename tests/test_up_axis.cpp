// The plan frame (issue 25): every file is turned at load so that its up axis is +z, with a
// proper rotation after its unit scale. Known answers on generated boxes in each format whose
// up axis the loader reads (glTF, COLLADA, FBX) or is told (OBJ + --up), real files from
// assimp-testmodels, and the properties downstream: the same plan for a y-up file and its
// z-up twin, --min-altitude on every guard, roadmap node and path point, missions that refuse
// to fly below the origin, and an upright iso picture.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/free_space/free_space.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/up_axis.hpp"
#include "core/planner.hpp"
#include "core/route/roadmap.hpp"
#include "io/mesh_loader.hpp"
#include "io/plan_reader.hpp"
#include "io/viewpoints_file.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/palette.hpp"
#include "render/render_scene.hpp"
#include "tests/cli_run.hpp"
#include "tests/scenes.hpp"
#include "tests/temp_dir.hpp"
#include "core/audit/coverage_audit.hpp"

using namespace sightline;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kModels = "/usr/share/assimp/models";

// ---- Generated files: boxes (and a house) written in several formats. ----

struct Shape {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

// The box [lo, hi]; corner i has x = hi.x when bit 0 is set, y with bit 1, z with bit 2.
Shape box(const Vec3& lo, const Vec3& hi) {
  Shape s;
  for (int i = 0; i < 8; ++i) {
    s.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
  }
  return s;
}

Shape turned(Shape s, const Mat3& r) {
  for (auto& v : s.vertices) v = r * v;
  return s;
}

std::string number(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

std::string obj_text(const std::vector<Shape>& shapes) {
  std::string out;
  int base = 1;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    out += "o part" + std::to_string(k) + "\n";
    for (const auto& v : shapes[k].vertices) {
      out += "v " + number(v.x()) + " " + number(v.y()) + " " + number(v.z()) + "\n";
    }
    for (const auto& t : shapes[k].triangles) {
      out += "f " + std::to_string(base + t[0]) + " " + std::to_string(base + t[1]) + " " +
             std::to_string(base + t[2]) + "\n";
    }
    base += static_cast<int>(shapes[k].vertices.size());
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[(n >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// glTF 2.0 with one mesh (float positions, uint16 indices) per shape, each its own node.
std::string gltf_text(const std::vector<Shape>& shapes) {
  std::string buffer;
  json accessors = json::array(), views = json::array(), meshes = json::array(),
       nodes = json::array(), roots = json::array();
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const Shape& s = shapes[k];
    const std::size_t pos_at = buffer.size();
    std::vector<double> lo(3, 1e300), hi(3, -1e300);
    for (const auto& v : s.vertices) {
      for (int c = 0; c < 3; ++c) {
        const float f = static_cast<float>(v[c]);
        buffer.append(reinterpret_cast<const char*>(&f), 4);
        lo[c] = std::min(lo[c], double(f));
        hi[c] = std::max(hi[c], double(f));
      }
    }
    const std::size_t idx_at = buffer.size();
    for (const auto& t : s.triangles) {
      for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::uint16_t>(t[c]);
        buffer.append(reinterpret_cast<const char*>(&i), 2);
      }
    }
    while (buffer.size() % 4) buffer.push_back('\0');
    const auto v0 = views.size();
    views.push_back({{"buffer", 0}, {"byteOffset", pos_at}, {"byteLength", idx_at - pos_at}});
    views.push_back(
        {{"buffer", 0}, {"byteOffset", idx_at}, {"byteLength", s.triangles.size() * 6}});
    const auto a0 = accessors.size();
    accessors.push_back({{"bufferView", v0}, {"componentType", 5126},
                         {"count", s.vertices.size()}, {"type", "VEC3"}, {"min", lo},
                         {"max", hi}});
    accessors.push_back({{"bufferView", v0 + 1}, {"componentType", 5123},
                         {"count", s.triangles.size() * 3}, {"type", "SCALAR"}});
    meshes.push_back({{"primitives", {{{"attributes", {{"POSITION", a0}}}, {"indices", a0 + 1}}}}});
    nodes.push_back({{"mesh", k}, {"name", "part" + std::to_string(k)}});
    roots.push_back(k);
  }
  json g = {{"asset", {{"version", "2.0"}}},
            {"scene", 0},
            {"scenes", {{{"nodes", roots}}}},
            {"nodes", nodes},
            {"meshes", meshes},
            {"accessors", accessors},
            {"bufferViews", views},
            {"buffers",
             {{{"byteLength", buffer.size()},
               {"uri", "data:application/octet-stream;base64," + base64(buffer)}}}}};
  return g.dump();
}

// COLLADA 1.4.1 with <up_axis> and <unit meter>.
std::string collada_text(const Shape& s, const std::string& up_axis, double unit) {
  std::string pos, idx;
  for (const auto& v : s.vertices) pos += number(v.x()) + " " + number(v.y()) + " " + number(v.z()) + " ";
  for (const auto& t : s.triangles) idx += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" + number(unit) + R"("/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="box-mesh" name="box">
      <mesh>
        <source id="box-pos">
          <float_array id="box-pos-array" count=")" + std::to_string(3 * s.vertices.size()) + R"(">)" + pos + R"(</float_array>
          <technique_common>
            <accessor source="#box-pos-array" count=")" + std::to_string(s.vertices.size()) + R"(" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
        <triangles count=")" + std::to_string(s.triangles.size()) + R"("><input semantic="VERTEX" source="#box-vtx" offset="0"/><p>)" + idx + R"(</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene"><node id="box" name="box"><instance_geometry url="#box-mesh"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";
}

// ASCII FBX 7.4 with GlobalSettings UpAxis / UpAxisSign / UnitScaleFactor (cm per unit).
std::string fbx_text(const Shape& s, int up_axis, int up_sign, double unit_cm) {
  std::string pos, idx;
  for (const auto& v : s.vertices) {
    pos += (pos.empty() ? "" : ",") + number(v.x()) + "," + number(v.y()) + "," + number(v.z());
  }
  for (const auto& t : s.triangles) {
    // The last corner of each polygon is written as -(index + 1).
    idx += (idx.empty() ? "" : ",") + std::to_string(t[0]) + "," + std::to_string(t[1]) + "," +
           std::to_string(-t[2] - 1);
  }
  return "; FBX 7.4.0 project file\n"
         "FBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
         "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n"
         "\t\tP: \"UpAxis\", \"int\", \"Integer\", \"\"," + std::to_string(up_axis) + "\n"
         "\t\tP: \"UpAxisSign\", \"int\", \"Integer\", \"\"," + std::to_string(up_sign) + "\n"
         "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\"," + number(unit_cm) + "\n"
         "\t}\n}\n"
         "Objects:  {\n"
         "\tGeometry: 1000, \"Geometry::box\", \"Mesh\" {\n"
         "\t\tVertices: *" + std::to_string(3 * s.vertices.size()) + " {\n\t\t\ta: " + pos + "\n\t\t}\n"
         "\t\tPolygonVertexIndex: *" + std::to_string(3 * s.triangles.size()) + " {\n\t\t\ta: " + idx + "\n\t\t}\n"
         "\t\tGeometryVersion: 124\n\t}\n"
         "\tModel: 2000, \"Model::box\", \"Mesh\" {\n\t\tVersion: 232\n\t}\n"
         "}\n"
         "Connections:  {\n\tC: \"OO\",2000,0\n\tC: \"OO\",1000,2000\n}\n";
}

// The 1 x 2 x 3 box of the issue, in file coordinates.
Shape box123() { return box({0, 0, 0}, {1, 2, 3}); }

io::LoadOptions with_up(const std::string& up) {
  io::LoadOptions o;
  o.up = parse_up_axis(up);
  return o;
}

bool same_box(const Aabb& a, const Aabb& b, double tol) {
  return (a.min - b.min).cwiseAbs().maxCoeff() <= tol && (a.max - b.max).cwiseAbs().maxCoeff() <= tol;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

Mat3 matrix_of(const json& rows9) {
  Mat3 r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = rows9.at(static_cast<std::size_t>(i)).get<double>();
  return r;
}

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream s(l);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    return f;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("to_plan_frame: a proper rotation taking each axis to +z, exact", "[up]") {
  for (const char* name : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
    INFO(name);
    const UpAxis up = parse_up_axis(name);
    CHECK(to_string(up) == name);
    const Mat3 r = to_plan_frame(up);
    Vec3 u = Vec3::Zero();
    u[up.axis] = up.sign;
    CHECK(r * u == Vec3::UnitZ());  // exact: a signed permutation
    CHECK(r.determinant() == 1.0);  // never a mirror
    CHECK((r.transpose() * r).isIdentity(0.0));
    for (int i = 0; i < 9; ++i) CHECK(std::abs(r(i / 3, i % 3)) == std::round(std::abs(r(i / 3, i % 3))));
  }
  // glTF's convention: the inverse of (x, y, z) -> (x, z, -y), which path.gltf writes.
  CHECK(to_plan_frame(parse_up_axis("+y")) * Vec3(1, 2, 3) == Vec3(1, -3, 2));
  CHECK(parse_up_axis("y") == UpAxis{1, 1});
  CHECK(parse_up_axis("-Z") == UpAxis{2, -1});
  for (const char* bad : {"", "up", "+w", "++y", "xy", "auto"}) {
    INFO(bad);
    try {
      parse_up_axis(bad);
      FAIL("accepted");
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == "--up");
    }
  }
}

TEST_CASE("a glTF box 1 x 2 x 3 is +y up: height 2, and info says so", "[up][gltf]") {
  test::TempDir dir;
  const auto file = dir.write("box.gltf", gltf_text({box123()}));
  const auto loaded = io::load_mesh(file);
  CHECK(to_string(loaded.up) == "+y");
  CHECK(loaded.up_source == "glTF");
  CHECK(loaded.scale == 1.0);
  // (x, y, z) -> (x, -z, y): x in [0, 1], y in [-3, 0], z in [0, 2].
  CHECK(same_box(loaded.mesh.bbox, Aabb{{0, -3, 0}, {1, 0, 2}}, 1e-12));
  CHECK(loaded.mesh.closed);
  CHECK(!loaded.mesh.orientation_flipped);  // a rotation keeps the outward winding
  CHECK(loaded.to_plan_frame == to_plan_frame(UpAxis{1, 1}));

  const auto info = test::run_cli("info --json " + test::shell_quote(file.string()), false);
  REQUIRE(info.exit_code == 0);
  const json j = json::parse(info.output);
  CHECK(j["up"] == "+y");
  CHECK(j["height"].get<double>() == Approx(2.0).margin(1e-12));
  CHECK(j["bbox"]["max"][2].get<double>() - j["bbox"]["min"][2].get<double>() ==
        Approx(2.0).margin(1e-12));
  CHECK(matrix_of(j["to_plan_frame"]) == to_plan_frame(UpAxis{1, 1}));
  // --up +z keeps the file's frame: the box stands 3 high.
  const auto as_is = test::run_cli("info --json --up +z " + test::shell_quote(file.string()), false);
  REQUIRE(as_is.exit_code == 0);
  CHECK(json::parse(as_is.output)["height"].get<double>() == Approx(3.0).margin(1e-12));
  const auto text = test::run_cli("info " + test::shell_quote(file.string()), false);
  CHECK(text.output.find("up:                   +y (glTF)") != std::string::npos);
  CHECK(text.output.find("height:               2 m") != std::string::npos);
}

TEST_CASE("the same box in OBJ with --up +y, or turned by hand, lands in the same plan frame",
          "[up][obj]") {
  test::TempDir dir;
  const auto gltf = io::load_mesh(dir.write("box.gltf", gltf_text({box123()})));
  const auto as_file = dir.write("box_y_up.obj", obj_text({box123()}));
  const auto told = io::load_mesh(as_file, with_up("+y"));
  CHECK(told.up_source == "given");
  CHECK(same_box(told.mesh.bbox, gltf.mesh.bbox, 1e-9));
  // OBJ is +z by default: without --up the box stands 3 high.
  const auto as_is = io::load_mesh(as_file);
  CHECK(to_string(as_is.up) == "+z");
  CHECK(as_is.up_source == "default");
  CHECK(as_is.mesh.bbox.extent().z() == 3.0);
  // The box turned by hand with the rotation plan.json records, read as z-up.
  const auto twin = io::load_mesh(dir.write("box_z_up.obj", obj_text({turned(box123(), gltf.to_plan_frame)})));
  CHECK(same_box(twin.mesh.bbox, gltf.mesh.bbox, 1e-9));
  // Every axis: a box whose extent along the named axis is 3 is 3 high after --up.
  for (const char* up : {"+x", "-x", "+y", "-y", "-z"}) {
    INFO(up);
    const UpAxis a = parse_up_axis(up);
    Vec3 hi(1, 2, 2);
    hi[a.axis] = 3;
    const auto m = io::load_mesh(dir.write(std::string("box") + up[1] + (up[0] == '-' ? "m" : "p") + ".obj",
                                           obj_text({box({0, 0, 0}, hi)})),
                                 with_up(up));
    CHECK(m.mesh.bbox.extent().z() == 3.0);
    CHECK(m.mesh.closed);
    CHECK(!m.mesh.orientation_flipped);
  }
  // --scale first, then the turn: 2 units per metre... 0.5 m per unit.
  io::LoadOptions half = with_up("+y");
  half.scale = 0.5;
  CHECK(io::load_mesh(as_file, half).mesh.bbox.extent().z() == 1.0);
}

TEST_CASE("COLLADA: <up_axis> and <unit> are read; --scale and --up replace them",
          "[up][collada]") {
  test::TempDir dir;
  struct Row {
    const char* axis;
    double unit;
    const char* up;
    double height;  // of the 1 x 2 x 3 box, metres
  };
  for (const Row& r : {Row{"Z_UP", 1.0, "+z", 3.0}, Row{"Y_UP", 1.0, "+y", 2.0},
                       Row{"X_UP", 1.0, "+x", 1.0}, Row{"Z_UP", 0.01, "+z", 0.03},
                       Row{"Y_UP", 0.0254, "+y", 0.0508}}) {
    INFO(r.axis << " unit " << r.unit);
    const auto file = dir.write(std::string("box_") + r.axis + std::to_string(int(r.unit * 1e4)) + ".dae",
                                collada_text(box123(), r.axis, r.unit));
    const auto m = io::load_mesh(file);
    CHECK(to_string(m.up) == r.up);
    CHECK(m.up_source == "COLLADA <up_axis>");
    CHECK(m.scale == Approx(r.unit).epsilon(1e-6));  // assimp stores the unit as float
    CHECK(m.scale_source == "COLLADA <unit>");
    CHECK(m.mesh.bbox.extent().z() == Approx(r.height).epsilon(1e-6));
    CHECK(m.mesh.bbox.extent().norm() == Approx(r.unit * std::sqrt(14.0)).epsilon(1e-6));
    CHECK(!m.mesh.orientation_flipped);
    // The file's own coordinates (no assimp turn): z-up files keep theirs.
    if (std::string(r.axis) == "Z_UP") {
      CHECK(m.mesh.bbox.max.isApprox(r.unit * Vec3(1, 2, 3), 1e-6));
    }
    // --scale 1 replaces the file's unit; --up +z keeps the file's axes.
    io::LoadOptions given;
    given.scale = 1.0;
    given.up = UpAxis{2, 1};
    const auto raw = io::load_mesh(file, given);
    CHECK(raw.scale_source == "given");
    CHECK(same_box(raw.mesh.bbox, Aabb{{0, 0, 0}, {1, 2, 3}}, 1e-6));
  }
  // A real file: teapots.DAE says Z_UP, in centimetres ("0,010000").
  const fs::path teapots = kModels / "Collada/teapots.DAE";
  if (fs::exists(teapots)) {
    const auto m = io::load_mesh(teapots);
    CHECK(to_string(m.up) == "+z");
    CHECK(m.scale == Approx(0.01));
  }
}

TEST_CASE("FBX: UpAxis / UpAxisSign and UnitScaleFactor from the file's metadata", "[up][fbx]") {
  test::TempDir dir;
  {
    const auto m = io::load_mesh(dir.write("z_up_m.fbx", fbx_text(box123(), 2, 1, 100.0)));
    CHECK(to_string(m.up) == "+z");
    CHECK(m.up_source == "FBX UpAxis");
    CHECK(m.scale == 1.0);  // 100 cm per unit
    CHECK(m.scale_source == "FBX UnitScaleFactor");
    CHECK(same_box(m.mesh.bbox, Aabb{{0, 0, 0}, {1, 2, 3}}, 1e-12));
  }
  {
    const auto m = io::load_mesh(dir.write("y_up_cm.fbx", fbx_text(box123(), 1, 1, 1.0)));
    CHECK(to_string(m.up) == "+y");
    CHECK(m.scale == Approx(0.01));
    CHECK(m.mesh.bbox.extent().z() == Approx(0.02));
  }
  {
    // Upside down along y: (x, y, z) -> (x, z, -y); the box hangs below z = 0.
    const auto m = io::load_mesh(dir.write("minus_y.fbx", fbx_text(box123(), 1, -1, 100.0)));
    CHECK(to_string(m.up) == "-y");
    CHECK(same_box(m.mesh.bbox, Aabb{{0, 0, -2}, {1, 3, 0}}, 1e-12));
    CHECK(!m.mesh.orientation_flipped);
  }
  // --units replaces the file's unit.
  io::LoadOptions mm;
  mm.scale = io::units_to_metres("mm");
  CHECK(io::load_mesh(dir.write("z_up_m2.fbx", fbx_text(box123(), 2, 1, 100.0)), mm)
            .mesh.bbox.extent()
            .z() == Approx(0.003));
  // A real file from Maya: +y up (UpAxis 1), centimetres.
  const fs::path cube = kModels / "FBX/phong_cube.fbx";
  if (fs::exists(cube)) {
    const auto m = io::load_mesh(cube);
    CHECK(to_string(m.up) == "+y");
    CHECK(m.up_source == "FBX UpAxis");
    CHECK(m.scale == Approx(0.01));
  }
}

TEST_CASE("STL, PLY, OFF and 3MF are +z; the IFC house is +y and 7.3 m tall", "[up][ifc]") {
  for (const char* f : {"STL/Spider_ascii.stl", "PLY/cube.ply", "OFF/Cube.off", "3MF/box.3mf"}) {
    if (!fs::exists(kModels / f)) continue;
    INFO(f);
    const auto m = io::load_mesh(kModels / f);
    CHECK(to_string(m.up) == "+z");
    CHECK(m.up_source == "default");
    CHECK(m.to_plan_frame.isIdentity(0.0));
  }
  const fs::path house = kModels / "IFC/AC14-FZK-Haus.ifc";
  if (!fs::exists(house)) return;
  const auto m = io::load_mesh(house);
  CHECK(to_string(m.up) == "+y");
  CHECK(m.up_source == "IFC");
  // The house's ground floor is at 0, its ridge at 6.32 m, its foundations reach 1 m down.
  CHECK(m.mesh.bbox.min.z() == Approx(-1.0).margin(0.05));
  CHECK(m.mesh.bbox.max.z() == Approx(6.32).margin(0.05));
  CHECK(m.mesh.bbox.extent().z() < m.mesh.bbox.extent().x());
}

namespace {

// A house, y up as glTF has it: walls 4 x 3 (high) x 4 and a pitched roof whose ridge runs
// along x at y = 5, overhanging the walls by 0.2 m.
std::vector<Shape> house_y_up() {
  Shape walls = box({0, 0, 0}, {4, 3, 4});
  Shape roof;
  // Prism: gable triangles at x = -0.2 and x = 4.2.
  roof.vertices = {{-0.2, 3, -0.2}, {-0.2, 3, 4.2}, {-0.2, 5, 2},
                   {4.2, 3, -0.2},  {4.2, 3, 4.2},  {4.2, 5, 2}};
  roof.triangles = {{0, 1, 2}, {3, 5, 4},             // gables
                    {0, 2, 5}, {0, 5, 3},             // the z = -0.2 slope
                    {1, 4, 5}, {1, 5, 2},             // the z = 4.2 slope
                    {0, 3, 4}, {0, 4, 1}};            // eaves underside
  return {walls, roof};
}

}  // namespace

TEST_CASE("the iso view of a y-up house shows the roof above the walls", "[up][render]") {
  test::TempDir dir;
  const auto loaded = io::load_mesh(dir.write("house.gltf", gltf_text(house_y_up())));
  const Mesh& m = loaded.mesh;
  REQUIRE(m.object_names.size() == 2);
  render::RenderScene scene;
  scene.mesh = &m;
  const render::Rgb roof = render::coverage_colour(render::CoverageState::NotSeen);
  const render::Rgb walls = render::coverage_colour(render::CoverageState::Seen);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    scene.triangle_colours.push_back(m.object_names[m.object_ids[t]] == "part1" ? roof : walls);
  }
  render::RenderOptions opt;
  opt.width = 240;
  opt.height = 180;
  opt.view = render::View::Iso;
  static render::OffscreenRenderer renderer;
  const render::RenderResult r = renderer.render(scene, opt);
  // Where each colour family falls (shading changes brightness, not the dominant channel).
  double roof_x = 0, roof_y = 0, wall_x = 0, wall_y = 0;
  std::size_t roof_n = 0, wall_n = 0;
  for (int y = 0; y < r.image.height; ++y) {
    for (int x = 0; x < r.image.width; ++x) {
      const render::Rgb c = r.image.at(x, y);
      if (c[0] > 60 && c[0] > 2 * c[1] && c[0] > 2 * c[2]) {
        roof_x += x, roof_y += y, ++roof_n;
      } else if (c[1] > 60 && c[1] > c[0] + 40 && c[1] > c[2] + 40) {
        wall_x += x, wall_y += y, ++wall_n;
      }
    }
  }
  REQUIRE(roof_n > 100);
  REQUIRE(wall_n > 100);
  roof_x /= double(roof_n), roof_y /= double(roof_n);
  wall_x /= double(wall_n), wall_y /= double(wall_n);
  INFO("roof centroid " << roof_x << "," << roof_y << " walls " << wall_x << "," << wall_y);
  // Picture rows grow downwards: the roof is clearly higher, and more above than beside.
  CHECK(wall_y - roof_y > 10.0);
  CHECK(wall_y - roof_y > 2.0 * std::abs(roof_x - wall_x));
  // Every roof pixel row is above the walls' lowest row... and the walls' top is under the ridge.
  const render::ScreenPoint ridge = r.camera.project(Vec3(2, -2, 5));
  const render::ScreenPoint floor = r.camera.project(Vec3(2, -2, 0));
  CHECK(ridge.y < floor.y);
}

namespace {

std::string plan_args(const fs::path& mesh, const fs::path& out) {
  return "plan " + test::shell_quote(mesh.string()) + " -o " + test::shell_quote(out.string()) +
         " --no-render --threads 1 --patch-size 0.6 --margin 1.5 --max-range 5 --audit-points "
         "4000 --no-guard-bound";
}

}  // namespace

TEST_CASE("a y-up plan and its z-up twin: same coverage, guards related by to_plan_frame",
          "[up][plan]") {
  test::TempDir dir;
  const std::vector<Shape> house = house_y_up();
  const auto y_up = dir.write("house.gltf", gltf_text(house));
  REQUIRE(test::run_cli(plan_args(y_up, dir.path() / "y"), true).exit_code == 0);
  const json py = read_json(dir.path() / "y/plan.json");
  CHECK(py["input"]["up"] == "+y");
  CHECK(py["input"]["up_source"] == "glTF");
  const Mat3 r = matrix_of(py["input"]["to_plan_frame"]);
  CHECK(r == to_plan_frame(UpAxis{1, 1}));
  // The twin: the file's vertices turned by the recorded rotation, read as z-up OBJ.
  std::vector<Shape> twin;
  for (const auto& s : house) twin.push_back(turned(s, r));
  const auto z_up = dir.write("house_z.obj", obj_text(twin));
  REQUIRE(test::run_cli(plan_args(z_up, dir.path() / "z"), true).exit_code == 0);
  const json pz = read_json(dir.path() / "z/plan.json");
  CHECK(pz["input"]["up"] == "+z");
  const double cy = py["coverage"]["fraction"].get<double>();
  const double cz = pz["coverage"]["fraction"].get<double>();
  CHECK(std::abs(cy - cz) <= 0.01);
  CHECK(py["workspace"] == pz["workspace"]);
  // Guards in the file's frame are the plan's guards turned back (R^T); the twin's file frame
  // is the plan frame, so mapped back both give the glTF file's coordinates for the same set.
  REQUIRE(py["guards"].size() == pz["guards"].size());
  for (std::size_t i = 0; i < py["guards"].size(); ++i) {
    const auto& a = py["guards"][i]["position"];
    const auto& b = pz["guards"][i]["position"];
    const Vec3 ga(a[0], a[1], a[2]), gb(b[0], b[1], b[2]);
    CHECK((r.transpose() * ga - r.transpose() * gb).norm() <= 1e-9);
  }
  // path.gltf is written back in glTF's y-up frame: the path's first point there is the file
  // frame's R^T * start.
  const json pg = read_json(dir.path() / "y/path.gltf");
  const json& acc = pg["accessors"][0];
  const auto& s = py["start"];
  const Vec3 start_file = r.transpose() * Vec3(s[0], s[1], s[2]);
  CHECK(acc["min"][1].get<double>() <= start_file.y() + 1e-4);
  CHECK(acc["max"][1].get<double>() >= start_file.y() - 1e-4);
}

TEST_CASE("an independent check: to_plan_frame applied to the file agrees with the coverage",
          "[up][audit]") {
  test::TempDir dir;
  const auto y_up = dir.write("house.gltf", gltf_text(house_y_up()));
  const auto out = dir.path() / "p";
  REQUIRE(test::run_cli(plan_args(y_up, out) + " --fov 84,62", true).exit_code == 0);
  const io::StoredPlan stored = io::read_plan(out / "plan.json");
  const json& input = stored.json["input"];
  // The file as it is (no turn, its scale), turned here by the recorded matrix.
  io::LoadOptions as_is;
  as_is.scale = input["scale"].get<double>();
  as_is.up = UpAxis{2, 1};
  io::LoadedMesh file = io::load_mesh(y_up, as_is);
  const Mat3 r = matrix_of(input["to_plan_frame"]);
  RawMesh raw;
  raw.vertices = file.mesh.vertices;
  for (auto& v : raw.vertices) v = r * v;
  for (std::size_t t = 0; t < file.mesh.triangle_count(); ++t) raw.triangles.push_back(file.mesh.triangles[t]);
  const Mesh mine = build_mesh(std::move(raw));
  CHECK(same_box(mine.bbox, Aabb{{stored.json["workspace"]["min"][0].get<double>() + 1.5,
                                  stored.json["workspace"]["min"][1].get<double>() + 1.5,
                                  stored.json["workspace"]["min"][2].get<double>() + 1.5},
                                 {stored.json["workspace"]["max"][0].get<double>() - 1.5,
                                  stored.json["workspace"]["max"][1].get<double>() - 1.5,
                                  stored.json["workspace"]["max"][2].get<double>() - 1.5}},
                 1e-6));
  // Free space and audit on the test's own mesh, with the plan's workspace and clearance.
  const double clearance = stored.json["constraints"]["clearance"].get<double>();
  Aabb ws;
  ws.add(Vec3(stored.json["workspace"]["min"][0], stored.json["workspace"]["min"][1],
              stored.json["workspace"]["min"][2]));
  ws.add(Vec3(stored.json["workspace"]["max"][0], stored.json["workspace"]["max"][1],
              stored.json["workspace"]["max"][2]));
  const RayCaster caster(mine);
  ReachableOptions ro;
  ro.fallback_voxel_size = clearance;
  const ReachableSpace reachable(mine, ws, clearance, ro);
  const FreeSpace space(caster, mine, ws, clearance, &reachable);
  AuditOptions ao;
  ao.samples = 20000;
  ao.seed = 7;
  ao.sensor = stored.sensor;
  ao.fov_h_deg = 84;
  ao.fov_v_deg = 62;
  ao.coverability_draws = 0;
  const auto views = io::plan_viewpoints(stored);
  const AuditResult a = audit_coverage(mine, caster, space, views, ao);
  const double planned = stored.json["coverage"]["fraction"].get<double>();
  INFO("audit " << a.coverage << " +- " << a.standard_error << ", plan " << planned);
  CHECK(std::abs(a.coverage - planned) <= 4.0 * a.standard_error + 0.01);
  // `sightline audit plan.json` reloads the file into the same frame (it checks the triangle
  // count) and agrees too.
  const auto cli = test::run_cli("audit " + test::shell_quote((out / "plan.json").string()) +
                                     " --json --points 20000",
                                 false);
  REQUIRE(cli.exit_code == 0);
  const json j = json::parse(cli.output);
  CHECK(std::abs(j["coverage"].get<double>() - planned) <=
        4.0 * j["standard_error"].get<double>() + 0.01);
  // Read as z-up, the same guards see a different surface (the check can fail).
  const auto wrong = test::run_cli("audit " + test::shell_quote(y_up.string()) + " --up +z --fov 84,62 --viewpoints " +
                                       test::shell_quote((out / "plan.json").string()) + " --json --max-range 5",
                                   false);
  REQUIRE(wrong.exit_code == 0);
  CHECK(json::parse(wrong.output)["coverage"].get<double>() < planned - 0.1);
}

TEST_CASE("--min-altitude: every guard, roadmap node and path point at z >= H", "[up][plan]") {
  // Two boxes on the ground (z = 0); the default workspace reaches 1.5 m below it.
  RawMesh raw = test::box_raw({0, 0, 0}, {2, 1, 1});
  const RawMesh second = test::box_raw({3, 0, 0}, {4, 2, 2});
  const auto base = static_cast<std::uint32_t>(raw.vertices.size());
  raw.vertices.insert(raw.vertices.end(), second.vertices.begin(), second.vertices.end());
  for (auto t : second.triangles) raw.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const Mesh mesh = build_mesh(std::move(raw));
  PlanOptions o;
  o.sensor.max_range = 4.0;
  o.patch_size = 0.5;
  o.margin = 1.5;
  o.guards.seed = 3;
  o.threads = 1;
  const Plan free_plan = plan_inspection(mesh, o);
  // Without the floor some of the flight is below z = 0.4 (the boxes' undersides are seen
  // from below), so the check below can fail.
  bool below = false;
  for (const auto& g : free_plan.guards.guards) below |= g.position.z() < 0.4;
  for (const auto& p : free_plan.path) below |= p.z() < 0.4;
  CHECK(below);

  const double h = 0.4;
  o.min_altitude = h;
  const Plan plan = plan_inspection(mesh, o);
  CHECK(plan.workspace.min.z() == h);
  REQUIRE(!plan.guards.guards.empty());
  REQUIRE(!plan.path.empty());
  for (const auto& g : plan.guards.guards) CHECK(g.position.z() >= h);
  for (const auto& g : plan.unreachable_guards) CHECK(g.position.z() >= h);
  for (const auto& p : plan.path) CHECK(p.z() >= h);
  CHECK(plan.start.z() >= h);
  // The roadmap again, as the planner built it (same free space, guards, start and seed).
  const RayCaster caster(mesh);
  ReachableOptions ro;
  ro.fallback_voxel_size = default_clearance(plan.patches.patch_size);
  ro.region = mesh.bbox.grown(1.05 * o.sensor.max_range + 2.0 * plan.clearance);
  const ReachableSpace reachable(mesh, plan.workspace, plan.clearance, ro);
  const FreeSpace space(caster, mesh, plan.workspace, plan.clearance, &reachable);
  std::vector<Vec3> guards;
  for (const auto& g : plan.guards.guards) guards.push_back(g.position);
  RoadmapOptions rmo;
  rmo.seed = o.guards.seed;
  const Roadmap map = build_roadmap(space, guards, plan.start, rmo);
  REQUIRE(map.node_count() > guards.size());
  for (const auto& n : map.nodes) CHECK(n.z() >= h);
  // Coverage is still high: only the undersides (and what only they showed) are lost.
  CHECK(plan.guards.fraction() > 0.6);

  // A floor below the workspace changes nothing.
  o.min_altitude = -100.0;
  const Plan same = plan_inspection(mesh, o);
  REQUIRE(same.guards.guards.size() == free_plan.guards.guards.size());
  for (std::size_t i = 0; i < same.guards.guards.size(); ++i) {
    CHECK(same.guards.guards[i].position == free_plan.guards.guards[i].position);
  }
  CHECK(same.path == free_plan.path);

  // Bad floors name the flag.
  o.min_altitude = 100.0;
  CHECK_THROWS_MATCHES(plan_inspection(mesh, o), ParameterError,
                       Catch::Matchers::Predicate<ParameterError>(
                           [](const ParameterError& e) { return e.parameter() == "--min-altitude"; }));
  o.min_altitude = 1.0;
  o.start = Vec3(-1, -1, 0.5);
  CHECK_THROWS_MATCHES(plan_inspection(mesh, o), ParameterError,
                       Catch::Matchers::Predicate<ParameterError>(
                           [](const ParameterError& e) { return e.parameter() == "--start"; }));
}

TEST_CASE("export refuses a mission below the origin unless told; --min-altitude fixes it",
          "[up][missions]") {
  test::TempDir dir;
  // A 2 m cube from z = 0: its bottom face is seen from below the ground.
  const auto mesh = dir.write("cube.obj", obj_text({box({0, 0, 0}, {2, 2, 2})}));
  const std::string origin = " --origin=49.1,8.4,120";
  const auto out = dir.path() / "low";
  REQUIRE(test::run_cli(plan_args(mesh, out), true).exit_code == 0);
  const std::string exp = "export " + test::shell_quote((out / "plan.json").string()) + " -o " +
                          test::shell_quote((out / "m").string()) + " --format csv,qgc" + origin;
  const auto refused = test::run_cli(exp, true);
  INFO(refused.output);
  CHECK(refused.exit_code == 1);
  CHECK(refused.output.find("below the origin's altitude") != std::string::npos);
  CHECK(refused.output.find("the lowest, waypoint") != std::string::npos);
  CHECK(refused.output.find("--min-altitude") != std::string::npos);
  CHECK(refused.output.find("--up") != std::string::npos);
  CHECK(!fs::exists(out / "m/mission.csv"));
  CHECK(!fs::exists(out / "m/mission.plan"));
  const auto allowed = test::run_cli(exp + " --allow-below-origin", true);
  CHECK(allowed.exit_code == 0);
  CHECK(fs::exists(out / "m/mission.csv"));

  // Planned with a floor, plan --export writes the mission; every waypoint is >= 0.5 m up.
  const auto high = dir.path() / "high";
  const auto r = test::run_cli(plan_args(mesh, high) + " --min-altitude 0.5 --export csv,qgc,kml,wpl" + origin, true);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto rows = read_csv(high / "mission.csv");
  REQUIRE(!rows.empty());
  for (const auto& row : rows) {
    REQUIRE(row.count("alt_m"));
    CHECK(std::stod(row.at("alt_m")) >= 0.5);
  }
  CHECK(read_json(high / "plan.json")["constraints"]["min_altitude"] == 0.5);
}
