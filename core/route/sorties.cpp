#include "core/route/sorties.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/math.hpp"

namespace sightline {
namespace {

// Improvements smaller than this (seconds) are rounding, not progress.
constexpr double kGain = 1e-9;

bool fits(const SortieLimits& limits, double budget, double time_s, std::size_t waypoints) {
  return time_s <= budget * (1 + 1e-12) &&
         (limits.max_waypoints == 0 || waypoints <= limits.max_waypoints);
}

void finish(const SortieCosts& c, SortieSplit& s) {
  s.total_s = 0.0;
  s.longest_s = 0.0;
  for (Sortie& r : s.sorties) {
    r.time_s = c.sortie_time_s(r.stops);
    r.waypoints = c.sortie_waypoints(r.stops);
    s.total_s += r.time_s;
    s.longest_s = std::max(s.longest_s, r.time_s);
  }
}

// Every stop alone must fit; otherwise the split is StopOutOfReach on the one needing most.
bool check_reach(const SortieCosts& c, const SortieLimits& limits,
                 const std::vector<std::size_t>& order, SortieSplit& out) {
  const double budget = limits.budget_s();
  bool ok = true;
  for (std::size_t x : order) {
    const std::vector<std::size_t> alone{x};
    const double t = c.sortie_time_s(alone);
    const std::size_t w = c.sortie_waypoints(alone);
    if (fits(limits, budget, t, w)) continue;
    if (ok || t > out.stop_time_s) {
      out.status = SplitStatus::StopOutOfReach;
      out.stop_out_of_reach = x;
      out.stop_time_s = t;
      out.stop_waypoints = w;
    }
    ok = false;
  }
  return ok;
}

}  // namespace

double SortieLimits::budget_s() const {
  return max_flight_time_s > 0.0 ? max_flight_time_s * (1.0 - reserve) : kInf;
}

void SortieLimits::validate() const {
  if (!(max_flight_time_s >= 0.0) || !std::isfinite(max_flight_time_s)) {
    throw ParameterError("max_flight_time", "must be a positive number of minutes");
  }
  if (!(reserve >= 0.0 && reserve < 1.0))
    throw ParameterError("reserve", "must be a fraction in [0, 1)");
}

double SortieCosts::sortie_time_s(const std::vector<std::size_t>& stops) const {
  if (stops.empty()) return 0.0;
  double t = leg(home(), stops.front()) + leg(stops.back(), home());
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) t += leg(stops[i], stops[i + 1]);
  return t + hold_s * static_cast<double>(stops.size());
}

std::size_t SortieCosts::sortie_waypoints(const std::vector<std::size_t>& stops) const {
  if (stops.empty()) return 0;
  std::size_t w = waypoints(home(), stops.front()) + waypoints(stops.back(), home());
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) w += waypoints(stops[i], stops[i + 1]);
  return w;
}

SortieSplit naive_cut(const SortieCosts& c, const SortieLimits& limits,
                      const std::vector<std::size_t>& order) {
  SortieSplit s;
  if (!check_reach(c, limits, order, s)) return s;
  const double budget = limits.budget_s();
  Sortie cur;
  for (std::size_t x : order) {
    cur.stops.push_back(x);
    if (cur.stops.size() > 1 &&
        !fits(limits, budget, c.sortie_time_s(cur.stops), c.sortie_waypoints(cur.stops))) {
      cur.stops.pop_back();
      s.sorties.push_back(std::move(cur));
      cur = Sortie{};
      cur.stops.push_back(x);
    }
  }
  if (!cur.stops.empty()) s.sorties.push_back(std::move(cur));
  finish(c, s);
  return s;
}

