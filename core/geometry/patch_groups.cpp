#include "core/geometry/patch_groups.hpp"

#include <cmath>

namespace sightline {

TriangleGroups group_small_triangles(const Mesh& mesh, std::span<const std::uint8_t> eligible,
                                     double size) {
  const std::size_t nt = mesh.triangle_count(), nv = mesh.vertices.size();
  // Eligible triangles around each vertex (ascending), by counting sort: edge neighbours of t
  // are the triangles around one of t's vertices that share a second one.
  std::vector<std::uint32_t> around_first(nv + 1, 0);
  for (std::size_t t = 0; t < nt; ++t)
    if (eligible[t])
      for (auto v : mesh.triangles[t]) ++around_first[v + 1];
  for (std::size_t v = 0; v < nv; ++v) around_first[v + 1] += around_first[v];
  std::vector<std::uint32_t> around(around_first[nv]);
  {
    std::vector<std::uint32_t> next(around_first.begin(), around_first.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      if (eligible[t])
        for (auto v : mesh.triangles[t]) around[next[v]++] = static_cast<std::uint32_t>(t);
  }

  const double max_area = size * size, ball2 = size * size;
  const double cos_limit = std::cos(deg_to_rad(kGroupNormalDeg));
  std::vector<std::uint8_t> taken(nt, 0);
  TriangleGroups out;
  out.triangles.reserve(nt / 2);
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (!eligible[seed] || taken[seed]) continue;
    const Vec3 c0 = (mesh.corner(seed, 0) + mesh.corner(seed, 1) + mesh.corner(seed, 2)) / 3.0;
    const auto in_ball = [&](std::size_t t) {
      for (int k = 0; k < 3; ++k)
        if ((mesh.corner(t, k) - c0).squaredNorm() > ball2) return false;
      return true;
    };
    if (!in_ball(seed) || mesh.areas[seed] > max_area) continue;
    const Vec3& n0 = mesh.normals[seed];
    const std::uint32_t object = mesh.object_ids[seed];
    const std::size_t begin = out.triangles.size();
    out.triangles.push_back(static_cast<std::uint32_t>(seed));
    taken[seed] = 1;
    double area = mesh.areas[seed];
    // Breadth first: the group's own list is the queue.
    for (std::size_t q = begin; q < out.triangles.size(); ++q) {
      const Triangle& m = mesh.triangles[out.triangles[q]];
      for (auto v : m) {
        for (std::uint32_t i = around_first[v]; i < around_first[v + 1]; ++i) {
          const std::uint32_t u = around[i];
          if (taken[u]) continue;
          const Triangle& tu = mesh.triangles[u];
          int shared = 0;
          for (auto w : tu) shared += (w == m[0]) + (w == m[1]) + (w == m[2]);
          if (shared < 2 || mesh.object_ids[u] != object) continue;
          if (mesh.normals[u].dot(n0) < cos_limit || area + mesh.areas[u] > max_area) continue;
          if (!in_ball(u)) continue;
          taken[u] = 1;
          area += mesh.areas[u];
          out.triangles.push_back(u);
        }
      }
    }
    if (out.triangles.size() - begin < 2) {
      // Alone: released, so a later seed's group may still take it.
      out.triangles.pop_back();
      taken[seed] = 0;
      continue;
    }
    out.first.push_back(static_cast<std::uint32_t>(out.triangles.size()));
  }
  return out;
}

}  // namespace sightline
