#pragma once
// Surface patches: the units of coverage. Every triangle is split by bisection at the midpoint
// of its longest edge while that edge is longer than the patch size s AND the piece's area is
// above s^2, so the count follows the surface area, not the triangles' shapes: a long sliver
// stays a few patches instead of (L / s)^2. Every split halves the area (exactly, in floating
// point too), so patch areas sum to the triangle's area, and a split piece has area above
// s^2 / 2:
//   patches <= 2 * (area of the split triangles) / s^2 + (triangles left whole)
//           <= 2 * area / s^2 + triangles.
// Triangles left whole that are small and neighbouring then share a patch (patch_groups.hpp:
// edge-connected, one object, normals within kGroupNormalDeg of the seed's, total area <= s^2,
// diameter <= 2 s), so on a finely tessellated mesh the count follows the area too; grouping
// only lowers the count, so the bound above still holds. A shared patch's centre is the
// centroid of its representative member (the one closest to the members' area-weighted
// centroid), so it lies on the surface; its normal is that member's; its area is the members'.
// No patch has area above s^2, so patches >= area / s^2. The piece count (before sharing)
// never grows with s (a larger s only stops the splitting earlier); the budget counts pieces.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/geometry/mesh.hpp"

namespace sightline {

struct Patch {
  Vec3 centre;              // a piece's centroid, or a shared patch's representative's
  Vec3 normal;              // unit, `triangle`'s normal
  double area;              // m^2
  std::uint32_t triangle;   // the triangle the centre lies on (a shared patch's representative)
  std::uint32_t piece;      // index among the triangle's pieces, in triangle_pieces() order
                            // (0 for a whole or shared patch)
};

struct PatchSet {
  std::vector<Patch> patches;  // sorted along a Morton curve of their centres (ray coherence)
  double patch_size = 0.0;     // the size s used, metres
  double total_area = 0.0;     // equals the mesh's surface area
  // The triangles patch i covers: members[member_first[i] .. member_first[i + 1]), its
  // `triangle` first. One triangle for a piece (piece `piece` of it) or a whole triangle; more
  // for a shared patch, which covers each member whole. Every triangle is either split into
  // pieces or covered whole by exactly one patch. Empty arrays (a set built by hand) mean
  // every patch is piece `piece` of its `triangle`.
  std::vector<std::uint32_t> member_first;
  std::vector<std::uint32_t> members;
  std::size_t count() const { return patches.size(); }
  std::span<const std::uint32_t> triangles_of(std::size_t i) const {
    if (member_first.empty()) return {&patches[i].triangle, 1};
    return {members.data() + member_first[i], member_first[i + 1] - member_first[i]};
  }
  bool shared(std::size_t i) const { return triangles_of(i).size() > 1; }
};

// The default budget: patches cost about 200 bytes each through the planner.
inline constexpr std::size_t kMaxPatches = 20'000'000;

// Default patch size: the smaller of max_range / 20 and the bounding-box diagonal / 100
// (with no range limit, diagonal / 100).
double default_patch_size(const Mesh& mesh, double max_range);

// Splits every triangle, then lets small neighbours share patches. Throws
// ParameterError("patch_size") when patch_size is not a positive finite number or would create
// more than max_patches pieces (the budget counts pieces before sharing: an upper bound of the
// patches, and the memory patching needs).
PatchSet make_patches(const Mesh& mesh, double patch_size, std::size_t max_patches = kMaxPatches);

// The planner's patches: at `patch_size` when it is > 0 (over the budget is the user's error
// and throws, as make_patches), else at default_patch_size() grown just enough to fit the
// budget; `warning` then says the size used (and stays empty otherwise). Throws GeometryError
// when the mesh has more triangles than the budget (no size can fit).
PatchSet make_patches_within_budget(const Mesh& mesh, double patch_size, double max_range,
                                    std::string& warning, std::size_t max_patches = kMaxPatches);

// Number of pieces triangle t is split into at size s (before any sharing: a triangle of one
// piece may be a shared patch's member).
std::size_t piece_count(const Mesh& mesh, std::size_t t, double size);
// The corners of triangle t's pieces at size s, in Patch::piece order (for drawing patches).
std::vector<std::array<Vec3, 3>> triangle_pieces(const Mesh& mesh, std::size_t t, double size);
// Per triangle: the patch covering it whole (alone or shared), or kSplitTriangle when it is
// split into pieces (each its own patch). For colouring or counting by triangle.
inline constexpr std::uint32_t kSplitTriangle = UINT32_MAX;
std::vector<std::uint32_t> whole_triangle_patches(const PatchSet& set, std::size_t triangles);
// The surface of patch i as triangles: its piece, or its member triangles whole.
std::vector<std::array<Vec3, 3>> patch_surface(const Mesh& mesh, const PatchSet& set,
                                               std::size_t i);

}  // namespace sightline
