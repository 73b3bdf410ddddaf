// The plan's claimed coverage against its audit: a warning exactly when the claim exceeds the
// audit by more than three standard errors and a hundredth of the surface.
#include <catch2/catch.hpp>

#include "core/audit/claim_check.hpp"

using namespace sightline;

TEST_CASE("a claim well above the audit warns with both figures, one within its error does not",
          "[audit]") {
  // The engine's figures (issue 24): 0.648 counted, 0.613 +/- 0.003 audited on 20,000 points.
  const std::string w = claim_beyond_audit(0.648, 0.61345, 0.00344, 20'000);
  CHECK(w.find("0.613 +/- 0.003") != std::string::npos);
  CHECK(w.find("0.648") != std::string::npos);
  CHECK(w.find("20000") != std::string::npos);
  CHECK(w.find("{patch_size}") != std::string::npos);
  CHECK(claim_beyond_audit(0.900, 0.900, 0.002, 20'000).empty());  // the scans agree
  CHECK(claim_beyond_audit(0.995, 0.990, 0.001, 20'000).empty());  // under a hundredth
  CHECK(claim_beyond_audit(0.70, 0.68, 0.01, 2'000).empty());      // within three errors
  CHECK_FALSE(claim_beyond_audit(0.70, 0.66, 0.01, 2'000).empty());
  CHECK(claim_beyond_audit(0.648, 0.0, 0.0, 0).empty());       // not audited
  CHECK(claim_beyond_audit(0.5, 0.6, 0.001, 20'000).empty());  // the audit sees more
}
