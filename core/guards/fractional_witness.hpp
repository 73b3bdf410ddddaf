#pragma once
// The fractional witness bound on the number of guards, valid for ANY viewpoints inside the
// workspace box (not only a candidate pool). Weights y_p >= 0 on witness patches such that no
// point of the workspace sees a total weight above 1 give, for every cover G,
//   sum_p y_p <= sum_p y_p * #{g in G : g sees p} = sum_g (weight g sees) <= |G|,
// since every witness is seen by at least one guard. So ceil(sum y - tolerance) guards are
// needed (the LP dual of set cover over all points, rounded up).
//
// "No point sees more than 1" is certified, not sampled: a branch and bound over workspace
// boxes, with visibility enclosed conservatively (core/guards/view_enclosure.hpp: range and
// incidence at the patch centre, occlusion ignored, which only over-counts). A box whose
// circumscribed ball may see witnesses of total weight <= 1 is certified; others are split.
// A box still above 1 at the minimum size (or once the box budget or time runs out) is left
// uncertified; the weights are then divided by the largest weight any uncertified box may see,
// which the enclosure bounds, so the result stays a proof.
//
// The weights come from an LP (COIN-OR CLP) over sampled points, maximising sum y subject to
// "each sample sees weight <= 1" under the same enclosure; the heaviest uncertified boxes are
// added as rows (what their ball may see, which the next LP keeps <= 1) and the LP solved
// again, round after round, and the best certified value is kept.
#include <cstdint>
#include <span>
#include <vector>

#include "core/guards/view_enclosure.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct FractionalWitnessOptions {
  std::size_t max_witnesses = 200;      // witness patches, taken from the given order
  std::size_t samples = 3'000;          // first sample points (view regions and uniform)
  std::size_t rounds = 24;              // LP + certification rounds at most
  std::size_t max_boxes = 400'000;      // boxes visited per certification
  std::size_t heavy_per_round = 1'500;  // uncertified box centres added as samples per round
  double min_box = 0.0;  // metres: boxes this small are not split (0 = min(diagonal, range) / 96)
  // Work budget, in work units: one enclosure test (one may_see of one witness against one
  // ball), or about eight nonzeros of one simplex iteration of the LP. Exploring
  // rounds take up to 60% of it, the final certification the rest; a box search cut by it
  // leaves its open boxes uncertified (the result stays valid, but weaker). Counted, not
  // timed, so the bound is the same on every machine and thread count.
  std::uint64_t work = UINT64_MAX;
  // Seconds, a wall-clock safety cap on top of `work` (kInf: none). When it binds
  // (`timed_out`), the result depends on the machine's speed.
  double time_s = kInf;
  std::uint64_t seed = 1;
};

struct FractionalWitness {
  double sum = 0.0;             // certified sum of the weights: a lower bound on any cover
  std::size_t bound = 0;        // ceil(sum - 1e-6)
  double lp_sum = 0.0;          // the best round's LP optimum before scaling
  double scale = 1.0;           // 1 / max(1, heaviest uncertified box) of that round
  std::size_t witnesses = 0;    // patches with a positive weight in the certificate
  std::size_t boxes = 0;        // leaf boxes of the certificate
  std::size_t uncertified = 0;  // of them, left above weight 1
  std::size_t rows = 0;         // sample rows of the last LP (after merging identical ones)
  std::size_t rounds = 0;
  std::uint64_t work = 0;          // work units spent (enclosure tests and LP iterations)
  bool out_of_work = false;        // a search or round stopped at the work budget
  bool timed_out = false;          // ... or at the wall-clock cap
  std::vector<std::uint32_t> ids;  // the certified weights (scaled), by patch id
  std::vector<double> weights;
};

struct Ball {
  Vec3 centre;
  double radius = 0.0;
};

// Certification of fixed weights: the branch and bound above.
struct WeightCertificate {
  double max_weight = 0.0;  // the most weight an uncertified box may see (0: none left)
  std::size_t boxes = 0;    // leaves
  std::size_t uncertified = 0;
  std::uint64_t work = 0;  // enclosure tests done
  bool out_of_work = false;
  bool timed_out = false;
  // The heaviest uncertified boxes, heaviest first: those at the smallest size as their ball
  // (what it may see is a conservative sample row), those left open by the budget as their
  // centre (radius 0).
  std::vector<Ball> heavy;
};

// `enclosures[i]` carries weight `weights[i]` >= 0. Visits at most `max_boxes` boxes and does at
// most `work` enclosure tests (both split evenly over a fixed number of root boxes, so the
// answer does not depend on thread count),
// and stops once `stop_after` boxes are left uncertified at the smallest size (to collect
// rows; the open boxes then count as uncertified too).
WeightCertificate certify_weights(std::span<const ViewEnclosure> enclosures,
                                  std::span<const double> weights, const Aabb& workspace,
                                  double min_box, std::size_t max_boxes, std::size_t heavy,
                                  const StopCondition& deadline = {},
                                  std::size_t stop_after = SIZE_MAX,
                                  std::uint64_t work = UINT64_MAX);

// The bound for covering patches `order` (the witness candidates, tried first to last; e.g.
// certified-disjoint ones first, then others spread over the surface).
FractionalWitness fractional_witness_bound(const PatchSet& patches,
                                           std::span<const std::uint32_t> order,
                                           const SensorConstraints& sensor, const Aabb& workspace,
                                           const FractionalWitnessOptions& options = {});

}  // namespace sightline
