// A posed scenes::Scene as an Embree 3 ray-tracing scene: closest hits and shadow rays, with the
// rules the PBGI renderer applies to single-sided and alpha-masked surfaces.
//
// Conventions
//  - One Embree triangle geometry per scenes::Primitive, geometry id = primitive index; a Hit
//    names the primitive and its triangle (indices / 3).
//  - Hit::t and Hit::b are computed here, in double precision from the scene's own float
//    positions (Moller & Trumbore 1997), for the triangle Embree found: Embree's own t, u, v come
//    from kernels it picks at run time for the CPU (SSE, AVX, AVX2 with fused multiply-add) and
//    round differently on each, so they are used only to find the triangle (and for the alpha
//    test, below). b are barycentrics of the triangle's vertices 0, 1, 2 as the index buffer
//    gives them, each in [0, 1], summing to 1.
//  - Sides. A triangle's front is the side its vertices are counter-clockwise from (glTF), its
//    geometric normal cross(p1 - p0, p2 - p0). For a material that is not double-sided:
//      camera rays (RayKind::camera) pass through its back, as the rasterizer culls back faces
//      (raster/rasterizer.h): the camera sees exactly the triangles the PBGI image shows;
//      every other ray stops at its back, which neither reflects nor emits: an opaque sheet with
//      a black back, as the PBGI solve treats it (a single-sided sample casts its shadow
//      backwards and reflects and emits only forwards, gi/solver.h, gi/sample_placement.cpp).
//  - Alpha mask (glTF alphaMode MASK; BLEND is MASK with cutoff 0.5, as the renderer draws it):
//    every ray passes through a point where base alpha x texture alpha x vertex alpha < cutoff,
//    tested at Embree's u, v (an Embree intersection filter). On a texel boundary that test can
//    differ between Embree's kernels.
//  - Determinism: on one machine a ray's result is a pure function of the ray (Embree's BVH is
//    built on one thread, the same every run); across CPUs the choice of triangle can differ
//    where a ray meets two triangles at the same distance (a shared edge, coincident surfaces)
//    or grazes an edge, and the alpha test on a texel boundary (docs/reference.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "core/math.h"
#include "scenes/scene.h"

namespace pbgi::reference {

inline constexpr float kOffset = 0x1.0p-17f;  // RayScene::offset

struct Ray {
  vec3 origin{0.0f};
  vec3 direction{0.0f, 0.0f, -1.0f};  // need not be unit: t is in units of its length
  float t_near = 0.0f;
  float t_far = 3.0e38f;
};

enum class RayKind {
  camera,     // passes through the backs of single-sided triangles
  secondary,  // stops at every surface (but masked texels)
};

struct Hit {
  std::uint32_t primitive = 0;  // index into Scene::primitives
  std::uint32_t triangle = 0;   // triangle of that primitive
  double t = 0;                 // distance along the ray, in units of |direction|
  float b[3] = {1.0f, 0.0f, 0.0f};
};

class RayScene {
 public:
  // Builds the BVH (one Embree thread). The scene must outlive this object. Throws
  // std::runtime_error with Embree's message if Embree fails.
  explicit RayScene(const scenes::Scene& scene);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // The closest hit in (t_near, t_far), or none. Thread-safe.
  std::optional<Hit> intersect(const Ray& ray, RayKind kind) const;
  // Whether any surface (secondary rules) lies in (t_near, t_far). Thread-safe.
  bool occluded(const Ray& ray) const;

  const scenes::Scene& scene() const { return scene_; }
  // p moved off its surface along the unit normal n (to the side a ray leaves by), far enough
  // that a ray from it does not meet that surface again: kOffset x (largest |coordinate| of p +
  // the scene's bounding radius). A point exactly on an edge where two surfaces meet at an angle
  // stays in the other surface's plane, and rays leaving through that plane can miss it.
  vec3 offset(const vec3& p, const vec3& n) const;
  // The most uv sets any primitive has, at most 4: the count the shader interpolates
  // (shading/vertex_stream.h), primitives lacking a set reading zeros.
  std::size_t uv_sets() const { return uv_sets_; }

  struct Impl;

 private:
  const scenes::Scene& scene_;
  std::size_t uv_sets_ = 0;
  float radius_ = 1.0f;  // of the scene's bounds
  std::unique_ptr<Impl> impl_;
};

// The triangle's unnormalised geometric normal cross(p1 - p0, p2 - p0): its front side.
vec3 geometric_normal(const scenes::Primitive& prim, std::uint32_t triangle);

}  // namespace pbgi::reference
