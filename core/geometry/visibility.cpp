#include "core/geometry/visibility.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace sightline {

VisibilityKernel::VisibilityKernel(const RayCaster& caster, const PatchSet& patches,
                                   const SensorConstraints& constraints)
    : caster_(caster),
      patches_(patches),
      constraints_((constraints.validate(), constraints)),
      fine_(patches, 0, patches.count(), kFine, constraints, caster.surface_epsilon()),
      coarse_(patches, 0, patches.count(), kCoarse, constraints, caster.surface_epsilon()) {
  max_range2_ = static_cast<float>(constraints_.max_range * constraints_.max_range);
  min_range2_ = static_cast<float>(constraints_.min_range * constraints_.min_range);
  const double cos_limit = constraints_.cos_max_incidence();
  cos_limit2_ = static_cast<float>(cos_limit * cos_limit);
  origin_ = caster.origin_offset();
  const std::size_t n = patches.count();
  for (auto* a : {&cx_, &cy_, &cz_, &nx_, &ny_, &nz_}) a->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Patch& p = patches.patches[i];
    const Vec3 c = p.centre - origin_;
    cx_[i] = static_cast<float>(c.x()), cy_[i] = static_cast<float>(c.y());
    cz_[i] = static_cast<float>(c.z());
    nx_[i] = static_cast<float>(p.normal.x()), ny_[i] = static_cast<float>(p.normal.y());
    nz_[i] = static_cast<float>(p.normal.z());
  }
  front_.resize(n);
  back_.resize(n);
  const double eps = caster.surface_epsilon();
  for (std::size_t i = 0; i < n; ++i) {
    const Patch& p = patches.patches[i];
    front_[i] = (p.centre + eps * p.normal - origin_).cast<float>();
    back_[i] = (p.centre - eps * p.normal - origin_).cast<float>();
  }
}

VisibilityKernel::~VisibilityKernel() = default;

inline bool VisibilityKernel::passes(std::size_t id, float vx, float vy, float vz) const {
  const float dx = vx - cx_[id], dy = vy - cy_[id], dz = vz - cz_[id];
  const float d2 = dx * dx + dy * dy + dz * dz;
  float c = nx_[id] * dx + ny_[id] * dy + nz_[id] * dz;
  if (constraints_.two_sided) c = std::abs(c);
  // c / |d| >= cos(limit) without the square root; c > 0 rejects grazing and back views.
  return (d2 <= max_range2_) & (d2 >= min_range2_) & (c > 0.0f) & (c * c >= cos_limit2_ * d2);
}

bool VisibilityKernel::within_constraints(std::uint32_t id, const Vec3& v) const {
  const Vec3 r = v - origin_;
  return passes(id, static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z()));
}

inline bool VisibilityKernel::front_side(std::size_t id, float vx, float vy, float vz) const {
  return nx_[id] * (vx - cx_[id]) + ny_[id] * (vy - cy_[id]) + nz_[id] * (vz - cz_[id]) >= 0.0f;
}

Vec3 VisibilityKernel::sight_origin(std::uint32_t id, const Vec3& v) const {
  const Vec3f r = (v - origin_).cast<float>();
  return (front_side(id, r.x(), r.y(), r.z()) ? front_[id] : back_[id]).cast<double>() + origin_;
}

Segment VisibilityKernel::sight_line(std::uint32_t id, const Vec3& v) const {
  return {sight_origin(id, v), v};
}

void VisibilityKernel::cast(const Vec3& v, std::span<const std::uint32_t> ids,
                            std::span<std::uint8_t> blocked) const {
  thread_local std::vector<Vec3f> origins;
  origins.resize(ids.size());
  const Vec3 r = v - origin_;
  const float vx = static_cast<float>(r.x()), vy = static_cast<float>(r.y()),
              vz = static_cast<float>(r.z());
  // The side from the float copies (as the cull's test): no pass over the double patches.
  for (std::size_t i = 0; i < ids.size(); ++i)
    origins[i] = front_side(ids[i], vx, vy, vz) ? front_[ids[i]] : back_[ids[i]];
  caster_.occluded_to_local(r, origins, blocked);
}

