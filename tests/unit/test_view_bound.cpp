// The camera's lazy-scoring bound (core/camera/view_bound.hpp): never below what the
// orientation choice finds, whatever is occluded, and far below the omnidirectional area.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "core/camera/frustum.hpp"
#include "core/camera/orientation_choice.hpp"
#include "core/camera/view_bound.hpp"
#include "core/random.hpp"

using namespace sightline;

namespace {

// The weight best_orientation's choice holds in view; -1 when it finds none.
double chosen_weight(const CameraModel& cam, const Vec3& target, const std::vector<Vec3>& offsets,
                     const std::vector<double>& weights) {
  const auto o = best_orientation(cam, target, offsets, weights);
  if (!o) return -1.0;
  const Frustum view({Vec3::Zero(), *o}, cam);
  double w = 0.0;
  for (std::size_t i = 0; i < offsets.size(); ++i)
    if (view.contains_offset(offsets[i])) w += weights[i];
  return w;
}

}  // namespace

TEST_CASE("the camera bound is never below the chosen orientation's weight, occluded or not",
          "[camera][bound]") {
  Rng rng(21);
  for (int trial = 0; trial < 400; ++trial) {
    CameraModel cam;
    cam.fov_h_deg = 10 + 165 * rng.uniform();
    cam.fov_v_deg = 10 + 165 * rng.uniform();
    cam.pitch_min_deg = -90 + 60 * rng.uniform();
    cam.pitch_max_deg = cam.pitch_min_deg + (90 - cam.pitch_min_deg) * rng.uniform();
    if (trial % 4 == 0) cam.fixed_yaw_deg = -180 + 360 * rng.uniform();
    const Vec3 target(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
    std::vector<Vec3> offsets{target};
    std::vector<double> weights{rng.uniform()};
    for (int i = 0; i < 80; ++i) {
      offsets.emplace_back(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
      weights.push_back(rng.uniform());
    }
    INFO("trial " << trial << " fov " << cam.fov_h_deg << " x " << cam.fov_v_deg);
    const double bound = best_orientation_bound(cam, target, offsets, weights);
    const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
    CHECK(bound <= total);
    const double all = chosen_weight(cam, target, offsets, weights);
    if (all < 0.0) {
      CHECK(bound == 0.0);  // no orientation sees the target: nothing to bound
      continue;
    }
    CHECK(bound >= all);
    // Occlusion hides some points: the choice among the rest still stays under the bound of all.
    std::vector<Vec3> kept_offsets{target};
    std::vector<double> kept_weights{weights[0]};
    for (std::size_t i = 1; i < offsets.size(); ++i)
      if (rng.uniform() < 0.5) kept_offsets.push_back(offsets[i]), kept_weights.push_back(weights[i]);
    CHECK(bound >= chosen_weight(cam, target, kept_offsets, kept_weights));
  }
}

TEST_CASE("a narrow camera's bound is a small part of the area around it", "[camera][bound]") {
  // 4000 unit weights evenly over the sphere (a Fibonacci lattice): a 40 x 30 camera's bound
  // cone (half-diagonal 24.3 deg plus a refinement turn of about 6 deg) holds about
  // (1 - cos 30.5 deg) / 2 = 6.9% of them; the omnidirectional bound holds all.
  CameraModel cam;
  cam.fov_h_deg = 40;
  cam.fov_v_deg = 30;
  std::vector<Vec3> offsets;
  std::vector<double> weights;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    const double a = i * kPi * (3.0 - std::sqrt(5.0));
    offsets.emplace_back(r * std::cos(a), r * std::sin(a), z);
    weights.push_back(1.0);
  }
  const Vec3 target(1, 0, -0.2);
  const double bound = best_orientation_bound(cam, target, offsets, weights);
  CHECK(bound >= chosen_weight(cam, target, offsets, weights));
  CHECK(bound / n > 0.04);
  CHECK(bound / n < 0.09);
}
