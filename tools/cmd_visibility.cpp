// `sightline visibility MESH --from X,Y,Z`: what one viewpoint sees.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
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
};

int run_visibility(const VisibilityOptions& opt) {
  const Vec3 from = parse_vec3(opt.from, "--from");
  const SensorConstraints sensor = opt.sensor.constraints();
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
  kernel.visible_from(from, seen, {}, &rays);
  double area = 0.0;
  for (auto id : seen) area += patches.patches[id].area;
  const double fraction = patches.total_area > 0 ? area / patches.total_area : 0.0;
  if (opt.json) {
    nlohmann::ordered_json j;
    j["from"] = {from.x(), from.y(), from.z()};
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
  opt->mesh_flags.add_to(*sub);
  sub->callback([&runner, opt] { runner = [opt] { return run_visibility(*opt); }; });
}

}  // namespace sightline::cli
