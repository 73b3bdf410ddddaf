#include "core/planar/guards.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/open_id_set.hpp"
#include "core/parallel.hpp"
#include "core/planar/heading_choice.hpp"

namespace sightline {

void PlanarGuardOptions::validate() const {
  CoveringOptions::validate();
  if (!std::isfinite(clearance) || clearance < 0.0)
    throw ParameterError("clearance", "must be a finite number of metres >= 0");
  if (sector) sector->validate();
}

bool draw_planar_candidate(const PlanarVisibility& kernel, std::uint32_t id, double clearance,
                           Rng& rng, Vec2& out) {
  const PlanarPiece& piece = kernel.pieces().pieces[id];
  const PlanarScene& scene = kernel.scene();
  const SensorConstraints& sc = kernel.constraints();
  // Direction: uniform angle inside the incidence wedge (a disc sector has area uniform in
  // angle), strictly inside at 90 degrees so the view is never grazing.
  const double half = deg_to_rad(sc.max_incidence_deg) * (sc.max_incidence_deg >= 90.0 ? 0.999 : 1.0);
  const double phi = rng.uniform(-half, half);
  const Vec2 n = piece.normal;
  const Vec2 t(n.y(), -n.x());
  const Vec2 d = std::cos(phi) * n + std::sin(phi) * t;
  const double diag = scene.workspace().bounds().diagonal();
  const double eps = 1e-9 * std::max(diag, 1e-9);
  const double range = std::min(sc.max_range, 2.0 * diag);
  double t_end = range;
  const Vec2 origin = piece.centre + eps * n;
  const double hit = scene.grid().first_hit(scene.workspace(), origin, d, range);
  if (std::isfinite(hit)) t_end = std::min(t_end, hit - clearance - eps);
  const double t_start = std::max(sc.min_range, clearance + eps);
  if (!(t_end > t_start)) return false;
  // Area-uniform radius in [t_start, t_end].
  const double r = std::sqrt(t_start * t_start + rng.uniform() * (t_end * t_end - t_start * t_start));
  const Vec2 c = origin + r * d;
  if (!kernel.within_constraints(id, c) || !scene.is_free(c, clearance)) return false;
  out = c;
  return true;
}

void finish_planar_guards(const PlanarVisibility& kernel, bool prune, PlanarGuardResult& result,
                          const PlanarSector* sector) {
  const auto& pieces = kernel.pieces().pieces;
  const std::size_t n = pieces.size();
  parallel_for(result.guards.size(), [&](std::size_t g) {
    PlanarGuard& guard = result.guards[g];
    if (!sector) return kernel.visible_from(guard.position, guard.seen);
    const SectorView view = SectorView::of(*sector, guard.heading_deg);
    kernel.visible_from(guard.position, guard.seen, {}, nullptr, &view);
  });
  if (prune) {
    const auto keep = redundant_guard_filter(
        result.guards.size(), n, [&](std::size_t g) -> const auto& { return result.guards[g].seen; },
        [&](std::size_t g) { return result.guards[g].new_length; });
    result.pruned += keep_flagged(result.guards, keep);
  }
  result.tally(
      n, [&](std::uint32_t id) { return pieces[id].length; }, kernel.pieces().total_length);
}

namespace {

// A planar candidate: a position and, with a sector, the heading choose() settles.
struct PlanarPose {
  Vec2 position{0, 0};
  double heading_deg = 0.0;
};

// The covering loop's planar workspace: wall pieces measured by length, candidates drawn by
// draw_planar_candidate and all scored exactly (a planar sight test is cheap).
class WallWorkspace {
 public:
  using Candidate = PlanarPose;

  WallWorkspace(const PlanarVisibility& kernel, double clearance, const PlanarSector* sector)
      : kernel_(kernel), clearance_(clearance), sector_(sector) {}

  std::size_t element_count() const { return kernel_.pieces().pieces.size(); }
  double measure(std::uint32_t id) const { return kernel_.pieces().pieces[id].length; }
  double total_measure() const { return kernel_.pieces().total_length; }
  std::uint64_t stream() const { return 100; }  // apart from the 3D workspace's streams
  bool draw(std::uint32_t target, Rng& rng, PlanarPose& out) const {
    if (!draw_planar_candidate(kernel_, target, clearance_, rng, out.position)) return false;
    if (!sector_ || !sector_->fixed_heading_deg) return true;
    // A fixed heading cannot turn towards the target: only draws that have it in view count.
    out.heading_deg = *sector_->fixed_heading_deg;
    const Vec2 d = kernel_.pieces().pieces[target].centre - out.position;
    return SectorView::of(*sector_, out.heading_deg).contains(d);
  }

