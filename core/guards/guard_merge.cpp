#include "core/guards/guard_merge.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>

#include "core/guards/area_pick.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/failed_pairs.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/set_cover.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

constexpr std::uint64_t kMergePurpose = 0x6d65'7267'6521ull;
constexpr std::uint64_t kMovePurpose = 0x6d6f'7665'7321ull;

// The state of the search: how many live guards see each patch, and the area that may still
// be given up above the target.
struct Cover {
  std::vector<std::uint32_t> count;
  std::vector<std::uint8_t> alive;
  // Per patch, the XOR of the indices of the live guards that see it: the one guard where the
  // count is 1. Per guard, the area only it sees, kept up as guards come and go (relocation
  // weights; drops recompute it exactly).
  std::vector<std::size_t> owner;
  std::vector<double> own_area;
  double covered = 0.0;
  double stop = 0.0;  // coverage may not fall below this
  double slack() const { return std::max(0.0, covered - stop); }
};

// Patches that only the guards a and b (b may equal a) see: lost if both went.
std::vector<std::uint32_t> lost_without(const Cover& cover, const std::vector<std::uint32_t>& a,
                                        const std::vector<std::uint32_t>& b, bool pair) {
  std::vector<std::uint32_t> out;
  if (!pair) {
    for (auto id : a)
      if (cover.count[id] == 1) out.push_back(id);
    return out;
  }
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i] < b[j])) {
      if (cover.count[a[i]] == 1) out.push_back(a[i]);
      ++i;
    } else if (i == a.size() || b[j] < a[i]) {
      if (cover.count[b[j]] == 1) out.push_back(b[j]);
      ++j;
    } else {
      if (cover.count[a[i]] == 2) out.push_back(a[i]);
      ++i, ++j;
    }
  }
  return out;
}

// Area of `ids` that v does not see, stopping once it exceeds `allowed` (then it returns
// more than `allowed`). Range and incidence first (no rays), then occlusion.
double missed_area(const VisibilityKernel& kernel, const Vec3& v,
                   std::span<const std::uint32_t> ids, std::span<const double> area, double allowed,
                   std::size_t& rays) {
  const auto& caster = kernel.caster();
  double missed = 0.0;
  std::vector<std::uint32_t> cast;
  cast.reserve(ids.size());
  for (auto id : ids) {
    if (kernel.within_constraints(id, v)) {
      cast.push_back(id);
    } else if ((missed += area[id]) > allowed) {
      return missed;
    }
  }
  for (auto id : cast) {
    const Segment s = kernel.sight_line(id, v);
    ++rays;
    if (caster.occluded(s.from, s.to) && (missed += area[id]) > allowed) return missed;
  }
  return missed;
}

// The step's state and its named steps; merge_guards() runs it once. Every change to the guards
// goes through see/unsee (one patch) or replace (whole guards), which keep `cover` exact.
class GuardMerge {
 public:
  GuardMerge(const VisibilityKernel& kernel, const FreeSpace& space, const MergeOptions& options,
             GuardResult& result);
  MergeStats run();

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  // Area only guard g sees (exact, from the counts).
  double unique_area(std::size_t g) const;
  // Records in the x order which guard alone sees patch id, if one does.
  void note_sole(std::uint32_t id) {
    sole_by_x_[slot_[id]] = cover_.count[id] == 1 ? cover_.owner[id] : kNone;
  }
  // Guard g comes to see patch id, or no longer sees it.
  void see(std::uint32_t id, std::size_t g);
  void unsee(std::uint32_t id, std::size_t g);
  void remove(std::size_t g);
  // A new guard at v with its full visible set.
  void add(const Vec3& v);
  // Replaces guards by new viewpoints (full visible sets). The draws' tests judge a patch as the
  // kernel does; should the new sets still fall short of the floor, the change is undone.
  bool replace(std::initializer_list<std::size_t> out, std::span<const Vec3> in);
  bool rays_spent() const { return options_.ray_budget > 0 && st_.rays >= options_.ray_budget; }
  // Every change keeps the floor, so the step may stop between any two of them.
  bool over_budget() const { return rays_spent() || options_.stop.expired(); }

