// Writes the planar benchmark scenes (GeoJSON, metres):
//   gen_planar_scenes [out_dir=scenes] [hilbert_order=4]
//   <out>/hilbert<order>.geojson  the Hilbert corridor polygon (core/planar/hilbert.hpp)
//   <out>/hilbert2.geojson        the "simple workspace" of the paper's Figure 4
//   <out>/corridors.geojson       a hall with long narrow side corridors (the paper's Figure 6)
//   <out>/office.geojson          an office floor: rooms off a corridor, desks as holes
#include <filesystem>
#include <iostream>
#include <string>

#include "core/error.hpp"
#include "core/planar/hilbert.hpp"
#include "io/atomic_file.hpp"
#include "io/planar_geojson.hpp"

using namespace sightline;

namespace {

std::vector<Vec2> rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// A 40 m x 3 m hall with 1.2 m wide, 10 m long side corridors: six going up, five going down
// (each side corridor is 10 m long, so "half a side corridor" is 5 m of range).
PlanarPolygon corridors() {
  const double w = 1.2, len = 10.0, hall = 3.0, width = 40.0;
  PlanarPolygon p;
  auto& o = p.outer;
  o.push_back({0, 0});
  for (double x : {6.0, 14.0, 22.0, 30.0, 36.0}) {  // down corridors, walking +x along y = 0
    o.push_back({x, 0});
    o.push_back({x, -len});
    o.push_back({x + w, -len});
    o.push_back({x + w, 0});
  }
  o.push_back({width, 0});
  o.push_back({width, hall});
  for (double x : {37.0, 31.0, 25.0, 17.0, 9.0, 2.0}) {  // up corridors, walking -x along y = hall
    o.push_back({x + w, hall});
    o.push_back({x + w, hall + len});
    o.push_back({x, hall + len});
    o.push_back({x, hall});
  }
  o.push_back({0, hall});
  return p;
}

// A 30 m x 16 m floor: a 2 m corridor along y in [7, 9]; four rooms below and four above are
// separated by T-shaped partitions (0.2 m walls) grown from the outer wall, leaving 2 m doors;
// a desk (hole) in each room and a meeting table in the corridor's widened east end.
PlanarPolygon office() {
  PlanarPolygon p;
  auto& o = p.outer;
  const double t = 0.1;  // half wall thickness
  o.push_back({0, 0});
  for (double xc : {7.5, 15.0, 22.5}) {  // partitions up from y = 0, front wall at y = 6.8..7
    o.push_back({xc - t, 0});
    o.push_back({xc - t, 6.8});
    o.push_back({xc - 2.0, 6.8});
    o.push_back({xc - 2.0, 7.0});
    o.push_back({xc + 2.0, 7.0});
    o.push_back({xc + 2.0, 6.8});
    o.push_back({xc + t, 6.8});
    o.push_back({xc + t, 0});
  }
  o.push_back({30, 0});
  o.push_back({30, 16});
  for (double xc : {22.5, 15.0, 7.5}) {  // partitions down from y = 16, front wall at 9..9.2
    o.push_back({xc + t, 16});
    o.push_back({xc + t, 9.2});
    o.push_back({xc + 2.0, 9.2});
    o.push_back({xc + 2.0, 9.0});
    o.push_back({xc - 2.0, 9.0});
    o.push_back({xc - 2.0, 9.2});
    o.push_back({xc - t, 9.2});
    o.push_back({xc - t, 16});
  }
  o.push_back({0, 16});
  for (double xc : {3.75, 11.25, 18.75, 26.25}) {
    p.holes.push_back(rect(xc - 0.8, 2.5, xc + 0.8, 3.3));    // desks, south rooms
    p.holes.push_back(rect(xc - 0.8, 12.7, xc + 0.8, 13.5));  // desks, north rooms
  }
  p.holes.push_back(rect(2.0, 7.6, 3.0, 8.4));  // a cabinet in the corridor
  return p;
}

void write(const std::filesystem::path& path, const PlanarPolygon& poly, const std::string& props) {
  const PlanarWorkspace ws = PlanarWorkspace::interior({&poly, 1});  // validates
  io::write_file_atomically(path, io::planar_geojson({&poly, 1}, props));
  std::cout << path.string() << ": " << ws.edges().size() << " edges, " << ws.rings().size()
            << " rings, " << ws.reflex_vertices().size() << " reflex vertices\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::filesystem::path out = argc > 1 ? argv[1] : "scenes";
    const int order = argc > 2 ? std::stoi(argv[2]) : 4;
    std::filesystem::create_directories(out);
    const std::string order_s = std::to_string(order);
    write(out / ("hilbert" + order_s + ".geojson"), hilbert_polygon(order),
          "{\"name\":\"hilbert" + order_s + "\",\"generator\":\"benchmarks/gen_planar_scenes\"}");
    if (order != 2)
      write(out / "hilbert2.geojson", hilbert_polygon(2),
            "{\"name\":\"hilbert2\",\"generator\":\"benchmarks/gen_planar_scenes\"}");
    write(out / "corridors.geojson", corridors(),
          "{\"name\":\"corridors\",\"side_corridor_length_m\":10,"
          "\"generator\":\"benchmarks/gen_planar_scenes\"}");
    write(out / "office.geojson", office(),
          "{\"name\":\"office\",\"generator\":\"benchmarks/gen_planar_scenes\"}");
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
