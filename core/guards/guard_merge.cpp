#include "core/guards/guard_merge.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "core/guards/area_pick.hpp"
#include "core/guards/covering_loop.hpp"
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

}  // namespace

MergeStats merge_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                        const MergeOptions& options, GuardResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  MergeStats st;
  st.before = result.guards.size();
  const auto& patches = kernel.patches().patches;
  const std::size_t n = patches.size();
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) area[i] = patches[i].area;

  // Patches in order of their centres' x (ties by id), with their centres in that order:
  // relocation gathers a slab of them, reading memory in sequence.
  std::vector<std::uint32_t> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0u);
  std::sort(by_x.begin(), by_x.end(), [&](std::uint32_t a, std::uint32_t b) {
    const double xa = patches[a].centre.x(), xb = patches[b].centre.x();
    return xa < xb || (xa == xb && a < b);
  });
  std::vector<Vec3> sorted_centre(n);
  std::vector<double> sorted_x(n);
  std::vector<std::uint32_t> slot(n);  // a patch's place in that order
  for (std::size_t i = 0; i < n; ++i) {
    sorted_centre[i] = patches[by_x[i]].centre;
    sorted_x[i] = sorted_centre[i].x();
    slot[by_x[i]] = static_cast<std::uint32_t>(i);
  }

  auto& guards = result.guards;
  Cover cover;
  cover.count.assign(n, 0);
  cover.alive.assign(guards.size(), 1);
  cover.owner.assign(n, 0);
  for (std::size_t g = 0; g < guards.size(); ++g) {
    for (auto id : guards[g].seen) {
      ++cover.count[id];
      cover.owner[id] ^= g;
    }
  }
  // In the x order: the one guard that sees the patch, or none (relocation reads these).
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> sole_by_x(n);
  auto note_sole = [&](std::uint32_t id) {
    sole_by_x[slot[id]] = cover.count[id] == 1 ? cover.owner[id] : kNone;
  };
  for (std::uint32_t id = 0; id < n; ++id) note_sole(id);
  cover.covered = result.covered_area;
  const double reachable = result.total_area - result.unreachable_area;
  cover.stop = std::min(options.coverage_target * reachable * (1 + 1e-12), result.covered_area);
  const double floor0 = cover.stop;  // the floor with no given-up patch seen

  auto unique_area = [&](std::size_t g) {
    double a = 0.0;
    for (auto id : guards[g].seen)
      if (cover.count[id] == 1) a += area[id];
    return a;
  };
  for (std::size_t g = 0; g < guards.size(); ++g) cover.own_area.push_back(unique_area(g));
  // A patch the loop gave up as unreachable that a new viewpoint sees becomes reachable: the
  // floor rises by the target share of it (and falls back if it is lost again).
  const std::vector<std::uint8_t>& given_up = result.unreachable;
  const double target_share = options.coverage_target * (1 + 1e-12);
  // Guard g comes to see patch id, or no longer sees it.
  auto see = [&](std::uint32_t id, std::size_t g) {
    const std::uint32_t before = cover.count[id]++;
    if (before == 1) cover.own_area[cover.owner[id]] -= area[id];
    cover.owner[id] ^= g;
    if (before <= 1) note_sole(id);
    if (before != 0) return;
    cover.own_area[g] += area[id];
    cover.covered += area[id];
    if (given_up[id]) cover.stop += target_share * area[id];
  };
  auto unsee = [&](std::uint32_t id, std::size_t g) {
    const std::uint32_t after = --cover.count[id];
    cover.owner[id] ^= g;
    if (after <= 1) note_sole(id);
    if (after == 1) cover.own_area[cover.owner[id]] += area[id];
    if (after != 0) return;
    cover.own_area[g] -= area[id];
    cover.covered -= area[id];
    if (given_up[id]) cover.stop -= target_share * area[id];
  };
  auto remove = [&](std::size_t g) {
    cover.alive[g] = 0;
    for (auto id : guards[g].seen) unsee(id, g);
  };
  // A new guard at v with its full visible set.
  auto add = [&](const Vec3& v) {
    Guard added;
    added.position = v;
    kernel.visible_from(added.position, added.seen, nullptr, &st.rays);
    const std::size_t g = guards.size();
    cover.own_area.push_back(0.0);
    for (auto id : added.seen) see(id, g);
    guards.push_back(std::move(added));
    cover.alive.push_back(1);
  };
  // Replaces guards by new viewpoints (full visible sets). The draws' tests judge a patch as the
  // kernel does; should the new sets still fall short of the floor, the change is undone.
  auto replace = [&](std::initializer_list<std::size_t> out, std::span<const Vec3> in) {
    const std::size_t first = guards.size();
    for (const Vec3& v : in) add(v);
    for (std::size_t g : out) remove(g);
    if (cover.covered >= cover.stop * (1 - 1e-12)) return true;
    for (std::size_t g = first; g < guards.size(); ++g) remove(g);
    for (std::size_t g : out) {
      cover.alive[g] = 1;
      for (auto id : guards[g].seen) see(id, g);
    }
    return false;
  };
  auto rays_spent = [&] { return options.ray_budget > 0 && st.rays >= options.ray_budget; };
  // Every change keeps the floor, so the step may stop between any two of them.
  auto over_budget = [&] { return rays_spent() || options.deadline.expired(); };

  const double range = kernel.constraints().max_range;
  // The range with a margin for the kernel's float test (infinite stays infinite).
  const double reach = range * (1 + 1e-5) + 1e-6;
  const std::size_t draws = options.draws_per_pair;
  std::vector<double> missed(draws);
  std::vector<Vec3> drawn(draws);
  std::vector<std::uint8_t> ok(draws);
  std::vector<std::size_t> rays(draws);
  std::uint64_t pair_key = 0;  // numbers the draw batches, in order: keys the draw streams
  // One batch of `count` draws in parallel, each from its own stream (purpose, batch, draw), so
  // the batch is the same on any thread count: draw i picks a patch of `around` by area and
  // shoots a free viewpoint at[i] that sees it (found[i]; cast[i] = 1, the draw's ray), then
  // `judge(i)` scores it.
  auto draw_around = [&](std::span<const std::uint32_t> around, std::uint64_t purpose,
                         std::size_t count, std::vector<Vec3>& at, std::vector<std::uint8_t>& found,
                         std::vector<std::size_t>& cast, const auto& judge) {
    AreaPick by_area;
    for (auto id : around) by_area.add(area[id]);
    const std::uint64_t key = pair_key++;
    parallel_for(count, [&](std::size_t i) {
      Rng rng = Rng::for_item(hash_combine(options.seed, purpose), key, i);
      const std::size_t k = by_area.pick(rng);
      cast[i] = 1;
      found[i] =
          draw_candidate(kernel, space, around[k], CandidateSampling::RayShooting, rng, at[i]);
      judge(i);
    });
  };
  // The best of `draws` viewpoints drawn around `lost` (a patch chosen by area, seen by
  // construction) that sees all of it but `allowed` area: the fewest missed, ties to the first.
  auto cover_by_one = [&](std::span<const std::uint32_t> lost, double allowed, Vec3& out) {
    draw_around(lost, kMergePurpose, draws, drawn, ok, rays, [&](std::size_t i) {
      missed[i] = ok[i] ? missed_area(kernel, drawn[i], lost, area, allowed, rays[i]) : kInf;
    });
    std::size_t best = draws;
    for (std::size_t i = 0; i < draws; ++i) {
      st.rays += rays[i];
      if (ok[i] && missed[i] <= allowed && (best == draws || missed[i] < missed[best])) best = i;
    }
    if (best == draws) return false;
    out = drawn[best];
    return true;
  };
  // The nearest live guards to g (ties to the lower index); beyond twice the range no single
  // viewpoint sees both guards' patches.
  auto nearest = [&](std::size_t g) {
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t h = 0; h < guards.size(); ++h) {
      if (h == g || !cover.alive[h]) continue;
      const double d = (guards[h].position - guards[g].position).norm();
      if (d <= 2.0 * range) near.emplace_back(d, h);
    }
    std::sort(near.begin(), near.end());
    if (near.size() > options.neighbours) near.resize(options.neighbours);
    return near;
  };
  // Guards that hold least on their own first: the likeliest to go.
  auto by_unique_area = [&] {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t g = 0; g < guards.size(); ++g)
      if (cover.alive[g]) order.emplace_back(unique_area(g), g);
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    return order;
  };

  // Pairs that found no merge, with what they would have lost and the slack then: tried
  // again only once either changed (the same draw test on the same patches rarely turns out
  // otherwise; the rays go to pairs and moves with new chances instead).
  struct Failed {
    std::uint64_t lost = 0;
    double slack = 0.0;
  };
  std::unordered_map<std::uint64_t, Failed> failed;
  auto pair_id = [](std::size_t g, std::size_t h) {
    return static_cast<std::uint64_t>(std::min(g, h)) << 32 | std::max(g, h);
  };
  auto digest = [](const std::vector<std::uint32_t>& ids) {
    std::uint64_t d = ids.size();
    for (auto id : ids) d = hash_combine(d, id);
    return d;
  };

  // Drops and pair merges, one sweep over the guards; true when something changed.
  auto sweep_pairs = [&] {
    bool changed = false;
    for (const auto& [ignored, g] : by_unique_area()) {
      if (!cover.alive[g] || over_budget()) continue;
      // What g alone holds may simply be given up.
      if (unique_area(g) <= cover.slack()) {
        remove(g);
        ++st.dropped;
        changed = true;
        continue;
      }
      for (const auto& [distance, h] : nearest(g)) {
        if (over_budget()) break;
        const auto lost = lost_without(cover, guards[g].seen, guards[h].seen, true);
        if (lost.empty()) continue;  // both redundant together: pruning's job
        const std::uint64_t d = digest(lost);
        const double slack = cover.slack();
        if (const auto it = failed.find(pair_id(g, h));
            it != failed.end() && it->second.lost == d && it->second.slack >= slack)
          continue;
        ++st.pairs;
        Vec3 v;
        if (!cover_by_one(lost, slack, v) || !replace({g, h}, std::span<const Vec3>(&v, 1))) {
          failed[pair_id(g, h)] = {d, slack};
          continue;
        }
        ++st.merges;
        changed = true;
        break;
      }
    }
    return changed;
  };

  // Relocation, one sweep: each guard moves to the best of `draws_per_move` viewpoints drawn
  // around its uniquely seen patches that still see them (but for the slack): the one that sees
  // most of the other guards' unique patches, each weighted by its area over its guard's unique
  // area (a guard nearly taken over counts most). Overlaps grow, so drops and merges open up
  // (two moves can do what replacing three guards by two would). True when a guard moved.
  const std::size_t move_draws = options.draws_per_move;
  std::vector<double> gain(move_draws);
  std::vector<Vec3> move_to(move_draws);
  std::vector<std::uint8_t> move_ok(move_draws);
  std::vector<std::size_t> move_rays(move_draws);
  auto sweep_moves = [&] {
    bool changed = false;
    for (const auto& [ignored, g] : by_unique_area()) {
      if (!cover.alive[g] || over_budget()) continue;
      const auto own = lost_without(cover, guards[g].seen, guards[g].seen, false);
      if (own.empty()) continue;
      // A draw stands within range of one of g's patches, so it sees nothing farther than
      // three ranges from g (the range is measured from patch centres): only the patches in
      // that slab of x are gathered, in x order, and each draw tests only those within range
      // of it in x.
      const Vec3 at = guards[g].position;
      std::vector<std::uint32_t> others;
      std::vector<double> weight, others_x;
      for (auto k = static_cast<std::size_t>(
               std::lower_bound(sorted_x.begin(), sorted_x.end(), at.x() - 3.0 * reach) -
               sorted_x.begin());
           k < n && sorted_x[k] <= at.x() + 3.0 * reach; ++k) {
        const std::size_t sole = sole_by_x[k];
        if (sole == kNone || sole == g) continue;
        if ((sorted_centre[k] - at).squaredNorm() > 9.0 * reach * reach) continue;
        const std::uint32_t id = by_x[k];
        others.push_back(id);
        others_x.push_back(sorted_x[k]);
        const double held = cover.own_area[sole];
        weight.push_back(held > 0.0 ? area[id] / held : 0.0);
      }
      if (others.empty()) continue;
      const double allowed = cover.slack();
      ++st.moves_tried;
      draw_around(own, kMovePurpose, move_draws, move_to, move_ok, move_rays, [&](std::size_t i) {
        gain[i] = 0.0;
        move_ok[i] = move_ok[i] &&
                     missed_area(kernel, move_to[i], own, area, allowed, move_rays[i]) <= allowed;
        if (!move_ok[i]) return;
        const auto& caster = kernel.caster();
        const double x = move_to[i].x();
        const auto from = std::lower_bound(others_x.begin(), others_x.end(), x - reach);
        const auto to = std::upper_bound(from, others_x.end(), x + reach);
        for (auto j = static_cast<std::size_t>(from - others_x.begin());
             j < static_cast<std::size_t>(to - others_x.begin()); ++j) {
          if (!kernel.within_constraints(others[j], move_to[i])) continue;
          const Segment sl = kernel.sight_line(others[j], move_to[i]);
          ++move_rays[i];
          if (!caster.occluded(sl.from, sl.to)) gain[i] += weight[j];
        }
      });
      std::size_t best = move_draws;
      for (std::size_t i = 0; i < move_draws; ++i) {
        st.rays += move_rays[i];
        if (move_ok[i] && gain[i] > 0.0 && (best == move_draws || gain[i] > gain[best])) best = i;
      }
      if (best == move_draws) continue;
      if (!replace({g}, std::span<const Vec3>(&move_to[best], 1))) continue;
      ++st.moves;
      changed = true;
    }
    return changed;
  };

  // The cover solved again over every viewpoint whose full visible set the step holds: the
  // loop's guards and each merged or moved one, live or not (a guard moved away may still be
  // the better choice next to a later one). Greedy set cover up to the floor, then redundancy
  // pruning; taken when it keeps fewer guards. No rays. A given-up patch raises the floor by
  // the target share of it when seen, so it counts the rest of its area.
  auto resolve_history = [&] {
    if (!options.resolve) return;
    std::size_t live = 0;
    for (auto a : cover.alive) live += a;
    std::vector<double> worth(n);
    for (std::size_t i = 0; i < n; ++i)
      worth[i] = given_up[i] ? std::max(0.0, (1 - target_share) * area[i]) : area[i];
    std::vector<std::vector<std::uint32_t>> sets;
    sets.reserve(guards.size());
    for (const auto& g : guards) sets.push_back(g.seen);
    const std::vector<std::size_t> chosen = greedy_irredundant_cover(sets, worth, floor0).chosen;
    if (chosen.size() >= live) return;
    // The exact check, as every change makes it: the chosen sets' coverage against their floor.
    std::vector<std::uint8_t> seen(n, 0);
    double covered = 0.0, floor = floor0;
    for (std::size_t c : chosen)
      for (auto id : guards[c].seen)
        if (!seen[id]) {
          seen[id] = 1;
          covered += area[id];
          if (given_up[id]) floor += target_share * area[id];
        }
    if (covered < floor * (1 - 1e-12)) return;
    for (std::size_t g = 0; g < guards.size(); ++g)
      if (cover.alive[g]) remove(g);
    for (std::size_t c : chosen) {
      cover.alive[c] = 1;
      for (auto id : guards[c].seen) see(id, c);
    }
    st.resolved = live - chosen.size();
  };

  // A round: pair sweeps, then moves with drops and merges tried again after each sweep that
  // moved a guard (moves change which guards overlap). When a round stops short of the budget
  // (a local optimum, not a lack of rays), the rest is spent on more rounds: every batch draws
  // from new streams, and the failed-pair memo is cleared, so the pairs get fresh draws too.
  for (std::size_t round = 0; round <= options.max_passes && !over_budget(); ++round) {
    const std::size_t changes = st.merges + st.dropped + st.moves;
    if (round > 0) failed.clear();
    for (std::size_t pass = 0; pass < options.max_passes && !over_budget(); ++pass)
      if (!sweep_pairs()) break;
    for (std::size_t pass = 0; options.moves && pass < options.max_passes && !over_budget();
         ++pass) {
      if (!sweep_moves()) break;
      for (std::size_t again = 0; again < options.max_passes && !over_budget(); ++again)
        if (!sweep_pairs()) break;
    }
    if (round > 0 && st.merges + st.dropped + st.moves == changes) break;
  }
  st.budget_hit = rays_spent();
  resolve_history();

  if (st.merges + st.dropped + st.moves + st.resolved > 0) {
    // Live guards in their order, the merged viewpoints after them.
    std::vector<Guard> kept;
    for (std::size_t g = 0; g < guards.size(); ++g)
      if (cover.alive[g]) kept.push_back(std::move(guards[g]));
    guards = std::move(kept);
    std::vector<double> seen_area(guards.size(), 0.0);
    for (std::size_t g = 0; g < guards.size(); ++g)
      for (auto id : guards[g].seen) seen_area[g] += area[id];
    const auto keep = redundant_guard_filter(
        guards.size(), n, [&](std::size_t g) -> const auto& { return guards[g].seen; },
        [&](std::size_t g) { return seen_area[g]; });
    result.pruned += keep_flagged(guards, keep);
    result.unreachable_area = tally_coverage(
        guards, n, [&](std::uint32_t id) { return area[id]; }, &Guard::new_area, &Guard::seen_area,
        result.covered, result.covered_area, result.unreachable);
  }
  st.after = guards.size();
  st.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace sightline
