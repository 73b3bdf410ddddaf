#pragma once
// The planar job's pictures: the floor plan from above (render/planar_walls.hpp), walls
// coloured by coverage, the path with its start marker and the guards numbered in tour order.
#include <filesystem>
#include <string>

#include "core/planar/planner.hpp"
#include "core/planar/scene.hpp"
#include "core/planner.hpp"

namespace sightline::app {

struct PlanarViewText {
  std::string file;       // input file as the user gave it
  bool exterior = false;
  double max_incidence_deg = 90.0;
  double max_range = 0.0;  // +infinity: no limit
};

// Writes outdir/view_top.png and the same bytes as outdir/view_iso.png (1600 x 1200). `lifted`
// is the plan at z = 0 (io::lift_planar_plan). Throws render::RenderError when drawing fails,
// InputError when a file cannot be written.
void write_planar_views(const std::filesystem::path& outdir, const PlanarScene& scene,
                        const PlanarPlan& plan, const Plan& lifted, const PlanarViewText& text);

}  // namespace sightline::app
