#pragma once
// The triangle mesh every algorithm works on. Coordinates are metres in the model's frame after
// node transforms and unit scale. Built only through build_mesh(), which validates it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.hpp"

namespace sightline {

using Triangle = std::array<std::uint32_t, 3>;

struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
  std::vector<Vec3> normals;               // unit normal per triangle (right-hand rule)
  std::vector<double> areas;               // area per triangle, m^2
  std::vector<std::uint32_t> object_ids;   // source object (node instance) of each triangle
  std::vector<std::string> object_names;   // indexed by object id
  Aabb bbox;
  double surface_area = 0.0;
  // Every edge is shared by exactly two triangles with opposite orientations, within every
  // object (so each object bounds a solid).
  bool closed = false;
  std::vector<std::uint8_t> object_closed;  // per object: that object alone is closed
  // A closed mesh whose triangles faced inwards was flipped to face outwards.
  bool orientation_flipped = false;
  std::size_t degenerate_dropped = 0;  // zero-area or repeated-vertex triangles removed
  std::size_t vertices_welded = 0;     // duplicate vertex positions merged

  std::size_t triangle_count() const { return triangles.size(); }
  Vec3 corner(std::size_t tri, int k) const { return vertices[triangles[tri][k]]; }
};

// Unvalidated geometry as a loader or generator produces it.
struct RawMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
  std::vector<std::uint32_t> object_ids;  // empty = all object 0
  std::vector<std::string> object_names;  // empty = one object called "mesh"
};

struct MeshBuildOptions {
  std::size_t max_triangles = 50'000'000;  // larger inputs are refused unless raised
  bool weld = true;                        // merge vertices with identical positions
  bool orient_closed_outwards = true;      // flip closed meshes with negative signed volume
};

// Validates and completes raw geometry: rejects NaN/Inf coordinates and out-of-range indices
// (GeometryError naming the triangle), welds duplicate vertices, drops degenerate triangles
// (counted), computes normals, areas, bounding box and closedness. Throws GeometryError when no
// valid triangle is left or the triangle count exceeds options.max_triangles.
Mesh build_mesh(RawMesh raw, const MeshBuildOptions& options = {});

// Signed volume of a mesh (positive when closed and facing outwards).
double signed_volume(const Mesh& mesh);

}  // namespace sightline
