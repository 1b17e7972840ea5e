#include "reference/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "reference/surface.h"

namespace pbgi::reference {

vec3 geometric_normal(const scenes::Primitive& prim, std::uint32_t triangle) {
  const std::uint32_t* v = &prim.indices[3 * static_cast<std::size_t>(triangle)];
  const vec3 p0 = prim.positions[v[0]];
  return glm::cross(prim.positions[v[1]] - p0, prim.positions[v[2]] - p0);
}

namespace {

// Embree's context extended with what the filters need (Embree passes the pointer through).
struct RayContext {
  RTCIntersectContext embree;
  const RayScene* scene;
};

const RayScene& scene_of(const RTCFilterFunctionNArguments* args) {
  return *reinterpret_cast<const RayContext*>(args->context)->scene;
}

// Embree's barycentrics u, v (of vertices 1 and 2) as b.
void embree_barycentrics(const RTCFilterFunctionNArguments* args, unsigned i, float b[3]) {
  b[1] = RTCHitN_u(args->hit, args->N, i);
  b[2] = RTCHitN_v(args->hit, args->N, i);
  b[0] = 1.0f - b[1] - b[2];
}

// Geometry filter of alpha-masked primitives, for every ray: masked texels are not hits.
void alpha_filter(const RTCFilterFunctionNArguments* args) {
  const RayScene& scene = scene_of(args);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    float b[3];
    embree_barycentrics(args, i, b);
    if (!alpha_passes(scene, RTCHitN_geomID(args->hit, args->N, i), RTCHitN_primID(args->hit, args->N, i), b))
      args->valid[i] = 0;
  }
}

// Context filter of camera rays: the backs of single-sided triangles are not hits (culled).
void camera_filter(const RTCFilterFunctionNArguments* args) {
  const scenes::Scene& scene = scene_of(args).scene();
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const scenes::Primitive& prim = scene.primitives[RTCHitN_geomID(args->hit, args->N, i)];
    if (scene.materials[prim.material].double_sided) continue;
    const vec3 n = geometric_normal(prim, RTCHitN_primID(args->hit, args->N, i));
    const vec3 d(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                 RTCRayN_dir_z(args->ray, args->N, i));
    if (!(glm::dot(d, n) < 0.0f)) args->valid[i] = 0;
  }
}

void check(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(error) + ")");
}

RTCRay embree_ray(const Ray& ray) {
  RTCRay r{};
  r.org_x = ray.origin.x, r.org_y = ray.origin.y, r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x, r.dir_y = ray.direction.y, r.dir_z = ray.direction.z;
  r.tnear = ray.t_near;
  r.tfar = ray.t_far;
  r.mask = 0xffffffffu;
  r.flags = 0;
  r.time = 0.0f;
  return r;
}

// Moller & Trumbore 1997 in double: the distance and barycentrics of the ray's crossing of the
// triangle's plane, clamped onto the triangle (Embree found the hit; rounding may put the
// double-precision crossing a hair outside an edge).
void exact_hit(const scenes::Primitive& prim, const Ray& ray, Hit& hit) {
  const std::uint32_t* v = &prim.indices[3 * static_cast<std::size_t>(hit.triangle)];
  const dvec3 p0(prim.positions[v[0]]), e1 = dvec3(prim.positions[v[1]]) - p0, e2 = dvec3(prim.positions[v[2]]) - p0;
  const dvec3 o(ray.origin), d(ray.direction);
  const dvec3 pv = glm::cross(d, e2);
  const double det = glm::dot(e1, pv);
  double b1 = 0, b2 = 0, t = 0;
  if (det != 0.0) {
    const dvec3 tv = o - p0;
    const dvec3 qv = glm::cross(tv, e1);
    b1 = glm::dot(tv, pv) / det;
    b2 = glm::dot(d, qv) / det;
    t = glm::dot(e2, qv) / det;
  }
  b1 = std::clamp(b1, 0.0, 1.0);
  b2 = std::clamp(b2, 0.0, 1.0);
  if (b1 + b2 > 1.0) {
    const double s = b1 + b2;
    b1 /= s;
    b2 /= s;
  }
  hit.t = t;
  hit.b[1] = static_cast<float>(b1);
  hit.b[2] = static_cast<float>(b2);
  hit.b[0] = static_cast<float>(1.0 - b1 - b2);
}

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(const scenes::Scene& scene) : scene_(scene), impl_(std::make_unique<Impl>()) {
  const scenes::Bounds bounds = scene.bounds();
  if (!bounds.empty) {
    const vec3 half = (bounds.hi - bounds.lo) * 0.5f;
    radius_ = std::sqrt(glm::dot(half, half));
  }
  for (const auto& prim : scene.primitives) uv_sets_ = std::max(uv_sets_, std::min<std::size_t>(prim.uvs.size(), 4));
  // One builder thread: the same BVH every run, whatever the machine's thread count.
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t p = 0; p < scene.primitives.size(); ++p) {
    const scenes::Primitive& prim = scene.primitives[p];
    RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), prim.positions.size()));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), prim.indices.size() / 3));
    check(impl_->device, "allocating a geometry buffer");
    for (std::size_t i = 0; i < prim.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) vertices[3 * i + c] = prim.positions[i][c];
    std::copy(prim.indices.begin(), prim.indices.begin() + static_cast<std::ptrdiff_t>(prim.indices.size() / 3 * 3), indices);
    if (scene.materials[prim.material].alpha_mode != scenes::Material::AlphaMode::Opaque) {
      rtcSetGeometryIntersectFilterFunction(geometry, alpha_filter);
      rtcSetGeometryOccludedFilterFunction(geometry, alpha_filter);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(impl_->scene, geometry, static_cast<unsigned>(p));
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(impl_->scene);
  check(impl_->device, "building the scene");
}

RayScene::~RayScene() = default;

vec3 RayScene::offset(const vec3& p, const vec3& n) const {
  const float scale = std::max(std::fabs(p.x), std::max(std::fabs(p.y), std::fabs(p.z))) + radius_;
  return p + n * (kOffset * scale);
}

std::optional<Hit> RayScene::intersect(const Ray& ray, RayKind kind) const {
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  context.scene = this;
  if (kind == RayKind::camera) context.embree.filter = camera_filter;
  RTCRayHit rayhit{};
  rayhit.ray = embree_ray(ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context.embree, &rayhit);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit hit;
  hit.primitive = rayhit.hit.geomID;
  hit.triangle = rayhit.hit.primID;
  exact_hit(scene_.primitives[hit.primitive], ray, hit);
  return hit;
}

bool RayScene::occluded(const Ray& ray) const {
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  context.scene = this;
  RTCRay r = embree_ray(ray);
  rtcOccluded1(impl_->scene, &context.embree, &r);
  return r.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

}  // namespace pbgi::reference
