// PLY triangle strips (io/ply_strips.hpp) against a decode written here, and the face-loss
// accounting (io/face_account.hpp) on generated files. The CLI side: tests/cli/test_face_loss.cpp;
// real files: tests/regress/test_declared_faces.cpp.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "io/face_account.hpp"
#include "io/mesh_loader.hpp"
#include "io/ply_header.hpp"
#include "io/ply_strips.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A torus as a W x H grid of vertices: i around the main axis, j around the tube. The quad
// (i,j) (i+1,j) (i+1,j+1) (i,j+1) is counter-clockwise seen from outside.
struct Torus {
  int w, h;
  std::vector<Vec3> vertices;
  Torus(int w_, int h_) : w(w_), h(h_) {
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const double u = 2 * kPi * i / w, v = 2 * kPi * j / h;
        vertices.emplace_back((2.0 + 0.7 * std::cos(v)) * std::cos(u),
                              (2.0 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v));
      }
    }
  }
  std::int64_t id(int i, int j) const { return (j % h) * w + (i % w); }

  // Band j as one strip: (i, j+1), (i, j) for i = 0..w, so its first triangle faces outwards.
  std::vector<std::int64_t> band(int j) const {
    std::vector<std::int64_t> s;
    for (int i = 0; i <= w; ++i) {
      s.push_back(id(i, j + 1));
      s.push_back(id(i, j));
    }
    return s;
  }

  // Two rows of strip lists covering every band. Bands are joined alternately by a restart
  // (-1) and by a degenerate run (repeat the last index and the next strip's first: four
  // degenerate triangles, even parity kept, as strip generators stitch).
  std::vector<std::vector<std::int64_t>> strip_rows(int* strips = nullptr,
                                                    int* stitches = nullptr) const {
    std::vector<std::vector<std::int64_t>> rows(2);
    int n_strips = 0, n_stitches = 0;
    for (int j = 0; j < h; ++j) {
      auto& row = rows[j < h / 2 ? 0 : 1];
      const auto b = band(j);
      if (row.empty() || j % 2 == 0) ++n_strips;
      if (!row.empty()) {
        if (j % 2 == 0) {
          row.push_back(-1);
        } else {
          row.push_back(row.back());
          row.push_back(b.front());
          ++n_stitches;
        }
      }
      row.insert(row.end(), b.begin(), b.end());
    }
    rows[1].push_back(-1);  // a trailing restart is allowed
    if (strips != nullptr) *strips = n_strips;
    if (stitches != nullptr) *stitches = n_stitches;
    return rows;
  }
};

struct Decoded {
  std::vector<std::array<std::int64_t, 3>> triangles;
  std::size_t degenerate = 0;
};

// The test's own decode: a sliding window of the last two indices and a flip flag.
Decoded decode(const std::vector<std::vector<std::int64_t>>& rows) {
  Decoded d;
  for (const auto& row : rows) {
    std::int64_t a = -1, b = -1;
    int have = 0;
    bool flip = false;
    for (const std::int64_t c : row) {
      if (c == -1) {
        have = 0;
        flip = false;
        continue;
      }
      if (have == 2) {
        const std::array<std::int64_t, 3> t =
            flip ? std::array<std::int64_t, 3>{b, a, c} : std::array<std::int64_t, 3>{a, b, c};
        flip = !flip;
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
          ++d.degenerate;
        } else {
          d.triangles.push_back(t);
        }
      } else {
        ++have;
      }
      a = b;
      b = c;
    }
  }
  return d;
}

enum class Fmt { Ascii, Le, Be };

const char* fmt_name(Fmt f) {
  return f == Fmt::Ascii ? "ascii" : f == Fmt::Le ? "binary_little_endian" : "binary_big_endian";
}

template <typename T>
void put(std::string& out, T v, Fmt f) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  const std::uint16_t one = 1;
  const bool host_le = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if ((f == Fmt::Le) != host_le) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// Writes an integer of PLY type `type` (-1 as all bits set for unsigned types).
