#pragma once
// A stored plan made drawable again without planning: the patches are rebuilt with the plan's
// patch size, and what the stored guards see is recomputed with the visibility kernel under the
// plan's constraints. Guards, tour and path are taken as stored; so is which surface is
// unreachable (that records where the guard loop found no viewpoint, not recomputable).
#include "core/geometry/mesh.hpp"
#include "core/planner.hpp"
#include "io/plan_reader.hpp"

namespace sightline::app {

// Throws InputError(plan_file, ...) when the mesh does not match the plan (triangle or patch
// count differ: a different file, scale or version).
Plan replay_plan(const Mesh& mesh, const io::StoredPlan& stored, const std::string& plan_file);

}  // namespace sightline::app
