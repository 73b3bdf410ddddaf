#pragma once
// Analytic test scenes built in code, so expected answers can be derived by hand.
#include "core/geometry/mesh.hpp"

namespace sightline::test {

// Axis-aligned box [lo, hi], 12 outward-facing triangles.
inline RawMesh box_raw(const Vec3& lo, const Vec3& hi, std::uint32_t object = 0) {
  RawMesh raw;
  for (int i = 0; i < 8; ++i) {
    raw.vertices.push_back({(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z()});
  }
  raw.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  raw.object_ids.assign(raw.triangles.size(), object);
  raw.object_names = {"box"};
  return raw;
}

// Appends `b` to `a` (object ids of b shifted past a's objects).
inline void append(RawMesh& a, const RawMesh& b) {
  if (a.object_ids.empty()) a.object_ids.assign(a.triangles.size(), 0);
  if (a.object_names.empty()) a.object_names.push_back("mesh");
  const auto base = static_cast<std::uint32_t>(a.vertices.size());
  const auto obj_base = static_cast<std::uint32_t>(a.object_names.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (std::size_t i = 0; i < b.triangles.size(); ++i) {
    const auto& t = b.triangles[i];
    a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    a.object_ids.push_back(obj_base + (b.object_ids.empty() ? 0 : b.object_ids[i]));
  }
  for (const auto& n : b.object_names) a.object_names.push_back(n);
}

// Three unit-ish boxes on the floor, 1 m apart: a small scene where the loop needs several
// guards and their runners-up and merges have room to differ.
inline RawMesh three_boxes_raw() {
  RawMesh raw = box_raw({0, 0, 0}, {1, 1, 1});
  append(raw, box_raw({2, 0.5, 0}, {3, 1.5, 1}));
  append(raw, box_raw({0.5, 2, 0}, {1.5, 3, 1.5}));
  return raw;
}

// A square in the plane z = z0 spanning [-h, h]^2, facing +z, split into n x n quads.
inline RawMesh plane_raw(double h, double z0 = 0.0, int n = 1) {
  RawMesh raw;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      raw.vertices.push_back({-h + 2 * h * i / n, -h + 2 * h * j / n, z0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (n + 1) + i);
      const auto b = a + 1, c = a + static_cast<std::uint32_t>(n + 1), d = c + 1;
      raw.triangles.push_back({a, b, d});
      raw.triangles.push_back({a, d, c});
    }
  raw.object_names = {"plane"};
  return raw;
}

// A closed latitude-longitude sphere (outward-facing), `rings` x `segments` quads.
inline RawMesh sphere_raw(const Vec3& c, double r, int rings = 24, int segments = 48) {
  RawMesh raw;
  raw.vertices.push_back(c + Vec3(0, 0, r));
  for (int i = 1; i < rings; ++i) {
    const double th = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * kPi * j / segments;
      raw.vertices.push_back(c + r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                          std::cos(th)));
    }
  }
  raw.vertices.push_back(c + Vec3(0, 0, -r));
  const auto south = static_cast<std::uint32_t>(raw.vertices.size() - 1);
  auto at = [&](int ring, int seg) {
    return static_cast<std::uint32_t>(1 + (ring - 1) * segments + (seg % segments));
  };
  for (int j = 0; j < segments; ++j) raw.triangles.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      raw.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      raw.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j)
    raw.triangles.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
  raw.object_names = {"sphere"};
  return raw;
}


// The axis-aligned box [lo, hi] with a square hole of side w in the middle of its +x face: the
// other five faces as in box_raw, the +x face as a frame of four strips around the hole.
inline RawMesh box_with_hole_raw(const Vec3& lo, const Vec3& hi, double w) {
  RawMesh raw = box_raw(lo, hi);
  // Drop box_raw's two +x triangles (the last two), then add the frame.
  raw.triangles.resize(raw.triangles.size() - 2);
  raw.object_ids.resize(raw.triangles.size());
  const double x = hi.x(), cy = 0.5 * (lo.y() + hi.y()), cz = 0.5 * (lo.z() + hi.z());
  const double y0 = cy - w / 2, y1 = cy + w / 2, z0 = cz - w / 2, z1 = cz + w / 2;
  // Outward (+x) quads in the plane x = hi.x: (ya..yb) x (za..zb).
  auto quad = [&](double ya, double yb, double za, double zb) {
    const auto base = static_cast<std::uint32_t>(raw.vertices.size());
    raw.vertices.push_back({x, ya, za});
    raw.vertices.push_back({x, yb, za});
    raw.vertices.push_back({x, yb, zb});
    raw.vertices.push_back({x, ya, zb});
    raw.triangles.push_back({base, base + 1, base + 2});
    raw.triangles.push_back({base, base + 2, base + 3});
    raw.object_ids.push_back(0);
    raw.object_ids.push_back(0);
  };
  quad(lo.y(), hi.y(), lo.z(), z0);  // below the hole
  quad(lo.y(), hi.y(), z1, hi.z());  // above
  quad(lo.y(), y0, z0, z1);          // left
  quad(y1, hi.y(), z0, z1);          // right
  return raw;
}

// The mesh with every triangle wound the other way (normals inward).
inline RawMesh inward(RawMesh raw) {
  for (auto& t : raw.triangles) std::swap(t[1], t[2]);
  return raw;
}

}  // namespace sightline::test
