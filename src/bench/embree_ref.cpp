#include "bench/embree_ref.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/error.h"

namespace ot::bench {
namespace {

using Clock = std::chrono::steady_clock;

RTCDevice dev(void* p) { return static_cast<RTCDevice>(p); }
RTCScene scn(void* p) { return static_cast<RTCScene>(p); }

bool count_bytes(void* user, ssize_t bytes, bool) {
  static_cast<std::atomic<std::int64_t>*>(user)->fetch_add(bytes);
  return true;
}

void check(RTCDevice device, const char* what) {
  RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE) throw Error(fmt::format("Embree: {} failed (error {})", what, static_cast<int>(e)));
}

}  // namespace

std::string EmbreeReference::version() { return RTC_VERSION_STRING; }

EmbreeReference::EmbreeReference(const GpuScene& scene, int threads) : threads_(std::max(1, threads)) {
  const std::string config = fmt::format("threads={}", threads_);
  RTCDevice device = rtcNewDevice(config.c_str());
  if (!device) throw Error("Embree: cannot create a device");
  device_ = device;
  rtcSetDeviceMemoryMonitorFunction(device, count_bytes, &allocated_);
  const auto start = Clock::now();
  RTCScene s = rtcNewScene(device);
  scene_ = s;

  // Geometry 0: the triangles, unshared vertices, in octrace's order (so primID is
  // octrace's primitive index); degenerate ones become points Embree never hits.
  const std::size_t n = scene.triangles.size();
  if (n > 0) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* idx = static_cast<std::uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), n));
    check(device, "allocating triangle buffers");
    for (std::size_t i = 0; i < n; ++i) {
      const gpu::Triangle& t = scene.triangles[i];
      vec3 p[3] = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
      if (!scene.valid_prim(static_cast<std::uint32_t>(i))) p[0] = p[1] = p[2] = vec3(0.0f);
      for (int k = 0; k < 3; ++k) {
        v[9 * i + 3 * k + 0] = p[k].x;
        v[9 * i + 3 * k + 1] = p[k].y;
        v[9 * i + 3 * k + 2] = p[k].z;
        idx[3 * i + k] = static_cast<std::uint32_t>(3 * i + k);
      }
    }
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(s, g, 0);
    rtcReleaseGeometry(g);
  }
  // Geometry 1: spheres.
  sphere_base_ = static_cast<std::uint32_t>(n);
  if (!scene.spheres.empty()) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                          4 * sizeof(float), scene.spheres.size()));
    check(device, "allocating sphere buffers");
    for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
      v[4 * i + 0] = scene.spheres[i].center.x;
      v[4 * i + 1] = scene.spheres[i].center.y;
      v[4 * i + 2] = scene.spheres[i].center.z;
      v[4 * i + 3] = scene.spheres[i].radius;
    }
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(s, g, 1);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(s);
  check(device, "building the scene");
  build_seconds_ = std::chrono::duration<double>(Clock::now() - start).count();
  bytes_ = allocated_.load();
}

EmbreeReference::~EmbreeReference() {
  if (scene_) rtcReleaseScene(scn(scene_));
  if (device_) rtcReleaseDevice(dev(device_));
}

EmbreeCast EmbreeReference::cast(const std::vector<gpu::RayQuery>& rays, int repeats) const {
  EmbreeCast out;
  out.prims.assign(rays.size(), OT_NO_PRIM);
  RTCScene s = scn(scene_);
  const std::uint32_t sphere_base = sphere_base_;
  constexpr std::size_t kBlock = 4096;
  const auto start = Clock::now();
  for (int r = 0; r < std::max(1, repeats); ++r) {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (std::size_t b = next.fetch_add(kBlock); b < rays.size(); b = next.fetch_add(kBlock)) {
        const std::size_t end = std::min(rays.size(), b + kBlock);
        for (std::size_t i = b; i < end; ++i) {
          const gpu::RayQuery& q = rays[i];
          RTCRayHit rh{};
          rh.ray.org_x = q.origin.x;
          rh.ray.org_y = q.origin.y;
          rh.ray.org_z = q.origin.z;
          rh.ray.dir_x = q.dir.x;
          rh.ray.dir_y = q.dir.y;
          rh.ray.dir_z = q.dir.z;
          rh.ray.tnear = q.tmin;
          rh.ray.tfar = q.tmax;
          rh.ray.mask = 0xFFFFFFFFu;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(s, &context, &rh);
          std::uint32_t prim = OT_NO_PRIM;
          if (rh.hit.geomID == 0) prim = rh.hit.primID;
          if (rh.hit.geomID == 1) prim = sphere_base + rh.hit.primID;
          out.prims[i] = prim;
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads_; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count() / std::max(1, repeats);
  check(dev(device_), "tracing");
  for (std::uint32_t p : out.prims) out.rays_hit += p != OT_NO_PRIM;
  return out;
}

}  // namespace ot::bench
