#include "core/free_space/surface_raster.hpp"

#include <algorithm>
#include <cmath>

#include "core/free_space/triangle_box.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

// A triangle testing more voxels than this checks the deadline per voxel layer; smaller ones
// check it every kCheckEvery triangles (a clock read costs about as much as a few voxel tests).
constexpr std::int64_t kLargeTriangleVoxels = 4096;
constexpr std::size_t kCheckEvery = 64;

}  // namespace

void rasterise_surface(const Mesh& mesh, double clearance, VoxelGrid& blocked,
                       DeadlineLatch* deadline) {
  const Vec3 half = 0.5 * blocked.cell() + Vec3::Constant(clearance);
  parallel_for(mesh.triangle_count(), [&](std::size_t t) {
    if (deadline && deadline->hit()) return;
    const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
    // Voxels whose grown box can meet the triangle: its bounding box grown by the clearance.
    VoxelIndex lo, hi;
    for (int i = 0; i < 3; ++i) {
      const double mn = std::min({a[i], b[i], c[i]}) - clearance;
      const double mx = std::max({a[i], b[i], c[i]}) + clearance;
      if (mx < blocked.box().min[i] || mn > blocked.box().max[i]) return;
      lo[i] = blocked.clamp_axis(i, mn);
      hi[i] = blocked.clamp_axis(i, mx);
    }
    // Quick accept: the voxel centre's foot on the triangle's plane lies in the triangle and in
    // the grown box, so the triangle meets the box (the full test decides the rest).
    const Vec3 e0 = b - a, e1 = c - a;
    const Vec3 n = e0.cross(e1);
    const double nn = n.squaredNorm();
    const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
    const double den = d00 * d11 - d01 * d01;
    auto foot_inside = [&](const Vec3& p) {
      if (!(nn > 0.0) || !(den > 0.0)) return false;
      const Vec3 off = n * (n.dot(p - a) / nn);  // from the foot to p
      if ((off.cwiseAbs().array() > half.array()).any()) return false;
      const Vec3 q = p - off - a;
      const double d20 = q.dot(e0), d21 = q.dot(e1);
      const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
      return v >= 0.0 && w >= 0.0 && v + w <= 1.0;
    };
    const bool large =
        (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1) > kLargeTriangleVoxels;
    if (deadline && !large && t % kCheckEvery == 0 && deadline->expired()) return;
    // Only the voxels whose grown box reaches the triangle's plane, |n . (centre - a)| <= reach,
    // are tested: per row, an x interval (one voxel wider each side against round-off). A long
    // triangle askew to the axes would otherwise test its whole bounding box (cylinder.nff's
    // 1,024 triangles took 2 s of CPU at 1 M voxels).
    const double reach = (n.cwiseAbs().array() * half.array()).sum();
    const double offset = n.dot(a);
    const double slack = 1e-9 * (std::abs(offset) + reach + n.cwiseAbs().sum());
    VoxelIndex v;
    for (v[2] = lo[2]; v[2] <= hi[2]; ++v[2]) {
      if (deadline && large && deadline->expired()) return;
      for (v[1] = lo[1]; v[1] <= hi[1]; ++v[1]) {
        const Vec3 c0 = blocked.centre({lo[0], v[1], v[2]});
        const double rest = n[1] * c0[1] + n[2] * c0[2] - offset;
        std::int64_t x0 = lo[0], x1 = hi[0];
        if (n[0] != 0.0) {
          double xa = (-reach - slack - rest) / n[0], xb = (reach + slack - rest) / n[0];
          if (xa > xb) std::swap(xa, xb);
          x0 = std::max(x0, blocked.clamp_axis(0, xa) - 1);
          x1 = std::min(x1, blocked.clamp_axis(0, xb) + 1);
        } else if (std::abs(rest) > reach + slack) {
          continue;
        }
        for (v[0] = x0; v[0] <= x1; ++v[0]) {
          if (blocked.test_atomic(v)) continue;  // set by a neighbour triangle already
          const Vec3 centre = blocked.centre(v);
          if (foot_inside(centre) || triangle_box_overlap(centre, half, a, b, c)) {
            blocked.set_atomic(v);
          }
        }
      }
    }
  });  // grain 1: one large triangle can cover most of the grid's surface voxels
}

}  // namespace sightline