void put_int(std::string& out, const std::string& type, std::int64_t v, Fmt f) {
  if (f == Fmt::Ascii) {
    out += std::to_string(v) + " ";
    return;
  }
  if (type == "uchar")
    put<std::uint8_t>(out, static_cast<std::uint8_t>(v), f);
  else if (type == "ushort")
    put<std::uint16_t>(out, static_cast<std::uint16_t>(v), f);
  else if (type == "int")
    put<std::int32_t>(out, static_cast<std::int32_t>(v), f);
  else if (type == "uint")
    put<std::uint32_t>(out, static_cast<std::uint32_t>(v), f);
  else
    FAIL("type " << type);
}

// A PLY file of the torus's vertices (double x, float y z, plus a uchar colour to skip) and
// either strip rows or polygon faces.
std::string ply(const Torus& t, Fmt f, const std::string& count_type, const std::string& index_type,
                const std::vector<std::vector<std::int64_t>>& lists, bool strips) {
  std::ostringstream h;
  h << "ply\nformat " << fmt_name(f) << " 1.0\ncomment generated by test_ply_strips\n"
    << "element vertex " << t.vertices.size() << "\nproperty double x\nproperty uchar red\n"
    << "property float y\nproperty float z\n"
    << "element " << (strips ? "tristrips " : "face ") << lists.size() << "\n"
    << "property list " << count_type << " " << index_type << " vertex_indices\n"
    << "end_header\n";
  std::string out = h.str();
  for (const Vec3& v : t.vertices) {
    if (f == Fmt::Ascii) {
      std::ostringstream line;
      line.precision(17);
      line << v.x() << " 200 " << static_cast<float>(v.y()) << " " << static_cast<float>(v.z())
           << "\n";
      out += line.str();
    } else {
      put<double>(out, v.x(), f);
      put<std::uint8_t>(out, 200, f);
      put<float>(out, static_cast<float>(v.y()), f);
      put<float>(out, static_cast<float>(v.z()), f);
    }
  }
  for (const auto& list : lists) {
    put_int(out, count_type, static_cast<std::int64_t>(list.size()), f);
    for (const std::int64_t i : list) put_int(out, index_type, i, f);
    if (f == Fmt::Ascii) out += "\n";
  }
  return out;
}

std::vector<std::vector<std::int64_t>> quads(const Torus& t) {
  std::vector<std::vector<std::int64_t>> q;
  for (int j = 0; j < t.h; ++j) {
    for (int i = 0; i < t.w; ++i) {
      q.push_back({t.id(i, j), t.id(i + 1, j), t.id(i + 1, j + 1), t.id(i, j + 1)});
    }
  }
  return q;
}

// The file's vertex as written (y and z went through float).
Vec3 as_written(const Vec3& v) {
  return {v.x(), static_cast<double>(static_cast<float>(v.y())),
          static_cast<double>(static_cast<float>(v.z()))};
}

double area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

// A triangle's corners as positions, rotated so the smallest comes first (winding kept).
using Key = std::array<std::array<double, 3>, 3>;
Key key(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto p = [](const Vec3& v) {
    return std::array<double, 3>{std::round(v.x() * 1e6), std::round(v.y() * 1e6),
                                 std::round(v.z() * 1e6)};
  };
  Key k{p(a), p(b), p(c)};
  const auto first = std::min_element(k.begin(), k.end()) - k.begin();
  std::rotate(k.begin(), k.begin() + first, k.end());
  return k;
}

std::map<Key, Vec3> normals_by_triangle(const Mesh& m) {
  std::map<Key, Vec3> out;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    out[key(m.corner(t, 0), m.corner(t, 1), m.corner(t, 2))] = m.normals[t];
  }
  return out;
}

}  // namespace

