#include "core/guards/view_merge.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>

#include "core/camera/frustum.hpp"
#include "core/camera/orientation_choice.hpp"
#include "core/guards/area_pick.hpp"
#include "core/guards/failed_pairs.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/parallel.hpp"
#include "core/patch_mask.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

constexpr std::uint64_t kViewMergePurpose = 0x7669'6577'6d72'6721ull;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// What a change (live items `out` replaced by one candidate) would do, relative to now.
struct Change {
  double slack = -kInf;  // area meeting the rule less the floor, after the change
  std::uint32_t item = kNone;
};

// The step's state and its named steps; merge_view_guards() runs it once. Items are every
// viewpoint known (the pool, the guards, accepted fresh draws); the live ones are the guards.
// Every change goes through replace(), which keeps the per-patch views, the rule and the floor
// exact.
class ViewMerge {
 public:
  ViewMerge(const VisibilityKernel& kernel, const FreeSpace& space, const CameraModel* camera,
            const MultiViewRule& rule, double floor_area, std::span<const std::uint8_t> unreachable,
            double target_share, std::vector<PoolView> pool, const ViewMergeOptions& options,
            std::vector<Guard>& guards);
  ViewMergeStats run();

 private:
  struct Item {
    Pose pose;
    std::vector<std::uint32_t> seen;
  };
  // The patches whose rule a removal of `out` would break: lost_ (ascending), marked with
  // stamp_ in lost_mark_; loss_ their area, fall_ the floor's fall (marked patches only the
  // removed items saw).
  void lose(std::uint32_t a, std::uint32_t b);
  // The slack after replacing `out` (lose() just ran for them) by a viewpoint at `at` whose
  // visible set `seen` holds at least every lost or unmet patch it sees.
  double slack_after(std::uint32_t a, std::uint32_t b, const Vec3& at,
                     std::span<const std::uint32_t> seen) const;
  // Does patch i meet the rule with its live views but those of items a and b (kNone: none),
  // plus one from `extra` (nullptr: none)?
  bool meets_with(std::uint32_t i, std::uint32_t a, std::uint32_t b, const Vec3* extra) const;
  Vec3 direction(const Vec3& from, std::uint32_t i) const {
    const Vec3 d = from - centre_[i];
    const double len = d.norm();
    return len > 0 ? Vec3(d / len) : Vec3::UnitZ();
  }
  double slack() const { return met_area_ - floor_; }
  double tolerance() const { return 1e-12 * std::max(floor_, 1.0); }
  // Replaces the live items `out` by `in`; the rule is recomputed on every touched patch. When
  // the area meeting it falls below the floor the change is undone and false returned.
  bool replace(std::span<const std::uint32_t> out, std::span<const std::uint32_t> in);
  void apply(std::span<const std::uint32_t> out, std::span<const std::uint32_t> in);
  std::uint32_t add_item(const Pose& pose, std::vector<std::uint32_t> seen);
  // The most constrained lost patch: the one fewest items see (ties to the lower id).
  std::uint32_t narrowest_lost() const;
  // The best of the (capped) items that see patch p, not live, as the replacement of a and b
  // (b = kNone: of a alone).
  Change best_from_pool(std::uint32_t p, std::uint32_t a, std::uint32_t b);
  // The best of draws_per_pair fresh viewpoints around the lost patches, as the replacement
  // of a and b; its full visible set is computed and it becomes an item.
  Change best_drawn(std::uint32_t a, std::uint32_t b);
  bool over_budget() const {
    return (options_.ray_budget > 0 && st_.rays >= options_.ray_budget) || options_.stop.expired();
  }
  // Live items, those whose removal loses least first (the likeliest to go).
  std::vector<std::uint32_t> by_loss();
  std::vector<std::uint32_t> nearest(std::uint32_t g) const;
  bool sweep_drops();
  // Merges by the pool's viewpoints, or (draw) by fresh ones only.
  bool sweep_pairs(bool draw);
  bool sweep_moves();
  void write_back();

  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  const VisibilityKernel& kernel_;
  const FreeSpace& space_;
  const CameraModel* camera_;
  MultiViewRule rule_;
  const ViewMergeOptions& options_;
  std::vector<Guard>& guards_;
  ViewMergeStats st_;
  std::size_t n_;
  std::vector<Vec3> centre_;
  std::vector<double> area_;
  std::vector<Item> items_;
  std::vector<std::uint8_t> live_;                   // per item
  std::vector<std::uint32_t> order_;                 // live items, in guard order
  std::vector<std::vector<std::uint32_t>> viewers_;  // per patch: the live items that see it
  std::vector<std::vector<std::uint32_t>> index_;    // per patch: every item that sees it
  std::vector<std::uint8_t> met_;
  // Patches the loop marked unreachable that no guard saw: when one comes into view, the
  // reachable base grows and the floor rises by the target share of its area.
  std::vector<std::uint8_t> marked_;
  double share_;
  double met_area_ = 0.0;
  double floor_ = 0.0;
  double range_;
  std::uint64_t batch_ = 0;  // numbers the draw batches: keys the draw streams

