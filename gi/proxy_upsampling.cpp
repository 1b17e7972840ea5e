#include "gi/proxy_upsampling.h"

#include <limits>

#include "gi/irradiance_basis.h"

namespace pbgi::gi {
namespace {

constexpr float kSqrt2 = 1.41421356237309505f;

// Ericson 2005, Real-Time Collision Detection 5.1.5: barycentrics of the point of triangle abc
// closest to p.
vec3 closest_barycentric(const vec3& p, const vec3& a, const vec3& b, const vec3& c) {
  const vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const float v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const float w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const float denom = 1 / (va + vb + vc);
  const float v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

}  // namespace

Upsampling find_upsampling(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                           const ProxyMesh& proxy, ThreadPool& pool) {
  const std::size_t triangles = proxy.indices.size() / 3;
  std::vector<vec3> corner(proxy.indices.size()), face_normal(triangles);
  for (std::size_t i = 0; i < proxy.indices.size(); ++i) corner[i] = positions[proxy.vertices[proxy.indices[i]]];
  for (std::size_t t = 0; t < triangles; ++t)
    face_normal[t] = glm::cross(corner[3 * t + 1] - corner[3 * t], corner[3 * t + 2] - corner[3 * t]);
  Upsampling up;
  up.triangle.assign(positions.size(), 0);
  up.barycentric.assign(positions.size(), vec3(1, 0, 0));
  if (triangles == 0) return up;
  pool.parallel_for(positions.size(), [&](std::size_t v, unsigned) {
    // Nearest facing triangle; failing that, nearest of all.
    for (bool facing_only : {true, false}) {
      float best = std::numeric_limits<float>::infinity();
      for (std::size_t t = 0; t < triangles; ++t) {
        if (facing_only && !(glm::dot(face_normal[t], normals[v]) > 0)) continue;
        const vec3 w = closest_barycentric(positions[v], corner[3 * t], corner[3 * t + 1], corner[3 * t + 2]);
        const vec3 q = corner[3 * t] * w.x + corner[3 * t + 1] * w.y + corner[3 * t + 2] * w.z;
        const float d2 = glm::dot(q - positions[v], q - positions[v]);
        if (d2 < best) {
          best = d2;
          up.triangle[v] = static_cast<std::uint32_t>(t);
          up.barycentric[v] = w;
        }
      }
      if (best < std::numeric_limits<float>::infinity()) break;
    }
  });
  return up;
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