SortieSplit optimal_split(const SortieCosts& c, const SortieLimits& limits,
                          const std::vector<std::size_t>& order) {
  SortieSplit s;
  if (!check_reach(c, limits, order, s)) return s;
  const double budget = limits.budget_s();
  const std::size_t m = order.size();
  // best[j]: least total time of orders[0, j) in whole sorties, with the fewest sorties on ties.
  std::vector<double> best(m + 1, kInf);
  std::vector<std::size_t> count(m + 1, 0), from(m + 1, 0);
  best[0] = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    if (!std::isfinite(best[i])) continue;
    // The sortie order[i, j): `inner` grows with j (legs are >= 0), so once the way out and
    // the stops alone exceed a limit no longer run fits.
    double inner = c.leg(c.home(), order[i]) + c.hold_s;
    std::size_t inner_wp = c.waypoints(c.home(), order[i]);
    for (std::size_t j = i + 1; j <= m; ++j) {
      if (j > i + 1) {
        inner += c.leg(order[j - 2], order[j - 1]) + c.hold_s;
        inner_wp += c.waypoints(order[j - 2], order[j - 1]);
      }
      if (!fits(limits, budget, inner, inner_wp)) break;
      const double t = inner + c.leg(order[j - 1], c.home());
      const std::size_t w = inner_wp + c.waypoints(order[j - 1], c.home());
      if (!fits(limits, budget, t, w)) continue;
      const double total = best[i] + t;
      if (total < best[j] - kGain || (total <= best[j] + kGain && count[i] + 1 < count[j])) {
        best[j] = total;
        count[j] = count[i] + 1;
        from[j] = i;
      }
    }
  }
  for (std::size_t j = m; j > 0; j = from[j]) {
    Sortie r;
    r.stops.assign(order.begin() + static_cast<std::ptrdiff_t>(from[j]),
                   order.begin() + static_cast<std::ptrdiff_t>(j));
    s.sorties.push_back(std::move(r));
  }
  std::reverse(s.sorties.begin(), s.sorties.end());
  finish(c, s);
  return s;
}

SortieSplit improve_sorties(const SortieCosts& c, const SortieLimits& limits, SortieSplit s,
                            int max_rounds) {
  if (s.status != SplitStatus::Ok) return s;
  const double budget = limits.budget_s();
  const std::size_t H = c.home();
  auto& R = s.sorties;
  finish(c, s);
  // Neighbours of position p in sortie r (home beyond either end).
  auto before = [&](const Sortie& r, std::size_t p) { return p == 0 ? H : r.stops[p - 1]; };
  auto after = [&](const Sortie& r, std::size_t p) {
    return p + 1 == r.stops.size() ? H : r.stops[p + 1];
  };
  auto wp_delta = [&](std::size_t a, std::size_t b, std::size_t x) {  // insert x between a and b
    return static_cast<long long>(c.waypoints(a, x)) + c.waypoints(x, b) - c.waypoints(a, b);
  };
  auto ok = [&](double t, long long w) {
    return fits(limits, budget, t, static_cast<std::size_t>(std::max(0LL, w)));
  };

  for (int round = 0; round < max_rounds; ++round) {
    bool improved = false;
    // 2-opt within each sortie: reverse stops[i..j].
    for (Sortie& r : R) {
      for (bool again = true; again;) {
        again = false;
        const std::size_t m = r.stops.size();
        for (std::size_t i = 0; i + 1 < m && !again; ++i) {
          for (std::size_t j = i + 1; j < m && !again; ++j) {
            const std::size_t a = before(r, i), b = after(r, j), x = r.stops[i], y = r.stops[j];
            const double dt = c.leg(a, y) + c.leg(x, b) - c.leg(a, x) - c.leg(y, b);
            const long long dw = static_cast<long long>(c.waypoints(a, y)) + c.waypoints(x, b) -
                                 c.waypoints(a, x) - c.waypoints(y, b);
            if (dt < -kGain && ok(r.time_s + dt, static_cast<long long>(r.waypoints) + dw)) {
              std::reverse(r.stops.begin() + static_cast<std::ptrdiff_t>(i),
                           r.stops.begin() + static_cast<std::ptrdiff_t>(j) + 1);
              r.time_s += dt;
              r.waypoints = static_cast<std::size_t>(static_cast<long long>(r.waypoints) + dw);
              again = improved = true;
            }
          }
        }
      }
    }
    // Move one stop to the best place in another sortie.
    for (std::size_t from = 0; from < R.size(); ++from) {
      for (std::size_t p = 0; p < R[from].stops.size();) {
        const Sortie& r = R[from];
        const std::size_t x = r.stops[p], a = before(r, p), b = after(r, p);
        const double out_dt = c.leg(a, b) - c.leg(a, x) - c.leg(x, b) - c.hold_s;
        const long long out_dw = -wp_delta(a, b, x);
        bool moved = false;
        if (ok(r.time_s + out_dt, static_cast<long long>(r.waypoints) + out_dw)) {
          double best = -kGain;
          std::size_t best_q = 0, best_t = 0;
          bool found = false;
          for (std::size_t q = 0; q < R.size(); ++q) {
            if (q == from) continue;
            const Sortie& s2 = R[q];
            for (std::size_t t = 0; t <= s2.stops.size(); ++t) {
              const std::size_t u = t == 0 ? H : s2.stops[t - 1],
                                v = t == s2.stops.size() ? H : s2.stops[t];
              const double in_dt = c.leg(u, x) + c.leg(x, v) - c.leg(u, v) + c.hold_s;
              if (out_dt + in_dt >= best) continue;
              if (!ok(s2.time_s + in_dt, static_cast<long long>(s2.waypoints) + wp_delta(u, v, x)))
                continue;
              best = out_dt + in_dt;
              best_q = q;
              best_t = t;
              found = true;
            }
          }
          if (found) {
            R[from].stops.erase(R[from].stops.begin() + static_cast<std::ptrdiff_t>(p));
            R[best_q].stops.insert(R[best_q].stops.begin() + static_cast<std::ptrdiff_t>(best_t),
                                   x);
            for (std::size_t k : {from, best_q}) {
              R[k].time_s = c.sortie_time_s(R[k].stops);
              R[k].waypoints = c.sortie_waypoints(R[k].stops);
            }
            moved = improved = true;
          }
        }
        if (!moved) ++p;
      }
    }
    std::erase_if(R, [](const Sortie& r) { return r.stops.empty(); });
    // Swap two stops of different sortites in place.
    for (std::size_t q1 = 0; q1 < R.size(); ++q1) {
      for (std::size_t p1 = 0; p1 < R[q1].stops.size(); ++p1) {
        for (std::size_t q2 = q1 + 1; q2 < R.size(); ++q2) {
          for (std::size_t p2 = 0; p2 < R[q2].stops.size(); ++p2) {
            Sortie& r1 = R[q1];
            Sortie& r2 = R[q2];
            const std::size_t x = r1.stops[p1], y = r2.stops[p2];
            const std::size_t a1 = before(r1, p1), b1 = after(r1, p1), a2 = before(r2, p2),
                              b2 = after(r2, p2);
            const double d1 = c.leg(a1, y) + c.leg(y, b1) - c.leg(a1, x) - c.leg(x, b1);
            const double d2 = c.leg(a2, x) + c.leg(x, b2) - c.leg(a2, y) - c.leg(y, b2);
            if (d1 + d2 >= -kGain) continue;
            const long long w1 = static_cast<long long>(c.waypoints(a1, y)) + c.waypoints(y, b1) -
                                 c.waypoints(a1, x) - c.waypoints(x, b1);
            const long long w2 = static_cast<long long>(c.waypoints(a2, x)) + c.waypoints(x, b2) -
                                 c.waypoints(a2, y) - c.waypoints(y, b2);
            if (!ok(r1.time_s + d1, static_cast<long long>(r1.waypoints) + w1) ||
                !ok(r2.time_s + d2, static_cast<long long>(r2.waypoints) + w2)) {
              continue;
            }
            std::swap(r1.stops[p1], r2.stops[p2]);
            r1.time_s += d1;
            r2.time_s += d2;
            r1.waypoints = static_cast<std::size_t>(static_cast<long long>(r1.waypoints) + w1);
            r2.waypoints = static_cast<std::size_t>(static_cast<long long>(r2.waypoints) + w2);
            improved = true;
          }
        }
      }
    }
    finish(c, s);  // exact sums again, so rounding does not build up
    if (!improved) break;
  }
  return s;
}