  std::vector<std::uint32_t> lost_;
  std::vector<std::uint32_t> lost_mark_;
  std::uint32_t stamp_ = 0;
  double loss_ = 0.0, fall_ = 0.0;

  // Pairs (and single guards, b = a) that found no change (core/guards/failed_pairs.hpp),
  // keyed on what they lose and the slack then.
  FailedPairs failed_;
  bool known_failure(std::uint64_t key) const {
    return failed_.known(key, FailedPairs::digest(lost_), slack());
  }
  void record_failure(std::uint64_t key) {
    failed_.record(key, FailedPairs::digest(lost_), slack());
  }
};

ViewMerge::ViewMerge(const VisibilityKernel& kernel, const FreeSpace& space,
                     const CameraModel* camera, const MultiViewRule& rule, double floor_area,
                     std::span<const std::uint8_t> unreachable, double target_share,
                     std::vector<PoolView> pool, const ViewMergeOptions& options,
                     std::vector<Guard>& guards)
    : kernel_(kernel),
      space_(space),
      camera_(camera),
      rule_(rule),
      options_(options),
      guards_(guards),
      n_(kernel.patches().patches.size()),
      share_(target_share),
      range_(kernel.constraints().max_range) {
  rule_.prepare();
  st_.before = guards.size();
  for (const auto& p : kernel.patches().patches) {
    centre_.push_back(p.centre);
    area_.push_back(p.area);
  }
  viewers_.resize(n_);
  index_.resize(n_);
  met_.assign(n_, 0);
  lost_mark_.assign(n_, 0);
  items_.reserve(pool.size() + guards.size());
  // A pool viewpoint at a guard's pose is that guard: as a second item it could become a second
  // guard there, two views of one photo (the audit counts identical viewpoints once).
  auto same = [&](const Pose& a, const Pose& b) {
    return a.position == b.position &&
           (!camera || (a.view.yaw_deg == b.view.yaw_deg && a.view.pitch_deg == b.view.pitch_deg));
  };
  for (auto& p : pool)
    if (std::none_of(guards.begin(), guards.end(), [&](const Guard& g) {
          return same(p.pose, Pose{g.position, g.view});
        }))
      add_item(p.pose, std::move(p.seen));
  for (auto& g : guards) {
    const std::uint32_t id = add_item(Pose{g.position, g.view}, g.seen);
    live_[id] = 1;
    order_.push_back(id);
    for (auto i : items_[id].seen) viewers_[i].push_back(id);
  }
  marked_.assign(n_, 0);
  for (std::size_t i = 0; i < n_; ++i) {
    if (i < unreachable.size() && unreachable[i] && viewers_[i].empty()) marked_[i] = 1;
    met_[i] = meets_with(static_cast<std::uint32_t>(i), kNone, kNone, nullptr);
    if (met_[i]) met_area_ += area_[i];
  }
  floor_ = std::min(floor_area, met_area_);
}

std::uint32_t ViewMerge::add_item(const Pose& pose, std::vector<std::uint32_t> seen) {
  const auto id = static_cast<std::uint32_t>(items_.size());
  for (auto i : seen) index_[i].push_back(id);
  items_.push_back({pose, std::move(seen)});
  live_.push_back(0);
  return id;
}

bool ViewMerge::meets_with(std::uint32_t i, std::uint32_t a, std::uint32_t b,
                           const Vec3* extra) const {
  thread_local std::vector<Vec3> dirs;
  dirs.clear();
  for (auto v : viewers_[i])
    if (v != a && v != b) dirs.push_back(direction(items_[v].pose.position, i));
  if (extra) dirs.push_back(direction(*extra, i));
  if (dirs.size() < rule_.views) return false;
  if (!rule_.multiview()) return true;
  for (std::size_t x = 0; x < dirs.size(); ++x)
    for (std::size_t y = x + 1; y < dirs.size(); ++y)
      if (rule_.pair_ok(dirs[x], dirs[y])) return true;
  return false;
}