TEST_CASE("PLY triangle strips decode as an independent decode, in every encoding", "[io][ply]") {
  struct Case {
    Fmt fmt;
    std::string count_type, index_type;
    int w, h;
  };
  const std::vector<Case> cases = {
      {Fmt::Ascii, "uchar", "uchar", 8, 6}, {Fmt::Le, "ushort", "uchar", 8, 6},
      {Fmt::Be, "ushort", "uchar", 8, 6},   {Fmt::Ascii, "int", "int", 24, 12},
      {Fmt::Le, "int", "int", 24, 12},      {Fmt::Be, "uint", "int", 24, 12},
      {Fmt::Ascii, "uint", "uint", 24, 12}, {Fmt::Le, "uint", "uint", 24, 12},
      {Fmt::Be, "int", "uint", 24, 12},
  };
  test::TempDir dir;
  for (const Case& c : cases) {
    INFO(fmt_name(c.fmt) << " count " << c.count_type << " index " << c.index_type);
    const Torus torus(c.w, c.h);
    int n_strips = 0, n_stitches = 0;
    const auto rows = torus.strip_rows(&n_strips, &n_stitches);
    const Decoded expected = decode(rows);
    // Every band gives 2w triangles; every degenerate join 4 dropped ones.
    REQUIRE(n_stitches > 0);
    REQUIRE(n_strips > 2);
    REQUIRE(expected.triangles.size() == static_cast<std::size_t>(2 * c.w * c.h));
    REQUIRE(expected.degenerate == static_cast<std::size_t>(4 * n_stitches));
    const fs::path strips =
        dir.write("strips.ply", ply(torus, c.fmt, c.count_type, c.index_type, rows, true));

    // The reader itself: the same triangles in the same order, same vertices.
    const auto header = io::read_ply_header(strips);
    REQUIRE(header);
    REQUIRE(io::ply_has_strips(*header));
    const io::PlyStripsMesh m = io::read_ply_strips(strips, *header, 1'000'000);
    CHECK(m.strip_rows == 2);
    CHECK(m.strips == static_cast<std::uint64_t>(n_strips));
    CHECK(m.degenerate_dropped == expected.degenerate);
    REQUIRE(m.raw.triangles.size() == expected.triangles.size());
    bool same = true;
    for (std::size_t t = 0; t < expected.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        same =
            same && m.raw.triangles[t][k] == static_cast<std::uint32_t>(expected.triangles[t][k]);
      }
    }
    CHECK(same);
    REQUIRE(m.raw.vertices.size() == torus.vertices.size());
    std::vector<Vec3> written;  // the vertices as the file holds them
    for (const Vec3& v : torus.vertices) written.push_back(as_written(v));
    double max_err = 0.0;
    for (std::size_t v = 0; v < written.size(); ++v) {
      max_err = std::max(max_err, (m.raw.vertices[v] - written[v]).norm());
    }
    CHECK(max_err == 0.0);

    // Loaded: all triangles, the decode's area, a closed torus that needed no flipping.
    double expected_area = 0.0;
    for (const auto& t : expected.triangles) {
      expected_area += area(written[t[0]], written[t[1]], written[t[2]]);
    }
    const io::LoadedMesh loaded = io::load_mesh(strips);
    CHECK(loaded.mesh.triangle_count() == expected.triangles.size());
    CHECK(loaded.mesh.surface_area == Approx(expected_area).epsilon(1e-12));
    CHECK(loaded.mesh.closed);
    CHECK_FALSE(loaded.mesh.orientation_flipped);
    CHECK(loaded.faces.declared_strips == 2u);
    CHECK(loaded.faces.declared_triangles == expected.triangles.size());
    CHECK(loaded.faces.loaded_triangles == expected.triangles.size());
    CHECK(loaded.faces.used_vertices == torus.vertices.size());
    CHECK(io::face_loss_warnings(loaded.faces).empty());

    // Winding: the same oriented triangles, with the same normals, as the quad twin that
    // assimp reads and fan-triangulates.
    const fs::path twin =
        dir.write("twin.ply", ply(torus, c.fmt, c.count_type == "uchar" ? "uchar" : "int",
                                  c.index_type, quads(torus), false));
    const io::LoadedMesh twin_mesh = io::load_mesh(twin);
    REQUIRE(twin_mesh.mesh.triangle_count() == loaded.mesh.triangle_count());
    const auto ours = normals_by_triangle(loaded.mesh);
    const auto theirs = normals_by_triangle(twin_mesh.mesh);
    std::size_t agree = 0;
    for (const auto& [k, n] : ours) {
      const auto it = theirs.find(k);
      if (it != theirs.end() && n.dot(it->second) > 1.0 - 1e-9) ++agree;
    }
    CHECK(agree == expected.triangles.size());
    // assimp keeps coordinates in single precision; ours are the file's doubles.
    CHECK(twin_mesh.mesh.surface_area == Approx(loaded.mesh.surface_area).epsilon(1e-7));
  }
}