  // One batch of `count` draws in parallel, each from its own stream (purpose, batch, draw), so
  // the batch is the same on any thread count: draw i picks a patch of `around` by area and
  // shoots a free viewpoint at[i] that sees it (found[i]; cast[i] = 1, the draw's ray), then
  // `judge(i)` scores it.
  template <class Judge>
  void draw_around(std::span<const std::uint32_t> around, std::uint64_t purpose, std::size_t count,
                   std::vector<Vec3>& at, std::vector<std::uint8_t>& found,
                   std::vector<std::size_t>& cast, const Judge& judge);
  // The best of draws_per_pair viewpoints drawn around `lost` (a patch chosen by area, seen by
  // construction) that sees all of it but `allowed` area: the fewest missed, ties to the first.
  bool cover_by_one(std::span<const std::uint32_t> lost, double allowed, Vec3& out);
  // The nearest live guards to g (ties to the lower index); beyond twice the range no single
  // viewpoint sees both guards' patches.
  std::vector<std::pair<double, std::size_t>> nearest(std::size_t g) const;
  // Live guards, those that hold least on their own first: the likeliest to go.
  std::vector<std::pair<double, std::size_t>> by_unique_area() const;

  // Drops and pair merges, one sweep over the guards; true when something changed.
  bool sweep_pairs();
  // Relocation, one sweep: each guard moves to the best of draws_per_move viewpoints drawn
  // around its uniquely seen patches that still see them (but for the slack): the one that sees
  // most of the other guards' unique patches, each weighted by its area over its guard's unique
  // area (a guard nearly taken over counts most). Overlaps grow, so drops and merges open up
  // (two moves can do what replacing three guards by two would). True when a guard moved.
  bool sweep_moves();
  // The cover solved again over every viewpoint whose full visible set the step holds: the
  // loop's guards and each merged or moved one, live or not (a guard moved away may still be
  // the better choice next to a later one). Greedy set cover up to the floor, then redundancy
  // pruning; taken when it keeps fewer guards. No rays. A given-up patch raises the floor by
  // the target share of it when seen, so it counts the rest of its area.
  void resolve_history();
  // The live guards in their order (the merged viewpoints after them) into the result, pruned,
  // with coverage tallied again.
  void write_back();

  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  const VisibilityKernel& kernel_;
  const FreeSpace& space_;
  const MergeOptions& options_;
  GuardResult& result_;
  std::vector<Guard>& guards_;
  MergeStats st_;
  std::size_t n_;
  std::vector<double> area_;
  // Patches in order of their centres' x (ties by id), with their centres in that order:
  // relocation gathers a slab of them, reading memory in sequence.
  std::vector<std::uint32_t> by_x_;
  std::vector<Vec3> sorted_centre_;
  std::vector<double> sorted_x_;
  std::vector<std::uint32_t> slot_;  // a patch's place in that order
  Cover cover_;
  // In the x order: the one guard that sees the patch, or none (relocation reads these).
  std::vector<std::size_t> sole_by_x_;
  double floor0_ = 0.0;  // the floor with no given-up patch seen
  // A patch the loop gave up as unreachable that a new viewpoint sees becomes reachable: the
  // floor rises by the target share of it (and falls back if it is lost again).
  const std::vector<std::uint8_t>& given_up_;
  double target_share_ = 0.0;
  double range_ = 0.0;
  // The range with a margin for the kernel's float test (infinite stays infinite).
  double reach_ = 0.0;
  std::uint64_t pair_key_ = 0;  // numbers the draw batches, in order: keys the draw streams
  // cover_by_one's batch.
  std::vector<double> missed_;
  std::vector<Vec3> drawn_;
  std::vector<std::uint8_t> ok_;
  std::vector<std::size_t> rays_;
  // sweep_moves' batch.
  std::vector<double> gain_;
  std::vector<Vec3> move_to_;
  std::vector<std::uint8_t> move_ok_;
  std::vector<std::size_t> move_rays_;

