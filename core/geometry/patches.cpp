#include "core/geometry/patches.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <iomanip>
#include <sstream>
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

// The bisection shared by counting, patching and drawing: visits the pieces of (a, b, c), of
// area `area`, depth first (the half at the longest edge's first end, then the other), so a
// piece's index is the same in every pass. A piece is split while its longest edge is above
// `size` and its area above size^2 (the count bound in the header); the first longest edge in
// the order ab, bc, ca wins ties, so the result depends only on the corners.
template <class Visit>
void bisect(const Vec3& a, const Vec3& b, const Vec3& c, double area, double size, Visit& visit) {
  const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
  const double longest = std::max({ab, bc, ca});
  if (!(longest > size * size && area > size * size)) {
    visit(a, b, c, area);
    return;
  }
  // Rotate so the longest edge is p -> q (orientation kept); split it at its midpoint m.
  const Vec3& p = ab == longest ? a : bc == longest ? b : c;
  const Vec3& q = ab == longest ? b : bc == longest ? c : a;
  const Vec3& r = ab == longest ? c : bc == longest ? a : b;
  const Vec3 m = (p + q) * 0.5;
  const double half = area * 0.5;  // exact: the areas of the pieces sum to the triangle's
  bisect(p, m, r, half, size, visit);
  bisect(m, q, r, half, size, visit);
}

std::size_t count_pieces(const Mesh& mesh, std::size_t t, double size) {
  std::size_t n = 0;
  auto visit = [&](const Vec3&, const Vec3&, const Vec3&, double) { ++n; };
  bisect(mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2), mesh.areas[t], size, visit);
  return n;
}

// Patch counts per triangle as prefix sums (first[t] .. first[t + 1]), or false when the total
// would pass max_patches. Every piece has area <= size^2 (it is unsplit: its edges are <= size,
// area <= 0.43 size^2, or its area is <= size^2), so area / size^2 patches at least: that test
// comes first and bounds the work of the exact count.
bool count_patches(const Mesh& mesh, double size, std::size_t max_patches,
                   std::vector<std::size_t>& first) {
  if (mesh.surface_area / (size * size) > static_cast<double>(max_patches)) return false;
  const std::size_t nt = mesh.triangle_count();
  first.assign(nt + 1, 0);
  parallel_for(nt, [&](std::size_t t) { first[t + 1] = count_pieces(mesh, t, size); }, 1024);
  for (std::size_t t = 0; t < nt; ++t) first[t + 1] += first[t];
  return first[nt] <= max_patches;
}

void check_size(double patch_size) {
  if (!std::isfinite(patch_size) || !(patch_size > 0.0)) {
    throw ParameterError("--patch-size", "must be a positive number of metres");
  }
}

std::string metres(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v << " m";
  return s.str();
}

}  // namespace

double default_patch_size(const Mesh& mesh, double max_range) {
  const double by_box = mesh.bbox.diagonal() / 100.0;
  return std::isfinite(max_range) ? std::min(max_range / 20.0, by_box) : by_box;
}

PatchSet make_patches(const Mesh& mesh, double patch_size, std::size_t max_patches) {
  check_size(patch_size);
  std::vector<std::size_t> first;
  if (!count_patches(mesh, patch_size, max_patches, first)) {
    throw ParameterError("--patch-size", "a patch size of " + metres(patch_size) +
                                             " would create more than " +
                                             std::to_string(max_patches) + " patches");
  }
  const std::size_t nt = mesh.triangle_count();
  PatchSet set;
  set.patch_size = patch_size;
  set.patches.resize(first[nt]);
  parallel_for(
      nt,
      [&](std::size_t t) {
        std::size_t k = first[t];
        auto visit = [&](const Vec3& a, const Vec3& b, const Vec3& c, double area) {
          set.patches[k] = {(a + b + c) / 3.0, mesh.normals[t], area, static_cast<std::uint32_t>(t),
                            static_cast<std::uint32_t>(k - first[t])};
          ++k;
        };
        bisect(mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2), mesh.areas[t], patch_size,
               visit);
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

namespace sightline {

PatchSet make_patches_within_budget(const Mesh& mesh, double patch_size, double max_range,
                                    std::string& warning, std::size_t max_patches) {
  warning.clear();
  if (patch_size > 0.0) return make_patches(mesh, patch_size, max_patches);
  if (mesh.triangle_count() > max_patches) {
    throw GeometryError("the mesh has " + std::to_string(mesh.triangle_count()) +
                        " triangles, more than the " + std::to_string(max_patches) +
                        "-patch budget (one patch per triangle at least)");
  }
  const double preferred = default_patch_size(mesh, max_range);
  check_size(preferred);
  double size = preferred;
  std::vector<std::size_t> first;
  // Patches fall roughly as 1 / size^2: grow by the square root of the excess (at least 10%),
  // a handful of counting passes. The count never grows with the size, and at a size above
  // every edge it equals the triangle count, so this ends.
  while (!count_patches(mesh, size, max_patches, first)) {
    const double over = first.empty() || first.back() == 0
                            ? mesh.surface_area / (size * size) / static_cast<double>(max_patches)
                            : static_cast<double>(first.back()) / static_cast<double>(max_patches);
    size *= std::max(1.1, std::sqrt(std::max(over, 1.0)) * 1.02);
    first.clear();
  }
  if (size != preferred) {
    warning = "the default patch size of " + metres(preferred) + " would create more than " +
              std::to_string(max_patches) + " patches; using " + metres(size);
  }
  return make_patches(mesh, size, max_patches);
}

std::size_t piece_count(const Mesh& mesh, std::size_t t, double size) {
  return count_pieces(mesh, t, size);
}

std::vector<std::array<Vec3, 3>> triangle_pieces(const Mesh& mesh, std::size_t t, double size) {
  std::vector<std::array<Vec3, 3>> out;
  auto visit = [&](const Vec3& a, const Vec3& b, const Vec3& c, double) { out.push_back({a, b, c}); };
  bisect(mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2), mesh.areas[t], size, visit);
  return out;
}

}  // namespace sightline
