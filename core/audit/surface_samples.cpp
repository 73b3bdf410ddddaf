#include "core/audit/surface_samples.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {
constexpr std::uint64_t kAuditSamplePurpose = 0xa0d17;
}

std::vector<SurfaceSample> sample_surface(const Mesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<double> cumulative(mesh.triangle_count() + 1, 0.0);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    cumulative[t + 1] = cumulative[t] + mesh.areas[t];
  const double total = cumulative.back();
  std::vector<SurfaceSample> out(count);
  parallel_for(
      count,
      [&](std::size_t i) {
        Rng rng = Rng::for_item(seed, kAuditSamplePurpose, i);
        const double s =
            (static_cast<double>(i) + rng.uniform()) / static_cast<double>(count) * total;
        std::size_t t = static_cast<std::size_t>(
            std::upper_bound(cumulative.begin(), cumulative.end(), s) - cumulative.begin());
        t = std::clamp<std::size_t>(t, 1, mesh.triangle_count()) - 1;
        // Uniform point in the triangle (square-root warp of two uniforms).
        const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
        const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
        out[i] = {(1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c, mesh.normals[t],
                  static_cast<std::uint32_t>(t)};
      },
      1024);
  return out;
}

}  // namespace sightline
