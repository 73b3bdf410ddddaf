#include "core/audit/claim_check.hpp"

#include <algorithm>
#include <cstdio>

namespace sightline {

std::string claim_beyond_audit(double claimed, double audited, double standard_error,
                               std::size_t samples) {
  // A hundredth: below it the gap is within what a user reads as the same figure.
  constexpr double kMinGap = 0.01;
  if (samples == 0 || claimed - audited <= std::max(3.0 * standard_error, kMinGap)) return {};
  char text[400];
  std::snprintf(text, sizeof text,
                "coverage: the audit's %zu independent surface points see %.3f +/- %.3f of the "
                "surface, less than the %.3f the plan counts (a patch counts as seen when its "
                "centre is, and parts of some are hidden from every guard): the audit's figure "
                "is the one to trust; a smaller {patch_size} counts closer to it",
                samples, audited, standard_error, claimed);
  return text;
}

}  // namespace sightline
