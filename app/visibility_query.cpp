#include "app/visibility_query.hpp"

#include <cmath>

#include "core/camera/frustum.hpp"
#include "core/error.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"

namespace sightline::app {

void VisibilityFlags::add_to(CLI::App& sub) {
  sub.add_option("--from", from, "Viewpoint X,Y,Z in metres")->required();
  sensor.add_to(sub);
  camera.add_to(sub, false);
  auto* look = sub.add_option("--look-at", look_at, "With --fov/--camera: aim at X,Y,Z");
  auto* y = sub.add_option("--yaw", yaw, "With --fov/--camera: yaw, degrees from +x to +y");
  auto* p = sub.add_option("--pitch", pitch, "With --fov/--camera: pitch, degrees (-90 = down)");
  look->excludes(y);
  look->excludes(p);
  mesh_flags.add_to(sub);
}

VisibilityRequest visibility_request(const VisibilityFlags& f) {
  VisibilityRequest r;
  r.from = parse_vec3(f.from, "from");
  r.sensor = f.sensor.constraints();
  r.camera = f.camera.model(r.sensor);
  r.patch_size = f.sensor.patch_size;
  if (r.camera) {
    r.pose = Pose{r.from, {}};
    if (f.look_at) {
      const Vec3 d = parse_vec3(*f.look_at, "look_at") - r.from;
      if (!(d.norm() > 0.0)) throw ParameterError("look_at", "must differ from {from}");
      r.pose->view = orientation_towards(d);
    } else if (f.yaw && f.pitch) {
      if (!std::isfinite(*f.pitch) || std::abs(*f.pitch) > 90.0)
        throw ParameterError("pitch", "must be in [-90, 90] degrees");
      if (!std::isfinite(*f.yaw)) throw ParameterError("yaw", "must be finite");
      r.pose->view = {*f.yaw, *f.pitch};
    } else {
      throw ParameterError("fov", "needs {look_at} X,Y,Z or both {yaw} and {pitch}");
    }
  } else if (f.look_at || f.yaw || f.pitch) {
    throw ParameterError(f.look_at ? "look_at"
                         : f.yaw   ? "yaw"
                                   : "pitch",
                         "needs {fov} or {camera}");
  }
  return r;
}

VisibilityReport visibility_of(const Mesh& mesh, const VisibilityRequest& request) {
  VisibilityReport out;
  const RayCaster caster(mesh);
  std::string patch_warning;
  out.patches = request.patch_size ? make_patches(mesh, *request.patch_size)
                                   : make_patches_within_budget(mesh, 0.0, request.sensor.max_range,
                                                                patch_warning);
  if (!patch_warning.empty()) out.warnings.push_back(patch_warning);
  const VisibilityKernel kernel(caster, out.patches, request.sensor);
  if (request.pose) {
    kernel.visible_from(Frustum(*request.pose, *request.camera), out.seen, {}, &out.rays);
  } else {
    kernel.visible_from(request.from, out.seen, {}, &out.rays);
  }
  for (auto id : out.seen) out.seen_area += out.patches.patches[id].area;
  out.fraction = out.patches.total_area > 0 ? out.seen_area / out.patches.total_area : 0.0;
  return out;
}

}  // namespace sightline::app
