// Independent count of what a robot of a plan's clearance can see, and how much of it the plan
// sees. Own free space, not the planner's: a dense voxel grid at the clearance over the
// model's box grown by the clearance and two voxels, a voxel free when its centre is at least
// the clearance from every triangle (exact point-triangle distance, own code), a 6-connected
// flood from the grid's boundary (the robot comes from outside; everything beyond the grid is
// farther than the clearance from the mesh, so free and reached). No enclosed-space rule: a
// robot that fits through an opening is let in.
//
// Surface: N area-weighted random points (seeded). A point is visible to the robot when some
// point p of the workspace, in a reached voxel (or beyond the grid) and at least the clearance
// from the mesh (Embree point query), sees it: |p - s| within [min_range, max_range], the line of
// sight within max_incidence of the front normal, unoccluded. Searched along K directions
// spread evenly over the incidence cone, stepping half a voxel. The plan sees a point when one
// of its guards does (same range, incidence, occlusion).
//
// Prints: "samples N robot_visible V plan_seen P plan_seen_of_visible F".
// With --explain it first rebuilds the planner's patches at the plan's patch size, marks those
// plan.json lists unreachable and those the planner's kernel counts seen from the guards, and
// sorts the robot-visible samples the guards miss by their patch: counted seen (the patch-level
// figure overclaims there), unreachable (the planner's reach disagrees with this count) or
// left open (the part of the surface the coverage target leaves). As the planner's facing
// step is not rerun, use it on plans without a "flipped" warning.
// Usage: robot_visible MESH PLAN.json [--samples N] [--directions K] [--explain]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
#include "core/parallel.hpp"
#include "io/mesh_loader.hpp"

using namespace sightline;

namespace {

double seg_dist2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

// Point-triangle distance by projection: inside the triangle's prism the plane distance,
// otherwise the nearest edge (written independently of the planner's Voronoi-region code).
double tri_dist2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0) {
    const double h = (p - a).dot(n);
    const Vec3 q = p - h / nn * n;
    const bool in = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                    (a - c).cross(q - c).dot(n) >= 0;
    if (in) return h * h / nn;
  }
  return std::min({seg_dist2(p, a, b), seg_dist2(p, b, c), seg_dist2(p, c, a)});
}

