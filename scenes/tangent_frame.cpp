#include "scenes/tangent_frame.h"

#include <algorithm>
#include <cmath>

namespace pbgi::scenes {

vec3 tangent_from_normal(const vec3& n) {
  float sign = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (sign + n.z);
  float b = n.x * n.y * a;
  return vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
}

vec3 orthonormal_tangent(const vec3& n, const vec3& t) {
  vec3 projected = t - n * glm::dot(n, t);
  float len2 = glm::dot(projected, projected);
  if (!(len2 > 1e-12f * std::max(glm::dot(t, t), 1e-30f))) return tangent_from_normal(n);
  return projected / std::sqrt(len2);
}

std::vector<vec4> tangents_from_normals(const std::vector<vec3>& normals) {
  std::vector<vec4> out(normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i) out[i] = vec4(tangent_from_normal(normals[i]), 1.0f);
  return out;
}

}  // namespace pbgi::scenes
