// Generates large test meshes as binary PLY: a "plant" of closed, outward-facing, disjoint
// solids (subdivided spheres and boxes, one per cell of a floor grid, above a floor slab)
// with about the requested triangle count.
//   gen_mesh OUT.ply TRIANGLES [SEED]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/random.hpp"

using sightline::kPi;
using sightline::Rng;
using sightline::Vec3;

namespace {

struct Soup {
  std::vector<Vec3> v;
  std::vector<std::array<unsigned, 3>> t;
};

void add_sphere(Soup& s, const Vec3& c, double r, int rings, int segs) {
  const auto base = static_cast<unsigned>(s.v.size());
  s.v.push_back(c + Vec3(0, 0, r));
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      const double th = kPi * i / rings, ph = 2 * kPi * j / segs;
      s.v.push_back(c + r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  s.v.push_back(c + Vec3(0, 0, -r));
  const unsigned south = static_cast<unsigned>(s.v.size() - 1);
  auto at = [&](int i, int j) { return base + 1 + static_cast<unsigned>((i - 1) * segs + j % segs); };
  for (int j = 0; j < segs; ++j) s.t.push_back({base, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      s.t.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.t.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < segs; ++j) s.t.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
}

void add_box(Soup& s, const Vec3& lo, const Vec3& hi) {
  const auto b = static_cast<unsigned>(s.v.size());
  for (int i = 0; i < 8; ++i)
    s.v.push_back({(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()});
  const unsigned f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) s.t.push_back({b + t[0], b + t[1], b + t[2]});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: gen_mesh OUT.ply TRIANGLES [SEED]\n");
    return 2;
  }
  const double target = std::atof(argv[2]);
  Rng rng(argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1);
  // Objects on a square floor plan; each sphere carries ~2 * rings * segs triangles.
  const int objects = std::max(4, static_cast<int>(std::sqrt(target / 2000.0) * 4));
  const int per = std::max(8, static_cast<int>(std::sqrt(target / (objects * 2.0 / 3.0) / 4.0)));
  const int cells = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(objects))));
  const double side = cells * 4.0;
  Soup s;
  add_box(s, {-1, -1, -1}, {side + 1, side + 1, 0});  // the floor slab
  for (int k = 0; k < objects; ++k) {
    // One object per 4 m cell, jittered inside it: solids never touch or overlap.
    const Vec3 c(4.0 * (k % cells) + 2.0 + rng.uniform(-0.4, 0.4),
                 4.0 * (k / cells) + 2.0 + rng.uniform(-0.4, 0.4), 0.1);
    if (k % 3 == 0) {
      const double h = rng.uniform(0.5, 3.0);
      add_box(s, c + Vec3(-0.8, -0.8, 0.0), c + Vec3(0.8, 0.8, h));
    } else {
      const double r = rng.uniform(0.4, 1.4);
      add_sphere(s, c + Vec3(0, 0, r + rng.uniform(0.2, 2.0)), r, per, 2 * per);
    }
  }
  FILE* f = std::fopen(argv[1], "wb");
  if (!f) {
    std::perror(argv[1]);
    return 1;
  }
  std::fprintf(f,
               "ply\nformat binary_little_endian 1.0\nelement vertex %zu\nproperty float x\n"
               "property float y\nproperty float z\nelement face %zu\n"
               "property list uchar int vertex_indices\nend_header\n",
               s.v.size(), s.t.size());
  for (const Vec3& p : s.v) {
    const float xyz[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    std::fwrite(xyz, sizeof xyz, 1, f);
  }
  for (const auto& t : s.t) {
    const unsigned char three = 3;
    const int idx[3] = {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])};
    std::fwrite(&three, 1, 1, f);
    std::fwrite(idx, sizeof idx, 1, f);
  }
  std::fclose(f);
  std::printf("%s: %zu vertices, %zu triangles, %d objects\n", argv[1], s.v.size(), s.t.size(), objects);
  return 0;
}
