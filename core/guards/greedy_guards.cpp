#include "core/guards/greedy_guards.hpp"

#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/guards/set_cover.hpp"
#include "core/parallel.hpp"

namespace sightline {

GuardResult select_guards_greedy(const VisibilityKernel& kernel, const FreeSpace& space,
                                 const GreedyOptions& options) {
  if (!(options.coverage_target > 0.0) || options.coverage_target > 1.0) {
    throw ParameterError("coverage", "must be in (0, 1]");
  }
  if (options.pool_size == 0) throw ParameterError("pool", "must be at least 1");
  const auto& patches = kernel.patches().patches;
  const std::size_t n = patches.size();

  // Only the workspace within sensor range of the model can see anything.
  Aabb box = space.workspace();
  const double range = kernel.constraints().max_range;
  if (std::isfinite(range)) {
    const Aabb reach = kernel.caster().bounds().grown(range);
    box.min = box.min.cwiseMax(reach.min);
    box.max = box.max.cwiseMin(reach.max);
  }
  const Vec3 ext = box.extent();
  const double volume = std::max(ext.prod(), 1e-300);
  const double step = std::cbrt(volume / static_cast<double>(options.pool_size));
  const Eigen::Vector3i cells = (ext / step).array().ceil().cast<int>().cwiseMax(1);
  std::vector<Vec3> grid;
  for (int i = 0; i < cells.x(); ++i)
    for (int j = 0; j < cells.y(); ++j)
      for (int l = 0; l < cells.z(); ++l) {
        const Vec3 f((i + 0.5) / cells.x(), (j + 0.5) / cells.y(), (l + 0.5) / cells.z());
        grid.push_back(box.min + ext.cwiseProduct(f));
      }
  std::vector<std::uint8_t> free(grid.size());
  parallel_for(grid.size(), [&](std::size_t i) { free[i] = space.is_free(grid[i]); }, 64);
  std::vector<Vec3> pool;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (free[i]) pool.push_back(grid[i]);
  const auto sets = kernel.visible_from_each(pool);

  GuardResult result;
  result.total_measure = kernel.patches().total_area;
  result.candidates_scored = pool.size();
  std::vector<std::uint8_t> coverable(n, 0);
  for (const auto& s : sets)
    for (auto id : s) coverable[id] = 1;
  double coverable_area = 0.0;
  result.unreachable.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (coverable[i]) coverable_area += patches[i].area;
    else result.unreachable[i] = 1;
  }

  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) area[i] = patches[i].area;
  result.status = CoverageStatus::Complete;
  const SetCoverResult cover = greedy_set_cover(
      sets, area, target_measure(options.coverage_target, coverable_area), [&](std::size_t taken) {
        if (taken >= options.max_guards) {
          result.status = CoverageStatus::MaxGuards;
          return false;
        }
        if (options.stop.expired()) {
          result.status = CoverageStatus::TimeLimit;
          return false;
        }
        if (options.stop.cancelled()) {
          result.status = CoverageStatus::Stopped;
          return false;
        }
        return true;
      });
  for (std::size_t k = 0; k < cover.chosen.size(); ++k) {
    Guard guard;
    guard.position = pool[cover.chosen[k]];
    guard.new_area = cover.gain[k];
    result.guards.push_back(std::move(guard));
  }
  result.rounds = cover.chosen.size();
  finish_guards(kernel, options.prune, result);
  result.finish(options.coverage_target);
  return result;
}

}  // namespace sightline
