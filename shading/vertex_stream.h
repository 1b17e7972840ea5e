// What the pixel shader reads of a sampled scene, without copying its vertices: the rasterizer
// draws primitive p as draw p over the primitive's own index array, so a fragment's global
// triangle id names a primitive and a triangle of it, and the attributes are the primitive's own
// arrays (vertex v of primitive p is sample first_sample[p] + v).
//
// Conventions
//  - Only the clip positions are a per-vertex copy (the rasterizer projects and clips them),
//    indexed by sample: draw p's are clip[first_sample[p] ...].
//  - interpolate() is a[v0] b0 + a[v1] b1 + a[v2] b2 in that order; an attribute a primitive
//    lacks (a uv set, COLOR_0) takes the same arithmetic on a constant (zero, white), so the bits
//    are those of a stream padded with the constant.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"

namespace pbgi::shading {

inline constexpr std::size_t kMaxUvSets = 4;

struct VertexStream {
  const gi::SampledScene* sampled = nullptr;
  std::span<const gi::SampleIrradiance> irradiance;  // per sample, as solved
  std::span<const vec3> subsurface;  // per sample, the dipole exitance M_o (W/m^2), or empty if nothing reads it
  std::vector<std::uint32_t> first_triangle;  // per primitive its first global triangle id, then the total
  std::vector<vec4> clip;                     // per drawn sample
  std::size_t uv_sets = 0;                    // the most any primitive has (at most kMaxUvSets)
};

VertexStream build_stream(const gi::SampledScene& sampled, std::span<const gi::SampleIrradiance> irradiance,
                          std::span<const vec3> subsurface, const mat4& world_to_clip);

// One triangle of the stream: its primitive and vertices, and their samples on the side shown.
struct StreamTriangle {
  const scenes::Primitive* prim;
  const std::uint32_t* v;   // its three vertex indices in the primitive
  std::uint32_t sample[3];  // their samples: the back's for the back of a double-sided surface
};

// Finds global triangle ids' primitives, starting from the last one found (a tile's pixels mostly
// share one). One per thread.
class TriangleFinder {
 public:
  explicit TriangleFinder(const VertexStream& stream) : stream_(stream) {}
  StreamTriangle operator()(std::uint32_t triangle, bool front_facing);

 private:
  const VertexStream& stream_;
  std::size_t p_ = 0;
};

template <class T>
T interpolate(const std::vector<T>& a, const std::uint32_t* v, const float b[3], const T& absent) {
  if (a.empty()) return absent * b[0] + absent * b[1] + absent * b[2];
  return a[v[0]] * b[0] + a[v[1]] * b[1] + a[v[2]] * b[2];
}

// Every uv set the stream has, at barycentrics b (zero for the sets the primitive lacks).
void uvs_at(const StreamTriangle& t, const float b[3], std::size_t sets, vec2 (&uvs)[kMaxUvSets]);

}  // namespace pbgi::shading
