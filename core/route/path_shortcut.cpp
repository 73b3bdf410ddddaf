#include "core/route/path_shortcut.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

struct Vertex {
  Vec3 p;
  std::size_t source;
};

class IntervalShortener {
 public:
  explicit IntervalShortener(const FreeSpace& space) : space_(space) {}

  // Furthest-reachable greedy: keeps the ends, drops every vertex a straight segment skips.
  std::vector<Vertex> greedy(const std::vector<Vertex>& in) {
    std::vector<Vertex> out{in.front()};
    std::size_t i = 0;
    const std::size_t last = in.size() - 1;
    while (i < last) {
      std::size_t j = last;
      // j = i + 1 is the input segment itself: taken without a check.
      while (j > i + 1 && !free(in[i].p, in[j].p)) --j;
      out.push_back(in[j]);
      i = j;
    }
    return out;
  }

  std::vector<Vertex> cut_corners(const std::vector<Vertex>& in) {
    std::vector<Vertex> out{in.front()};
    for (std::size_t k = 1; k + 1 < in.size(); ++k) {
      const Vec3& a = out.back().p;  // may be the q2 of the previous cut
      const Vec3& p = in[k].p;
      const Vec3& c = in[k + 1].p;
      bool cut = false;
      for (double s = 0.5; s >= 0.125; s *= 0.5) {
        const Vec3 q1 = p + s * (a - p);
        const Vec3 q2 = p + s * (c - p);
        if (free(q1, q2)) {
          out.push_back({q1, ShortcutResult::kNew});
          out.push_back({q2, ShortcutResult::kNew});
          cut = true;
          break;
        }
      }
      if (!cut) out.push_back(in[k]);
    }
    out.push_back(in.back());
    return out;
  }

  // Moves each interior vertex p (neighbours a, c) towards the foot f of p on segment a-c,
  // the straightest spot: |a - q| + |q - c| is convex in q and minimal at f, so every point of
  // p -> f shortens the path. When that is blocked near an obstacle, the vertex steps down the
  // local length's gradient with the part going into the surface removed: it slides along the
  // clearance surface, which lets the path leave the plane the roadmap's random vertices put
  // it in (corner cutting alone never does). Only strictly shorter moves are accepted.
  std::vector<Vertex> relax(const std::vector<Vertex>& in) {
    std::vector<Vertex> out = in;
    for (std::size_t k = 1; k + 1 < out.size(); ++k) {
      const Vec3 a = out[k - 1].p, p = out[k].p, c = out[k + 1].p;
      const double before = (a - p).norm() + (p - c).norm();
      const Vec3 ac = c - a;
      const double ac2 = ac.squaredNorm();
      const double t = ac2 > 0.0 ? std::clamp((p - a).dot(ac) / ac2, 0.0, 1.0) : 0.0;
      const Vec3 move = a + t * ac - p;
      if (move.norm() <= space_.caster().surface_epsilon()) continue;
      if (try_move(a, p, c, move, before, out[k])) continue;
      // Blocked: step down the length's gradient instead, after removing the parts that would
      // push the vertex, or the closest points of its two segments, into the surface.
      Vec3 down = -((p - a).normalized() + (p - c).normalized());
      const Vec3 normals[3] = {surface_gradient(p), closest_gradient(a, p), closest_gradient(p, c)};
      for (int round = 0; round < 3; ++round) {
        for (const Vec3& n : normals) {
          const double into = down.dot(n);
          if (into < 0.0) down -= into * n;
        }
      }
      const double norm = down.norm();
      if (!(norm > 1e-9)) continue;
      const double step = 0.5 * std::min((p - a).norm(), (p - c).norm());
      try_move(a, p, c, down * (step / norm), before, out[k]);
    }
    return out;
  }

  std::size_t checks() const { return checks_; }

 private:
  bool try_move(const Vec3& a, const Vec3& p, const Vec3& c, const Vec3& move, double before,
                Vertex& v) {
    for (double s = 1.0; s >= 1.0 / 64.0; s *= 0.5) {
      const Vec3 q = p + s * move;
      // Only strictly shorter moves, so the length never grows even for the slid direction.
      if ((a - q).norm() + (q - c).norm() >= before - 1e-12) continue;
      if (space_.is_free(q) && free(a, q) && free(q, c)) {
        v = {q, ShortcutResult::kNew};
        return true;
      }
    }
    return false;
  }

