// The closest point of a triangle to a point, as the up-sampling search compares candidates
// (gi/proxy_upsampling.h). Shared by the brute-force search (the test oracle) and the BVH search
// (gi/proxy_triangle_bvh.h), so that both compute the same bits for the same triangle.
#pragma once

#include <cstdint>
#include <limits>

#include "core/math.h"

namespace pbgi::gi {

// Ericson 2005, Real-Time Collision Detection 5.1.5: barycentrics of the point of triangle abc
// closest to p. A degenerate triangle can give non-finite weights; its distance is then NaN and
// it never wins (see NearestTriangle::consider).
inline vec3 closest_barycentric(const vec3& p, const vec3& a, const vec3& b, const vec3& c) {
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

// The best candidate so far: smallest squared distance, ties to the lowest triangle index. The
// result is the minimum of (distance, index) over the candidates, whatever order they come in.
struct NearestTriangle {
  float d2 = std::numeric_limits<float>::infinity();
  std::uint32_t triangle = std::numeric_limits<std::uint32_t>::max();
  vec3 barycentric{1, 0, 0};

  bool found() const { return d2 < std::numeric_limits<float>::infinity(); }

  // corner points at triangle t's three corners.
  void consider(const vec3& p, std::uint32_t t, const vec3* corner) {
    const vec3 w = closest_barycentric(p, corner[0], corner[1], corner[2]);
    const vec3 q = corner[0] * w.x + corner[1] * w.y + corner[2] * w.z;
    const float dist2 = glm::dot(q - p, q - p);
    if (!(dist2 < std::numeric_limits<float>::infinity())) return;  // NaN or overflow: never the nearest
    if (dist2 < d2 || (dist2 == d2 && t < triangle)) {
      d2 = dist2;
      triangle = t;
      barycentric = w;
    }
  }
};

}  // namespace pbgi::gi
