#include "core/guards/fractional_witness.hpp"

#include <ClpSimplex.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <unordered_set>

#include "core/guards/maximal_rows.hpp"
#include "core/guards/view_region.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

constexpr std::uint64_t kSamplePurpose = 0xf7a1;
constexpr double kWeightTolerance = 1e-9;  // a box is certified at weight <= 1 + this
constexpr std::size_t kRoots = 8;          // root boxes searched independently (in parallel)
// Indices stored in the search's open boxes, summed over them: past this the search stops as
// if out of boxes (memory, not time, is what a wide view region costs).
constexpr std::size_t kMaxStoredIndices = 40'000'000;

using Index = std::uint32_t;

struct OpenBox {
  double weight;
  Aabb box;
  std::vector<Index> seen;  // enclosures its ball may see
  bool operator<(const OpenBox& o) const { return weight < o.weight; }
};

struct HeavyBox {
  double weight;
  Vec3 centre;
  double radius;  // its ball's, at the smallest size; 0 (its centre) when left open
};

struct RootResult {
  double max_weight = 0.0;
  std::size_t boxes = 0, uncertified = 0;
  std::uint64_t work = 0;
  bool out_of_work = false, timed_out = false;
  std::vector<HeavyBox> heavy;
};

// Best-first search of one root box: the heaviest open box is split first, so when the budget
// runs out the open boxes left are the lightest the budget could reach.
RootResult search_root(std::span<const ViewEnclosure> enc, std::span<const double> w,
                       const Aabb& root, std::span<const Index> all, double min_box,
                       std::size_t budget, std::size_t heavy, std::size_t stop_after,
                       const StopCondition& deadline, std::uint64_t work) {
  RootResult out;
  std::priority_queue<OpenBox> open;
  std::size_t stored = 0;
  auto make = [&](const Aabb& box, std::span<const Index> from) {
    OpenBox b{0.0, box, {}};
    const Vec3 c = box.centre();
    const double r = 0.5 * box.extent().norm();
    out.work += from.size();
    for (Index i : from)
      if (w[i] > 0.0 && may_see(enc[i], c, r)) b.seen.push_back(i), b.weight += w[i];
    ++out.boxes;
    if (b.weight <= 1.0 + kWeightTolerance) return;  // certified leaf
    stored += b.seen.size();
    open.push(std::move(b));
  };
  make(root, all);
  std::size_t visited = 0;
  while (!open.empty()) {
    if (visited >= budget || stored > kMaxStoredIndices || out.uncertified >= stop_after) break;
    if (out.work >= work) {
      out.out_of_work = true;
      break;
    }
    if ((visited & 255) == 0 && deadline.expired()) {
      out.timed_out = true;
      break;
    }
    OpenBox b = std::move(const_cast<OpenBox&>(open.top()));
    open.pop();
    stored -= b.seen.size();
    ++visited;
    const Vec3 e = b.box.extent();
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (e[a] > e[axis]) axis = a;
    if (e[axis] <= min_box) {  // too small to split: stays uncertified at its weight
      out.max_weight = std::max(out.max_weight, b.weight);
      ++out.uncertified;
      if (out.heavy.size() < heavy) out.heavy.push_back({b.weight, b.box.centre(), 0.5 * e.norm()});
      continue;
    }
    --out.boxes;  // split: no longer a leaf
    Aabb lo = b.box, hi = b.box;
    lo.max[axis] = hi.min[axis] = 0.5 * (b.box.min[axis] + b.box.max[axis]);
    make(lo, b.seen);
    make(hi, b.seen);
  }
  // Open boxes left (budget, work or time): uncertified at their weight.
  while (!open.empty()) {
    const OpenBox& b = open.top();
    out.max_weight = std::max(out.max_weight, b.weight);
    ++out.uncertified;
    if (out.heavy.size() < heavy) out.heavy.push_back({b.weight, b.box.centre(), 0.0});
    open.pop();
  }
  return out;
}

