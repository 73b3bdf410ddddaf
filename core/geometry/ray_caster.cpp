#include "core/geometry/ray_caster.hpp"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "core/cpu_time.hpp"
#include "core/error.hpp"
#include "core/geometry/coordinate_limit.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace ray_caster_detail {

// Embree reports errors through a callback; we keep the first one and throw it after the call.
// (A named namespace: RayCaster::Impl holds one, and a member of internal linkage would make
// the class differ between translation units in a unity build.)
struct ErrorSink {
  std::mutex mutex;
  std::string message;
};

}  // namespace ray_caster_detail
namespace {

using ray_caster_detail::ErrorSink;

void on_embree_error(void* user, RTCError code, const char* text) {
  auto* sink = static_cast<ErrorSink*>(user);
  std::lock_guard<std::mutex> lock(sink->mutex);
  if (sink->message.empty()) {
    sink->message = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                    (text ? text : "(no message)");
  }
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Embree aborts (an assertion) on a ray it cannot represent, so every point is checked here
// first: a bad point is a GeometryError naming it, whoever the caller.
void check_point(const Vec3& p, const char* what) {
  if (within_coordinate_limit(p)) return;
  char text[160];
  std::snprintf(text, sizeof text, "%s (%g, %g, %g) has ", what, p.x(), p.y(), p.z());
  throw GeometryError(text + coordinate_limit_reason(p));
}

}  // namespace

struct RayCaster::Impl {
  ErrorSink errors;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  const float* vertices = nullptr;         // Embree-owned, recentred, xyz per vertex (+pad)
  const std::uint32_t* indices = nullptr;  // Embree-owned, 3 per triangle
  std::vector<Vec3f> normals;
  std::size_t triangles = 0;

  void check() {
    std::lock_guard<std::mutex> lock(errors.mutex);
    if (!errors.message.empty()) {
      std::string m = std::move(errors.message);
      errors.message.clear();
      throw BackendError(m);
    }
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

void RayCaster::prepare_thread() {
  thread_local bool prepared = false;
  if (!prepared) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    prepared = true;
  }
}

RayCaster::RayCaster(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  prepare_thread();
  bounds_ = mesh.bbox;
  offset_ = mesh.bbox.empty() ? Vec3::Zero() : mesh.bbox.centre();
  // Float round-off of recentred coordinates is ~6e-8 of the half-extent; 1e-5 of the diagonal
  // clears it with a wide margin and stays far below any patch size.
  epsilon_ = std::max(1e-5 * mesh.bbox.diagonal(), 1e-30);

  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    check_point(mesh.vertices[i], "a mesh vertex");

  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) {
    throw BackendError("Embree device creation failed (error " +
                       std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(impl_->device, on_embree_error, &impl_->errors);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  // Robust mode: no watertightness-reducing shortcuts, so rays through shared edges cannot leak.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);

  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  auto* ib = static_cast<std::uint32_t*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(std::uint32_t), mesh.triangles.size()));
  impl_->check();
  if (!vb || !ib) throw BackendError("Embree could not allocate geometry buffers");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3 p = mesh.vertices[i] - offset_;
    vb[3 * i] = static_cast<float>(p.x());
    vb[3 * i + 1] = static_cast<float>(p.y());
    vb[3 * i + 2] = static_cast<float>(p.z());
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) ib[3 * t + k] = mesh.triangles[t][k];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  impl_->check();
  impl_->vertices = vb;
  impl_->indices = ib;
  impl_->triangles = mesh.triangles.size();
  impl_->normals.reserve(mesh.normals.size());
  for (const auto& n : mesh.normals) impl_->normals.push_back(n.cast<float>());
}

RayCaster::~RayCaster() = default;

std::size_t RayCaster::triangle_count() const {
  return impl_->triangles;
}

