#pragma once
// Splitting one inspection tour into sorties a battery can fly, each from home and back
// (route first, cluster second): the optimal split of the tour's order at cut points (a
// shortest path over cut points, O(n^2)), then local search across sorties (move a stop to
// another sortie or place, swap two stops of different sorties, 2-opt within a sortie) that
// keeps every sortie within the limits and only accepts a lower total flight time.
//
// The problem is given as costs between stops and home, so the geometry (which walks are
// collision-free, how the model times them) stays with the caller; see core/route/flight_time
// for the model and docs/missions.md for how missions fill these costs in.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sightline {

struct SortieLimits {
  double max_flight_time_s = 0.0;  // 0: no limit on time
  double reserve = 0.2;            // fraction of the flight time kept back, in [0, 1)
  std::size_t max_waypoints = 0;   // 0: no limit on waypoints per sortie
  // max_flight_time_s * (1 - reserve), or +inf without a limit.
  double budget_s() const;
  bool limited() const { return max_flight_time_s > 0.0 || max_waypoints > 0; }
  void validate() const;  // throws ParameterError naming the setting
};

// n stops; node n is home. leg(a, b): seconds flown from a to b (from home: the climb and the
// way out; to home: the way back), waypoints(a, b): waypoints that leg adds (b's own included,
// a's not; a leg to home adds those before home). Legs between stops must be symmetric in both
// (2-opt reverses stretches of a sortie). Each stop costs hold_s more.
struct SortieCosts {
  std::size_t n = 0;
  std::vector<double> leg_s;          // (n + 1) x (n + 1), row = from
  std::vector<std::uint32_t> leg_wp;  // (n + 1) x (n + 1)
  double hold_s = 0.0;

  std::size_t home() const { return n; }
  double leg(std::size_t a, std::size_t b) const { return leg_s[a * (n + 1) + b]; }
  std::uint32_t waypoints(std::size_t a, std::size_t b) const { return leg_wp[a * (n + 1) + b]; }
  // Time and waypoints of home -> stops... -> home.
  double sortie_time_s(const std::vector<std::size_t>& stops) const;
  std::size_t sortie_waypoints(const std::vector<std::size_t>& stops) const;
};

struct Sortie {
  std::vector<std::size_t> stops;  // in flying order
  double time_s = 0.0;
  std::size_t waypoints = 0;
};

enum class SplitStatus {
  Ok,
  StopOutOfReach,  // a stop alone (home -> stop -> home) does not fit the limits
};

struct SortieSplit {
  SplitStatus status = SplitStatus::Ok;
  std::size_t stop_out_of_reach = 0;  // with StopOutOfReach: the stop,
  double stop_time_s = 0.0;           // the time it needs alone,
  std::size_t stop_waypoints = 0;     // and the waypoints
  std::vector<Sortie> sorties;
  double total_s = 0.0;
  double longest_s = 0.0;
};

// Naive cut of `order`: a sortie closes when the next stop, with the way back, no longer fits.
SortieSplit naive_cut(const SortieCosts& c, const SortieLimits& limits,
                      const std::vector<std::size_t>& order);

// The split of `order` into consecutive runs with the least total time within the limits
// (dynamic programming over cut points; ties go to fewer sorties).
SortieSplit optimal_split(const SortieCosts& c, const SortieLimits& limits,
                          const std::vector<std::size_t>& order);

// Local search from `start` (an Ok split): moves, swaps and 2-opt, first improvement, until
// none lowers the total or `max_rounds` rounds have run. Every sortie stays within the limits.
SortieSplit improve_sorties(const SortieCosts& c, const SortieLimits& limits, SortieSplit start,
                            int max_rounds = 50);

// optimal_split then improve_sorties.
SortieSplit split_into_sorties(const SortieCosts& c, const SortieLimits& limits,
                               const std::vector<std::size_t>& order);

// A reference for how much splitting must cost on this tour: the single tour's time plus k - 1
// of the cheapest extra a cut of the tour costs (a return home and a new way out, less the leg
// it replaces), where k is the fewest sorties the budget allows for that total. Not a
// certified bound over all orders: another tour could be shorter.
struct SplitReference {
  double single_s = 0.0;  // the whole order as one sortie
  double cut_extra_s = 0.0;
  std::size_t sorties = 0;
  double lower_s = 0.0;
};
SplitReference split_reference(const SortieCosts& c, const SortieLimits& limits,
                               const std::vector<std::size_t>& order);

}  // namespace sightline
