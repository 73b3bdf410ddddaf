#pragma once
// Surface patches: the units of coverage. Every triangle is split into n x n congruent
// sub-triangles (n = ceil(longest edge / patch size)), so each patch's edges are at most the
// patch size and patch areas sum exactly to the triangle's area.
#include <cstdint>
#include <vector>

#include "core/math.hpp"
#include "core/geometry/mesh.hpp"

namespace sightline {

struct Patch {
  Vec3 centre;              // centroid, metres
  Vec3 normal;              // unit, the source triangle's normal
  double area;              // m^2
  std::uint32_t triangle;   // source triangle index in the mesh
};

struct PatchSet {
  std::vector<Patch> patches;  // sorted along a Morton curve of their centres (ray coherence)
  double patch_size = 0.0;     // the edge-length bound used, metres
  double total_area = 0.0;     // equals the mesh's surface area
  std::size_t count() const { return patches.size(); }
};

// Default patch size: the smaller of max_range / 20 and the bounding-box diagonal / 100
// (with no range limit, diagonal / 100).
double default_patch_size(const Mesh& mesh, double max_range);

// Splits every triangle. Throws ParameterError("--patch-size") when patch_size is not a
// positive finite number or would create more than max_patches patches.
PatchSet make_patches(const Mesh& mesh, double patch_size, std::size_t max_patches = 20'000'000);

}  // namespace sightline