  std::size_t choose(std::span<PlanarPose> cands, std::uint32_t target, const PatchMask& guarded,
                     std::vector<std::uint32_t>& seen, double& score,
                     LoopCounters& counters) const {
    const auto& pieces = kernel_.pieces().pieces;
    const std::size_t nc = cands.size();
    std::vector<std::vector<std::uint32_t>> visible(nc);
    std::vector<double> scores(nc);
    std::vector<std::size_t> tests(nc, 0);
    parallel_for(nc, [&](std::size_t c) {
      if (sector_) {
        aim(cands[c], target, guarded, visible[c], tests[c]);
      } else {
        kernel_.visible_from(cands[c].position, visible[c], guarded.bits(), &tests[c]);
      }
      double len = 0.0;
      bool sees_target = false;
      for (auto id : visible[c]) {
        len += pieces[id].length;
        sees_target |= id == target;
      }
      scores[c] = sees_target ? len : -1.0;  // a candidate that misses p (round-off) cannot win
    });
    counters.candidates_scored += nc;
    for (std::size_t c = 0; c < nc; ++c) counters.tests += tests[c];
    std::size_t best = 0;
    for (std::size_t c = 1; c < nc; ++c)
      if (scores[c] > scores[best]) best = c;
    if (scores[best] < 0.0) return nc;
    seen = std::move(visible[best]);
    score = scores[best];
    return best;
  }

 private:
  // With a sector: the unguarded pieces `pose` sees, its heading chosen (when free) to see the
  // most unguarded length with the target in view. Occlusion does not depend on the heading, so
  // sight lines are walked once, only to pieces a sector holding the target could reach.
  void aim(PlanarPose& pose, std::uint32_t target, const PatchMask& guarded,
           std::vector<std::uint32_t>& visible, std::size_t& tests) const {
    const auto& pieces = kernel_.pieces().pieces;
    const Vec2 v = pose.position;
    if (sector_->fixed_heading_deg) {
      const SectorView view = SectorView::of(*sector_, pose.heading_deg);
      kernel_.visible_from(v, visible, guarded.bits(), &tests, &view);
      return;
    }
    const Vec2 to_target = pieces[target].centre - v;
    // Pieces more than a full angle from the target cannot share a sector with it (a hair
    // wider, so round-off never culls what the chosen sector holds).
    const double reach = std::min(kPi, 2.0 * sector_->half_rad() * (1 + 1e-9) + 1e-9);
    const SectorView cull(std::atan2(to_target.y(), to_target.x()), reach);
    kernel_.visible_from(v, visible, guarded.bits(), &tests, &cull);
    const auto at = std::find(visible.begin(), visible.end(), target);
    if (at == visible.end()) return;  // choose() scores it as missing the target
    std::vector<Vec2> directions;
    std::vector<double> weights;
    for (auto id : visible) {
      directions.push_back(pieces[id].centre - v);
      weights.push_back(pieces[id].length);
    }
    const double heading = best_heading(directions, weights,
                                        static_cast<std::size_t>(at - visible.begin()),
                                        deg_to_rad(sector_->fov_deg));
    pose.heading_deg = rad_to_deg(heading);
    // Exactly the final pass's test (finish_planar_guards), so claimed and final sets agree.
    const SectorView view = SectorView::of(*sector_, pose.heading_deg);
    std::erase_if(visible, [&](std::uint32_t id) { return !view.contains(pieces[id].centre - v); });
  }

  const PlanarVisibility& kernel_;
  double clearance_;
  const PlanarSector* sector_;
};

}  // namespace

PlanarGuardResult select_planar_guards(const PlanarVisibility& kernel,
                                       const PlanarGuardOptions& options,
                                       const ImproveOptions& improve,
                                       const PlanarGuardProgressCallback& progress) {
  options.validate();
  const PlanarSector* sector = options.sector ? &*options.sector : nullptr;
  const WallWorkspace ws(kernel, options.clearance, sector);
  auto loop = run_covering_loop(ws, options, progress);
  PlanarGuardResult result;
  result.total_measure = kernel.pieces().total_length;
  result.unreachable = std::move(loop.unreachable);
  result.status = loop.status;
  result.rounds = loop.rounds;
  result.draws = loop.draws;
  result.candidates_scored = loop.counters.candidates_scored;
  result.sight_tests = loop.counters.tests;
  for (std::size_t g = 0; g < loop.guards.size(); ++g) {
    PlanarGuard guard;
    guard.position = loop.guards[g].position;
    guard.heading_deg = loop.guards[g].heading_deg;
    guard.new_length = loop.new_measure[g];
    result.guards.push_back(std::move(guard));
  }
  finish_planar_guards(kernel, improve.prune, result, sector);
  result.finish(options.coverage_target);
  return result;
}

}  // namespace sightline
