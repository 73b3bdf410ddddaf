#pragma once
// A plan as a binary glTF (GLB) scene for the report's 3D view, in the plan frame (z up) under a
// root node that turns it to glTF's y up, with coordinates relative to the model's centre
// (float precision far from the origin; the root's extras give that origin):
//   - "surface" and "unreachable surface": the mesh coloured per patch as the PNGs colour it
//     (PlanPicture: triangles split at colour boundaries between patches) by vertex colours,
//     triangles ordered by the patch they show; vertices are shared only within one colour, so
//     a colour boundary is a seam that simplification keeps;
//   - "path": the path as a line strip coloured start -> end (path_colour);
//   - "frusta": each camera guard's frustum as lines (as deep as the PNGs draw them);
//   - one node "guard N" per guard, N its number in tour order as in the PNGs, with a small
//     marker mesh and extras: id (plan.json's guards[id]), position (plan frame, metres),
//     yaw/pitch, seen_area and seen_runs: [first, count] into the root's seen_runs_view, a
//     buffer view of (first triangle, triangle count) pairs of "surface" showing patches it
//     sees;
//   - "start": the start marker.
// Large surfaces are simplified for display only (meshoptimizer), down to a triangle budget.
#include <cstddef>
#include <string>

#include "core/geometry/mesh.hpp"
#include "core/planner.hpp"
#include "render/plan_picture.hpp"

namespace sightline::render {

struct ViewerSceneOptions {
  ColourBy colour_by = ColourBy::Coverage;
  // Surface triangles the GLB holds at most (surface and unreachable together); above it the
  // coloured surface is simplified. ~30 bytes a triangle in the page (base64 included).
  std::size_t max_triangles = 400'000;
};

struct ViewerScene {
  std::string glb;
  std::size_t source_triangles = 0;    // the mesh's
  std::size_t coloured_triangles = 0;  // after splitting at patch colour boundaries
  std::size_t display_triangles = 0;   // in the GLB (surface + unreachable surface)
  bool simplified = false;
  double simplify_error = 0.0;  // meshoptimizer's relative error (0 when not simplified)
};

ViewerScene viewer_scene(const Mesh& mesh, const Plan& plan, const ViewerSceneOptions& options);

}  // namespace sightline::render
