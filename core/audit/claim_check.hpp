#pragma once
// The plan's claimed coverage against its own audit. A patch counts as seen when its centre is
// seen, so a plan whose patches are partly hidden from every guard claims more than its guards
// see; the audit (independent surface samples) shows by how much.
#include <cstddef>
#include <string>

namespace sightline {

// A warning (core's {key} spelling) when `claimed` (fraction of the surface the plan counts
// seen) exceeds `audited` (the audit's fraction, binomial standard error `standard_error`,
// from `samples` points) by more than three standard errors and by more than a hundredth of
// the surface; empty otherwise, and when nothing was audited (samples = 0).
std::string claim_beyond_audit(double claimed, double audited, double standard_error,
                               std::size_t samples);

}  // namespace sightline