TEST_CASE("a strip-encoded scan plans like its face-list twin", "[io][ply]") {
  test::TempDir dir;
  const Torus torus(24, 12);
  const fs::path strips =
      dir.write("scan.ply", ply(torus, Fmt::Le, "int", "int", torus.strip_rows(), true));
  std::vector<std::vector<std::int64_t>> faces;
  for (const auto& t : decode(torus.strip_rows()).triangles) faces.push_back({t[0], t[1], t[2]});
  const fs::path twin = dir.write("twin.ply", ply(torus, Fmt::Le, "uchar", "int", faces, false));
  const io::LoadedMesh a = io::load_mesh(strips);
  const io::LoadedMesh b = io::load_mesh(twin);
  REQUIRE(a.mesh.triangle_count() == 2 * 24 * 12);
  REQUIRE(b.mesh.triangle_count() == a.mesh.triangle_count());
  PlanOptions o;
  o.patches.patch_size = 0.5;
  o.guards.candidates = 20;
  o.threads = 1;
  const Plan pa = plan_inspection(a.mesh, o);
  const Plan pb = plan_inspection(b.mesh, o);
  CHECK(pa.guards.fraction() > 0.5);
  CHECK(pa.guards.fraction() == Approx(pb.guards.fraction()).margin(1e-12));
  CHECK(pa.guards.guards.size() == pb.guards.guards.size());
  CHECK(pa.patches.count() == pb.patches.count());
}

TEST_CASE("hostile strip files are refused naming the element and row", "[io][ply]") {
  test::TempDir dir;
  const Torus torus(8, 6);
  auto reason = [&](const std::string& name, const std::string& content) {
    const fs::path p = dir.write(name, content);
    try {
      (void)io::load_mesh(p);
    } catch (const InputError& e) {
      CHECK(e.file() == p.string());
      return e.reason();
    }
    return std::string();
  };
  auto rows = torus.strip_rows();
  rows[1][3] = 48;  // one past the last vertex
  CHECK(reason("range.ply", ply(torus, Fmt::Le, "int", "int", rows, true)) ==
        "element 'tristrips' row 1: vertex index 48 is not below the vertex count 48");
  rows[1][3] = -2;
  CHECK(reason("negative.ply", ply(torus, Fmt::Ascii, "int", "int", rows, true)) ==
        "element 'tristrips' row 1: vertex index -2 is not below the vertex count 48");
  // A list length the rest of the file cannot hold, refused before anything is allocated.
  std::string big = ply(torus, Fmt::Le, "uint", "int", {{0, 1, 2}}, true);
  const auto at = big.size() - 16;
  big[at] = big[at + 1] = big[at + 2] = '\x7f';
  CHECK_THAT(reason("length.ply", big),
             Catch::Contains("element 'tristrips' row 0: list 'vertex_indices' declares"));
  // Truncated inside the strips.
  std::string cut = ply(torus, Fmt::Ascii, "int", "int", torus.strip_rows(), true);
  cut.resize(cut.size() - 10);
  CHECK_THAT(reason("cut.ply", cut), Catch::Contains("element 'tristrips' row 1: the file ends"));
  // More rows declared than the body can hold.
  std::string many = ply(torus, Fmt::Le, "int", "int", torus.strip_rows(), true);
  many.replace(many.find("tristrips 2"), 11, "tristrips 99999999");
  CHECK_THAT(reason("rows.ply", many), Catch::Contains("99999999 tristrips"));
  // An element of no properties takes no bytes, so its count is not bounded by the file: it
  // must not be walked row by row (10^18 rows would never finish).
  std::string empty = ply(torus, Fmt::Le, "int", "int", torus.strip_rows(), true);
  empty.replace(empty.find("end_header"), 10, "element nothing 999999999999999999\nend_header");
  CHECK(io::load_mesh(dir.write("empty_rows.ply", empty)).mesh.triangle_count() ==
        static_cast<std::size_t>(2 * 8 * 6));
  std::string faces = ply(torus, Fmt::Le, "uchar", "int", quads(torus), false);
  faces.replace(faces.find("element face"), 12, "element nothing 999999999999999999\nelement face");
  CHECK(io::declared_faces(dir.write("empty_rows_faces.ply", faces)).declared_triangles ==
        static_cast<std::uint64_t>(2 * 8 * 6));
  // A float index.
  std::string flt = ply(torus, Fmt::Ascii, "int", "int", torus.strip_rows(), true);
  flt.replace(flt.rfind(" 1 "), 3, " 1.5 ");
  CHECK_THAT(reason("float.ply", flt), Catch::Contains("is not an integer"));
  // No vertex coordinates.
  std::string noz = ply(torus, Fmt::Ascii, "int", "int", torus.strip_rows(), true);
  noz.replace(noz.find("property float z"), 16, "property float w");
  CHECK(reason("noz.ply", noz) == "element 'vertex' has no scalar property 'z'");
  // The triangle limit applies to decoded strips.
  const fs::path ok =
      dir.write("limit.ply", ply(torus, Fmt::Le, "int", "int", torus.strip_rows(), true));
  io::LoadOptions small;
  small.max_triangles = 50;
  CHECK_THROWS_WITH(io::load_mesh(ok, small),
                    Catch::Contains("raise the limit with --max-triangles"));
}