void ViewMerge::lose(std::uint32_t a, std::uint32_t b) {
  lost_.clear();
  loss_ = fall_ = 0.0;
  ++stamp_;
  auto visit = [&](std::uint32_t i) {
    if (met_[i] && !meets_with(i, a, b, nullptr)) {
      lost_.push_back(i);
      lost_mark_[i] = stamp_;
      loss_ += area_[i];
    }
    if (marked_[i] && std::all_of(viewers_[i].begin(), viewers_[i].end(),
                                  [&](std::uint32_t v) { return v == a || v == b; }))
      fall_ += share_ * area_[i];
  };
  const auto& sa = items_[a].seen;
  if (b == kNone) {
    for (auto i : sa) visit(i);
    return;
  }
  const auto& sb = items_[b].seen;
  std::size_t x = 0, y = 0;
  while (x < sa.size() || y < sb.size()) {
    if (y == sb.size() || (x < sa.size() && sa[x] < sb[y])) {
      visit(sa[x++]);
    } else if (x == sa.size() || sb[y] < sa[x]) {
      visit(sb[y++]);
    } else {
      visit(sa[x]);
      ++x, ++y;
    }
  }
}

double ViewMerge::slack_after(std::uint32_t a, std::uint32_t b, const Vec3& at,
                              std::span<const std::uint32_t> seen) const {
  double s = slack() - loss_ + fall_;
  for (auto i : seen) {
    const bool lost = lost_mark_[i] == stamp_;
    if ((lost || !met_[i]) && meets_with(i, a, b, &at)) s += area_[i];
    if (marked_[i] && std::all_of(viewers_[i].begin(), viewers_[i].end(),
                                  [&](std::uint32_t v) { return v == a || v == b; }))
      s -= share_ * area_[i];  // seen after all: the floor rises (or does not fall)
  }
  return s;
}

void ViewMerge::apply(std::span<const std::uint32_t> out, std::span<const std::uint32_t> in) {
  thread_local std::vector<std::uint32_t> touched;
  touched.clear();
  ++stamp_;  // lost_ is stale after a change
  auto touch = [&](std::uint32_t i) {
    if (lost_mark_[i] == stamp_) return;
    lost_mark_[i] = stamp_;
    touched.push_back(i);
    if (marked_[i] && !viewers_[i].empty()) floor_ -= share_ * area_[i];
  };
  for (auto g : out)
    for (auto i : items_[g].seen) touch(i);
  for (auto g : in)
    for (auto i : items_[g].seen) touch(i);
  for (auto g : out) {
    live_[g] = 0;
    order_.erase(std::find(order_.begin(), order_.end(), g));
    for (auto i : items_[g].seen) std::erase(viewers_[i], g);
  }
  for (auto g : in) {
    live_[g] = 1;
    order_.push_back(g);
    for (auto i : items_[g].seen) viewers_[i].push_back(g);
  }
  for (auto i : touched) {
    if (marked_[i] && !viewers_[i].empty()) floor_ += share_ * area_[i];
    const bool now = meets_with(i, kNone, kNone, nullptr);
    if (now != static_cast<bool>(met_[i])) met_area_ += now ? area_[i] : -area_[i];
    met_[i] = now;
  }
  ++stamp_;
}

bool ViewMerge::replace(std::span<const std::uint32_t> out, std::span<const std::uint32_t> in) {
  const std::vector<std::uint32_t> order = order_;
  apply(out, in);
  if (slack() >= -tolerance()) return true;
  apply(in, out);
  order_ = order;  // the guards keep their order
  return false;
}

std::uint32_t ViewMerge::narrowest_lost() const {
  std::uint32_t best = kNone;
  for (auto i : lost_)
    if (best == kNone || index_[i].size() < index_[best].size()) best = i;
  return best;
}

