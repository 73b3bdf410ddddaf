// `sightline info MESH`: loads a mesh and reports what the planner will see (sizes, area, the
// file's up axis and units, the box in the plan frame, closedness, what cleaning changed, how
// long loading took).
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

// What the file's header declares against what was loaded (io/face_account.hpp); null counts
// where the format states none.
nlohmann::json declared_json(const io::FaceAccount& a) {
  const auto opt = [](const std::optional<std::uint64_t>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"source", a.source.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.source)},
          {"faces", opt(a.declared_faces)},
          {"strips", opt(a.declared_strips)},
          {"triangles", opt(a.declared_triangles)},
          {"triangle_rule", a.triangle_rule},
          {"vertices", opt(a.declared_vertices)},
          {"loaded_triangles", a.loaded_triangles},
          {"file_vertices", a.file_vertices},
          {"used_vertices", a.used_vertices}};
}

// One line for the text output: "PLY header: 12 faces, 20 triangles (rule); 20 loaded".
std::string declared_text(const io::FaceAccount& a) {
  std::string s = a.source.empty() ? "no counts stated" : a.source + ":";
  if (a.declared_faces) s += " " + std::to_string(*a.declared_faces) + " faces";
  if (a.declared_strips) s += " " + std::to_string(*a.declared_strips) + " strip rows";
  if (a.declared_triangles) {
    s += ", " + std::to_string(*a.declared_triangles) + " triangles (" + a.triangle_rule + ")";
  } else if (!a.triangle_rule.empty()) {
    s += " (" + a.triangle_rule + ")";
  }
  s += "; " + std::to_string(a.loaded_triangles) + " loaded, using " +
       std::to_string(a.used_vertices) + " of " + std::to_string(a.file_vertices) + " vertices";
  return s;
}

int run_info(const InfoOptions& opt) {
  const io::LoadedMesh loaded = io::load_mesh(opt.mesh, opt.mesh_flags.load_options());
  for (const auto& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
  const Mesh& m = loaded.mesh;

  const auto bvh_start = std::chrono::steady_clock::now();
  { const RayCaster caster(m); }
  const std::optional<double> bvh_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - bvh_start).count();

  if (opt.json) {
    nlohmann::json j;
    j["file"] = opt.mesh;
    j["scale"] = loaded.scale;
    j["scale_source"] = loaded.scale_source;
    j["up"] = to_string(loaded.up);
    j["up_source"] = loaded.up_source;
    const Mat3& r = loaded.to_plan_frame;
    j["to_plan_frame"] = {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1),
                          r(1, 2), r(2, 0), r(2, 1), r(2, 2)};
    j["triangles"] = m.triangle_count();
    j["vertices"] = m.vertices.size();
    j["objects"] = m.object_names.size();
    j["object_names"] = m.object_names;
    j["surface_area"] = m.surface_area;
    // In the plan frame (z up): the height is bbox.max.z - bbox.min.z.
    j["bbox"] = {{"min", vec_json(m.bbox.min)}, {"max", vec_json(m.bbox.max)}};
    j["height"] = m.bbox.extent().z();
    j["closed"] = m.closed;
    j["orientation_flipped"] = m.orientation_flipped;
    j["degenerate_dropped"] = m.degenerate_dropped;
    j["vertices_welded"] = m.vertices_welded;
    j["points_lines_dropped"] = loaded.points_lines_dropped;
    j["load_ms"] = loaded.load_ms;
    j["bvh_ms"] = bvh_ms ? nlohmann::json(*bvh_ms) : nlohmann::json(nullptr);
    j["warnings"] = loaded.warnings;
    j["declared"] = declared_json(loaded.faces);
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
            << "up:                   " << to_string(loaded.up) << " (" << loaded.up_source
            << "), turned to +z\n"
            << "scale:                " << loaded.scale << " m per file unit ("
            << loaded.scale_source << ")\n"
            << "bbox:                 " << v3(m.bbox.min) << " .. " << v3(m.bbox.max) << " m\n"
            << "height:               " << m.bbox.extent().z() << " m\n"
            << "closed:               " << (m.closed ? "yes" : "no")
            << (m.orientation_flipped ? " (flipped to face outwards)" : "") << "\n"
            << "degenerate_dropped:   " << m.degenerate_dropped << "\n"
            << "vertices_welded:      " << m.vertices_welded << "\n"
            << "points_lines_dropped: " << loaded.points_lines_dropped << "\n"
            << "declared:             " << declared_text(loaded.faces) << "\n"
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
