#pragma once
// Area-uniform stratified points on a mesh's surface, independent of the planner's patches:
// the surface area is laid out along a line (triangles in index order) and cut into N equal
// strata; sample i is drawn uniformly inside stratum i, i.e. on the triangle (or triangles)
// that stratum covers. Every sample therefore stands for exactly area / N, and a fraction
// estimated from them has at most the binomial variance p(1-p)/N (stratification only lowers it).
#include <cstdint>
#include <vector>

#include "core/geometry/mesh.hpp"

namespace sightline {

struct SurfaceSample {
  Vec3 position;
  Vec3 normal;            // the triangle's unit normal
  std::uint32_t triangle;
};

// `count` samples (>= 1), deterministic for a seed (Rng::for_item per sample).
std::vector<SurfaceSample> sample_surface(const Mesh& mesh, std::size_t count, std::uint64_t seed);

}  // namespace sightline