namespace {

void fill_segment_ray(RTCRay& r, const Vec3& from, const Vec3& to, const Vec3& offset) {
  check_point(from, "a segment end");
  check_point(to, "a segment end");
  const Vec3 o = from - offset;
  const Vec3 d = to - from;
  r.org_x = static_cast<float>(o.x());
  r.org_y = static_cast<float>(o.y());
  r.org_z = static_cast<float>(o.z());
  r.dir_x = static_cast<float>(d.x());
  r.dir_y = static_cast<float>(d.y());
  r.dir_z = static_cast<float>(d.z());
  r.tnear = 0.0f;
  r.tfar = 1.0f;
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;  // Debian's Embree has ray masks on: mask 0 would never hit.
  r.id = 0;
  r.flags = 0;
}

void fill_ray(RTCRay& r, const Ray& ray, const Vec3& offset) {
  check_point(ray.origin, "a ray origin");
  if (!ray.direction.allFinite() || !(ray.t_near >= 0.0) || !(ray.t_near <= kMaxCoordinate) ||
      std::isnan(ray.t_far)) {
    throw GeometryError("a ray has a direction or range Embree cannot take");
  }
  const Vec3 o = ray.origin - offset;
  r.org_x = static_cast<float>(o.x());
  r.org_y = static_cast<float>(o.y());
  r.org_z = static_cast<float>(o.z());
  r.dir_x = static_cast<float>(ray.direction.x());
  r.dir_y = static_cast<float>(ray.direction.y());
  r.dir_z = static_cast<float>(ray.direction.z());
  r.tnear = static_cast<float>(ray.t_near);
  r.tfar = std::isfinite(ray.t_far) ? static_cast<float>(ray.t_far)
                                    : std::numeric_limits<float>::infinity();
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

}  // namespace

bool RayCaster::occluded(const Vec3& from, const Vec3& to) const {
  prepare_thread();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  fill_segment_ray(r, from, to, offset_);
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0.0f;
}

void RayCaster::occluded(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const {
  prepare_thread();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  const std::size_t n = segments.size();
  switch (batch_mode_) {
    case OcclusionBatchMode::Single:
      for (std::size_t i = 0; i < n; ++i) {
        RTCRay r;
        fill_segment_ray(r, segments[i].from, segments[i].to, offset_);
        rtcOccluded1(impl_->scene, &ctx, &r);
        blocked[i] = r.tfar < 0.0f;
      }
      break;
    case OcclusionBatchMode::Stream: {
      constexpr std::size_t kBlock = 256;
      RTCRay rays[kBlock];
      for (std::size_t b = 0; b < n; b += kBlock) {
        const std::size_t m = std::min(kBlock, n - b);
        for (std::size_t i = 0; i < m; ++i) {
          fill_segment_ray(rays[i], segments[b + i].from, segments[b + i].to, offset_);
        }
        rtcOccluded1M(impl_->scene, &ctx, rays, static_cast<unsigned>(m), sizeof(RTCRay));
        for (std::size_t i = 0; i < m; ++i) blocked[b + i] = rays[i].tfar < 0.0f;
      }
      break;
    }
    case OcclusionBatchMode::Packet16: {
      for (std::size_t b = 0; b < n; b += 16) {
        alignas(64) RTCRay16 p;
        alignas(64) int valid[16];
        const std::size_t m = std::min<std::size_t>(16, n - b);
        for (std::size_t i = 0; i < 16; ++i) {
          RTCRay r;
          const Segment& s = segments[b + std::min(i, m - 1)];
          fill_segment_ray(r, s.from, s.to, offset_);
          valid[i] = i < m ? -1 : 0;
          p.org_x[i] = r.org_x;
          p.org_y[i] = r.org_y;
          p.org_z[i] = r.org_z;
          p.dir_x[i] = r.dir_x;
          p.dir_y[i] = r.dir_y;
          p.dir_z[i] = r.dir_z;
          p.tnear[i] = r.tnear;
          p.tfar[i] = r.tfar;
          p.time[i] = 0.0f;
          p.mask[i] = 0xFFFFFFFFu;
          p.id[i] = 0;
          p.flags[i] = 0;
        }
        rtcOccluded16(valid, impl_->scene, &ctx, &p);
        for (std::size_t i = 0; i < m; ++i) blocked[b + i] = p.tfar[i] < 0.0f;
      }
      break;
    }
  }
}

void RayCaster::occluded_to_local(const Vec3& target_local, std::span<const Vec3f> origins,
                                  std::span<std::uint8_t> blocked) const {
  prepare_thread();
  // Local coordinates: a point within the limit is within twice the limit of the centre.
  check_point(target_local + offset_, "a segment end");
  constexpr float kLocalMax = static_cast<float>(2 * kMaxCoordinate);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  constexpr std::size_t kBlock = 2048;
  thread_local std::vector<RTCRay> block(kBlock);
  RTCRay* rays = block.data();
  const std::size_t n = origins.size();
  for (std::size_t b = 0; b < n; b += kBlock) {
    const std::size_t m = std::min(kBlock, n - b);
    for (std::size_t i = 0; i < m; ++i) {
      RTCRay& r = rays[i];
      const Vec3f& o = origins[b + i];
      if (!(o.cwiseAbs().maxCoeff() <= kLocalMax)) {
        check_point(o.cast<double>() + offset_, "a segment end");
      }
      r.org_x = o.x(), r.org_y = o.y(), r.org_z = o.z();
      r.dir_x = static_cast<float>(target_local.x() - o.x());
      r.dir_y = static_cast<float>(target_local.y() - o.y());
      r.dir_z = static_cast<float>(target_local.z() - o.z());
      r.tnear = 0.0f, r.tfar = 1.0f, r.time = 0.0f;
      r.mask = 0xFFFFFFFFu, r.id = 0, r.flags = 0;
    }
    rtcOccluded1M(impl_->scene, &ctx, rays, static_cast<unsigned>(m), sizeof(RTCRay));
    for (std::size_t i = 0; i < m; ++i) blocked[b + i] = rays[i].tfar < 0.0f;
  }
}

namespace {

Hit to_hit(const RTCRayHit& rh, const std::vector<Vec3f>& normals) {
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.triangle = rh.hit.primID;
  h.distance = rh.ray.tfar;
  const Vec3f d(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  h.back_face = normals[h.triangle].dot(d) > 0.0f;
  return h;
}

void init_hit(RTCRayHit& rh) {
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace

Hit RayCaster::first_hit(const Ray& ray) const {
  prepare_thread();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fill_ray(rh.ray, ray, offset_);
  init_hit(rh);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return to_hit(rh, impl_->normals);
}

void RayCaster::first_hits(std::span<const Ray> rays, std::span<Hit> hits) const {
  prepare_thread();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  constexpr std::size_t kBlock = 128;
  RTCRayHit block[kBlock];
  for (std::size_t b = 0; b < rays.size(); b += kBlock) {
    const std::size_t m = std::min(kBlock, rays.size() - b);
    for (std::size_t i = 0; i < m; ++i) {
      fill_ray(block[i].ray, rays[b + i], offset_);
      init_hit(block[i]);
    }
    rtcIntersect1M(impl_->scene, &ctx, block, static_cast<unsigned>(m), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < m; ++i) hits[b + i] = to_hit(block[i], impl_->normals);
  }
}

namespace {

struct NearestQuery {
  const float* vertices;
  const std::uint32_t* indices;
  Vec3 point;  // recentred
  double best = kInf;
};

bool nearest_callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<NearestQuery*>(args->userPtr);
  const std::uint32_t* t = q->indices + 3 * static_cast<std::size_t>(args->primID);
  auto vertex = [&](std::uint32_t v) {
    const float* p = q->vertices + 3 * static_cast<std::size_t>(v);
    return Vec3(p[0], p[1], p[2]);
  };
  const Vec3 c = closest_point_on_triangle(q->point, vertex(t[0]), vertex(t[1]), vertex(t[2]));
  const double d = (c - q->point).norm();
  if (d < q->best) {
    q->best = d;
    if (d < args->query->radius) {
      args->query->radius = static_cast<float>(d);
      return true;
    }
  }
  return false;
}

}  // namespace

double RayCaster::distance_to_surface(const Vec3& p, double max_distance) const {
  prepare_thread();
  check_point(p, "a query point");
  NearestQuery q{impl_->vertices, impl_->indices, p - offset_};
  RTCPointQuery query;
  query.x = static_cast<float>(q.point.x());
  query.y = static_cast<float>(q.point.y());
  query.z = static_cast<float>(q.point.z());
  query.time = 0.0f;
  query.radius = std::isfinite(max_distance) ? static_cast<float>(max_distance)
                                             : std::numeric_limits<float>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(impl_->scene, &query, &ctx, nearest_callback, &q);
  return q.best <= max_distance ? q.best : kInf;
}

}  // namespace sightline

namespace sightline {

RayCaster::BareTime RayCaster::time_bare_occlusion(std::span<const Segment> segments,
                                                   OcclusionBatchMode mode,
                                                   std::span<std::uint8_t> blocked) const {
  const std::size_t n = segments.size();
  constexpr std::size_t kChunk = 4096;  // rays per parallel task
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<RTCRay> rays;
  std::vector<RTCRay16> packets;
  if (mode == OcclusionBatchMode::Packet16) {
    packets.resize((n + 15) / 16);
    for (std::size_t i = 0; i < packets.size() * 16; ++i) {
      RTCRay r;
      fill_segment_ray(r, segments[std::min(i, n - 1)].from, segments[std::min(i, n - 1)].to,
                       offset_);
      RTCRay16& p = packets[i / 16];
      const std::size_t l = i % 16;
      p.org_x[l] = r.org_x, p.org_y[l] = r.org_y, p.org_z[l] = r.org_z, p.tnear[l] = r.tnear;
      p.dir_x[l] = r.dir_x, p.dir_y[l] = r.dir_y, p.dir_z[l] = r.dir_z, p.time[l] = 0.0f;
      p.tfar[l] = r.tfar, p.mask[l] = r.mask, p.id[l] = 0, p.flags[l] = 0;
    }
  } else {
    rays.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      fill_segment_ray(rays[i], segments[i].from, segments[i].to, offset_);
  }
  RTCScene scene = impl_->scene;
  const double cpu_start = process_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  parallel_for(chunks, [&](std::size_t c) {
    prepare_thread();
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const std::size_t b = c * kChunk, e = std::min(n, b + kChunk);
    if (mode == OcclusionBatchMode::Single) {
      for (std::size_t i = b; i < e; ++i) rtcOccluded1(scene, &ctx, &rays[i]);
    } else if (mode == OcclusionBatchMode::Stream) {
      rtcOccluded1M(scene, &ctx, rays.data() + b, static_cast<unsigned>(e - b), sizeof(RTCRay));
    } else {
      alignas(64) int valid[16];
      for (std::size_t p = b / 16; p < (e + 15) / 16; ++p) {
        for (std::size_t l = 0; l < 16; ++l) valid[l] = p * 16 + l < n ? -1 : 0;
        rtcOccluded16(valid, scene, &ctx, &packets[p]);
      }
    }
  });
  const BareTime time{
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
      process_cpu_seconds() - cpu_start};
  for (std::size_t i = 0; i < n; ++i) {
    blocked[i] = mode == OcclusionBatchMode::Packet16 ? packets[i / 16].tfar[i % 16] < 0.0f
                                                      : rays[i].tfar < 0.0f;
  }
  return time;
}

}  // namespace sightline
