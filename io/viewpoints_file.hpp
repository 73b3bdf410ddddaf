#pragma once
// Viewpoints for `sightline audit`: a CSV of `x,y,z[,yaw_deg,pitch_deg]` per row (a first row
// in which no field is a number is a header; blank lines and lines starting with '#' are
// skipped; coordinates within +-1e15 m, core/geometry/coordinate_limit.hpp), or a
// plan.json (its reachable guards, with their yaw_deg/pitch_deg when the plan has a camera).
#include <filesystem>
#include <vector>

#include "core/audit/coverage_audit.hpp"
#include "io/plan_reader.hpp"

namespace sightline::io {

// Throws InputError(path, reason): missing file, a bad row ("line N: ..."), or no viewpoint.
std::vector<AuditViewpoint> read_viewpoints_csv(const std::filesystem::path& path);

// The guards of a stored plan as viewpoints (oriented when the guards carry yaw_deg/pitch_deg).
std::vector<AuditViewpoint> plan_viewpoints(const StoredPlan& plan);

// CSV or plan.json, by content (a plan starts with '{').
std::vector<AuditViewpoint> read_viewpoints(const std::filesystem::path& path);

}  // namespace sightline::io
