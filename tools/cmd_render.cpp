// `sightline render PLAN.json -o DIR`: draws a stored plan again without planning. The mesh is
// reloaded from the plan's input (relative to the current folder, else to the plan's folder),
// the patches rebuilt and the guards' visibility recomputed; then the same picture and report
// code as `sightline plan` runs, so the same plan gives the same PNG bytes.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli_util.hpp"
#include "app/locate_mesh.hpp"
#include "app/plan_replay.hpp"
#include "core/error.hpp"
#include "io/mesh_loader.hpp"
#include "io/plan_reader.hpp"
#include "render/run_pictures.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

namespace fs = std::filesystem;

struct RenderFlags {
  std::string plan;
  std::string outdir;
  std::string views = "iso,top,front,side";
  std::string size = "1600x1200";
  std::string colour_by = "coverage";
  std::string report_viewer = "on";
};

// The plan's folder as seen from the output folder, for the report's links to plan.json etc.
std::string outputs_prefix(const fs::path& plan_file, const fs::path& outdir) {
  std::error_code ec;
  const fs::path from = fs::weakly_canonical(fs::absolute(outdir), ec);
  const fs::path to = fs::weakly_canonical(fs::absolute(plan_file).parent_path(), ec);
  if (ec) return "";
  const fs::path rel = to.lexically_relative(from);
  if (rel.empty() || rel == ".") return "";
  return rel.generic_string() + "/";
}

int run_render(const RenderFlags& f) {
  render::RunPictureOptions options;
  options.pictures.views = render::parse_views(f.views);
  render::parse_size(f.size, options.pictures.width, options.pictures.height);
  options.pictures.colour_by = render::parse_colour_by(f.colour_by);
  options.pictures.report_viewer = render::parse_report_viewer(f.report_viewer);
  options.renderer_optional = false;  // drawing is this command's whole purpose

  const fs::path plan_file(f.plan);
  io::StoredPlan stored = io::read_plan(plan_file);
  const io::LoadOptions load = io::load_options(stored);
  const io::LoadedMesh loaded = io::load_mesh(locate_mesh(stored.mesh, plan_file), load);
  for (const auto& w : loaded.warnings) std::cerr << "warning: " << stored.mesh << ": " << w << "\n";
  const Plan plan = replay_plan(loaded.mesh, stored, plan_file.string());

  const fs::path outdir(f.outdir);
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec) throw InputError(outdir.string(), "cannot create the output folder: " + ec.message());
  options.outputs_prefix = outputs_prefix(plan_file, outdir);
  const auto ms = render::write_run_pictures(loaded.mesh, plan, stored.json, options, outdir);
  std::cout << "report: " << (outdir / "report.html").string() << " (render " << ms.value_or(0.0)
            << " ms)\n";
  return kExitOk;
}

}  // namespace

void register_render(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<RenderFlags>();
  CLI::App* sub = app.add_subcommand("render", "Draw a stored plan again: PNG views and report.html");
  sub->add_option("plan", f->plan, "plan.json written by `sightline plan`")->required();
  sub->add_option("-o,--output", f->outdir, "Output folder")->required();
  sub->add_option("--views", f->views, "Views to draw, comma-separated: iso,top,front,side");
  sub->add_option("--size", f->size, "Picture size WxH in pixels (default 1600x1200)");
  sub->add_option("--colour-by", f->colour_by, "Surface colours: coverage or count");
  sub->add_option("--report-viewer", f->report_viewer,
                  "report.html's interactive 3D view: on or off");
  sub->callback([&runner, f] { runner = [f] { return run_render(*f); }; });
}

}  // namespace sightline::cli
