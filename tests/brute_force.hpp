#pragma once
// Independent coverage check for tests: dense random points on the surface, each tested
// against every guard with plain range / incidence arithmetic and one occlusion ray. It shares
// nothing with the visibility kernel but the ray caster. With a camera, each guard also needs
// the point inside its view rectangle, tested with the frame's formula directly.
#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"
#include "core/geometry/mesh.hpp"
#include "core/random.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline::test {

inline double brute_force_coverage(const Mesh& mesh, const RayCaster& rc,
                                   const std::vector<Vec3>& guards, const SensorConstraints& s,
                                   int samples = 20000, std::uint64_t seed = 99,
                                   const CameraModel* camera = nullptr,
                                   const std::vector<Orientation>* views = nullptr) {
  std::vector<double> cdf(mesh.triangle_count());
  double acc = 0.0;
  for (std::size_t t = 0; t < cdf.size(); ++t) cdf[t] = (acc += mesh.areas[t]);
  Rng rng(seed);
  const double cos_lim = std::cos(deg_to_rad(s.max_incidence_deg));
  const double eps = 1e-4 * mesh.bbox.diagonal();
  int seen = 0;
  std::vector<CameraFrame> frames;
  if (camera) {
    for (const auto& v : *views) frames.push_back(camera_frame(v));
  }
  const double th = camera ? std::tan(deg_to_rad(camera->fov_h_deg) / 2) : 0.0;
  const double tv = camera ? std::tan(deg_to_rad(camera->fov_v_deg) / 2) : 0.0;
  for (int i = 0; i < samples; ++i) {
    const double u = rng.uniform() * acc;
    const std::size_t t = std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin();
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 p = mesh.corner(t, 0) + a * (mesh.corner(t, 1) - mesh.corner(t, 0)) +
                   b * (mesh.corner(t, 2) - mesh.corner(t, 0));
    const Vec3& n = mesh.normals[t];
    for (std::size_t gi = 0; gi < guards.size(); ++gi) {
      const Vec3& g = guards[gi];
      const Vec3 d = g - p;
      if (camera) {
        const Vec3 q = p - g;  // from the camera to the point
        const double depth = q.dot(frames[gi].forward);
        if (!(depth > 0) || std::abs(q.dot(frames[gi].right)) > th * depth ||
            std::abs(q.dot(frames[gi].up)) > tv * depth)
          continue;
      }
      const double dist = d.norm();
      if (dist > s.max_range || dist < s.min_range) continue;
      double c = n.dot(d) / dist;
      if (s.two_sided) c = std::abs(c);
      if (!(c > 0) || c < cos_lim - 1e-12) continue;
      const double side = n.dot(d) >= 0 ? 1.0 : -1.0;
      if (rc.occluded(p + side * eps * n, g)) continue;
      ++seen;
      break;
    }
  }
  return static_cast<double>(seen) / samples;
}

}  // namespace sightline::test
