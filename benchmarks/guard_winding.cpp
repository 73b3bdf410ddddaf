// Independent check of a plan's guards: for each guard of plan.json, the mesh's generalized
// winding number (signed solid angle / 4 pi; > 0.5 = inside a solid) at its position.
// Prints one line: "guards G inside I unreachable U lost_area A" (lost_area: area seen only by
// unreachable guards, i.e. seen_area summed over them).
// Usage: guard_winding MESH PLAN.json [--list]   (--list: one line per guard inside)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "io/mesh_loader.hpp"
#include "tests/winding_number.hpp"  // the tests' independent checker

using namespace sightline;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: guard_winding MESH PLAN.json [--list]\n");
    return 2;
  }
  const bool list = argc > 3 && std::string(argv[3]) == "--list";
  std::ifstream in(argv[2]);
  const auto plan = nlohmann::json::parse(in);
  io::LoadOptions lo;
  lo.scale = plan["input"]["scale"].get<double>();
  if (plan["input"].contains("up")) lo.up = parse_up_axis(plan["input"]["up"].get<std::string>());
  const Mesh mesh = io::load_mesh(argv[1], lo).mesh;
  std::size_t inside = 0, guards = 0;
  for (const auto& g : plan["guards"]) {
    const Vec3 p(g["position"][0].get<double>(), g["position"][1].get<double>(),
                 g["position"][2].get<double>());
    const double w = test::winding_number(mesh, p);
    if (std::abs(w) > 0.5) {
      ++inside;
      if (list) std::printf("inside: guard %zu at %g,%g,%g winding %.3f\n", guards, p.x(), p.y(), p.z(), w);
    }
    ++guards;
  }
  double lost = 0.0;
  for (const auto& u : plan["unreachable_guards"]) lost += u["seen_area"].get<double>();
  std::printf("guards %zu inside %zu unreachable %zu lost_area %.6g\n", guards, inside,
              plan["unreachable_guards"].size(), lost);
  return 0;
}