// The packing LP: weights maximising their sum with every row (a set of enclosure indices)
// seeing <= 1. Rows only grow from round to round (cutting planes), so one CLP model is kept
// and re-solved warm: the first solve is primal simplex from y = 0; after rows change the old
// basis is the start and dual simplex repairs it in a few iterations instead of solving the
// whole LP again. Validity never rests on the LP (the certificate checks and scales the
// weights), so a solve cut short by `seconds` (kInf: none; CLP is then deterministic) still
// gives usable weights.
//
// Only the maximal rows enter the model: a row whose set lies inside another row's is implied
// by it (y >= 0), so dropping it leaves the feasible set, and so the optimum, exactly the same.
// Most sample rows are such subsets (two cubes: 4,025 distinct rows, 343 maximal; 110,795
// nonzeros down to 10,044), and a simplex iteration's cost grows with the rows and nonzeros.
class PackingLp {
 public:
  explicit PackingLp(std::size_t columns) : columns_(columns), maximal_(columns) {
    model_.setLogLevel(0);
  }

  // Solves over rows[0 .. rows.size()); rows before the last call's size must be unchanged.
  // Returns false only when CLP reports the problem infeasible or unbounded.
  // `work` caps the solve (in the work units of FractionalWitnessOptions::work: a simplex
  // iteration costs about nonzeros / kNonzerosPerWork of them, a subset test of two rows one);
  // work() is what it used.
  bool solve(const std::vector<std::vector<Index>>& rows, double seconds, std::uint64_t work,
             std::vector<double>& y, double& value) {
    if (std::isfinite(seconds))
      model_.setMaximumSeconds(std::max(0.01, seconds));
    else
      model_.setMaximumSeconds(-1.0);
    work_ = 0;
    sync(rows);
    const double per_iteration =
        std::max(1.0, static_cast<double>(model_.getNumElements()) / kNonzerosPerWork);
    const std::uint64_t left = work > work_ ? work - work_ : 0;
    const double iterations = static_cast<double>(left) / per_iteration;
    model_.setMaximumIterations(
        static_cast<int>(std::clamp(iterations, static_cast<double>(kMinIterations), 1e9)));
    if (first_)
      model_.primal();
    else
      model_.dual();
    first_ = false;
    work_ += static_cast<std::uint64_t>(per_iteration * model_.numberIterations());
    if (model_.status() == 1 || model_.status() == 2) return false;
    const double* x = model_.primalColumnSolution();
    y.assign(x, x + columns_);
    value = 0.0;
    for (double& v : y) {
      v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
      value += v;
    }
    return true;
  }

  std::uint64_t work() const { return work_; }

 private:
  // Measured: a dual simplex iteration over these 0/1 rows takes 3-8 ns per nonzero, an
  // enclosure test about 4-8 ns, so a work unit is about eight nonzeros of one iteration.
  static constexpr double kNonzerosPerWork = 8.0;
  static constexpr int kMinIterations = 50;

  // Brings the model to the maximal rows of rows[0 .. rows.size()), in the order they came.
  void sync(const std::vector<std::vector<Index>>& rows) {
    const std::size_t in_model = maximal_.entries().size();  // all kept, after compact()
    for (std::size_t r = seen_; r < rows.size(); ++r) work_ += maximal_.offer(r, rows[r]);
    seen_ = rows.size();
    // Rows of the model now implied by a new one leave it; new maximal rows join at the end.
    std::vector<int> drop;
    std::vector<CoinBigIndex> start{0};
    std::vector<int> index;
    const auto& entries = maximal_.entries();
    for (std::size_t k = 0; k < entries.size(); ++k) {
      if (k < in_model) {
        if (entries[k].dropped) drop.push_back(static_cast<int>(k));
      } else if (!entries[k].dropped) {
        for (Index c : rows[entries[k].id]) index.push_back(static_cast<int>(c));
        start.push_back(static_cast<CoinBigIndex>(index.size()));
      }
    }
    maximal_.compact();
    const std::size_t n = start.size() - 1;
    if (!loaded_) {
      load(index, start);
      return;
    }
    if (!drop.empty()) model_.deleteRows(static_cast<int>(drop.size()), drop.data());
    if (n > 0) {
      const std::vector<double> ones(index.size(), 1.0), lo(n, -COIN_DBL_MAX), hi(n, 1.0);
      model_.addRows(static_cast<int>(n), lo.data(), hi.data(), start.data(), index.data(),
                     ones.data());
    }
  }

