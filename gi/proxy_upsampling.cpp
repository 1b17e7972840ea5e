#include "gi/proxy_upsampling.h"

#include "gi/irradiance_basis.h"
#include "gi/proxy_closest_point.h"
#include "gi/proxy_triangle_bvh.h"

namespace pbgi::gi {
namespace {

constexpr float kSqrt2 = 1.41421356237309505f;

struct ProxyCorners {
  std::vector<vec3> corner;       // three per proxy triangle, at the render mesh's positions
  std::vector<vec3> face_normal;  // one per proxy triangle, not normalised
};

ProxyCorners proxy_corners(const std::vector<vec3>& proxy_positions, const ProxyMesh& proxy) {
  ProxyCorners out;
  const std::size_t triangles = proxy.indices.size() / 3;
  out.corner.resize(proxy.indices.size());
  out.face_normal.resize(triangles);
  for (std::size_t i = 0; i < proxy.indices.size(); ++i) out.corner[i] = proxy_positions[proxy.vertices[proxy.indices[i]]];
  for (std::size_t t = 0; t < triangles; ++t)
    out.face_normal[t] = glm::cross(out.corner[3 * t + 1] - out.corner[3 * t], out.corner[3 * t + 2] - out.corner[3 * t]);
  return out;
}

// Every render vertex's nearest facing triangle, failing that nearest of all; `nearest(v,
// facing_only)` searches for one vertex. Vertices whose search finds nothing keep triangle 0.
template <typename Search>
Upsampling search_each_vertex(std::size_t vertices, std::size_t triangles, ThreadPool& pool, const Search& nearest) {
  Upsampling up;
  up.triangle.assign(vertices, 0);
  up.barycentric.assign(vertices, vec3(1, 0, 0));
  if (triangles == 0) return up;
  pool.parallel_for(vertices, [&](std::size_t v, unsigned) {
    for (bool facing_only : {true, false}) {
      const NearestTriangle best = nearest(v, facing_only);
      if (!best.found()) continue;
      up.triangle[v] = best.triangle;
      up.barycentric[v] = best.barycentric;
      break;
    }
  });
  return up;
}

}  // namespace

Upsampling find_upsampling_brute(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                 const std::vector<vec3>& proxy_positions, const ProxyMesh& proxy, ThreadPool& pool) {
  const ProxyCorners c = proxy_corners(proxy_positions, proxy);
  const std::size_t triangles = c.face_normal.size();
  return search_each_vertex(positions.size(), triangles, pool, [&](std::size_t v, bool facing_only) {
    NearestTriangle best;
    for (std::uint32_t t = 0; t < triangles; ++t)
      if (!facing_only || glm::dot(c.face_normal[t], normals[v]) > 0) best.consider(positions[v], t, &c.corner[3 * t]);
    return best;
  });
}

Upsampling find_upsampling(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                           const std::vector<vec3>& proxy_positions, const ProxyMesh& proxy, ThreadPool& pool) {
  ProxyCorners c = proxy_corners(proxy_positions, proxy);
  const std::size_t triangles = c.face_normal.size();
  const ProxyTriangleBvh bvh(std::move(c.corner), std::move(c.face_normal));
  return search_each_vertex(positions.size(), triangles, pool, [&](std::size_t v, bool facing_only) {
    return bvh.nearest(positions[v], normals[v], facing_only);
  });
}

SampleIrradiance reoriented(const SampleIrradiance& ir, const Sample& from, const Sample& to) {
  SampleIrradiance out;
  for (int k = 0; k < 3; ++k) {
    const vec3& d_ts = kBasisDirections[k];
    const vec3 d = to.tangent * d_ts.x + to.bitangent * d_ts.y + to.normal * d_ts.z;
    const vec3 in_from(glm::dot(d, from.tangent), glm::dot(d, from.bitangent), glm::dot(d, from.normal));
    out.ir[k] = irradiance_along(ir.ir, in_from) * kSqrt2;
  }
  return out;
}

SampleIrradiance upsampled(const Upsampling& up, const ProxyMesh& proxy, std::size_t v, const Sample& render_vertex,
                           const Sample* corners, const SampleIrradiance* corner_irradiance) {
  const std::uint32_t t = up.triangle[v];
  const vec3 w = up.barycentric[v];
  SampleIrradiance out{};
  for (int c = 0; c < 3; ++c) {
    const std::uint32_t j = proxy.indices[3 * t + c];
    const SampleIrradiance r = reoriented(corner_irradiance[j], corners[j], render_vertex);
    for (int k = 0; k < 3; ++k) out.ir[k] += r.ir[k] * w[c];
  }
  return out;
}

}  // namespace pbgi::gi