void VisibilityKernel::cull(const Vec3& v, const PatchMask* skip,
                            std::vector<std::uint32_t>& out) const {
  const Vec3 r = v - origin_;
  const float vx = static_cast<float>(r.x()), vy = static_cast<float>(r.y()),
              vz = static_cast<float>(r.z());
  const std::size_t n = patches_.count();
  // Compacted into a per-thread buffer of every id, then copied out once: growing `out` run
  // by run cost a zero fill per run and a reallocation and copy per doubling, as much as the
  // tests themselves on a million patches.
  thread_local std::vector<std::uint32_t> scratch;
  if (scratch.size() < n) scratch.resize(n);
  std::uint32_t* ids = scratch.data();
  std::size_t pos = 0;
  std::uint8_t ok[kFine];
  // Appends the passing, unskipped ids of [b, b + m); exact per-patch tests unless `all`.
  auto emit = [&](std::size_t b, std::size_t m, bool all) {
    if (all && !skip) {
      for (std::size_t i = 0; i < m; ++i) ids[pos + i] = static_cast<std::uint32_t>(b + i);
      pos += m;
      return;
    }
    if (all) {
      for (std::size_t i = 0; i < m; ++i) ok[i] = 1;
    } else {
      for (std::size_t i = 0; i < m; ++i) ok[i] = passes(b + i, vx, vy, vz);
    }
    if (skip) {
      const std::uint8_t* masked = skip->bits().data() + b;
      for (std::size_t i = 0; i < m; ++i) ok[i] &= !masked[i];
    }
    // Branch-free compaction; ids has room for every id, so the writes past the last kept
    // one stay inside it (each run writes at most m slots from pos, and pos <= b).
    for (std::size_t i = 0; i < m; ++i) {
      ids[pos] = static_cast<std::uint32_t>(b + i);
      pos += ok[i];
    }
  };
  for (std::size_t c = 0; c < coarse_.size(); ++c) {
    const BoundVerdict coarse = coarse_.classify(c, v);
    if (coarse == BoundVerdict::None) continue;
    const std::size_t end = std::min(n, (c + 1) * kCoarse);
    for (std::size_t b = c * kCoarse; b < end; b += kFine) {
      if (skip && skip->run_full(b / kFine)) continue;
      const BoundVerdict fine =
          coarse == BoundVerdict::All ? BoundVerdict::All : fine_.classify(b / kFine, v);
      if (fine != BoundVerdict::None) emit(b, std::min(kFine, end - b), fine == BoundVerdict::All);
    }
  }
  out.insert(out.end(), ids, ids + pos);
}

void VisibilityKernel::visible_from(const Vec3& v, std::vector<std::uint32_t>& seen,
                                    const PatchMask* skip, std::size_t* rays) const {
  thread_local std::vector<std::uint32_t> candidates;
  thread_local std::vector<std::uint8_t> blocked;
  candidates.clear();
  cull(v, skip, candidates);
  blocked.resize(candidates.size());
  cast(v, candidates, blocked);
  seen.clear();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!blocked[i]) seen.push_back(candidates[i]);
  }
  if (rays) *rays += candidates.size();
}

void VisibilityKernel::keep_in_view(const Frustum& view, std::vector<std::uint32_t>& ids) const {
  std::erase_if(ids, [&](std::uint32_t id) { return !view.contains(patches_.patches[id].centre); });
}

void VisibilityKernel::visible_from(const Frustum& view, std::vector<std::uint32_t>& seen,
                                    const PatchMask* skip, std::size_t* rays) const {
  thread_local std::vector<std::uint32_t> candidates;
  thread_local std::vector<std::uint8_t> blocked;
  candidates.clear();
  cull(view.apex(), skip, candidates);
  keep_in_view(view, candidates);
  blocked.resize(candidates.size());
  cast(view.apex(), candidates, blocked);
  seen.clear();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!blocked[i]) seen.push_back(candidates[i]);
  }
  if (rays) *rays += candidates.size();
}

