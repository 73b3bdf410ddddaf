#pragma once
// The content of a run's report.html, assembled from its plan.json document: the same source
// for `sightline plan` (the document it is about to write) and `sightline render` (the document
// it read), so both reports show the same figures.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "render/report_html.hpp"

namespace sightline::render {

// `views`/`files`: the pictures beside the report. `outputs_prefix`: where the plan's other
// files (plan.json, guards.csv, ...) are relative to the report ("" = the same folder, else a
// relative folder ending in '/').
Report plan_report(const nlohmann::ordered_json& plan,
                           const std::vector<View>& views,
                           const std::vector<std::string>& files,
                           const std::string& outputs_prefix);

// The mesh's file name (without folders) from input.mesh: the report title and caption.
std::string plan_title(const nlohmann::ordered_json& plan);

}  // namespace sightline::render