  // Unit gradient of the distance to the surface at p (central differences), or zero where it
  // is not well defined (e.g. equidistant from two surfaces).
  Vec3 surface_gradient(const Vec3& p) const {
    const RayCaster& rc = space_.caster();
    const double h = std::max(0.1 * space_.clearance(), 10.0 * rc.surface_epsilon());
    Vec3 g;
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = h;
      g[i] = (rc.distance_to_surface(p + e) - rc.distance_to_surface(p - e)) / (2.0 * h);
    }
    const double norm = g.norm();
    return norm > 0.5 && std::isfinite(norm) ? Vec3(g / norm) : Vec3(Vec3::Zero());
  }

  // The surface gradient at the point of segment a -> b nearest the surface (of 7 interior
  // samples), or zero when the segment is well clear of it (not an active constraint).
  Vec3 closest_gradient(const Vec3& a, const Vec3& b) const {
    double best = kInf;
    Vec3 at = a;
    for (int i = 1; i < 8; ++i) {
      const Vec3 q = a + (b - a) * (i / 8.0);
      const double d = space_.caster().distance_to_surface(q);
      if (d < best) {
        best = d;
        at = q;
      }
    }
    if (best > 1.5 * space_.clearance() + (b - a).norm() / 16.0) return Vec3::Zero();
    return surface_gradient(at);
  }

  bool free(const Vec3& a, const Vec3& b) {
    ++checks_;
    return space_.segment_free(a, b);
  }
  const FreeSpace& space_;
  std::size_t checks_ = 0;
};

double piece_length(const std::vector<Vertex>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i].p - path[i - 1].p).norm();
  return length;
}

}  // namespace

double polyline_length(std::span<const Vec3> points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

ShortcutResult shortcut_path(const FreeSpace& space, std::span<const Vec3> points,
                             std::span<const std::size_t> keep, const ShortcutOptions& options) {
  ShortcutResult result;
  if (points.empty()) return result;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i] >= points.size() || (i > 0 && keep[i] <= keep[i - 1])) {
      throw ParameterError("keep", "indices must be ascending and inside the polyline");
    }
  }
  // Anchors: the first vertex, the kept ones, the last vertex.
  std::vector<std::size_t> anchors{0};
  for (std::size_t k : keep)
    if (k != anchors.back()) anchors.push_back(k);
  if (anchors.back() != points.size() - 1) anchors.push_back(points.size() - 1);
  if (anchors.size() == 1) {
    result.points = {points[0]};
    result.source = {0};
    return result;
  }

  const std::size_t intervals = anchors.size() - 1;
  std::vector<std::vector<Vertex>> pieces(intervals);
  std::vector<std::size_t> checks(intervals, 0);
  parallel_for(intervals, [&](std::size_t t) {
    std::vector<Vertex> path;
    for (std::size_t i = anchors[t]; i <= anchors[t + 1]; ++i) path.push_back({points[i], i});
    IntervalShortener shortener(space);
    path = shortener.greedy(path);
    double length = piece_length(path);
    for (std::size_t pass = 0; pass < options.smoothing_passes && path.size() > 2; ++pass) {
      path = shortener.greedy(shortener.relax(shortener.cut_corners(path)));
      const double shorter = piece_length(path);
      // Converged: the last pass gained less than options.min_gain of the length.
      const bool done = shorter >= length * (1.0 - options.min_gain);
      length = shorter;
      if (done) break;
    }
    pieces[t] = std::move(path);
    checks[t] = shortener.checks();
  });

  for (std::size_t t = 0; t < intervals; ++t) {
    result.segment_checks += checks[t];
    // Each piece starts with the anchor the previous one ended with.
    for (std::size_t i = (t == 0 ? 0 : 1); i < pieces[t].size(); ++i) {
      result.points.push_back(pieces[t][i].p);
      result.source.push_back(pieces[t][i].source);
    }
  }
  return result;
}

}  // namespace sightline
