#pragma once
// The objects a guard test plans with: mesh, caster, patches, free space (the bounding box
// grown by `margin`) and kernel, built in order from raw geometry.
#include <utility>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/guard_selection.hpp"

namespace sightline::test {

struct Setup {
  Mesh mesh;
  RayCaster rc;
  PatchSet patches;
  SensorConstraints sensor;
  FreeSpace space;
  VisibilityKernel kernel;
  Setup(RawMesh raw, const SensorConstraints& s, double patch, double margin, double clearance = 0)
      : mesh(build_mesh(std::move(raw))),
        rc(mesh),
        patches(make_patches(mesh, patch)),
        sensor(s),
        space(rc, mesh, mesh.bbox.grown(margin), clearance),
        kernel(rc, patches, sensor) {}
  std::vector<Vec3> positions(const GuardResult& r) const {
    std::vector<Vec3> p;
    for (const auto& g : r.guards) p.push_back(g.position);
    return p;
  }
};

}  // namespace sightline::test
