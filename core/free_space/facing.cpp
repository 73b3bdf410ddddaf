#include "core/free_space/facing.hpp"

#include <algorithm>
#include <cstdio>

#include "core/parallel.hpp"

namespace sightline {

bool FacingVotes::any_away() const {
  return std::any_of(away.begin(), away.end(), [](std::uint8_t a) { return a != 0; });
}

FacingVotes facing_votes(const Mesh& mesh, const RayCaster& caster, const PatchSet& patches,
                         const ReachableSpace& space, std::size_t max_probes) {
  FacingVotes v;
  const std::size_t objects = mesh.object_names.size();
  v.front.assign(objects, 0.0);
  v.back.assign(objects, 0.0);
  v.away.assign(objects, 0);
  const std::size_t n = patches.count();
  if (n == 0 || max_probes == 0) return v;
  const std::size_t stride = (n + max_probes - 1) / max_probes;
  v.probes = (n + stride - 1) / stride;
  // Far enough to leave any pocket of the workspace; the walk is clipped to it anyway.
  const double length = space.workspace().diagonal();
  const double eps = caster.surface_epsilon();
  // Per probe: bit 0 = open in front, bit 1 = open behind.
  std::vector<std::uint8_t> open(v.probes, 0);
  parallel_for(v.probes, [&](std::size_t k) {
    const Patch& p = patches.patches[k * stride];
    std::vector<RayInterval> parts;
    for (int side = 0; side < 2; ++side) {
      const Vec3 d = side ? Vec3(-p.normal) : p.normal;
      const Hit h = caster.first_hit(Ray{p.centre, d, eps, length});
      space.reachable_intervals(p.centre, d, eps, h.hit() ? h.distance : length, parts, true);
      if (!parts.empty()) open[k] |= static_cast<std::uint8_t>(1u << side);
    }
  });
  for (std::size_t k = 0; k < v.probes; ++k) {
    const Patch& p = patches.patches[k * stride];
    const std::uint32_t o = mesh.object_ids[p.triangle];
    if (open[k] == 1) v.front[o] += p.area;
    if (open[k] == 2) v.back[o] += p.area;
  }
  for (std::size_t o = 0; o < objects; ++o) v.away[o] = v.back[o] > v.front[o];
  return v;
}

std::string describe_flips(const Mesh& mesh, const FacingVotes& votes) {
  std::vector<double> area(votes.away.size(), 0.0);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t o = mesh.object_ids[t];
    if (o < area.size() && votes.away[o]) area[o] += mesh.areas[t];
  }
  std::size_t count = 0;
  double total = 0.0;
  std::string names;
  for (std::size_t o = 0; o < votes.away.size(); ++o) {
    if (!votes.away[o]) continue;
    total += area[o];
    if (++count <= 3) names += (count > 1 ? ", " : "") + mesh.object_names[o];
  }
  if (count > 3) names += ", ...";
  char buf[160];
  std::snprintf(buf, sizeof buf, "%zu object%s (%.4g m^2: ", count, count == 1 ? "" : "s", total);
  return std::string("orientation: ") + buf + names +
         ") faced away from the space the robot can reach and were flipped to face it (one-sided "
         "inspection sees a surface from its front only; {two_sided} sees both sides)";
}

void flip_objects(std::span<const std::uint8_t> objects, Mesh& mesh, PatchSet& patches) {
  const auto flipped = [&](std::uint32_t t) {
    const std::uint32_t o = mesh.object_ids[t];
    return o < objects.size() && objects[o];
  };
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!flipped(static_cast<std::uint32_t>(t))) continue;
    std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    mesh.normals[t] = -mesh.normals[t];
  }
  for (auto& p : patches.patches)
    if (flipped(p.triangle)) p.normal = -p.normal;
}

}  // namespace sightline
