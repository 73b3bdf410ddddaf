#pragma once
// The coverage audit of any viewpoints over a mesh, as `sightline audit` runs it: shared by the
// command (tools/cmd_audit.cpp) and the Python module's audit(), so both find the same
// coverability for the same arguments.
#include <span>
#include <string>

#include "core/audit/coverage_audit.hpp"
#include "core/geometry/mesh.hpp"

namespace sightline::app {

// Coverability looks for viewpoints where the planner would: reachable free space (the
// planner's voxels: connected to the outside, `clearance` metres from the surface) in the
// bounding box grown by the default margin. Free-space notes (none today) go to `warning`
// (empty when none). `options` must be validated.
// `progress` (optional) as core's audit_coverage reports it.
AuditResult audit_viewpoints(const Mesh& mesh, std::span<const AuditViewpoint> views,
                             const AuditOptions& options, double clearance, std::string& warning,
                             const AuditProgressCallback& progress = {});

}  // namespace sightline::app
