#include "render/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace charmix {
namespace {

// Rays go to Embree in chunks that fit comfortably on the stack.
constexpr int kChunk = 256;

void throwOnError(RTCDevice device, const char* what) {
  RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree: ") + what + " failed (error " +
                             std::to_string(int(e)) + ")");
}

void fillRay(const Ray& r, RTCRay& out) {
  out.org_x = r.org[0];
  out.org_y = r.org[1];
  out.org_z = r.org[2];
  out.dir_x = r.dir[0];
  out.dir_y = r.dir[1];
  out.dir_z = r.dir[2];
  out.tnear = r.tnear;
  out.tfar = r.tfar;
  out.time = 0;
  out.mask = 0xFFFFFFFFu;
  out.id = 0;
  out.flags = 0;
}

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

RayScene::RayScene(const RenderMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  // Characters are rendered once per frame: a high-quality build pays back in traversal.
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // New (Embree-owned) buffers come with the padding Embree's SSE loads need.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                        mesh.positions.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
      mesh.triangles.size()));
  throwOnError(impl_->device, "allocating geometry buffers");
  std::memcpy(v, mesh.positions.data(), mesh.positions.size() * 3 * sizeof(float));
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[i * 3 + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  throwOnError(impl_->device, "building the BVH");
}

RayScene::~RayScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

void RayScene::intersect(const Ray* rays, Hit* hits, int count, bool coherent) const {
  RTCRayHit batch[kChunk];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  for (int start = 0; start < count; start += kChunk) {
    int n = std::min(kChunk, count - start);
    for (int i = 0; i < n; ++i) {
      fillRay(rays[start + i], batch[i].ray);
      batch[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
      batch[i].hit.primID = RTC_INVALID_GEOMETRY_ID;
      batch[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(impl_->scene, &ctx, batch, n, sizeof(RTCRayHit));
    for (int i = 0; i < n; ++i) {
      Hit& h = hits[start + i];
      if (batch[i].hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        h = Hit{};
        continue;
      }
      h.t = batch[i].ray.tfar;
      h.u = batch[i].hit.u;
      h.v = batch[i].hit.v;
      h.prim = static_cast<int>(batch[i].hit.primID);
    }
  }
}

void RayScene::occluded(const Ray* rays, bool* blocked, int count) const {
  RTCRay batch[kChunk];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  for (int start = 0; start < count; start += kChunk) {
    int n = std::min(kChunk, count - start);
    for (int i = 0; i < n; ++i) fillRay(rays[start + i], batch[i]);
    rtcOccluded1M(impl_->scene, &ctx, batch, n, sizeof(RTCRay));
    // Embree marks an occluded ray by setting tfar to -infinity.
    for (int i = 0; i < n; ++i) blocked[start + i] = batch[i].tfar < 0;
  }
}

}  // namespace charmix