  // Pairs that found no merge (core/guards/failed_pairs.hpp); the rays go to pairs and moves
  // with new chances instead.
  FailedPairs failed_;
};

GuardMerge::GuardMerge(const VisibilityKernel& kernel, const FreeSpace& space,
                       const MergeOptions& options, GuardResult& result)
    : kernel_(kernel),
      space_(space),
      options_(options),
      result_(result),
      guards_(result.guards),
      n_(kernel.patches().patches.size()),
      given_up_(result.unreachable) {
  st_.before = guards_.size();
  const auto& patches = kernel.patches().patches;
  area_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) area_[i] = patches[i].area;

  by_x_.resize(n_);
  std::iota(by_x_.begin(), by_x_.end(), 0u);
  std::sort(by_x_.begin(), by_x_.end(), [&](std::uint32_t a, std::uint32_t b) {
    const double xa = patches[a].centre.x(), xb = patches[b].centre.x();
    return xa < xb || (xa == xb && a < b);
  });
  sorted_centre_.resize(n_);
  sorted_x_.resize(n_);
  slot_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    sorted_centre_[i] = patches[by_x_[i]].centre;
    sorted_x_[i] = sorted_centre_[i].x();
    slot_[by_x_[i]] = static_cast<std::uint32_t>(i);
  }

  cover_.count.assign(n_, 0);
  cover_.alive.assign(guards_.size(), 1);
  cover_.owner.assign(n_, 0);
  for (std::size_t g = 0; g < guards_.size(); ++g) {
    for (auto id : guards_[g].seen) {
      ++cover_.count[id];
      cover_.owner[id] ^= g;
    }
  }
  sole_by_x_.resize(n_);
  for (std::uint32_t id = 0; id < n_; ++id) note_sole(id);
  cover_.covered = result.covered_measure;
  const double reachable = result.total_measure - result.unreachable_measure;
  cover_.stop = std::min(options.coverage_target * reachable * (1 + 1e-12), result.covered_measure);
  floor0_ = cover_.stop;
  for (std::size_t g = 0; g < guards_.size(); ++g) cover_.own_area.push_back(unique_area(g));
  target_share_ = options.coverage_target * (1 + 1e-12);

  range_ = kernel.constraints().max_range;
  reach_ = range_ * (1 + 1e-5) + 1e-6;
  missed_.resize(options.draws_per_pair);
  drawn_.resize(options.draws_per_pair);
  ok_.resize(options.draws_per_pair);
  rays_.resize(options.draws_per_pair);
  gain_.resize(options.draws_per_move);
  move_to_.resize(options.draws_per_move);
  move_ok_.resize(options.draws_per_move);
  move_rays_.resize(options.draws_per_move);
}

double GuardMerge::unique_area(std::size_t g) const {
  double a = 0.0;
  for (auto id : guards_[g].seen)
    if (cover_.count[id] == 1) a += area_[id];
  return a;
}

void GuardMerge::see(std::uint32_t id, std::size_t g) {
  const std::uint32_t before = cover_.count[id]++;
  if (before == 1) cover_.own_area[cover_.owner[id]] -= area_[id];
  cover_.owner[id] ^= g;
  if (before <= 1) note_sole(id);
  if (before != 0) return;
  cover_.own_area[g] += area_[id];
  cover_.covered += area_[id];
  if (given_up_[id]) cover_.stop += target_share_ * area_[id];
}

void GuardMerge::unsee(std::uint32_t id, std::size_t g) {
  const std::uint32_t after = --cover_.count[id];
  cover_.owner[id] ^= g;
  if (after <= 1) note_sole(id);
  if (after == 1) cover_.own_area[cover_.owner[id]] += area_[id];
  if (after != 0) return;
  cover_.own_area[g] -= area_[id];
  cover_.covered -= area_[id];
  if (given_up_[id]) cover_.stop -= target_share_ * area_[id];
}

