#pragma once
// Surface patches: the units of coverage. Every triangle is split by bisection at the midpoint
// of its longest edge while that edge is longer than the patch size s AND the piece's area is
// above s^2, so the count follows the surface area, not the triangles' shapes: a long sliver
// stays a few patches instead of (L / s)^2. Every split halves the area (exactly, in floating
// point too), so patch areas sum to the triangle's area, and a split piece has area above
// s^2 / 2:
//   patches <= 2 * (area of the split triangles) / s^2 + (triangles left whole)
//           <= 2 * area / s^2 + triangles.
// The count never grows with s (a larger s only stops the splitting earlier).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/geometry/mesh.hpp"

namespace sightline {

struct Patch {
  Vec3 centre;              // centroid, metres
  Vec3 normal;              // unit, the source triangle's normal
  double area;              // m^2
  std::uint32_t triangle;   // source triangle index in the mesh
  std::uint32_t piece;      // index among the triangle's pieces, in triangle_pieces() order
};

struct PatchSet {
  std::vector<Patch> patches;  // sorted along a Morton curve of their centres (ray coherence)
  double patch_size = 0.0;     // the size s used, metres
  double total_area = 0.0;     // equals the mesh's surface area
  std::size_t count() const { return patches.size(); }
};

// The default budget: patches cost about 200 bytes each through the planner.
inline constexpr std::size_t kMaxPatches = 20'000'000;

// Default patch size: the smaller of max_range / 20 and the bounding-box diagonal / 100
// (with no range limit, diagonal / 100).
double default_patch_size(const Mesh& mesh, double max_range);

// Splits every triangle. Throws ParameterError("--patch-size") when patch_size is not a
// positive finite number or would create more than max_patches patches.
PatchSet make_patches(const Mesh& mesh, double patch_size, std::size_t max_patches = kMaxPatches);

// The planner's patches: at `patch_size` when it is > 0 (over the budget is the user's error
// and throws, as make_patches), else at default_patch_size() grown just enough to fit the
// budget; `warning` then says the size used (and stays empty otherwise). Throws GeometryError
// when the mesh has more triangles than the budget (no size can fit).
PatchSet make_patches_within_budget(const Mesh& mesh, double patch_size, double max_range,
                                    std::string& warning, std::size_t max_patches = kMaxPatches);

// Number of patches triangle t is split into at size s.
std::size_t piece_count(const Mesh& mesh, std::size_t t, double size);
// The corners of triangle t's pieces at size s, in Patch::piece order (for drawing patches).
std::vector<std::array<Vec3, 3>> triangle_pieces(const Mesh& mesh, std::size_t t, double size);

}  // namespace sightline
