#pragma once
// An audit of coverage, independent of the planner's patches and visibility kernel: area-uniform
// stratified surface samples (core/audit/surface_samples.hpp), each tested against the
// viewpoints with plain rays through the ray caster (range, incidence, the camera frustum when
// a viewpoint has an orientation, occlusion). Reports the covered and coverable fractions of
// the surface area with their binomial standard errors, a per-object table and the uncovered
// surface as clusters.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/audit/surface_samples.hpp"
#include "core/free_space/free_space.hpp"
#include "core/geometry/mesh.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/sensor.hpp"
#include "core/guards/view_demand.hpp"

namespace sightline {

// A viewpoint to audit; with an orientation it sees only inside its camera frustum.
// Yaw from +x towards +y, pitch from the horizontal (-90 = straight down), roll 0: the
// convention of core/camera/frame.hpp.
struct AuditViewpoint {
  Vec3 position = Vec3::Zero();
  bool oriented = false;
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
};

struct AuditOptions {
  SensorConstraints sensor;
  std::size_t samples = 100'000;
  std::uint64_t seed = 1;
  double fov_h_deg = 84.0;  // full frustum angles, used for oriented viewpoints only
  double fov_v_deg = 62.0;
  // Coverability: random lines of sight per uncovered sample, inside its sensor cone, looking
  // for a free point within range that sees it. 0 = skip (coverable is then not estimated).
  std::size_t coverability_draws = 32;
  std::size_t max_gaps = 20;  // largest clusters reported
  // Photogrammetry coverage (core/guards/view_demand.hpp): with K >= 2 every viewpoint seeing
  // a sample is counted (not just the first) and the samples meeting the rule are reported.
  MultiViewRule views;

  void validate() const;  // ParameterError naming the setting (points, fov, ...)
};

enum class SampleState : std::uint8_t { Covered, Uncovered, NotCoverable };

struct AuditObject {
  std::string name;
  double area = 0.0;            // m^2 (sample estimate: samples * area per sample)
  std::size_t samples = 0;
  double coverage = 0.0;        // fraction of this object's area
  double coverable = 0.0;
};

struct AuditGap {
  Vec3 centroid = Vec3::Zero();
  double area = 0.0;            // m^2, estimated from samples
  std::size_t samples = 0;
  double not_coverable = 0.0;   // fraction of the gap no free viewpoint was found for
  std::size_t nearest_viewpoint = 0;  // index into the viewpoints; SIZE_MAX when there are none
  double nearest_distance = kInf;
};

struct AuditResult {
  std::vector<SurfaceSample> points;  // the samples
  std::vector<SampleState> state;    // per sample
  std::size_t samples = 0;
  std::size_t viewpoints = 0;
  std::size_t viewpoints_inside_solid = 0;  // see nothing (they are inside a closed object)
  std::size_t rays = 0;
  double area_per_sample = 0.0;
  double coverage = 0.0;        // fraction of the surface area seen by some viewpoint
  double coverable = 0.0;       // fraction seen, or seeable from some found free viewpoint
  bool coverable_estimated = false;
  double standard_error = 0.0;  // binomial, sqrt(p(1-p)/N), on coverage
  double coverable_standard_error = 0.0;
  std::vector<AuditObject> objects;
  std::vector<AuditGap> gaps;   // largest first
  // With options.views K >= 2 (views_counted): per sample, the viewpoints seeing it; the
  // fraction of the area meeting the rule (K views and a pair within the angles) and its
  // binomial standard error; the area fractions seen by 0, 1, ..., 9, >= 10 viewpoints.
  bool views_counted = false;
  std::vector<std::uint32_t> view_count;
  std::vector<std::uint8_t> meets_views;
  double views_coverage = 0.0;
  double views_standard_error = 0.0;
  std::array<double, ViewCoverage::kBins> views_histogram{};
};

// How far an audit is: `done` of `total` samples tested in `stage` ("visibility": each sample
// against the viewpoints; "coverability": the uncovered samples' searches for a free viewpoint).
struct AuditProgress {
  const char* stage = "";
  std::size_t done = 0;
  std::size_t total = 0;
};
// Called from the audit's worker threads, one call at a time, with `done` increasing within a
// stage: at its start (0), about every 1% and at its end (total). Must not throw.
using AuditProgressCallback = std::function<void(const AuditProgress&)>;

// Binomial standard error of a fraction p estimated from n samples.
double binomial_standard_error(double p, std::size_t n);

// `space` (built on the same caster) tells which viewpoints are inside solids and where
// viewpoints may be for coverability (with a ReachableSpace, as `sightline audit` builds it,
// only where the robot can get to). Deterministic for a seed whatever the thread count.
// `progress` (optional) reports how far the two sample loops are.
AuditResult audit_coverage(const Mesh& mesh, const RayCaster& caster, const FreeSpace& space,
                           std::span<const AuditViewpoint> viewpoints, const AuditOptions& options,
                           const AuditProgressCallback& progress = {});

}  // namespace sightline