struct Grid {
  Vec3 lo, cell;
  std::int64_t n[3];
  std::vector<std::uint8_t> state;  // 0 free, 1 blocked, 2 reached
  std::size_t at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::size_t>((z * n[1] + y) * n[0] + x);
  }
  Vec3 centre(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return lo + cell.cwiseProduct(Vec3(x + 0.5, y + 0.5, z + 0.5));
  }
  // -1 outside the grid, else the voxel's state.
  int lookup(const Vec3& p) const {
    std::int64_t i[3];
    for (int k = 0; k < 3; ++k) {
      const double f = std::floor((p[k] - lo[k]) / cell[k]);
      if (!(f >= 0) || f >= static_cast<double>(n[k])) return -1;
      i[k] = static_cast<std::int64_t>(f);
    }
    return state[at(i[0], i[1], i[2])];
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr, "usage: robot_visible MESH PLAN.json [--samples N] [--directions K] [--explain]\n");
    return 2;
  }
  std::size_t samples = 20000, dirs = 256;
  bool explain = false;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--explain") {
      explain = true;
      continue;
    }
    if (i + 1 >= argc) break;
    if (a == "--samples") samples = std::stoul(argv[i + 1]);
    if (a == "--directions") dirs = std::stoul(argv[i + 1]);
    ++i;
  }
  std::ifstream in(argv[2]);
  const auto plan = nlohmann::json::parse(in);
  io::LoadOptions lo;
  lo.scale = plan["input"]["scale"].get<double>();
  if (plan["input"].contains("up")) lo.up = parse_up_axis(plan["input"]["up"].get<std::string>());
  const Mesh mesh = io::load_mesh(argv[1], lo).mesh;
  const RayCaster caster(mesh);
  const auto& con = plan["constraints"];
  const double c = con["clearance"].get<double>();
  const double rmax = con["max_range"].is_number() ? con["max_range"].get<double>() : kInf;
  const double rmin = con["min_range"].get<double>();
  const double cos_inc = std::cos(con["max_incidence_deg"].get<double>() * kPi / 180.0);
  Aabb ws;
  for (int k = 0; k < 3; ++k) {
    ws.min[k] = plan["workspace"]["min"][k].get<double>();
    ws.max[k] = plan["workspace"]["max"][k].get<double>();
  }

  // Own free space at voxels of the clearance.
  Grid g;
  const double h = c;
  const Aabb box = mesh.bbox.grown(c + 2 * h);
  for (int k = 0; k < 3; ++k) {
    g.n[k] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(box.extent()[k] / h)));
    g.cell[k] = box.extent()[k] / static_cast<double>(g.n[k]);
  }
  g.lo = box.min;
  g.state.assign(static_cast<std::size_t>(g.n[0] * g.n[1] * g.n[2]), 0);
  parallel_for(
      mesh.triangle_count(),
      [&](std::size_t t) {
        const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), cc = mesh.corner(t, 2);
        std::int64_t i0[3], i1[3];
        for (int k = 0; k < 3; ++k) {
          const double mn = std::min({a[k], b[k], cc[k]}) - c,
                       mx = std::max({a[k], b[k], cc[k]}) + c;
          i0[k] = std::max<std::int64_t>(
              0, static_cast<std::int64_t>(std::floor((mn - g.lo[k]) / g.cell[k])));
          i1[k] = std::min<std::int64_t>(
              g.n[k] - 1, static_cast<std::int64_t>(std::floor((mx - g.lo[k]) / g.cell[k])));
        }
        for (std::int64_t z = i0[2]; z <= i1[2]; ++z)
          for (std::int64_t y = i0[1]; y <= i1[1]; ++y)
            for (std::int64_t x = i0[0]; x <= i1[0]; ++x)
              if (tri_dist2(g.centre(x, y, z), a, b, cc) < c * c) {
                // Races write the same value.
                reinterpret_cast<volatile std::uint8_t&>(g.state[g.at(x, y, z)]) = 1;
              }
      },
      64);
  {
    std::vector<std::size_t> stack;
    auto seed = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::size_t i = g.at(x, y, z);
      if (g.state[i] == 0) g.state[i] = 2, stack.push_back(i);
    };
    for (std::int64_t z = 0; z < g.n[2]; ++z)
      for (std::int64_t y = 0; y < g.n[1]; ++y)
        for (std::int64_t x = 0; x < g.n[0]; ++x)
          if (x == 0 || y == 0 || z == 0 || x == g.n[0] - 1 || y == g.n[1] - 1 || z == g.n[2] - 1)
            seed(x, y, z);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const auto x = static_cast<std::int64_t>(i % static_cast<std::size_t>(g.n[0]));
      const auto y = static_cast<std::int64_t>((i / static_cast<std::size_t>(g.n[0])) %
                                               static_cast<std::size_t>(g.n[1]));
      const auto z = static_cast<std::int64_t>(i / static_cast<std::size_t>(g.n[0] * g.n[1]));
      if (x > 0) seed(x - 1, y, z);
      if (y > 0) seed(x, y - 1, z);
      if (z > 0) seed(x, y, z - 1);
      if (x + 1 < g.n[0]) seed(x + 1, y, z);
      if (y + 1 < g.n[1]) seed(x, y + 1, z);
      if (z + 1 < g.n[2]) seed(x, y, z + 1);
    }
  }

  // Surface samples.
  std::vector<double> cum(mesh.triangle_count());
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) cum[t] = (total += mesh.areas[t]);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  struct Sample {
    Vec3 p, n;
    std::size_t t;
  };
  std::vector<Sample> pts;
  for (std::size_t i = 0; i < samples; ++i) {
    const double r = u01(rng) * total;
    const std::size_t t = std::min(
        mesh.triangle_count() - 1,
        static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), r) - cum.begin()));
    double s1 = u01(rng), s2 = u01(rng);
    if (s1 + s2 > 1) s1 = 1 - s1, s2 = 1 - s2;
    const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), cc = mesh.corner(t, 2);
    pts.push_back({a + s1 * (b - a) + s2 * (cc - a), mesh.normals[t].normalized(), t});
  }
  std::vector<Vec3> guards;
  for (const auto& q : plan["guards"])
    guards.emplace_back(q["position"][0].get<double>(), q["position"][1].get<double>(),
                        q["position"][2].get<double>());

  const double eps = caster.surface_epsilon();
  const double reach_far = std::min(rmax, ws.diagonal());
  std::vector<std::uint8_t> vis(pts.size(), 0), seen(pts.size(), 0);
  parallel_for(
      pts.size(),
      [&](std::size_t i) {
        const Sample& s = pts[i];
        auto sees = [&](const Vec3& p) {
          const Vec3 d = p - s.p;
          const double l = d.norm();
          if (!(l >= rmin && l <= rmax) || d.dot(s.n) < cos_inc * l) return false;
          return !caster.occluded(s.p + eps * s.n, p);
        };
        for (const Vec3& q : guards)
          if (sees(q)) {
            seen[i] = 1;
            break;
          }
        // Directions over the cone about the normal (Fibonacci spiral in cos theta).
        Vec3 e1 = std::abs(s.n.x()) < 0.9 ? Vec3::UnitX().cross(s.n) : Vec3::UnitY().cross(s.n);
        e1.normalize();
        const Vec3 e2 = s.n.cross(e1);
        for (std::size_t k = 0; k < dirs && !vis[i]; ++k) {
          const double ct = 1.0 - (1.0 - cos_inc) * (k + 0.5) / static_cast<double>(dirs);
          const double st = std::sqrt(std::max(0.0, 1 - ct * ct));
          const double ph = static_cast<double>(k) * 2.399963229728653;
          const Vec3 d = ct * s.n + st * (std::cos(ph) * e1 + std::sin(ph) * e2);
          const Vec3 o = s.p + eps * s.n;
          const Hit hit = caster.first_hit({o, d, 0.0, reach_far});
          const double t_end = hit.hit() ? std::min(hit.distance, reach_far) : reach_far;
          for (double t = std::max(rmin, 0.5 * h); t <= t_end; t += 0.5 * h) {
            const Vec3 p = o + t * d;
            if (!ws.contains(p)) break;
            const int st_v = g.lookup(p);
            if (st_v == -1) {
              vis[i] = 1;  // beyond the grid: free and reached
              break;
            }
            if (st_v == 2 && caster.distance_to_surface(p, c) >= c) {
              vis[i] = 1;
              break;
            }
          }
        }
      },
      16);
  std::size_t nv = 0, ns = 0, nboth = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    nv += vis[i];
    ns += seen[i];
    nboth += vis[i] && seen[i];
  }
  if (explain) {
    // Where the plan's misses are, by the planner's own patches: each robot-visible sample the
    // guards miss is in a patch the planner counts seen (its centre seen), one it counts
    // unreachable, or one it leaves open.
    const PatchSet patches = make_patches(mesh, plan["patches"]["size"].get<double>());
    std::vector<std::uint8_t> unreach(patches.count(), 0);
    for (const auto& run : plan["coverage"]["unreachable_patch_runs"])
      for (std::size_t k = 0; k < run[1].get<std::size_t>(); ++k)
        unreach[run[0].get<std::size_t>() + k] = 1;
    SensorConstraints sc;
    sc.max_range = rmax;
    sc.min_range = rmin;
    sc.max_incidence_deg = con["max_incidence_deg"].get<double>();
    const VisibilityKernel kernel(caster, patches, sc);
    const auto each = kernel.visible_from_each(guards);
    std::vector<std::uint8_t> pseen(patches.count(), 0);
    for (const auto& v : each)
      for (auto id : v) pseen[id] = 1;
    const auto whole = whole_triangle_patches(patches, mesh.triangle_count());
    std::unordered_map<std::uint64_t, std::uint32_t> piece_id;
    for (std::uint32_t i = 0; i < patches.count(); ++i)
      if (!patches.shared(i))
        piece_id[(std::uint64_t(patches.patches[i].triangle) << 20) | patches.patches[i].piece] = i;
    auto patch_of = [&](const Sample& s) -> std::uint32_t {
      if (whole[s.t] != kSplitTriangle) return whole[s.t];
      const auto pieces = triangle_pieces(mesh, s.t, patches.patch_size);
      std::size_t best = 0;
      double best_w = -kInf;
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const auto& q = pieces[k];
        const Vec3 n = (q[1] - q[0]).cross(q[2] - q[0]);
        const double w = std::min({(q[1] - q[0]).cross(s.p - q[0]).dot(n),
                                   (q[2] - q[1]).cross(s.p - q[1]).dot(n),
                                   (q[0] - q[2]).cross(s.p - q[2]).dot(n)}) /
                         n.squaredNorm();
        if (w > best_w) best_w = w, best = k;
      }
      return piece_id.at((std::uint64_t(s.t) << 20) | best);
    };
    std::size_t miss_seen = 0, miss_seen_shared = 0, miss_unreach = 0, miss_open = 0;
    std::size_t seen_pts_in_seen = 0, pts_in_seen = 0, vis_in_unreach = 0, notvis_in_reach = 0;
    double seen_area = 0, reach_area = 0;
    for (std::size_t i = 0; i < patches.count(); ++i) {
      if (pseen[i]) seen_area += patches.patches[i].area;
      if (!unreach[i]) reach_area += patches.patches[i].area;
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::uint32_t id = patch_of(pts[i]);
      if (pseen[id]) ++pts_in_seen, seen_pts_in_seen += seen[i];
      if (unreach[id] && vis[i]) ++vis_in_unreach;
      if (!unreach[id] && !vis[i]) ++notvis_in_reach;
      if (!vis[i] || seen[i]) continue;
      if (pseen[id]) {
        ++miss_seen;
        miss_seen_shared += patches.shared(id);
      } else if (unreach[id]) {
        ++miss_unreach;
      } else {
        ++miss_open;
      }
    }
    std::printf(
        "patches %zu size %.4g: seen area %.4f reachable area %.4f of surface; samples in "
        "seen patches %.4f, of them seen by the guards %.4f\n"
        "robot-visible samples the guards miss: in seen patches %zu (shared %zu), in "
        "unreachable patches %zu, in open patches %zu\n"
        "robot-visible samples in unreachable patches %zu; not robot-visible in reachable "
        "patches %zu\n",
        patches.count(), patches.patch_size, seen_area / mesh.surface_area,
        reach_area / mesh.surface_area, double(pts_in_seen) / pts.size(),
        pts_in_seen ? double(seen_pts_in_seen) / pts_in_seen : 0.0, miss_seen, miss_seen_shared,
        miss_unreach, miss_open, vis_in_unreach, notvis_in_reach);
  }
  std::printf(
      "samples %zu robot_visible %.4f plan_seen %.4f plan_seen_of_visible %.4f "
      "(grid %lldx%lldx%lld at %.4g)\n",
      pts.size(), double(nv) / pts.size(), double(ns) / pts.size(), nv ? double(nboth) / nv : 1.0,
      static_cast<long long>(g.n[0]), static_cast<long long>(g.n[1]),
      static_cast<long long>(g.n[2]), h);
  return 0;
}