double VisibilityKernel::visible_area(const Vec3& v, const PatchMask* skip) const {
  std::vector<std::uint32_t> seen;
  visible_from(v, seen, skip);
  double area = 0.0;
  for (auto id : seen) area += patches_.patches[id].area;
  return area;
}

std::vector<std::vector<std::uint32_t>> VisibilityKernel::visible_from_each(
    std::span<const Vec3> viewpoints, const PatchMask* skip, std::size_t* rays,
    std::span<const Frustum> views) const {
  const std::size_t nv = viewpoints.size();
  std::vector<std::vector<std::uint32_t>> candidates(nv);
  parallel_for(nv, [&](std::size_t v) {
    cull(viewpoints[v], skip, candidates[v]);
    if (!views.empty()) keep_in_view(views[v], candidates[v]);
  });
  std::vector<std::size_t> first(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) first[v + 1] = first[v] + candidates[v].size();
  const std::size_t total = first[nv];
  if (rays) *rays += total;

  // Equal chunks of the flattened (viewpoint, patch) list.
  constexpr std::size_t kChunk = 2048;
  std::vector<std::uint8_t> blocked(total);
  parallel_for((total + kChunk - 1) / kChunk, [&](std::size_t c) {
    const std::size_t b = c * kChunk, e = std::min(total, b + kChunk);
    std::size_t v = static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), b) -
                                             first.begin()) - 1;
    // The chunk's rays, one viewpoint's run at a time.
    for (std::size_t i = b; i < e; v++) {
      const std::size_t run_end = std::min(e, first[v + 1]);
      if (run_end > i) {
        cast(viewpoints[v],
             std::span<const std::uint32_t>(candidates[v].data() + (i - first[v]), run_end - i),
             std::span<std::uint8_t>(blocked.data() + i, run_end - i));
      }
      i = run_end;
    }
  });

  std::vector<std::vector<std::uint32_t>> result(nv);
  parallel_for(nv, [&](std::size_t v) {
    for (std::size_t i = 0; i < candidates[v].size(); ++i)
      if (!blocked[first[v] + i]) result[v].push_back(candidates[v][i]);
  });
  return result;
}

void VisibilityKernel::candidates_from(const Vec3& v, std::vector<std::uint32_t>& out,
                                       const PatchMask* skip) const {
  out.clear();
  cull(v, skip, out);
}

void VisibilityKernel::unoccluded_from(const Vec3& v, std::span<const std::uint32_t> candidates,
                                       std::vector<std::uint32_t>& seen) const {
  constexpr std::size_t kChunk = 2048;
  const std::size_t n = candidates.size();
  std::vector<std::uint8_t> blocked(n);
  parallel_for((n + kChunk - 1) / kChunk, [&](std::size_t c) {
    const std::size_t b = c * kChunk, e = std::min(n, b + kChunk);
    cast(v, candidates.subspan(b, e - b), std::span<std::uint8_t>(blocked.data() + b, e - b));
  });
  seen.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (!blocked[i]) seen.push_back(candidates[i]);
}

bool VisibilityKernel::sees(const Vec3& v, std::uint32_t id) const {
  if (!within_constraints(id, v)) return false;
  // The same ray as the batched paths cast, so single and batched answers agree exactly.
  std::uint8_t blocked = 0;
  cast(v, std::span<const std::uint32_t>(&id, 1), std::span<std::uint8_t>(&blocked, 1));
  return !blocked;
}

bool VisibilityKernel::sees(const Frustum& view, std::uint32_t id) const {
  return view.contains(patches_.patches[id].centre) && sees(view.apex(), id);
}

}  // namespace sightline
