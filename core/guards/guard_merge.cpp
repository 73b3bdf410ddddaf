#include "core/guards/guard_merge.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <limits>
#include <numeric>

#include "core/guards/area_pick.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

constexpr std::uint64_t kMergePurpose = 0x6d65'7267'6521ull;
constexpr std::uint64_t kMovePurpose = 0x6d6f'7665'7321ull;
constexpr std::uint64_t kSwapPurpose = 0x7377'6170'3332ull;

// The state of the search: how many live guards see each patch, and the area that may still
// be given up above the target.
struct Cover {
  std::vector<std::uint32_t> count;
  std::vector<std::uint8_t> alive;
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

// Patches seen only by the given guards (each list ascending): lost if all of them went.
std::vector<std::uint32_t> lost_without_all(
    const Cover& cover, std::initializer_list<const std::vector<std::uint32_t>*> lists) {
  std::vector<std::uint32_t> all;
  for (const auto* l : lists) all.insert(all.end(), l->begin(), l->end());
  std::sort(all.begin(), all.end());
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j] == all[i]) ++j;
    if (cover.count[all[i]] == j - i) out.push_back(all[i]);
    i = j;
  }
  return out;
}

// Which of `ids` v sees (bit i for ids[i]), as the kernel judges them; returns their area.
double seen_among(const VisibilityKernel& kernel, const Vec3& v, std::span<const std::uint32_t> ids,
                  std::span<const double> area, std::vector<std::uint64_t>& bits,
                  std::size_t& rays) {
  const auto& caster = kernel.caster();
  double seen = 0.0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!kernel.within_constraints(ids[i], v)) continue;
    const Segment s = kernel.sight_line(ids[i], v);
    ++rays;
    if (caster.occluded(s.from, s.to)) continue;
    bits[i / 64] |= std::uint64_t{1} << (i % 64);
    seen += area[ids[i]];
  }
  return seen;
}

// Area of `ids` that neither bit set marks.
double missed_by_pair(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b,
                      std::span<const std::uint32_t> ids, std::span<const double> area) {
  double missed = 0.0;
  for (std::size_t w = 0; w < a.size(); ++w) {
    std::uint64_t open = ~(a[w] | b[w]);
    while (open) {
      const std::size_t i = w * 64 + static_cast<std::size_t>(std::countr_zero(open));
      open &= open - 1;
      if (i < ids.size()) missed += area[ids[i]];
    }
  }
  return missed;
}