SortieSplit split_into_sorties(const SortieCosts& c, const SortieLimits& limits,
                               const std::vector<std::size_t>& order) {
  return improve_sorties(c, limits, optimal_split(c, limits, order));
}

SplitReference split_reference(const SortieCosts& c, const SortieLimits& limits,
                               const std::vector<std::size_t>& order) {
  SplitReference r;
  r.single_s = c.sortie_time_s(order);
  r.cut_extra_s = order.size() > 1 ? kInf : 0.0;
  for (std::size_t i = 0; i + 1 < order.size(); ++i) {
    r.cut_extra_s =
        std::min(r.cut_extra_s, c.leg(order[i], c.home()) + c.leg(c.home(), order[i + 1]) -
                                    c.leg(order[i], order[i + 1]));
  }
  const double budget = limits.budget_s();
  std::size_t k = 1;
  if (limits.max_waypoints > 0)
    k = std::max(k, (order.size() + limits.max_waypoints - 1) / limits.max_waypoints);
  while (k < order.size() &&
         r.single_s + static_cast<double>(k - 1) * r.cut_extra_s > static_cast<double>(k) * budget)
    ++k;
  r.sorties = k;
  r.lower_s = r.single_s + static_cast<double>(k - 1) * r.cut_extra_s;
  return r;
}

}  // namespace sightline
