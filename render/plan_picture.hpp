#pragma once
// A plan as a picture: translates the planner's result (per-patch coverage, guards, tour, path)
// into a RenderScene with coverage colours, caption and legend. The glue between core/ and the
// renderer, so `sightline plan` and `sightline render` draw a plan through the same code and
// the same plan gives the same bytes.
//
// Colouring is per mesh triangle, from its patches: a triangle takes the state most of its area
// has (its n x n patches are congruent, so this is a count), ties going to the worse state
// (not seen, then unreachable, then seen) so that a half-seen triangle is never shown green.
// Drawing the patch sub-triangles instead would split mixed triangles exactly, but multiply the
// triangles drawn; the metrics in the report are per patch either way.
#include <string>
#include <string_view>
#include <vector>

#include "core/mesh.hpp"
#include "core/planner.hpp"
#include "render/render_scene.hpp"

namespace sightline::render {

enum class ColourBy {
  Coverage,  // seen / not seen / unreachable
  Count,     // heat colour of how many guards see the triangle (0 stays "not seen" red)
};

// "coverage" or "count"; anything else is ParameterError("--colour-by").
ColourBy parse_colour_by(std::string_view name);

// Per mesh triangle: the majority state of its patches (see above).
std::vector<CoverageState> triangle_states(const Mesh& mesh, const Plan& plan);

// Per mesh triangle: the mean number of guards seeing its patches, rounded to nearest.
std::vector<std::size_t> triangle_guard_counts(const Mesh& mesh, const Plan& plan);

// The first caption line: "<title>   (<view> view, <n> triangles)".
std::string caption_title(const Mesh& mesh, const std::string& title, const std::string& view);

// The scene for one picture of `plan` over `mesh` (which must outlive the scene). `title` is
// the first caption line (normally the mesh's file name); `view` is named in the caption.
RenderScene plan_scene(const Mesh& mesh, const Plan& plan, const std::string& title,
                       ColourBy colour_by, const std::string& view);

}  // namespace sightline::render