// The ids whose bit is not set.
std::vector<std::uint32_t> unset_of(const std::vector<std::uint64_t>& bits,
                                    std::span<const std::uint32_t> ids) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (!(bits[i / 64] >> (i % 64) & 1)) out.push_back(ids[i]);
  return out;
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

  auto& guards = result.guards;
  Cover cover;
  cover.count.assign(n, 0);
  cover.alive.assign(guards.size(), 1);
  for (const auto& g : guards)
    for (auto id : g.seen) ++cover.count[id];
  cover.covered = result.covered_area;
  const double reachable = result.total_area - result.unreachable_area;
  cover.stop = std::min(options.coverage_target * reachable * (1 + 1e-12), result.covered_area);

  auto unique_area = [&](std::size_t g) {
    double a = 0.0;
    for (auto id : guards[g].seen)
      if (cover.count[id] == 1) a += area[id];
    return a;
  };
  // A patch the loop gave up as unreachable that a new viewpoint sees becomes reachable: the
  // floor rises by the target share of it (and falls back if it is lost again).
  const std::vector<std::uint8_t>& given_up = result.unreachable;
  const double target_share = options.coverage_target * (1 + 1e-12);
  auto see = [&](std::uint32_t id) {
    if (cover.count[id]++ != 0) return;
    cover.covered += area[id];
    if (given_up[id]) cover.stop += target_share * area[id];
  };
  auto unsee = [&](std::uint32_t id) {
    if (--cover.count[id] != 0) return;
    cover.covered -= area[id];
    if (given_up[id]) cover.stop -= target_share * area[id];
  };
  auto remove = [&](std::size_t g) {
    cover.alive[g] = 0;
    for (auto id : guards[g].seen) unsee(id);
  };
  // A new guard at v with its full visible set.
  auto add = [&](const Vec3& v) {
    Guard added;
    added.position = v;
    kernel.visible_from(added.position, added.seen, nullptr, &st.rays);
    for (auto id : added.seen) see(id);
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
      for (auto id : guards[g].seen) see(id);
    }
    return false;
  };
  auto rays_spent = [&] { return options.ray_budget > 0 && st.rays >= options.ray_budget; };
  // Every change keeps the floor, so the step may stop between any two of them.
  auto over_budget = [&] { return rays_spent() || options.deadline.expired(); };

  const double range = kernel.constraints().max_range;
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
        ++st.pairs;
        Vec3 v;
        if (!cover_by_one(lost, cover.slack(), v)) continue;
        if (!replace({g, h}, std::span<const Vec3>(&v, 1))) continue;
        ++st.merges;
        changed = true;
        break;
      }
    }
    return changed;
  };

  // Three guards by two new viewpoints, one sweep; true when something changed. The first is
  // the best of `draws` drawn around the three's lost patches (each tested against all of them);
  // the second covers the rest but for the slack: another of those draws (any pair), or, for
  // the three first draws that see most, one drawn around what they miss (as a pair merge).
  const std::size_t firsts = 3;
  std::vector<std::vector<std::uint64_t>> bits(draws);
  std::vector<double> seen_lost(draws);
  auto sweep_triples = [&] {
    bool changed = false;
    for (const auto& [ignored, g] : by_unique_area()) {
      if (!cover.alive[g] || over_budget()) continue;
      const auto near = nearest(g);
      bool swapped = false;
      for (std::size_t a = 0; a < near.size() && !swapped && !over_budget(); ++a) {
        for (std::size_t b = a + 1; b < near.size() && !swapped && !over_budget(); ++b) {
          const std::size_t h = near[a].second, k = near[b].second;
          const auto lost =
              lost_without_all(cover, {&guards[g].seen, &guards[h].seen, &guards[k].seen});
          if (lost.empty()) continue;
          ++st.triples;
          const double allowed = cover.slack();
          const std::size_t words = (lost.size() + 63) / 64;
          draw_around(lost, kSwapPurpose, draws, drawn, ok, rays, [&](std::size_t i) {
            bits[i].assign(words, 0);
            seen_lost[i] = 0.0;
            if (ok[i]) seen_lost[i] = seen_among(kernel, drawn[i], lost, area, bits[i], rays[i]);
          });
          for (std::size_t i = 0; i < draws; ++i) st.rays += rays[i];
          // Any two draws that together see all but the slack: the fewest missed.
          std::size_t bi = draws, bj = draws;
          double best_missed = kInf;
          for (std::size_t i = 0; i < draws; ++i) {
            if (!ok[i]) continue;
            for (std::size_t j = i + 1; j < draws; ++j) {
              if (!ok[j]) continue;
              const double m = missed_by_pair(bits[i], bits[j], lost, area);
              if (m <= allowed && m < best_missed) best_missed = m, bi = i, bj = j;
            }
          }
          std::vector<Vec3> placed;
          if (bi < draws) {
            placed = {drawn[bi], drawn[bj]};
          } else {
            std::vector<std::size_t> rank;
            for (std::size_t i = 0; i < draws; ++i)
              if (ok[i]) rank.push_back(i);
            std::stable_sort(rank.begin(), rank.end(), [&](std::size_t x, std::size_t y) {
              return seen_lost[x] > seen_lost[y];
            });
            if (rank.size() > firsts) rank.resize(firsts);
            const std::vector<Vec3> first_of = [&] {
              std::vector<Vec3> f;
              for (std::size_t i : rank) f.push_back(drawn[i]);
              return f;
            }();
            std::vector<std::vector<std::uint32_t>> rest_of;
            for (std::size_t i : rank) rest_of.push_back(unset_of(bits[i], lost));
            for (std::size_t r = 0; r < rank.size() && placed.empty() && !over_budget(); ++r) {
              Vec3 second;
              if (cover_by_one(rest_of[r], allowed, second)) placed = {first_of[r], second};
            }
          }
          if (placed.empty()) continue;
          if (!replace({g, h, k}, placed)) continue;
          ++st.swaps;
          swapped = changed = true;
        }
      }
    }
    return changed;
  };

  // Relocation, one sweep: each guard moves to the best of `draws_per_move` viewpoints drawn
  // around its uniquely seen patches that still see them (but for the slack): the one that sees
  // most of the other guards' unique patches, each weighted by its area over its guard's unique
  // area (a guard nearly taken over counts most). Overlaps grow, so drops and merges open up
  // (two moves can do what a 3-for-2 swap does). True when a guard moved.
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
      std::vector<std::uint32_t> others;
      std::vector<double> weight;
      for (std::size_t h = 0; h < guards.size(); ++h) {
        if (h == g || !cover.alive[h]) continue;
        const std::size_t from = others.size();
        double unique = 0.0;
        for (auto id : guards[h].seen)
          if (cover.count[id] == 1) others.push_back(id), unique += area[id];
        for (std::size_t j = from; j < others.size(); ++j)
          weight.push_back(area[others[j]] / unique);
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
        for (std::size_t j = 0; j < others.size(); ++j) {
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

  for (std::size_t pass = 0; pass < options.max_passes && !over_budget(); ++pass)
    if (!sweep_pairs()) break;
  // Moves and swaps change which guards overlap: drops and merges are tried again after each
  // sweep that changed something. Swaps get what the budget leaves.
  for (std::size_t pass = 0; options.moves && pass < options.max_passes && !over_budget(); ++pass) {
    if (!sweep_moves()) break;
    for (std::size_t again = 0; again < options.max_passes && !over_budget(); ++again)
      if (!sweep_pairs()) break;
  }
  for (std::size_t pass = 0; options.swaps && pass < options.max_passes && !over_budget(); ++pass) {
    if (!sweep_triples()) break;
    for (std::size_t again = 0; again < options.max_passes && !over_budget(); ++again)
      if (!sweep_pairs()) break;
  }
  st.budget_hit = rays_spent();

  if (st.merges + st.dropped + st.swaps + st.moves > 0) {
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
