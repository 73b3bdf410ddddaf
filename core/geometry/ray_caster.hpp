#pragma once
// RayCaster: the only door to Embree. Builds one BVH over a mesh and answers segment occlusion,
// first-hit and nearest-surface queries, single or batched. Thread-safe for concurrent queries.
//
// Precision: coordinates are recentred on the mesh's bounding-box centre and stored as floats,
// so accuracy is relative to the model's size, not to its distance from the origin. Callers
// offset ray origins off surfaces by surface_epsilon() (scale-aware) to avoid self-hits.
#include <cstdint>
#include <memory>
#include <span>

#include "core/geometry/mesh.hpp"
#include "core/math.hpp"

namespace sightline {

struct Segment {
  Vec3 from;
  Vec3 to;
};

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length
  double t_near = 0.0;
  double t_far = kInf;
};

struct Hit {
  static constexpr std::uint32_t kNone = UINT32_MAX;
  std::uint32_t triangle = kNone;  // index into Mesh::triangles, kNone when nothing was hit
  double distance = kInf;          // along the unit direction
  bool back_face = false;          // the ray met the triangle from behind its normal
  bool hit() const { return triangle != kNone; }
};

// How batched occlusion queries are issued to Embree (for benchmarking; Stream is the default).
enum class OcclusionBatchMode { Single, Stream, Packet16 };

class RayCaster {
 public:
  // Builds the BVH. The mesh is copied (as recentred floats); it need not outlive the caster.
  // Throws BackendError if Embree fails (the message is Embree's).
  explicit RayCaster(const Mesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // True when some triangle meets the closed segment from -> to.
  bool occluded(const Vec3& from, const Vec3& to) const;
  // Batched occlusion: blocked[i] = occluded(segments[i]). Sizes must match.
  void occluded(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const;

  // Many segments sharing one end, the visibility kernel's hot path: blocked[i] tells whether
  // the segment origins[i] -> target is occluded, with the origins already in Embree's frame
  // (p - origin_offset(), as floats) and the target given as (target - origin_offset()), so
  // no conversion is done per ray.
  void occluded_to_local(const Vec3& target_local, std::span<const Vec3f> origins_local,
                         std::span<std::uint8_t> blocked) const;

  // The first triangle met by the ray within [t_near, t_far].
  Hit first_hit(const Ray& ray) const;
  void first_hits(std::span<const Ray> rays, std::span<Hit> hits) const;

  // Distance from p to the nearest surface point, or kInf when none lies within max_distance.
  double distance_to_surface(const Vec3& p, double max_distance = kInf) const;

  // A distance that is safely above float round-off at the model's scale: offset ray ends
  // by this much off surfaces.
  double surface_epsilon() const { return epsilon_; }
  const Aabb& bounds() const { return bounds_; }
  std::size_t triangle_count() const;

  void set_batch_mode(OcclusionBatchMode mode) { batch_mode_ = mode; }
  OcclusionBatchMode batch_mode() const { return batch_mode_; }

  // Sets flush-to-zero / denormals-are-zero on the calling thread, as Embree recommends.
  // Every query calls it (once per thread); exposed for benchmarks that call Embree directly.
  static void prepare_thread();

  // Baseline for benchmarks: the same segments through bare Embree calls in `mode`, in
  // parallel chunks, with rays converted to Embree's layout before the clocks start. Returns
  // the wall and process CPU seconds spent in Embree; blocked[i] receives the answers (to check
  // against ours).
  struct BareTime {
    double wall_s = 0.0;
    double cpu_s = 0.0;  // user + system, all threads (core/cpu_time.hpp)
  };
  BareTime time_bare_occlusion(std::span<const Segment> segments, OcclusionBatchMode mode,
                               std::span<std::uint8_t> blocked) const;
  // Recentring offset: Embree coordinates are (p - origin_offset()).
  const Vec3& origin_offset() const { return offset_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Vec3 offset_;
  Aabb bounds_;
  double epsilon_ = 0.0;
  OcclusionBatchMode batch_mode_ = OcclusionBatchMode::Stream;
};

}  // namespace sightline