void GuardMerge::remove(std::size_t g) {
  cover_.alive[g] = 0;
  for (auto id : guards_[g].seen) unsee(id, g);
}

void GuardMerge::add(const Vec3& v) {
  Guard added;
  added.position = v;
  kernel_.visible_from(added.position, added.seen, nullptr, &st_.rays);
  const std::size_t g = guards_.size();
  cover_.own_area.push_back(0.0);
  for (auto id : added.seen) see(id, g);
  guards_.push_back(std::move(added));
  cover_.alive.push_back(1);
}

bool GuardMerge::replace(std::initializer_list<std::size_t> out, std::span<const Vec3> in) {
  const std::size_t first = guards_.size();
  for (const Vec3& v : in) add(v);
  for (std::size_t g : out) remove(g);
  if (cover_.covered >= cover_.stop * (1 - 1e-12)) return true;
  for (std::size_t g = first; g < guards_.size(); ++g) remove(g);
  for (std::size_t g : out) {
    cover_.alive[g] = 1;
    for (auto id : guards_[g].seen) see(id, g);
  }
  return false;
}

template <class Judge>
void GuardMerge::draw_around(std::span<const std::uint32_t> around, std::uint64_t purpose,
                             std::size_t count, std::vector<Vec3>& at,
                             std::vector<std::uint8_t>& found, std::vector<std::size_t>& cast,
                             const Judge& judge) {
  AreaPick by_area;
  for (auto id : around) by_area.add(area_[id]);
  const std::uint64_t key = pair_key_++;
  parallel_for(count, [&](std::size_t i) {
    Rng rng = Rng::for_item(hash_combine(options_.seed, purpose), key, i);
    const std::size_t k = by_area.pick(rng);
    cast[i] = 1;
    found[i] =
        draw_candidate(kernel_, space_, around[k], CandidateSampling::RayShooting, rng, at[i]);
    judge(i);
  });
}

bool GuardMerge::cover_by_one(std::span<const std::uint32_t> lost, double allowed, Vec3& out) {
  const std::size_t draws = options_.draws_per_pair;
  draw_around(lost, kMergePurpose, draws, drawn_, ok_, rays_, [&](std::size_t i) {
    missed_[i] = ok_[i] ? missed_area(kernel_, drawn_[i], lost, area_, allowed, rays_[i]) : kInf;
  });
  std::size_t best = draws;
  for (std::size_t i = 0; i < draws; ++i) {
    st_.rays += rays_[i];
    if (ok_[i] && missed_[i] <= allowed && (best == draws || missed_[i] < missed_[best])) best = i;
  }
  if (best == draws) return false;
  out = drawn_[best];
  return true;
}

std::vector<std::pair<double, std::size_t>> GuardMerge::nearest(std::size_t g) const {
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t h = 0; h < guards_.size(); ++h) {
    if (h == g || !cover_.alive[h]) continue;
    const double d = (guards_[h].position - guards_[g].position).norm();
    if (d <= 2.0 * range_) near.emplace_back(d, h);
  }
  std::sort(near.begin(), near.end());
  if (near.size() > options_.neighbours) near.resize(options_.neighbours);
  return near;
}

std::vector<std::pair<double, std::size_t>> GuardMerge::by_unique_area() const {
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t g = 0; g < guards_.size(); ++g)
    if (cover_.alive[g]) order.emplace_back(unique_area(g), g);
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  return order;
}

