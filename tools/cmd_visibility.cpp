// `sightline visibility MESH --from X,Y,Z`: what one viewpoint sees; with --fov or --camera,
// what a camera there sees looking at --look-at X,Y,Z or along --yaw/--pitch.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/visibility_query.hpp"
#include "core/camera/frame.hpp"
#include "io/mesh_loader.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

struct VisibilityOptions {
  std::string mesh;
  bool json = false;
  VisibilityFlags flags;
};

int run_visibility(const VisibilityOptions& opt) {
  const VisibilityRequest request = visibility_request(opt.flags);
  const io::LoadedMesh loaded = io::load_mesh(opt.mesh, opt.flags.mesh_flags.load_options());
  for (const auto& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
  const VisibilityReport r = visibility_of(loaded.mesh, request);
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  const Vec3& from = request.from;
  const auto& pose = request.pose;
  const auto& camera = request.camera;
  const PatchSet& patches = r.patches;
  const auto& seen = r.seen;
  const double area = r.seen_area, fraction = r.fraction;
  const std::size_t rays = r.rays;
  if (opt.json) {
    nlohmann::ordered_json j;
    j["from"] = {from.x(), from.y(), from.z()};
    if (pose) {
      const Vec3 f = camera_frame(pose->view).forward;
      j["yaw_deg"] = pose->view.yaw_deg;
      j["pitch_deg"] = pose->view.pitch_deg;
      j["direction"] = {f.x(), f.y(), f.z()};
      j["fov_h_deg"] = camera->fov_h_deg;
      j["fov_v_deg"] = camera->fov_v_deg;
    }
    j["seen_area"] = area;
    j["total_area"] = patches.total_area;
    j["fraction"] = fraction;
    j["patches_seen"] = seen.size();
    j["patches"] = patches.count();
    j["patch_size"] = patches.patch_size;
    j["rays"] = rays;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "seen_area:    " << area << " m^2\n"
              << "total_area:   " << patches.total_area << " m^2\n"
              << "fraction:     " << fraction << "\n"
              << "patches_seen: " << seen.size() << " of " << patches.count() << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_visibility(CLI::App& app, CommandRunner& runner) {
  auto opt = std::make_shared<VisibilityOptions>();
  CLI::App* sub = app.add_subcommand("visibility", "What one viewpoint sees of a mesh");
  sub->add_option("mesh", opt->mesh, "Mesh file")->required();
  sub->add_flag("--json", opt->json, "Print JSON");
  opt->flags.add_to(*sub);
  sub->callback([&runner, opt] { runner = [opt] { return run_visibility(*opt); }; });
}

}  // namespace sightline::cli
