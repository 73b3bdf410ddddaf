#include "core/audit/coverage_audit.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numeric>
#include <unordered_map>

#include "core/camera/frustum.hpp"
#include "core/error.hpp"
#include "core/guards/view_region.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

constexpr std::uint64_t kCoverabilityPurpose = 0xc0ab1e;

// One stage's progress from parallel workers: each finished range adds its items; a call is
// made when the count passes the next 1% step, under a lock so calls never overlap and `done`
// only grows.
class StageProgress {
 public:
  StageProgress(const AuditProgressCallback& callback, const char* stage, std::size_t total)
      : callback_(callback),
        stage_(stage),
        total_(total),
        step_(std::max<std::size_t>(1, total / 100)) {
    report(0);
  }
  void add(std::size_t items) {
    if (!callback_) return;
    const std::size_t before = done_.fetch_add(items);
    if ((before + items) / step_ != before / step_) report(before + items);
  }
  void finish() { report(total_); }

 private:
  void report(std::size_t done) {
    if (!callback_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (done < reported_ || (done == reported_ && reported_any_)) return;
    reported_ = done, reported_any_ = true;
    callback_({stage_, done, total_});
  }
  const AuditProgressCallback& callback_;
  const char* stage_;
  std::size_t total_, step_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::size_t reported_ = 0;
  bool reported_any_ = false;
};

// Calls body(i) for every i in [0, n) in parallel, counting finished items in `progress`.
template <class Body>
void parallel_for_counted(std::size_t n, std::size_t grain, StageProgress& progress, Body&& body) {
  parallel_for_ranges(n, grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) body(i);
    progress.add(e - b);
  });
  progress.finish();
}

// An oriented viewpoint's camera frustum (core/camera), from the audit's full FOV angles.
Frustum frustum_of(const AuditViewpoint& v, const AuditOptions& o) {
  return Frustum(Pose{v.position, {v.yaw_deg, v.pitch_deg}}, std::tan(deg_to_rad(o.fov_h_deg / 2)),
                 std::tan(deg_to_rad(o.fov_v_deg / 2)));
}

