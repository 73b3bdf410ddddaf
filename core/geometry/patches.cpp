#include "core/geometry/patches.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

// Interleaves the low 21 bits of x, y, z.
std::uint64_t morton3(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
  };
  return spread(x) | spread(y) << 1 | spread(z) << 2;
}

std::size_t subdivisions(const Mesh& mesh, std::size_t t, double size) {
  const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(longest / size - 1e-9)));
}

}  // namespace

double default_patch_size(const Mesh& mesh, double max_range) {
  const double by_box = mesh.bbox.diagonal() / 100.0;
  return std::isfinite(max_range) ? std::min(max_range / 20.0, by_box) : by_box;
}

PatchSet make_patches(const Mesh& mesh, double patch_size, std::size_t max_patches) {
  if (!std::isfinite(patch_size) || !(patch_size > 0.0)) {
    throw ParameterError("--patch-size", "must be a positive number of metres");
  }
  const std::size_t nt = mesh.triangle_count();
  std::vector<std::size_t> first(nt + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t n = subdivisions(mesh, t, patch_size);
    first[t + 1] = first[t] + n * n;
    if (first[t + 1] > max_patches) {
      throw ParameterError("--patch-size", "a patch size of " + std::to_string(patch_size) +
                                               " m would create more than " +
                                               std::to_string(max_patches) + " patches");
    }
  }
  PatchSet set;
  set.patch_size = patch_size;
  set.patches.resize(first[nt]);
  parallel_for(
      nt,
      [&](std::size_t t) {
        const std::size_t n = subdivisions(mesh, t, patch_size);
        const Vec3 a = mesh.corner(t, 0);
        const Vec3 u = (mesh.corner(t, 1) - a) / static_cast<double>(n);
        const Vec3 v = (mesh.corner(t, 2) - a) / static_cast<double>(n);
        const double sub_area = mesh.areas[t] / static_cast<double>(n * n);
        std::size_t k = first[t];
        // Row i, column j: "up" triangles (i + j <= n - 1) and "down" ones (i + j <= n - 2).
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t j = 0; i + j < n; ++j) {
            const Vec3 p = a + static_cast<double>(i) * u + static_cast<double>(j) * v;
            set.patches[k++] = {p + (u + v) / 3.0, mesh.normals[t], sub_area,
                                static_cast<std::uint32_t>(t)};
            if (i + j + 1 < n) {
              set.patches[k++] = {p + 2.0 * (u + v) / 3.0, mesh.normals[t], sub_area,
                                  static_cast<std::uint32_t>(t)};
            }
          }
        }
      },
      256);
  // Spatial sort: neighbouring patches cast neighbouring rays.
  const Aabb& box = mesh.bbox;
  const Vec3 ext = box.extent().cwiseMax(Vec3::Constant(1e-300));
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(set.patches.size());
  parallel_for(
      set.patches.size(),
      [&](std::size_t i) {
        const Vec3 q = ((set.patches[i].centre - box.min).cwiseQuotient(ext) * 2097151.0)
                           .cwiseMax(0.0)
                           .cwiseMin(2097151.0);
        keys[i] = {morton3(static_cast<std::uint32_t>(q.x()), static_cast<std::uint32_t>(q.y()),
                           static_cast<std::uint32_t>(q.z())),
                   static_cast<std::uint32_t>(i)};
      },
      4096);
  std::sort(keys.begin(), keys.end());
  std::vector<Patch> sorted(set.patches.size());
  for (std::size_t i = 0; i < keys.size(); ++i) sorted[i] = set.patches[keys[i].second];
  set.patches = std::move(sorted);
  for (const auto& p : set.patches) set.total_area += p.area;
  return set;
}

}  // namespace sightline