Change ViewMerge::best_from_pool(std::uint32_t p, std::uint32_t a, std::uint32_t b) {
  std::vector<std::uint32_t> cands;
  for (auto c : index_[p])
    if (!live_[c]) cands.push_back(c);
  const std::size_t cap = options_.pool_per_pair;
  if (cands.size() > cap) {
    // An even spread over the pool's order (the loop's rounds), deterministic.
    std::vector<std::uint32_t> spread;
    for (std::size_t j = 0; j < cap; ++j) spread.push_back(cands[j * cands.size() / cap]);
    cands = std::move(spread);
  }
  std::vector<double> s(cands.size());
  parallel_for(cands.size(), [&](std::size_t j) {
    const Item& it = items_[cands[j]];
    s[j] = slack_after(a, b, it.pose.position, it.seen);
  });
  Change best;
  for (std::size_t j = 0; j < cands.size(); ++j)
    if (s[j] > best.slack) best = {s[j], cands[j]};
  return best;
}

Change ViewMerge::best_drawn(std::uint32_t a, std::uint32_t b) {
  const std::size_t draws = options_.draws_per_pair;
  if (draws == 0 || lost_.empty()) return {};
  // Only the lost patches and those not meeting the rule can change: the rest are skipped.
  PatchMask skip(n_);
  for (std::size_t i = 0; i < n_; ++i)
    if (met_[i] && lost_mark_[i] != stamp_) skip.set(i);
  AreaPick by_area;
  for (auto i : lost_) by_area.add(area_[i]);
  std::vector<Pose> at(draws);
  std::vector<std::uint8_t> ok(draws, 0);
  std::vector<double> s(draws, -kInf);
  std::vector<std::size_t> rays(draws, 0);
  const std::uint64_t key = batch_++;
  parallel_for(draws, [&](std::size_t d) {
    Rng rng = Rng::for_item(hash_combine(options_.seed, kViewMergePurpose), key, d);
    const std::uint32_t p = lost_[by_area.pick(rng)];
    ++rays[d];  // the draw's ray
    if (!draw_candidate(kernel_, space_, p, CandidateSampling::RayShooting, rng, at[d].position))
      return;
    std::vector<std::uint32_t> seen;
    if (camera_) {
      // Aimed to hold the most lost area (occlusion aside), the drawn-for patch in view.
      std::vector<Vec3> offsets;
      std::vector<double> w;
      patch_offsets(kernel_.patches(), at[d].position, lost_, offsets, w);
      const auto view = best_orientation(*camera_, centre_[p] - at[d].position, offsets, w);
      if (!view) return;
      at[d].view = *view;
      kernel_.visible_from(Frustum(at[d], *camera_), seen, &skip, &rays[d]);
    } else {
      kernel_.visible_from(at[d].position, seen, &skip, &rays[d]);
    }
    ok[d] = 1;
    s[d] = slack_after(a, b, at[d].position, seen);
  });
  std::size_t best = draws;
  for (std::size_t d = 0; d < draws; ++d) {
    st_.rays += rays[d];
    if (ok[d] && (best == draws || s[d] > s[best])) best = d;
  }
  st_.draws += draws;
  if (best == draws || s[best] < -tolerance()) return {};
  std::vector<std::uint32_t> seen;
  if (camera_)
    kernel_.visible_from(Frustum(at[best], *camera_), seen, nullptr, &st_.rays);
  else
    kernel_.visible_from(at[best].position, seen, nullptr, &st_.rays);
  return {s[best], add_item(at[best], std::move(seen))};
}

std::vector<std::uint32_t> ViewMerge::by_loss() {
  std::vector<double> loss(order_.size());
  parallel_for(order_.size(), [&](std::size_t k) {
    const std::uint32_t g = order_[k];
    double l = 0.0;
    for (auto i : items_[g].seen)
      if (met_[i] && !meets_with(i, g, kNone, nullptr)) l += area_[i];
    loss[k] = l;
  });
  std::vector<std::size_t> rank(order_.size());
  std::iota(rank.begin(), rank.end(), std::size_t{0});
  std::stable_sort(rank.begin(), rank.end(),
                   [&](std::size_t x, std::size_t y) { return loss[x] < loss[y]; });
  std::vector<std::uint32_t> out;
  for (std::size_t k : rank) out.push_back(order_[k]);
  return out;
}

std::vector<std::uint32_t> ViewMerge::nearest(std::uint32_t g) const {
  std::vector<std::pair<double, std::uint32_t>> near;
  const Vec3& at = items_[g].pose.position;
  for (auto h : order_) {
    if (h == g) continue;
    const double d = (items_[h].pose.position - at).norm();
    if (d <= 2.0 * range_) near.emplace_back(d, h);
  }
  std::sort(near.begin(), near.end());
  if (near.size() > options_.neighbours) near.resize(options_.neighbours);
  std::vector<std::uint32_t> out;
  for (const auto& [d, h] : near) out.push_back(h);
  return out;
}