bool GuardMerge::sweep_pairs() {
  bool changed = false;
  for (const auto& [ignored, g] : by_unique_area()) {
    if (!cover_.alive[g] || over_budget()) continue;
    // What g alone holds may simply be given up.
    if (unique_area(g) <= cover_.slack()) {
      remove(g);
      ++st_.dropped;
      changed = true;
      continue;
    }
    for (const auto& [distance, h] : nearest(g)) {
      if (over_budget()) break;
      const auto lost = lost_without(cover_, guards_[g].seen, guards_[h].seen, true);
      if (lost.empty()) continue;  // both redundant together: pruning's job
      const std::uint64_t d = FailedPairs::digest(lost);
      const double slack = cover_.slack();
      if (failed_.known(FailedPairs::key(g, h), d, slack)) continue;
      ++st_.pairs;
      Vec3 v;
      if (!cover_by_one(lost, slack, v) || !replace({g, h}, std::span<const Vec3>(&v, 1))) {
        failed_.record(FailedPairs::key(g, h), d, slack);
        continue;
      }
      ++st_.merges;
      changed = true;
      break;
    }
  }
  return changed;
}

bool GuardMerge::sweep_moves() {
  const std::size_t move_draws = options_.draws_per_move;
  bool changed = false;
  for (const auto& [ignored, g] : by_unique_area()) {
    if (!cover_.alive[g] || over_budget()) continue;
    const auto own = lost_without(cover_, guards_[g].seen, guards_[g].seen, false);
    if (own.empty()) continue;
    // A draw stands within range of one of g's patches, so it sees nothing farther than
    // three ranges from g (the range is measured from patch centres): only the patches in
    // that slab of x are gathered, in x order, and each draw tests only those within range
    // of it in x.
    const Vec3 at = guards_[g].position;
    std::vector<std::uint32_t> others;
    std::vector<double> weight, others_x;
    for (auto k = static_cast<std::size_t>(
             std::lower_bound(sorted_x_.begin(), sorted_x_.end(), at.x() - 3.0 * reach_) -
             sorted_x_.begin());
         k < n_ && sorted_x_[k] <= at.x() + 3.0 * reach_; ++k) {
      const std::size_t sole = sole_by_x_[k];
      if (sole == kNone || sole == g) continue;
      if ((sorted_centre_[k] - at).squaredNorm() > 9.0 * reach_ * reach_) continue;
      const std::uint32_t id = by_x_[k];
      others.push_back(id);
      others_x.push_back(sorted_x_[k]);
      const double held = cover_.own_area[sole];
      weight.push_back(held > 0.0 ? area_[id] / held : 0.0);
    }
    if (others.empty()) continue;
    const double allowed = cover_.slack();
    ++st_.moves_tried;
    draw_around(own, kMovePurpose, move_draws, move_to_, move_ok_, move_rays_, [&](std::size_t i) {
      gain_[i] = 0.0;
      move_ok_[i] = move_ok_[i] && missed_area(kernel_, move_to_[i], own, area_, allowed,
                                               move_rays_[i]) <= allowed;
      if (!move_ok_[i]) return;
      const auto& caster = kernel_.caster();
      const double x = move_to_[i].x();
      const auto from = std::lower_bound(others_x.begin(), others_x.end(), x - reach_);
      const auto to = std::upper_bound(from, others_x.end(), x + reach_);
      for (auto j = static_cast<std::size_t>(from - others_x.begin());
           j < static_cast<std::size_t>(to - others_x.begin()); ++j) {
        if (!kernel_.within_constraints(others[j], move_to_[i])) continue;
        const Segment sl = kernel_.sight_line(others[j], move_to_[i]);
        ++move_rays_[i];
        if (!caster.occluded(sl.from, sl.to)) gain_[i] += weight[j];
      }
    });
    std::size_t best = move_draws;
    for (std::size_t i = 0; i < move_draws; ++i) {
      st_.rays += move_rays_[i];
      if (move_ok_[i] && gain_[i] > 0.0 && (best == move_draws || gain_[i] > gain_[best])) best = i;
    }
    if (best == move_draws) continue;
    if (!replace({g}, std::span<const Vec3>(&move_to_[best], 1))) continue;
    ++st_.moves;
    changed = true;
  }
  return changed;
}

