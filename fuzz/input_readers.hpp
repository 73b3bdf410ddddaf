#pragma once
// What the fuzz targets for Sightline's own input files do with a file, shared with the
// normal suite's corpus replay (tests/unit/test_fuzz_corpora.cpp) so a seed or a crasher is
// read there exactly as the fuzzer read it. Each function reads the file as the commands do
// and uses what they use of the result; it returns normally or throws sightline::Error (the
// expected rejection). Anything else escaping, a crash or a sanitizer report is a finding.
#include <string>
#include <string_view>

#include "core/camera/optics.hpp"
#include "io/camera_file.hpp"
#include "io/manifest.hpp"
#include "io/mission.hpp"
#include "io/mission_formats.hpp"
#include "io/plan_reader.hpp"
#include "io/viewpoints_file.hpp"

namespace sightline::fuzz {

// A plan.json as `export` (the mission in every format), `audit` (the guards as viewpoints)
// and `render` (the plan's load options; the replay needs the mesh, so stops there) read it.
inline void read_plan_input(const std::string& file) {
  const io::StoredPlan plan = io::read_plan(file);
  (void)io::load_options(plan);
  (void)io::plan_viewpoints(plan);
  io::MissionOptions options;
  options.origin = {47.0, 8.0, 400.0};
  const io::Mission m = io::build_mission(plan, file, options);
  for (const auto f : io::parse_mission_formats("qgc,wpl,kml,csv", "formats"))
    (void)io::mission_text(m, f);
}

// A viewpoints file as `audit --viewpoints` reads it (CSV, or a plan.json by content).
inline void read_viewpoints_input(const std::string& file) {
  (void)io::read_viewpoints(file);
}

// A camera file as `--camera` reads it: the optics, checked, and the angles and range from them.
inline void read_camera_input(const std::string& file) {
  const Optics o = io::read_camera_file(file);
  o.validate();
  (void)o.fov_h_deg();
  (void)o.fov_v_deg();
  (void)o.range_for_gsd(1.0);
}

// A batch manifest as `batch` reads it (the cells' values are checked later by the plan flags).
inline void read_manifest_input(const std::string& file) {
  (void)io::read_manifest(file);
}

// The reader of a kind ("plan_json", "viewpoints", "camera", "manifest") and its file
// extension; nullptr for another kind.
using InputReader = void (*)(const std::string&);
struct InputKind {
  std::string_view name;
  std::string_view extension;
  InputReader read;
};
inline constexpr InputKind kInputKinds[] = {{"plan_json", ".json", read_plan_input},
                                            {"viewpoints", ".csv", read_viewpoints_input},
                                            {"camera", ".toml", read_camera_input},
                                            {"manifest", ".csv", read_manifest_input}};

}  // namespace sightline::fuzz
