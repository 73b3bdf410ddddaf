#include "core/guards/witness_bound.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace sightline {
namespace {

// Upper bound of d.v over the enclosure of a patch's view region (d unit): the centre's
// projection, the patch radius, the farthest the cone reaches along d within `reach`, and no
// more than the workspace box reaches along d.
double support(const Patch& p, double radius, const SensorConstraints& s, double reach,
               const Aabb& box, const Vec3& d) {
  const double theta = deg_to_rad(s.max_incidence_deg);
  auto cone = [&](const Vec3& n) {
    const double phi = std::acos(std::clamp(d.dot(n), -1.0, 1.0));
    const double off = std::max(0.0, phi - theta);
    return off >= kPi / 2 ? 0.0 : std::cos(off);
  };
  double g = cone(p.normal);
  if (s.two_sided) g = std::max(g, cone(-p.normal));
  const double region = p.centre.dot(d) + radius + reach * g;
  double boxed = 0.0;  // the box's support along d
  for (int i = 0; i < 3; ++i) boxed += d[i] * (d[i] > 0 ? box.max[i] : box.min[i]);
  return std::min(region, boxed);
}

}  // namespace

bool view_regions_disjoint(const Patch& a, double ra, const Patch& b, double rb,
                           const SensorConstraints& s, const Aabb& box) {
  const double reach = std::min(s.max_range, box.diagonal());
  auto separates = [&](Vec3 d) {
    const double len = d.norm();
    if (!(len > 1e-12)) return false;
    d /= len;
    // max over A of d.v < min over B of d.v, with a margin for round-off.
    const double gap = support(a, ra, s, reach, box, d) + support(b, rb, s, reach, box, -d);
    return gap < -1e-9 * (1.0 + reach);
  };
  const Vec3 ab = (b.centre - a.centre).normalized();
  const Vec3 nn = b.normal - a.normal;
  const Vec3 nnu = nn.norm() > 1e-12 ? Vec3(nn.normalized()) : Vec3(ab);
  if (separates(ab) || separates(-a.normal) || separates(b.normal) || separates(nn)) return true;
  for (double t : {0.25, 0.5, 0.75})
    if (separates(t * ab + (1 - t) * nnu) || separates(t * ab - (1 - t) * a.normal) ||
        separates(t * ab + (1 - t) * b.normal))
      return true;
  return false;
}

std::vector<std::uint32_t> witness_set(const Mesh& mesh, const PatchSet& patches,
                                       const SensorConstraints& sensor,
                                       const Aabb& workspace, std::span<const std::uint32_t> order,
                                       const WitnessOptions& options) {
  std::vector<std::uint32_t> chosen;
  std::vector<double> chosen_radius;
  std::unordered_map<std::uint32_t, std::vector<std::array<Vec3, 3>>> pieces;  // by triangle
  const std::size_t tested = std::min(order.size(), options.max_tested);
  for (std::size_t k = 0; k < tested && chosen.size() < options.max_witnesses; ++k) {
    const Patch& p = patches.patches[order[k]];
    // The patch's exact radius about its centre (pieces may be longer than the patch size; a
    // shared patch reaches its members' corners).
    double radius = 0.0;
    if (patches.shared(order[k])) {
      for (const auto& tri : patch_surface(mesh, patches, order[k]))
        for (const Vec3& c : tri) radius = std::max(radius, (c - p.centre).norm());
    } else {
      auto [it, added] = pieces.try_emplace(p.triangle);
      if (added) it->second = triangle_pieces(mesh, p.triangle, patches.patch_size);
      for (const Vec3& c : it->second.at(p.piece)) radius = std::max(radius, (c - p.centre).norm());
    }
    radius *= 1.0 + 1e-9;
    bool ok = true;
    for (std::size_t w = 0; w < chosen.size() && ok; ++w)
      ok = view_regions_disjoint(patches.patches[chosen[w]], chosen_radius[w], p, radius, sensor,
                                 workspace);
    if (ok) chosen.push_back(order[k]), chosen_radius.push_back(radius);
  }
  return chosen;
}

}  // namespace sightline
