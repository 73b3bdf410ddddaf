#pragma once
// Small model files written by tests: boxes (and a house) in OBJ, glTF, COLLADA and ASCII FBX,
// with the up-axis and unit fields each format has, for the plan-frame tests (issue 25).
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/geometry/up_axis.hpp"
#include "core/math.hpp"
#include "tests/file_text.hpp"

namespace sightline::test {

struct Shape {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

// The box [lo, hi]; corner i has x = hi.x when bit 0 is set, y with bit 1, z with bit 2.
inline Shape box(const Vec3& lo, const Vec3& hi) {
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

inline Shape turned(Shape s, const Mat3& r) {
  for (auto& v : s.vertices) v = r * v;
  return s;
}

inline std::string number(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

inline std::string obj_text(const std::vector<Shape>& shapes) {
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

inline std::string base64(const std::string& bytes) {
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
inline std::string gltf_text(const std::vector<Shape>& shapes) {
  std::string buffer;
  nlohmann::json accessors = nlohmann::json::array(), views = nlohmann::json::array(),
                 meshes = nlohmann::json::array(), nodes = nlohmann::json::array(),
                 roots = nlohmann::json::array();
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
    accessors.push_back({{"bufferView", v0},
                         {"componentType", 5126},
                         {"count", s.vertices.size()},
                         {"type", "VEC3"},
                         {"min", lo},
                         {"max", hi}});
    accessors.push_back({{"bufferView", v0 + 1},
                         {"componentType", 5123},
                         {"count", s.triangles.size() * 3},
                         {"type", "SCALAR"}});
    meshes.push_back({{"primitives", {{{"attributes", {{"POSITION", a0}}}, {"indices", a0 + 1}}}}});
    nodes.push_back({{"mesh", k}, {"name", "part" + std::to_string(k)}});
    roots.push_back(k);
  }
  nlohmann::json g = {{"asset", {{"version", "2.0"}}},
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
inline std::string collada_text(const Shape& s, const std::string& up_axis, double unit) {
  std::string pos, idx;
  for (const auto& v : s.vertices)
    pos += number(v.x()) + " " + number(v.y()) + " " + number(v.z()) + " ";
  for (const auto& t : s.triangles)
    idx += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" +
         number(unit) + R"("/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="box-mesh" name="box">
      <mesh>
        <source id="box-pos">
          <float_array id="box-pos-array" count=")" +
         std::to_string(3 * s.vertices.size()) + R"(">)" + pos + R"(</float_array>
          <technique_common>
            <accessor source="#box-pos-array" count=")" +
         std::to_string(s.vertices.size()) + R"(" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
        <triangles count=")" +
         std::to_string(s.triangles.size()) +
         R"("><input semantic="VERTEX" source="#box-vtx" offset="0"/><p>)" + idx +
         R"(</p></triangles>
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
inline std::string fbx_text(const Shape& s, int up_axis, int up_sign, double unit_cm) {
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
         "\t\tP: \"UpAxis\", \"int\", \"Integer\", \"\"," +
         std::to_string(up_axis) +
         "\n"
         "\t\tP: \"UpAxisSign\", \"int\", \"Integer\", \"\"," +
         std::to_string(up_sign) +
         "\n"
         "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\"," +
         number(unit_cm) +
         "\n"
         "\t}\n}\n"
         "Objects:  {\n"
         "\tGeometry: 1000, \"Geometry::box\", \"Mesh\" {\n"
         "\t\tVertices: *" +
         std::to_string(3 * s.vertices.size()) + " {\n\t\t\ta: " + pos +
         "\n\t\t}\n"
         "\t\tPolygonVertexIndex: *" +
         std::to_string(3 * s.triangles.size()) + " {\n\t\t\ta: " + idx +
         "\n\t\t}\n"
         "\t\tGeometryVersion: 124\n\t}\n"
         "\tModel: 2000, \"Model::box\", \"Mesh\" {\n\t\tVersion: 232\n\t}\n"
         "}\n"
         "Connections:  {\n\tC: \"OO\",2000,0\n\tC: \"OO\",1000,2000\n}\n";
}

// The 1 x 2 x 3 box of the issue, in file coordinates.
inline Shape box123() {
  return box({0, 0, 0}, {1, 2, 3});
}

inline bool same_box(const Aabb& a, const Aabb& b, double tol) {
  return (a.min - b.min).cwiseAbs().maxCoeff() <= tol &&
         (a.max - b.max).cwiseAbs().maxCoeff() <= tol;
}

inline Mat3 matrix_of(const nlohmann::json& rows9) {
  Mat3 r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = rows9.at(static_cast<std::size_t>(i)).get<double>();
  return r;
}

inline std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& p) {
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

// A house, y up as glTF has it: walls 4 x 3 (high) x 4 and a pitched roof whose ridge runs
// along x at y = 5, overhanging the walls by 0.2 m.
inline std::vector<Shape> house_y_up() {
  Shape walls = box({0, 0, 0}, {4, 3, 4});
  Shape roof;
  // Prism: gable triangles at x = -0.2 and x = 4.2.
  roof.vertices = {{-0.2, 3, -0.2}, {-0.2, 3, 4.2}, {-0.2, 5, 2},
                   {4.2, 3, -0.2},  {4.2, 3, 4.2},  {4.2, 5, 2}};
  roof.triangles = {{0, 1, 2}, {3, 5, 4},   // gables
                    {0, 2, 5}, {0, 5, 3},   // the z = -0.2 slope
                    {1, 4, 5}, {1, 5, 2},   // the z = 4.2 slope
                    {0, 3, 4}, {0, 4, 1}};  // eaves underside
  return {walls, roof};
}

}  // namespace sightline::test