void GuardMerge::resolve_history() {
  if (!options_.resolve) return;
  std::size_t live = 0;
  for (auto a : cover_.alive) live += a;
  std::vector<double> worth(n_);
  for (std::size_t i = 0; i < n_; ++i)
    worth[i] = given_up_[i] ? std::max(0.0, (1 - target_share_) * area_[i]) : area_[i];
  std::vector<std::vector<std::uint32_t>> sets;
  sets.reserve(guards_.size());
  for (const auto& g : guards_) sets.push_back(g.seen);
  const std::vector<std::size_t> chosen = greedy_irredundant_cover(sets, worth, floor0_).chosen;
  if (chosen.size() >= live) return;
  // The exact check, as every change makes it: the chosen sets' coverage against their floor.
  std::vector<std::uint8_t> seen(n_, 0);
  double covered = 0.0, floor = floor0_;
  for (std::size_t c : chosen)
    for (auto id : guards_[c].seen)
      if (!seen[id]) {
        seen[id] = 1;
        covered += area_[id];
        if (given_up_[id]) floor += target_share_ * area_[id];
      }
  if (covered < floor * (1 - 1e-12)) return;
  for (std::size_t g = 0; g < guards_.size(); ++g)
    if (cover_.alive[g]) remove(g);
  for (std::size_t c : chosen) {
    cover_.alive[c] = 1;
    for (auto id : guards_[c].seen) see(id, c);
  }
  st_.resolved = live - chosen.size();
}

void GuardMerge::write_back() {
  std::vector<Guard> kept;
  for (std::size_t g = 0; g < guards_.size(); ++g)
    if (cover_.alive[g]) kept.push_back(std::move(guards_[g]));
  guards_ = std::move(kept);
  std::vector<double> seen_area(guards_.size(), 0.0);
  for (std::size_t g = 0; g < guards_.size(); ++g)
    for (auto id : guards_[g].seen) seen_area[g] += area_[id];
  const auto keep = redundant_guard_filter(
      guards_.size(), n_, [&](std::size_t g) -> const auto& { return guards_[g].seen; },
      [&](std::size_t g) { return seen_area[g]; });
  result_.pruned += keep_flagged(guards_, keep);
  result_.unreachable_measure = tally_coverage(
      guards_, n_, [&](std::uint32_t id) { return area_[id]; }, &Guard::new_area, &Guard::seen_area,
      result_.covered, result_.covered_measure, result_.unreachable);
}

MergeStats GuardMerge::run() {
  // A round: pair sweeps, then moves with drops and merges tried again after each sweep that
  // moved a guard (moves change which guards overlap). When a round stops short of the budget
  // (a local optimum, not a lack of rays), the rest is spent on more rounds: every batch draws
  // from new streams, and the failed-pair memo is cleared, so the pairs get fresh draws too.
  for (std::size_t round = 0; round <= options_.max_passes && !over_budget(); ++round) {
    const std::size_t changes = st_.merges + st_.dropped + st_.moves;
    if (round > 0) failed_.clear();
    for (std::size_t pass = 0; pass < options_.max_passes && !over_budget(); ++pass)
      if (!sweep_pairs()) break;
    for (std::size_t pass = 0; options_.moves && pass < options_.max_passes && !over_budget();
         ++pass) {
      if (!sweep_moves()) break;
      for (std::size_t again = 0; again < options_.max_passes && !over_budget(); ++again)
        if (!sweep_pairs()) break;
    }
    if (round > 0 && st_.merges + st_.dropped + st_.moves == changes) break;
  }
  st_.budget_hit = rays_spent();
  resolve_history();
  if (st_.merges + st_.dropped + st_.moves + st_.resolved > 0) write_back();
  st_.after = guards_.size();
  st_.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  return st_;
}

}  // namespace

MergeStats merge_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                        const MergeOptions& options, GuardResult& result) {
  return GuardMerge(kernel, space, options, result).run();
}

}  // namespace sightline