  // The first model: the given rows (row-major), transposed to the columns CLP loads.
  void load(const std::vector<int>& index, const std::vector<CoinBigIndex>& start) {
    const std::size_t n = start.size() - 1;
    std::vector<std::vector<int>> col_rows(columns_);
    for (std::size_t r = 0; r < n; ++r)
      for (CoinBigIndex e = start[r]; e < start[r + 1]; ++e)
        col_rows[static_cast<std::size_t>(index[static_cast<std::size_t>(e)])].push_back(
            static_cast<int>(r));
    std::vector<CoinBigIndex> col_start(columns_ + 1, 0);
    std::vector<int> col_index;
    for (std::size_t c = 0; c < columns_; ++c) {
      col_index.insert(col_index.end(), col_rows[c].begin(), col_rows[c].end());
      col_start[c + 1] = static_cast<CoinBigIndex>(col_index.size());
    }
    const std::vector<double> ones(col_index.size(), 1.0), col_lo(columns_, 0.0),
        col_hi(columns_, 1.0), obj(columns_, -1.0), row_lo(n, -COIN_DBL_MAX), row_hi(n, 1.0);
    model_.loadProblem(static_cast<int>(columns_), static_cast<int>(n), col_start.data(),
                       col_index.data(), ones.data(), col_lo.data(), col_hi.data(), obj.data(),
                       row_lo.data(), row_hi.data());
    loaded_ = true;
  }

  std::size_t columns_;
  std::size_t seen_ = 0;  // rows[0 .. seen_) were offered
  MaximalRows maximal_;   // the model's rows, in its order
  bool loaded_ = false, first_ = true;
  std::uint64_t work_ = 0;
  ClpSimplex model_;
};

}  // namespace

WeightCertificate certify_weights(std::span<const ViewEnclosure> enclosures,
                                  std::span<const double> weights, const Aabb& workspace,
                                  double min_box, std::size_t max_boxes, std::size_t heavy,
                                  const StopCondition& deadline, std::size_t stop_after,
                                  std::uint64_t work) {
  WeightCertificate cert;
  // Fixed root boxes: the workspace halved along its longest side three times.
  std::vector<Aabb> roots{workspace};
  while (roots.size() < kRoots) {
    std::vector<Aabb> next;
    for (const Aabb& b : roots) {
      const Vec3 e = b.extent();
      int axis = 0;
      for (int a = 1; a < 3; ++a)
        if (e[a] > e[axis]) axis = a;
      Aabb lo = b, hi = b;
      lo.max[axis] = hi.min[axis] = 0.5 * (b.min[axis] + b.max[axis]);
      next.push_back(lo);
      next.push_back(hi);
    }
    roots = std::move(next);
  }
  std::vector<Index> all;
  for (std::size_t i = 0; i < enclosures.size(); ++i)
    if (weights[i] > 0.0) all.push_back(static_cast<Index>(i));
  std::vector<RootResult> results(roots.size());
  parallel_for(roots.size(), [&](std::size_t k) {
    results[k] = search_root(
        enclosures, weights, roots[k], all, min_box,
        std::max<std::size_t>(1, max_boxes / roots.size()), heavy,
        stop_after == SIZE_MAX ? SIZE_MAX : std::max<std::size_t>(1, stop_after / roots.size()),
        deadline,
        work == UINT64_MAX ? UINT64_MAX : std::max<std::uint64_t>(1, work / roots.size()));
  });
  std::vector<HeavyBox> heavy_all;
  for (RootResult& r : results) {
    cert.max_weight = std::max(cert.max_weight, r.max_weight);
    cert.boxes += r.boxes;
    cert.uncertified += r.uncertified;
    cert.work += r.work;
    cert.out_of_work = cert.out_of_work || r.out_of_work;
    cert.timed_out = cert.timed_out || r.timed_out;
    for (auto& h : r.heavy) heavy_all.push_back(std::move(h));
  }
  std::stable_sort(heavy_all.begin(), heavy_all.end(),
                   [](const auto& a, const auto& b) { return a.weight > b.weight; });
  for (std::size_t i = 0; i < heavy_all.size() && i < heavy; ++i)
    cert.heavy.push_back({heavy_all[i].centre, heavy_all[i].radius});
  return cert;
}

