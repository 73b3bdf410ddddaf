// The audit of the planner's own plan agrees with the planner's coverage figure within 1%, on the
// paper scenes and on real files (assimp-testmodels), with and without a camera.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/planner.hpp"
#include "io/mesh_loader.hpp"

using namespace sightline;
namespace fs = std::filesystem;

TEST_CASE("audit: of the planner's own plan agrees with the planner within 1%", "[audit][slow]") {
  const fs::path src = SIGHTLINE_SOURCE_DIR;
  struct Case {
    fs::path mesh;
    double range, incidence, margin;
  };
  const std::vector<Case> cases = {
      {src / "scenes/two_cubes.obj", 3.0, 45.0, 10.0},
      {src / "scenes/cubes_and_tetrahedra.obj", 3.0, 45.0, 10.0},
      {"/usr/share/assimp/models/OBJ/spider.obj", 1e9, 60.0, -1.0},
      {"/usr/share/assimp/models/PLY/cube.ply", 1e9, 60.0, -1.0},
  };
  for (const auto& c : cases) {
    if (!fs::exists(c.mesh)) continue;  // assimp-testmodels missing: the scenes still run
    INFO(c.mesh.string());
    const Mesh mesh = io::load_mesh(c.mesh).mesh;
    PlanOptions po;
    po.sensor.max_range = c.range >= 1e9 ? kInf : c.range;
    po.sensor.max_incidence_deg = c.incidence;
    po.free_space.margin = c.margin;
    po.route.connect = false;
    po.report.audit_samples = 50'000;  // the planner's own audit (camera plans: posed viewpoints)
    const Plan plan = plan_inspection(mesh, po);
    REQUIRE(plan.audit.samples == 50'000);
    CHECK(std::abs(plan.audit.coverage - plan.guards.fraction()) <= 0.01);
    if (c.mesh.filename() == "two_cubes.obj") {
      po.guards.camera = CameraModel{};  // 84 x 62
      const Plan posed = plan_inspection(mesh, po);
      CHECK(std::abs(posed.audit.coverage - posed.guards.fraction()) <= 0.01);
    }
  }
}
