#pragma once
// Missions a battery can fly: the plan's tour split into sorties from home and back
// (core/route/sorties), each one a complete mission of its own. Transit legs are shortest walks
// on the plan's own path (core/route/path_graph) plus, when the free space is given, straight
// legs between the start and guards that FreeSpace::segment_free proves clear: the way out
// flies from home to the path's start, then on that graph; the way back on it to the start and
// then home. So the only legs not proven collision-free are the climb at home and the straight
// line between home and the start, exactly as in the single mission. docs/missions.md, "Sorties".
#include <functional>
#include <string>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/route/flight_time.hpp"
#include "core/route/sorties.hpp"
#include "io/mission.hpp"
#include "io/mission_formats.hpp"

namespace sightline::io {

struct SortieMission {
  Mission mission;
  std::vector<std::size_t> guards;  // guard ids photographed, in flying order
  std::vector<Vec3> waypoints;      // model frame, in flying order (as mission.waypoints)
  double length_m = 0.0;            // under the flight-time model (climb and way back included)
  double flight_time_s = 0.0;
};

struct SortieMissions {
  bool split = false;  // false: the single mission fits the limits and is the only sortie
  std::vector<SortieMission> sorties;
  SortieLimits limits;
  FlightModel model;
  Vec3 home = Vec3::Zero();
  // For comparison (split only): the naive cut of the tour and the reference for this tour.
  SortieSplit naive;
  SplitReference reference;
  double total_s = 0.0, longest_s = 0.0;
  bool straight_legs_checked = false;  // a free space was given
  std::size_t straight_legs = 0;       // straight legs proven clear and added to the path graph
};

// Splits by options.limits. `space` (optional, called only when the tour must be split; it may
// return nullptr): the plan's free space (mesh, workspace,
// clearance) for straight legs between the start and guards and between near guards (each
// guard's 24 nearest). Throws InputError(plan file) naming the guard and the time (and waypoints)
// it needs when a guard alone cannot be flown to and back within the limits, and build_mission's
// errors.
SortieMissions build_sortie_missions(const StoredPlan& plan, const std::string& plan_file,
                                     const MissionOptions& options,
                                     const std::function<const FreeSpace*()>& space = {});

// "mission_01" for sortie index 0 (two digits at least), and its file in format f
// ("mission_01.plan", ...).
std::string sortie_file_stem(std::size_t index);
std::string sortie_file_name(std::size_t index, MissionFormat f);

// sorties.json: the limits, the model, and per sortie its guards, waypoints, length and time.
std::string sorties_to_json(const SortieMissions& s);
// One KML with a folder per sortie (its path and guards, a colour per sortie).
std::string sorties_to_kml(const SortieMissions& s);
// sorties.html: the sorties listed and drawn from above, a colour per sortie (io/sorties_html).
std::string sorties_to_html(const SortieMissions& s);
// mission.csv with a leading `sortie` column (1-based; index counts within the sortie).
std::string sorties_to_csv(const SortieMissions& s);

}  // namespace sightline::io