TEST_CASE("a file that loads a tiny part of its vertices gets a warning with the numbers",
          "[io][ply]") {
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
  const io::LoadedMesh m = io::load_mesh(p);
  CHECK(m.mesh.triangle_count() == 1);
  CHECK(m.faces.file_vertices == 10000);
  CHECK(m.faces.used_vertices == 3);
  const auto w = io::face_loss_warnings(m.faces);
  REQUIRE(w.size() == 1);
  CHECK_THAT(w[0], Catch::StartsWith("only 3 of the file's 10000 vertices (0.03%) are used by "
                                     "the 1 loaded triangles"));
  CHECK(std::find(m.warnings.begin(), m.warnings.end(), w[0]) != m.warnings.end());
}

TEST_CASE("declared face counts are fan triangle counts and mismatches are reported", "[io][ply]") {
  test::TempDir dir;
  // A quad, a pentagon and a line: 2 + 3 + 0 triangles.
  const fs::path off = dir.write("mixed.off",
                                 "OFF\n# comment\n6 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0\n"
                                 "0 2 1\n4 0 1 2 3\n5 0 1 4 2 5\n2 0 5\n");
  const io::FaceAccount a = io::declared_faces(off);
  CHECK(a.source == "OFF header");
  CHECK(a.declared_faces == 3u);
  CHECK(a.declared_vertices == 6u);
  CHECK(a.declared_triangles == 5u);
  io::FaceAccount lost = a;
  lost.loaded_triangles = 2;
  lost.file_vertices = 6;
  lost.used_vertices = 4;
  const auto w = io::face_loss_warnings(lost);
  REQUIRE(w.size() == 1);
  CHECK(w[0] ==
        "the OFF header declares 3 faces (5 triangles, n-2 per n-gon, from the face "
        "lists), but 2 triangles were loaded (3 missing)");
  lost.loaded_triangles = 5;
  CHECK(io::face_loss_warnings(lost).empty());
  // Binary STL: one triangle per record.
  std::string stl(80, ' ');
  stl += std::string("\x02\x00\x00\x00", 4) + std::string(100, '\0');
  const io::FaceAccount s = io::declared_faces(dir.write("two.stl", stl));
  CHECK(s.source == "binary STL header");
  CHECK(s.declared_triangles == 2u);
}
