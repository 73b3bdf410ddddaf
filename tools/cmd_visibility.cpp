// `sightline visibility MESH --from X,Y,Z`: what one viewpoint sees; with --fov or --camera,
// what a camera there sees looking at --look-at X,Y,Z or along --yaw/--pitch.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/camera/frustum.hpp"
#include "core/error.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
#include "tools/camera_flags.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"
#include "tools/sensor_flags.hpp"

namespace sightline::cli {
namespace {

struct VisibilityOptions {
  std::string mesh;
  std::string from;
  bool json = false;
  MeshFlags mesh_flags;
  SensorFlags sensor;
  CameraFlags camera;
  std::optional<std::string> look_at;
  std::optional<double> yaw, pitch;
};

int run_visibility(const VisibilityOptions& opt) {
  const Vec3 from = parse_vec3(opt.from, "--from");
  SensorConstraints sensor = opt.sensor.constraints();
  const std::optional<CameraModel> camera = opt.camera.model(sensor);
  std::optional<Pose> pose;
  if (camera) {
    pose = Pose{from, {}};
    if (opt.look_at) {
      const Vec3 d = parse_vec3(*opt.look_at, "--look-at") - from;
      if (!(d.norm() > 0.0)) throw ParameterError("--look-at", "must differ from --from");
      pose->view = orientation_towards(d);
    } else if (opt.yaw && opt.pitch) {
      if (!std::isfinite(*opt.pitch) || std::abs(*opt.pitch) > 90.0)
        throw ParameterError("--pitch", "must be in [-90, 90] degrees");
      if (!std::isfinite(*opt.yaw)) throw ParameterError("--yaw", "must be finite");
      pose->view = {*opt.yaw, *opt.pitch};
    } else {
      throw ParameterError("--fov", "needs --look-at X,Y,Z or both --yaw and --pitch");
    }
  } else if (opt.look_at || opt.yaw || opt.pitch) {
    throw ParameterError(opt.look_at ? "--look-at" : opt.yaw ? "--yaw" : "--pitch",
                         "needs --fov or --camera");
  }
  const io::LoadedMesh loaded = io::load_mesh(opt.mesh, opt.mesh_flags.load_options());
  for (const auto& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
  const Mesh& mesh = loaded.mesh;
  const RayCaster caster(mesh);
  std::string patch_warning;
  const PatchSet patches = opt.sensor.patch_size
                               ? make_patches(mesh, *opt.sensor.patch_size)
                               : make_patches_within_budget(mesh, 0.0, sensor.max_range, patch_warning);
  if (!patch_warning.empty()) std::cerr << "warning: " << patch_warning << "\n";
  const VisibilityKernel kernel(caster, patches, sensor);
  std::vector<std::uint32_t> seen;
  std::size_t rays = 0;
  if (pose) {
    kernel.visible_from(Frustum(*pose, *camera), seen, {}, &rays);
  } else {
    kernel.visible_from(from, seen, {}, &rays);
  }
  double area = 0.0;
  for (auto id : seen) area += patches.patches[id].area;
  const double fraction = patches.total_area > 0 ? area / patches.total_area : 0.0;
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
  sub->add_option("--from", opt->from, "Viewpoint X,Y,Z in metres")->required();
  sub->add_flag("--json", opt->json, "Print JSON");
  opt->sensor.add_to(*sub);
  opt->camera.add_to(*sub, false);
  auto* look = sub->add_option("--look-at", opt->look_at, "With --fov/--camera: aim at X,Y,Z");
  auto* yaw = sub->add_option("--yaw", opt->yaw, "With --fov/--camera: yaw, degrees from +x to +y");
  auto* pitch =
      sub->add_option("--pitch", opt->pitch, "With --fov/--camera: pitch, degrees (-90 = down)");
  look->excludes(yaw);
  look->excludes(pitch);
  opt->mesh_flags.add_to(*sub);
  sub->callback([&runner, opt] { runner = [opt] { return run_visibility(*opt); }; });
}

}  // namespace sightline::cli