struct GapClusters {
  std::vector<std::uint32_t> parent;
  explicit GapClusters(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Clusters of uncovered samples: samples closer than `link` are joined (grid hashing).
std::vector<AuditGap> cluster_gaps(const AuditResult& r, std::span<const AuditViewpoint> views,
                                   double link, std::size_t max_gaps) {
  std::vector<std::uint32_t> open;
  for (std::size_t i = 0; i < r.state.size(); ++i)
    if (r.state[i] != SampleState::Covered) open.push_back(static_cast<std::uint32_t>(i));
  if (open.empty()) return {};
  auto cell_of = [&](const Vec3& p) {
    return Eigen::Vector3i((p / link).array().floor().cast<int>());
  };
  auto key = [](const Eigen::Vector3i& c) {
    return hash_combine(hash_combine(static_cast<std::uint64_t>(c.x()), static_cast<std::uint64_t>(c.y())),
                        static_cast<std::uint64_t>(c.z()));
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::uint32_t k = 0; k < open.size(); ++k) grid[key(cell_of(r.points[open[k]].position))].push_back(k);
  GapClusters sets(open.size());
  const double link2 = link * link;
  for (std::uint32_t k = 0; k < open.size(); ++k) {
    const Vec3& p = r.points[open[k]].position;
    const Eigen::Vector3i c = cell_of(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (auto m : it->second)
            if (m < k && (r.points[open[m]].position - p).squaredNorm() <= link2) sets.unite(k, m);
        }
  }
  std::unordered_map<std::uint32_t, std::size_t> index;
  std::vector<AuditGap> gaps;
  for (std::uint32_t k = 0; k < open.size(); ++k) {
    const std::uint32_t root = sets.find(k);
    auto [it, added] = index.try_emplace(root, gaps.size());
    if (added) gaps.emplace_back();
    AuditGap& g = gaps[it->second];
    g.centroid += r.points[open[k]].position;
    ++g.samples;
    if (r.state[open[k]] == SampleState::NotCoverable) g.not_coverable += 1.0;
  }
  for (auto& g : gaps) {
    g.centroid /= static_cast<double>(g.samples);
    g.not_coverable /= static_cast<double>(g.samples);
    g.area = static_cast<double>(g.samples) * r.area_per_sample;
  }
  std::stable_sort(gaps.begin(), gaps.end(),
                   [](const AuditGap& a, const AuditGap& b) { return a.samples > b.samples; });
  if (gaps.size() > max_gaps) gaps.resize(max_gaps);
  for (auto& g : gaps) {
    g.nearest_viewpoint = SIZE_MAX;
    for (std::size_t v = 0; v < views.size(); ++v) {
      const double d = (views[v].position - g.centroid).norm();
      if (d < g.nearest_distance) g.nearest_distance = d, g.nearest_viewpoint = v;
    }
  }
  return gaps;
}

}  // namespace

void AuditOptions::validate() const {
  sensor.validate();
  if (samples == 0) throw ParameterError("points", "must be at least 1");
  if (!(fov_h_deg > 0 && fov_h_deg < 180) || !(fov_v_deg > 0 && fov_v_deg < 180))
    throw ParameterError("fov", "full angles must be in (0, 180) degrees");
  views.validate();
}

double binomial_standard_error(double p, std::size_t n) {
  return n ? std::sqrt(std::max(0.0, p * (1 - p)) / static_cast<double>(n)) : 0.0;
}

AuditResult audit_coverage(const Mesh& mesh, const RayCaster& caster, const FreeSpace& space,
                           std::span<const AuditViewpoint> viewpoints, const AuditOptions& options,
                           const AuditProgressCallback& progress) {
  options.validate();
  AuditResult r;
  r.points = sample_surface(mesh, options.samples, options.seed);
  const std::size_t n = r.points.size();
  r.samples = n;
  r.viewpoints = viewpoints.size();
  r.area_per_sample = mesh.surface_area / static_cast<double>(n);
  r.state.assign(n, SampleState::Uncovered);

  // A viewpoint inside a closed solid sees nothing (no sensor can be there).
  std::vector<AuditViewpoint> views;
  std::vector<Frustum> frusta;
  for (const auto& v : viewpoints) {
    if (space.inside_solid(v.position)) {
      ++r.viewpoints_inside_solid;
      continue;
    }
    views.push_back(v);
    frusta.push_back(frustum_of(v, options));
  }
  const SensorConstraints& s = options.sensor;
  const double max2 = s.max_range * s.max_range, min2 = s.min_range * s.min_range;
  const double cos_lim = s.cos_max_incidence(), cos2 = cos_lim * cos_lim;
  const double eps = caster.surface_epsilon();
  std::atomic<std::size_t> rays{0};
  const bool count_views = options.views.multiview();
  MultiViewRule rule = options.views;
  rule.prepare();
  if (count_views) {
    r.views_counted = true;
    r.view_count.assign(n, 0);
    r.meets_views.assign(n, 0);
  }
  StageProgress tested(progress, "visibility", n);
  parallel_for_counted(n, 256, tested, [&](std::size_t i) {
    const SurfaceSample& q = r.points[i];
    std::size_t cast = 0;
    thread_local std::vector<Vec3> dirs;
    dirs.clear();
    for (std::size_t v = 0; v < views.size(); ++v) {
      const Vec3 d = views[v].position - q.position;
      const double d2 = d.squaredNorm();
      if (d2 > max2 || d2 < min2) continue;
      double c = q.normal.dot(d);
      if (s.two_sided) c = std::abs(c);
      if (!(c > 0) || c * c < cos2 * d2) continue;
      if (views[v].oriented && !frusta[v].contains_offset(-d)) continue;
      const Vec3 from = q.position + (q.normal.dot(d) >= 0 ? eps : -eps) * q.normal;
      ++cast;
      if (!caster.occluded(from, views[v].position)) {
        r.state[i] = SampleState::Covered;
        if (!count_views) break;
        dirs.push_back(d / std::sqrt(d2));
      }
    }
    if (count_views) {
      r.view_count[i] = static_cast<std::uint32_t>(dirs.size());
      r.meets_views[i] = meets_rule(rule, dirs);
    }
    rays += cast;
  });
  r.rays = rays;

  // Coverability of the uncovered samples: a free point within range and cone with a clear line.
  if (options.coverability_draws > 0) {
    r.coverable_estimated = true;
    const Aabb& box = space.workspace();
    StageProgress searched(progress, "coverability", n);
    parallel_for_counted(n, 64, searched, [&](std::size_t i) {
      if (r.state[i] == SampleState::Covered) return;
      const SurfaceSample& q = r.points[i];
      const Patch at{q.position, q.normal, 0.0, q.triangle, 0};
      const ViewRegion region = view_region(at, s, box.diagonal());
      Rng rng = Rng::for_item(options.seed, kCoverabilityPurpose, i);
      for (std::size_t k = 0; k < options.coverability_draws; ++k) {
        const Vec3 d = sample_view_direction(region, rng);
        const Vec3 origin = q.position + (d.dot(q.normal) >= 0 ? eps : -eps) * q.normal;
        if (!box.contains(origin)) continue;
        double t_end = std::min(region.r_max, exit_distance(box, origin, d));
        const Hit hit = caster.first_hit({origin, d, 0.0, t_end});
        if (hit.hit()) t_end = std::min(t_end, hit.distance - space.clearance() - eps);
        const double t_start = std::max(region.r_min, space.clearance() + eps);
        if (!(t_end > t_start)) continue;
        const Vec3 c = origin + sample_volume_radius(t_start, t_end, rng) * d;
        if (space.is_free(c)) return;  // coverable (uncovered)
      }
      r.state[i] = SampleState::NotCoverable;
    });
  }

  std::size_t covered = 0, coverable = 0;
  std::vector<AuditObject> objects(mesh.object_names.size());
  for (std::size_t o = 0; o < objects.size(); ++o) objects[o].name = mesh.object_names[o];
  for (std::size_t i = 0; i < n; ++i) {
    const bool seen = r.state[i] == SampleState::Covered;
    const bool can = r.state[i] != SampleState::NotCoverable;
    covered += seen, coverable += can;
    const std::uint32_t o = mesh.object_ids.empty() ? 0 : mesh.object_ids[r.points[i].triangle];
    if (o >= objects.size()) objects.resize(o + 1);
    ++objects[o].samples;
    objects[o].coverage += seen;
    objects[o].coverable += can;
  }
  for (auto& o : objects) {
    o.area = static_cast<double>(o.samples) * r.area_per_sample;
    if (o.samples) o.coverage /= static_cast<double>(o.samples), o.coverable /= static_cast<double>(o.samples);
  }
  r.objects = std::move(objects);
  r.coverage = static_cast<double>(covered) / static_cast<double>(n);
  r.coverable = static_cast<double>(coverable) / static_cast<double>(n);
  r.standard_error = binomial_standard_error(r.coverage, n);
  r.coverable_standard_error = binomial_standard_error(r.coverable, n);
  if (count_views) {
    std::size_t met = 0;
    for (std::size_t i = 0; i < n; ++i) {
      met += r.meets_views[i];
      r.views_histogram[std::min<std::size_t>(r.view_count[i], ViewCoverage::kBins - 1)] += 1.0;
    }
    for (double& h : r.views_histogram) h /= static_cast<double>(n);
    r.views_coverage = static_cast<double>(met) / static_cast<double>(n);
    r.views_standard_error = binomial_standard_error(r.views_coverage, n);
  }
  // Uncovered samples within three mean spacings are one gap: a uniform sample has no neighbour
  // that close with probability about exp(-9 pi), so one connected uncovered region is one gap.
  const double link = 3.0 * std::sqrt(r.area_per_sample);
  r.gaps = cluster_gaps(r, viewpoints, link, options.max_gaps);
  return r;
}

}  // namespace sightline
