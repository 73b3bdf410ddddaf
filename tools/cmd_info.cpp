// `sightline info MESH`: loads a mesh and reports what the planner will see (sizes, area, box,
// closedness, what cleaning changed, how long loading took).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/cli_util.hpp"
#include "core/geometry/ray_caster.hpp"
#include "io/mesh_loader.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

struct InfoOptions {
  std::string mesh;
  bool json = false;
  MeshFlags mesh_flags;
};

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

int run_info(const InfoOptions& opt) {
  const io::LoadOptions load = opt.mesh_flags.load_options();
  const io::LoadedMesh loaded = io::load_mesh(opt.mesh, load);
  for (const auto& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
  const Mesh& m = loaded.mesh;

  const auto bvh_start = std::chrono::steady_clock::now();
  { const RayCaster caster(m); }
  const std::optional<double> bvh_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - bvh_start).count();

  if (opt.json) {
    nlohmann::json j;
    j["file"] = opt.mesh;
    j["scale"] = load.scale;
    j["triangles"] = m.triangle_count();
    j["vertices"] = m.vertices.size();
    j["objects"] = m.object_names.size();
    j["object_names"] = m.object_names;
    j["surface_area"] = m.surface_area;
    j["bbox"] = {{"min", vec_json(m.bbox.min)}, {"max", vec_json(m.bbox.max)}};
    j["closed"] = m.closed;
    j["orientation_flipped"] = m.orientation_flipped;
    j["degenerate_dropped"] = m.degenerate_dropped;
    j["vertices_welded"] = m.vertices_welded;
    j["points_lines_dropped"] = loaded.points_lines_dropped;
    j["load_ms"] = loaded.load_ms;
    j["bvh_ms"] = bvh_ms ? nlohmann::json(*bvh_ms) : nlohmann::json(nullptr);
    j["warnings"] = loaded.warnings;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  const auto v3 = [](const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x(), v.y(), v.z());
    return std::string(buf);
  };
  std::cout << "file:                 " << opt.mesh << "\n"
            << "triangles:            " << m.triangle_count() << "\n"
            << "vertices:             " << m.vertices.size() << "\n"
            << "objects:              " << m.object_names.size() << "\n"
            << "surface_area:         " << m.surface_area << " m^2\n"
            << "bbox:                 " << v3(m.bbox.min) << " .. " << v3(m.bbox.max) << " m\n"
            << "closed:               " << (m.closed ? "yes" : "no")
            << (m.orientation_flipped ? " (flipped to face outwards)" : "") << "\n"
            << "degenerate_dropped:   " << m.degenerate_dropped << "\n"
            << "vertices_welded:      " << m.vertices_welded << "\n"
            << "points_lines_dropped: " << loaded.points_lines_dropped << "\n"
            << "load_ms:              " << loaded.load_ms << "\n"
            << "bvh_ms:               " << (bvh_ms ? std::to_string(*bvh_ms) : "n/a") << "\n";
  return kExitOk;
}

}  // namespace

void register_info(CLI::App& app, CommandRunner& runner) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Load a mesh and print its statistics");
  sub->add_option("mesh", opt->mesh, "Mesh file (any format assimp reads)")->required();
  sub->add_flag("--json", opt->json, "Print JSON instead of text");
  opt->mesh_flags.add_to(*sub);
  sub->callback([&runner, opt] { runner = [opt] { return run_info(*opt); }; });
}

}  // namespace sightline::cli
