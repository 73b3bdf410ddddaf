#include "core/geometry/patches.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "core/geometry/patch_groups.hpp"
#include "core/metres_text.hpp"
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
    throw ParameterError("patch_size", "must be a positive number of metres");
  }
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
    throw ParameterError("patch_size", "a patch size of " + metres_text(patch_size) +
                                           " would create more than " +
                                           std::to_string(max_patches) + " patches");
  }
  const std::size_t nt = mesh.triangle_count();
  // Triangles left whole may share a patch with small neighbours.
  std::vector<std::uint8_t> whole(nt);
  for (std::size_t t = 0; t < nt; ++t) whole[t] = first[t + 1] - first[t] == 1;
  const TriangleGroups groups = group_small_triangles(mesh, whole, patch_size);
  std::vector<std::uint8_t>().swap(whole);
  std::vector<std::uint8_t> grouped(nt, 0);
  for (auto t : groups.triangles) grouped[t] = 1;
  // Slots: the pieces of the ungrouped triangles in triangle order, then one per group.
  std::vector<std::size_t> slot(nt + 1, 0);
  for (std::size_t t = 0; t < nt; ++t)
    slot[t + 1] = slot[t] + (grouped[t] ? 0 : first[t + 1] - first[t]);
  std::vector<std::size_t>().swap(first);
  const std::size_t pieces = slot[nt], n = pieces + groups.count();
  PatchSet set;
  set.patch_size = patch_size;
  set.patches.resize(n);
  parallel_for(
      nt,
      [&](std::size_t t) {
        if (grouped[t]) return;
        std::size_t k = slot[t];
        auto visit = [&](const Vec3& a, const Vec3& b, const Vec3& c, double area) {
          set.patches[k] = {(a + b + c) / 3.0, mesh.normals[t], area, static_cast<std::uint32_t>(t),
                            static_cast<std::uint32_t>(k - slot[t])};
          ++k;
        };
        bisect(mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2), mesh.areas[t], patch_size,
               visit);
      },
      256);
  // A shared patch sits on its representative: the member whose centroid is closest to the
  // members' area-weighted centroid (the first of equals), so the centre is on the surface.
  std::vector<std::uint32_t> representative(groups.count());
  const auto centroid = [&](std::uint32_t t) {
    return Vec3((mesh.corner(t, 0) + mesh.corner(t, 1) + mesh.corner(t, 2)) / 3.0);
  };
  parallel_for(
      groups.count(),
      [&](std::size_t g) {
        const auto members = groups.members(g);
        double area = 0.0;
        Vec3 weighted = Vec3::Zero();
        for (auto t : members) area += mesh.areas[t], weighted += mesh.areas[t] * centroid(t);
        weighted /= area;
        std::uint32_t best = members[0];
        double best_d2 = kInf;
        for (auto t : members) {
          const double d2 = (centroid(t) - weighted).squaredNorm();
          if (d2 < best_d2) best_d2 = d2, best = t;
        }
        representative[g] = best;
        set.patches[pieces + g] = {centroid(best), mesh.normals[best], area, best, 0};
      },
      64);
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
  // Members in sorted order, the representative first.
  set.member_first.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = keys[i].second;
    set.member_first[i + 1] =
        set.member_first[i] +
        (j < pieces ? 1 : static_cast<std::uint32_t>(groups.members(j - pieces).size()));
  }
  set.members.resize(set.member_first[n]);
  parallel_for(
      n,
      [&](std::size_t i) {
        const std::size_t j = keys[i].second;
        std::uint32_t* out = set.members.data() + set.member_first[i];
        if (j < pieces) {
          *out = set.patches[i].triangle;
          return;
        }
        const std::uint32_t rep = representative[j - pieces];
        *out++ = rep;
        for (auto t : groups.members(j - pieces))
          if (t != rep) *out++ = t;
      },
      4096);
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
                        "-patch budget (patching counts one piece per triangle at least)");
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
    warning = "the default patch size of " + metres_text(preferred) + " would create more than " +
              std::to_string(max_patches) + " patches; using " + metres_text(size);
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

std::vector<std::uint32_t> whole_triangle_patches(const PatchSet& set, std::size_t triangles) {
  std::vector<std::uint32_t> out(triangles, kSplitTriangle), covers(triangles, 0);
  for (std::size_t i = 0; i < set.count(); ++i)
    for (auto t : set.triangles_of(i)) ++covers[t], out[t] = static_cast<std::uint32_t>(i);
  for (std::size_t t = 0; t < triangles; ++t)
    if (covers[t] != 1) out[t] = kSplitTriangle;
  return out;
}

std::vector<std::array<Vec3, 3>> patch_surface(const Mesh& mesh, const PatchSet& set,
                                               std::size_t i) {
  const Patch& p = set.patches[i];
  if (!set.shared(i)) {
    auto pieces = triangle_pieces(mesh, p.triangle, set.patch_size);
    return {pieces.at(p.piece)};
  }
  std::vector<std::array<Vec3, 3>> out;
  for (auto t : set.triangles_of(i))
    out.push_back({mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)});
  return out;
}

}  // namespace sightline
