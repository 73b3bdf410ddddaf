#pragma once
// A plan as a picture: translates the planner's result (per-patch coverage, guards, tour, path)
// into a RenderScene with coverage colours, caption and legend. The glue between core/ and the
// renderer, so `sightline plan` and `sightline render` draw a plan through the same code and
// the same plan gives the same bytes.
//
// Colouring follows the patches, the units coverage is measured in: every patch gets its state's
// colour (or its guard count's heat colour). A triangle whose patches all share one colour is
// drawn as itself (so is each member of a shared patch, whole, in its patch's colour); a
// triangle whose patches differ is drawn as its patch pieces, so
// a hole in a large CAD face shows where it is instead of being averaged away. Above a budget of
// drawn triangles, further mixed triangles take the colour of the state most of their area has
// (ties to the worse state), which keeps huge patch sets drawable.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/planner.hpp"
#include "render/render_scene.hpp"

namespace sightline::render {

enum class ColourBy {
  Coverage,  // seen / not seen / unreachable
  Count,     // heat colour of how many guards see the triangle (0 stays "not seen" red)
};

// "coverage" or "count"; anything else is ParameterError("colour_by").
ColourBy parse_colour_by(std::string_view name);

// Per mesh triangle: the state most of its area has, ties to the worse (the fallback above).
std::vector<CoverageState> triangle_states(const Mesh& mesh, const Plan& plan);

// Per mesh triangle: the mean number of guards seeing its patches, rounded to nearest.
std::vector<std::size_t> triangle_guard_counts(const Mesh& mesh, const Plan& plan);

// The first caption line: "<title>   (<view> view, <n> triangles)".
std::string caption_title(const Mesh& mesh, const std::string& title, const std::string& view);

// Camera guards draw full frusta up to this many guards; beyond, each draws a short view ray
// (kViewRayFraction of the frustum's depth) along its optical axis, so dozens of guards do not
// bury the model under wireframes.
inline constexpr std::size_t kMaxFrustaDrawn = 12;
inline constexpr double kViewRayFraction = 0.6;

// One picture of `plan` over `mesh` (which must outlive it): the scene to render and the surface
// it draws, which it owns (hence neither copyable nor movable: scene.mesh points into it).
// `title` is the first caption line (normally the mesh's file name); `view` is named in it.
class PlanPicture {
 public:
  PlanPicture(const Mesh& mesh, const Plan& plan, const std::string& title, ColourBy colour_by,
              const std::string& view, std::size_t max_drawn_triangles = 4'000'000);
  PlanPicture(const PlanPicture&) = delete;
  PlanPicture& operator=(const PlanPicture&) = delete;

  RenderScene scene;
  std::size_t split_triangles = 0;  // mesh triangles drawn as their patches
  // Per drawn triangle (scene.mesh's order): the patch it shows, i.e. its piece's patch when
  // split, else the first patch covering it (a whole triangle's patches share its colour), or
  // kNoPatch for a triangle no patch covers.
  static constexpr std::uint32_t kNoPatch = 0xFFFFFFFFu;
  std::vector<std::uint32_t> triangle_patch;

 private:
  Mesh surface_;
};

}  // namespace sightline::render
