#include "core/planar/guards.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/guards/open_id_set.hpp"
#include "core/parallel.hpp"

namespace sightline {

void PlanarGuardOptions::validate() const {
  CoveringOptions::validate();
  if (!std::isfinite(clearance) || clearance < 0.0)
    throw ParameterError("--clearance", "must be a finite number of metres >= 0");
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

void finish_planar_guards(const PlanarVisibility& kernel, bool prune, PlanarGuardResult& result) {
  const auto& pieces = kernel.pieces().pieces;
  const std::size_t n = pieces.size();
  parallel_for(result.guards.size(), [&](std::size_t g) {
    kernel.visible_from(result.guards[g].position, result.guards[g].seen);
  });
  if (prune) {
    const auto keep = redundant_guard_filter(
        result.guards.size(), n, [&](std::size_t g) -> const auto& { return result.guards[g].seen; },
        [&](std::size_t g) { return result.guards[g].new_length; });
    result.pruned += keep_flagged(result.guards, keep);
  }
  result.unreachable_length = tally_coverage(
      result.guards, n, [&](std::uint32_t id) { return pieces[id].length; },
      &PlanarGuard::new_length, &PlanarGuard::seen_length, result.covered, result.covered_length,
      result.unreachable);
  result.total_length = kernel.pieces().total_length;
}

namespace {

// The covering loop's planar workspace: wall pieces measured by length, candidates drawn by
// draw_planar_candidate and all scored exactly (a planar sight test is cheap).
class WallWorkspace {
 public:
  using Candidate = Vec2;

  WallWorkspace(const PlanarVisibility& kernel, double clearance)
      : kernel_(kernel), clearance_(clearance) {}

  std::size_t element_count() const { return kernel_.pieces().pieces.size(); }
  double measure(std::uint32_t id) const { return kernel_.pieces().pieces[id].length; }
  double total_measure() const { return kernel_.pieces().total_length; }
  std::uint64_t stream() const { return 100; }  // apart from the 3D workspace's streams
  bool draw(std::uint32_t target, Rng& rng, Vec2& out) const {
    return draw_planar_candidate(kernel_, target, clearance_, rng, out);
  }

  std::size_t choose(std::span<const Vec2> cands, std::uint32_t target, const PatchMask& guarded,
                     std::vector<std::uint32_t>& seen, double& score,
                     LoopCounters& counters) const {
    const auto& pieces = kernel_.pieces().pieces;
    const std::size_t nc = cands.size();
    std::vector<std::vector<std::uint32_t>> visible(nc);
    std::vector<double> scores(nc);
    std::vector<std::size_t> tests(nc, 0);
    parallel_for(nc, [&](std::size_t c) {
      kernel_.visible_from(cands[c], visible[c], guarded.bits(), &tests[c]);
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
  const PlanarVisibility& kernel_;
  double clearance_;
};

}  // namespace

PlanarGuardResult select_planar_guards(const PlanarVisibility& kernel,
                                       const PlanarGuardOptions& options,
                                       const PlanarGuardProgressCallback& progress) {
  options.validate();
  const WallWorkspace ws(kernel, options.clearance);
  auto loop = run_covering_loop(ws, options, progress);
  PlanarGuardResult result;
  result.total_length = kernel.pieces().total_length;
  result.unreachable = std::move(loop.unreachable);
  result.status = loop.status;
  result.rounds = loop.rounds;
  result.draws = loop.draws;
  result.candidates_scored = loop.counters.candidates_scored;
  result.sight_tests = loop.counters.tests;
  for (std::size_t g = 0; g < loop.guards.size(); ++g) {
    PlanarGuard guard;
    guard.position = loop.guards[g];
    guard.new_length = loop.new_measure[g];
    result.guards.push_back(std::move(guard));
  }
  const CoverageStatus stop = result.status;
  finish_planar_guards(kernel, options.prune, result);
  if (stop == CoverageStatus::Complete &&
      result.fraction() < options.coverage_target * (1 - 1e-12))
    result.status = CoverageStatus::Partial;
  return result;
}

}  // namespace sightline