FractionalWitness fractional_witness_bound(const PatchSet& patches,
                                           std::span<const std::uint32_t> order,
                                           const SensorConstraints& sensor, const Aabb& workspace,
                                           const FractionalWitnessOptions& options) {
  FractionalWitness out;
  if (order.empty() || workspace.empty()) return out;
  const double diag = workspace.diagonal();
  // Slack for the kernel's float arithmetic (recentred coordinates, squared-cosine test).
  const double slack = 1e-5 * diag + 1e-9;
  std::vector<std::uint32_t> ids;
  std::unordered_set<std::uint32_t> taken;
  for (std::uint32_t id : order) {
    if (ids.size() >= options.max_witnesses) break;
    if (taken.insert(id).second) ids.push_back(id);
  }
  const std::size_t m = ids.size();
  std::vector<ViewEnclosure> enc(m);
  for (std::size_t i = 0; i < m; ++i)
    enc[i] = view_enclosure(patches.patches[ids[i]], sensor, slack);
  const double min_box =
      options.min_box > 0.0 ? options.min_box : std::min(diag, sensor.max_range) / 96.0;

  // First samples: points in each witness's view region (inside the workspace), then uniform.
  std::vector<Vec3> samples(options.samples);
  std::vector<std::uint8_t> ok(options.samples, 0);
  const double range_cap = std::min(sensor.max_range, diag);
  parallel_for(options.samples, [&](std::size_t k) {
    Rng rng = Rng::for_item(options.seed, kSamplePurpose, k);
    if (k % 2 == 0) {
      const ViewRegion region =
          view_region(patches.patches[ids[(k / 2) % m]], sensor,
                      std::max(range_cap, sensor.min_range + 1e-9 * (1.0 + diag)));
      for (int attempt = 0; attempt < 8 && !ok[k]; ++attempt) {
        samples[k] = sample_view_point(region, rng);
        ok[k] = workspace.contains(samples[k]);
      }
    } else {
      for (int a = 0; a < 3; ++a) samples[k][a] = rng.uniform(workspace.min[a], workspace.max[a]);
      ok[k] = 1;
    }
  });
  std::vector<Ball> points;
  for (std::size_t k = 0; k < samples.size(); ++k)
    if (ok[k]) points.push_back({samples[k], 0.0});

  // Rows: the witnesses each sample may see, identical rows merged.
  std::vector<std::vector<Index>> rows;
  std::unordered_set<std::uint64_t> row_keys;
  auto add_index_rows = [&](std::vector<std::vector<Index>> seen) {
    for (auto& s : seen) {
      if (s.size() < 2) continue;  // y <= 1 already says it
      std::uint64_t key = s.size();
      for (Index i : s) key = hash_combine(key, i);
      if (row_keys.insert(key).second) rows.push_back(std::move(s));
    }
  };
  // A row per ball: every witness the ball may see (radius 0: a point).
  auto add_rows = [&](std::span<const Ball> balls) {
    out.work += static_cast<std::uint64_t>(balls.size()) * m;
    std::vector<std::vector<Index>> seen(balls.size());
    parallel_for(
        balls.size(),
        [&](std::size_t k) {
          for (std::size_t i = 0; i < m; ++i)
            if (may_see(enc[i], balls[k].centre, balls[k].radius))
              seen[k].push_back(static_cast<Index>(i));
        },
        16);
    add_index_rows(std::move(seen));
  };
  add_rows(points);

  // Exploring rounds (in the first 60% of the work and time) stop each search once enough
  // heavy boxes are found, to add them as rows; the last LP's weights are then certified in
  // full with what is left.
  const auto t0 = StopCondition::Clock::now();
  const StopCondition explore_end = StopCondition::after(t0, 0.6 * options.time_s);
  const StopCondition end = StopCondition::after(t0, options.time_s);
  auto seconds_to = [&](double share) {
    if (!std::isfinite(options.time_s)) return kInf;
    return share * options.time_s -
           std::chrono::duration<double>(StopCondition::Clock::now() - t0).count();
  };
  const bool capped = options.work != UINT64_MAX;
  const std::uint64_t explore_work =
      capped ? static_cast<std::uint64_t>(0.6 * static_cast<double>(options.work)) : UINT64_MAX;
  auto work_left = [&](std::uint64_t until) -> std::uint64_t {
    if (until == UINT64_MAX) return UINT64_MAX;
    return out.work >= until ? 0 : until - out.work;
  };
  std::vector<double> y;
  auto keep_if_best = [&](const WeightCertificate& cert, double value) {
    out.timed_out = out.timed_out || cert.timed_out;
    const double scale = 1.0 / std::max(1.0 + kWeightTolerance, cert.max_weight);
    double sum = 0.0;
    for (double v : y) sum += v * scale;
    if (sum <= out.sum) return;
    out.sum = sum;
    out.lp_sum = value;
    out.scale = scale;
    out.boxes = cert.boxes;
    out.uncertified = cert.uncertified;
    out.ids.clear();
    out.weights.clear();
    for (std::size_t i = 0; i < m; ++i)
      if (y[i] > 0.0) out.ids.push_back(ids[i]), out.weights.push_back(y[i] * scale);
    out.witnesses = out.ids.size();
  };
  PackingLp lp(m);
  bool certified = false, rows_added = true;
  for (std::size_t round = 0; round < options.rounds; ++round) {
    if (round > 0 && explore_end.expired()) {
      out.timed_out = true;
      break;
    }
    if (round > 0 && work_left(explore_work) == 0) {
      out.out_of_work = true;
      break;
    }
    double value = 0.0;
    if (!lp.solve(rows, seconds_to(0.6), work_left(explore_work) / 2, y, value)) return out;
    out.work += lp.work();
    ++out.rounds;
    out.rows = rows.size();
    const WeightCertificate cert =
        certify_weights(enc, y, workspace, min_box, options.max_boxes, options.heavy_per_round,
                        explore_end, options.heavy_per_round, work_left(explore_work));
    out.work += cert.work;
    out.out_of_work = out.out_of_work || cert.out_of_work;
    keep_if_best(cert, value);
    rows_added = false;
    if (cert.uncertified == 0) {
      certified = true;
      break;
    }
    const std::size_t before = rows.size();
    add_rows(cert.heavy);
    rows_added = rows.size() > before;
    if (!rows_added) break;
  }
  if (!certified) {
    double value = 0.0;
    if (rows_added) {
      if (!lp.solve(rows, seconds_to(0.8), work_left(options.work) / 2, y, value)) return out;
      out.work += lp.work();
      ++out.rounds;
      out.rows = rows.size();
    } else {
      value = out.lp_sum;
    }
    // The final certification gets what is left of the whole budget (at least a tenth of it,
    // so a heavy exploration cannot starve it).
    const std::uint64_t final_work =
        capped ? std::max(work_left(options.work), options.work / 10) : UINT64_MAX;
    const WeightCertificate cert =
        certify_weights(enc, y, workspace, min_box, options.max_boxes, options.heavy_per_round, end,
                        SIZE_MAX, final_work);
    out.work += cert.work;
    out.out_of_work = out.out_of_work || cert.out_of_work;
    out.timed_out = out.timed_out || cert.timed_out;
    keep_if_best(cert, value);
  }
  out.bound = out.sum > 0.0 ? static_cast<std::size_t>(std::ceil(out.sum - 1e-6)) : 0;
  return out;
}

}  // namespace sightline