bool ViewMerge::sweep_drops() {
  bool changed = false;
  for (auto g : by_loss()) {
    if (order_.size() <= 1) break;
    const std::uint32_t out[] = {g};
    if (replace(out, {})) {
      ++st_.dropped;
      changed = true;
    }
  }
  return changed;
}

bool ViewMerge::sweep_pairs(bool draw) {
  bool changed = false;
  for (auto g : by_loss()) {
    if (!live_[g]) continue;
    for (auto h : nearest(g)) {
      if (over_budget()) return changed;
      lose(g, h);
      if (lost_.empty()) continue;  // both redundant together: the drops' job
      const std::uint64_t key = FailedPairs::key(g, h);
      if (known_failure(key)) continue;
      ++st_.pairs;
      const std::uint32_t out[] = {g, h};
      // The pool's viewpoints were tried before the draws began (pool_rounds).
      const Change c = draw ? best_drawn(g, h) : best_from_pool(narrowest_lost(), g, h);
      const std::uint32_t in[] = {c.item};
      if (c.item == kNone || c.slack < -tolerance() || !replace(out, in)) {
        lose(g, h);  // the memo keys on what the pair loses now
        record_failure(key);
        continue;
      }
      ++st_.merges;
      st_.from_draws += draw;
      changed = true;
      break;
    }
  }
  return changed;
}

bool ViewMerge::sweep_moves() {
  bool changed = false;
  const double total = kernel_.patches().total_area;
  for (auto g : by_loss()) {
    if (!live_[g] || over_budget()) continue;
    lose(g, kNone);
    if (lost_.empty()) continue;
    const std::uint64_t key = FailedPairs::key(g, g);
    if (known_failure(key)) continue;
    const double before = slack();
    const Change c = best_from_pool(narrowest_lost(), g, kNone);
    const std::uint32_t out[] = {g};
    const std::uint32_t in[] = {c.item};
    // Only a real gain: moves then never cycle (the slack rises with each).
    if (c.item == kNone || c.slack <= before + 1e-9 * total || !replace(out, in)) {
      record_failure(key);
      continue;
    }
    ++st_.moves;
    changed = true;
  }
  return changed;
}

void ViewMerge::write_back() {
  std::vector<Guard> out;
  for (auto g : order_) {
    Guard guard;
    guard.position = items_[g].pose.position;
    if (camera_) guard.view = items_[g].pose.view;
    guard.seen = items_[g].seen;
    for (auto i : guard.seen)
      if (met_[i] && !meets_with(i, g, kNone, nullptr)) guard.new_area += area_[i];
    out.push_back(std::move(guard));
  }
  guards_ = std::move(out);
}

ViewMergeStats ViewMerge::run() {
  if (order_.size() > 1) {
    // The pool first (no rays): drops, merges and relocations while they change something.
    // Then fresh draws for the pairs the pool could not merge, each merge followed by the
    // pool's steps again, while the ray budget lasts.
    auto pool_rounds = [&] {
      for (std::size_t round = 0; round < options_.max_passes && !over_budget(); ++round) {
        bool changed = sweep_drops();
        changed = sweep_pairs(false) || changed;
        if (options_.moves) changed = sweep_moves() || changed;
        if (!changed) break;
      }
    };
    pool_rounds();
    for (std::size_t round = 0; round < options_.max_passes && !over_budget(); ++round) {
      failed_.clear();  // the pool's failures: now tried with draws
      if (!sweep_pairs(true)) break;
      pool_rounds();
    }
    sweep_drops();  // the pruning again, after a stop by the budget too (drops cast no rays)
  }
  st_.budget_hit = options_.ray_budget > 0 && st_.rays >= options_.ray_budget;
  if (st_.merges + st_.moves + st_.dropped > 0) write_back();
  st_.after = guards_.size();
  st_.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  return st_;
}

}  // namespace

ViewMergeStats merge_view_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                                 const CameraModel* camera, const MultiViewRule& rule,
                                 double floor_area, std::span<const std::uint8_t> unreachable,
                                 double target_share, std::vector<PoolView> pool,
                                 const ViewMergeOptions& options, std::vector<Guard>& guards) {
  return ViewMerge(kernel, space, camera, rule, floor_area, unreachable, target_share,
                   std::move(pool), options, guards)
      .run();
}

}  // namespace sightline
