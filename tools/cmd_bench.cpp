// `sightline bench visibility MESH`: the visibility kernel's ray throughput against bare Embree
// on the same segments, side by side in one run. (`bench plan` is in cmd_bench_plan.cpp.)
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/cli_util.hpp"
#include "app/sensor_flags.hpp"
#include "core/cpu_time.hpp"
#include "core/free_space/free_space.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

struct BenchOptions {
  std::string mesh;
  std::size_t threads = 2;
  std::size_t viewpoints = 64;
  std::size_t repeats = 9;
  bool json = false;
  MeshFlags mesh_flags;
  SensorFlags sensor;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int run_bench_visibility(const BenchOptions& opt) {
  const SensorFlags& sf = opt.sensor;
  const SensorConstraints sensor = sf.constraints();
  const io::LoadedMesh loaded = io::load_mesh(opt.mesh, opt.mesh_flags.load_options());
  const Mesh& mesh = loaded.mesh;
  ThreadLimit limit(opt.threads);
  const RayCaster caster(mesh);
  std::string patch_warning;
  const PatchSet patches =
      sf.patch_size ? make_patches(mesh, *sf.patch_size)
                    : make_patches_within_budget(mesh, 0.0, sensor.max_range, patch_warning);
  if (!patch_warning.empty()) std::cerr << "warning: " << patch_warning << "\n";
  const VisibilityKernel kernel(caster, patches, sensor);
  const FreeSpace space(caster, mesh, mesh.bbox.grown(0.2 * mesh.bbox.diagonal()), 0.0);

  // Free viewpoints around and inside the model, from a fixed seed.
  std::vector<Vec3> views;
  const Aabb box = space.workspace();
  for (std::uint64_t i = 0; views.size() < opt.viewpoints && i < 100 * opt.viewpoints; ++i) {
    Rng rng = Rng::for_item(1234, 0, i);
    const Vec3 p(rng.uniform(box.min.x(), box.max.x()), rng.uniform(box.min.y(), box.max.y()),
                 rng.uniform(box.min.z(), box.max.z()));
    if (space.is_free(p)) views.push_back(p);
  }

  // The segments the kernel casts, rebuilt here for the bare-Embree runs.
  std::vector<Segment> segments;
  for (std::size_t v = 0; v < views.size(); ++v) {
    for (std::uint32_t id = 0; id < patches.count(); ++id)
      if (kernel.within_constraints(id, views[v]))
        segments.push_back(kernel.sight_line(id, views[v]));
  }
  const std::size_t total_rays = segments.size();
  std::vector<std::uint8_t> blocked(segments.size());
  const std::pair<OcclusionBatchMode, const char*> all[] = {
      {OcclusionBatchMode::Single, "rtcOccluded1"},
      {OcclusionBatchMode::Stream, "rtcOccluded1M"},
      {OcclusionBatchMode::Packet16, "rtcOccluded16"}};
  double best_s[3] = {kInf, kInf, kInf};
  double best_cpu_s[3] = {kInf, kInf, kInf};
  std::size_t bare_seen = 0;

  // Interleaved repeats (kernel, then each bare mode), best of each: load changes on the
  // machine hit all contenders alike.
  std::vector<std::vector<std::uint32_t>> seen(views.size());
  std::vector<std::size_t> rays(views.size());
  // CPU seconds (user + system, all threads) beside wall seconds: on a loaded machine wall time
  // also counts other processes, so the CPU ratio is the steadier figure.
  double kernel_s = kInf, kernel_cpu_s = kInf;
  for (std::size_t r = 0; r < opt.repeats; ++r) {
    // The kernel: culling, segment set-up and batched occlusion, parallel over viewpoints.
    const double cpu = process_cpu_seconds();
    const auto t = std::chrono::steady_clock::now();
    rays.assign(1, 0);
    seen = kernel.visible_from_each(views, {}, &rays[0]);
    kernel_s = std::min(kernel_s, seconds_since(t));
    kernel_cpu_s = std::min(kernel_cpu_s, process_cpu_seconds() - cpu);
    for (int m = 0; m < 3; ++m) {
      const RayCaster::BareTime bare = caster.time_bare_occlusion(segments, all[m].first, blocked);
      best_s[m] = std::min(best_s[m], bare.wall_s);
      best_cpu_s[m] = std::min(best_cpu_s[m], bare.cpu_s);
      if (all[m].first == OcclusionBatchMode::Stream) {
        bare_seen = 0;
        for (auto b : blocked) bare_seen += !b;
      }
    }
  }
  std::size_t kernel_rays = 0;
  for (auto n : rays) kernel_rays += n;
  nlohmann::ordered_json modes, cpu_modes;
  double best_embree = 0.0, best_embree_cpu = 0.0;
  std::string best_mode, best_cpu_mode;
  for (int m = 0; m < 3; ++m) {
    const double rate = static_cast<double>(total_rays) / best_s[m];
    const double cpu_rate = static_cast<double>(total_rays) / best_cpu_s[m];
    modes[all[m].second] = rate;
    cpu_modes[all[m].second] = cpu_rate;
    if (rate > best_embree) best_embree = rate, best_mode = all[m].second;
    if (cpu_rate > best_embree_cpu) best_embree_cpu = cpu_rate, best_cpu_mode = all[m].second;
  }
  std::size_t kernel_seen = 0;
  for (const auto& s : seen) kernel_seen += s.size();
  const double kernel_rate = static_cast<double>(total_rays) / kernel_s;
  const double kernel_cpu_rate = static_cast<double>(total_rays) / kernel_cpu_s;

  nlohmann::ordered_json j;
  j["mesh"] = opt.mesh;
  j["triangles"] = mesh.triangle_count();
  j["patches"] = patches.count();
  j["viewpoints"] = views.size();
  j["rays"] = total_rays;
  j["kernel_rays_per_s"] = kernel_rate;
  j["embree_rays_per_s"] = best_embree;
  j["embree_best_mode"] = best_mode;
  j["embree_modes_rays_per_s"] = modes;
  j["ratio"] = kernel_rate / best_embree;
  // Rays per CPU second (user + system, all threads): the same comparison, robust to load.
  j["kernel_rays_per_cpu_s"] = kernel_cpu_rate;
  j["embree_rays_per_cpu_s"] = best_embree_cpu;
  j["embree_best_cpu_mode"] = best_cpu_mode;
  j["embree_modes_rays_per_cpu_s"] = cpu_modes;
  j["ratio_cpu"] = kernel_cpu_rate / best_embree_cpu;
  j["answers_agree"] = kernel_seen == bare_seen && kernel_rays == total_rays;
  j["machine"] = {{"cpu", cpu_model()},
                  {"threads", opt.threads == 0 ? hardware_threads() : opt.threads},
                  {"hardware_threads", hardware_threads()}};
  if (opt.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    for (auto it = j.begin(); it != j.end(); ++it)
      std::cout << it.key() << ": " << it.value().dump() << "\n";
  }
  return kernel_seen == bare_seen && kernel_rays == total_rays ? kExitOk : kExitInputFailure;
}

}  // namespace

void register_bench(CLI::App& app, CommandRunner& runner) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  CLI::App* sub = bench->add_subcommand(
      "visibility", "Visibility kernel rays/s against bare Embree on the same segments");
  sub->add_option("mesh", opt->mesh, "Mesh file")->required();
  sub->add_option("--threads", opt->threads, "Worker threads (0 = all)");
  sub->add_option("--viewpoints", opt->viewpoints, "Number of viewpoints")
      ->check(CLI::PositiveNumber);
  sub->add_option("--repeats", opt->repeats, "Best of N timings")->check(CLI::PositiveNumber);
  sub->add_flag("--json", opt->json, "Print JSON");
  opt->sensor.add_to(*sub);
  opt->mesh_flags.add_to(*sub);
  sub->callback([&runner, opt] { runner = [opt] { return run_bench_visibility(*opt); }; });
  register_bench_plan(*bench, runner);
}

}  // namespace sightline::cli
