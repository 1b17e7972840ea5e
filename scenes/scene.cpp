#include "scenes/scene.h"

#include <algorithm>

#include "core/detmath.h"

namespace pbgi::scenes {

void Bounds::extend(const vec3& p) {
  if (empty) {
    lo = hi = p;
    empty = false;
    return;
  }
  lo = glm::min(lo, p);
  hi = glm::max(hi, p);
}

Bounds Scene::bounds() const {
  Bounds b;
  for (const auto& primitive : primitives)
    for (const auto& p : primitive.positions) b.extend(p);
  return b;
}

std::size_t Scene::triangle_count() const {
  std::size_t n = 0;
  for (const auto& primitive : primitives) n += primitive.indices.size() / 3;
  return n;
}

Camera framing_camera(const Bounds& bounds, float aspect) {
  Camera camera;
  camera.name = "default framing camera";
  vec3 centre = bounds.empty ? vec3(0) : (bounds.lo + bounds.hi) * 0.5f;
  vec3 half = bounds.empty ? vec3(1) : (bounds.hi - bounds.lo) * 0.5f;
  // Back off along +z until the front face of the box fits the field of view, with 5 % margin.
  float tan_half = static_cast<float>(detmath::tan(camera.yfov * 0.5));
  float fit = std::max(half.y, half.x / std::max(aspect, 1e-6f)) * 1.05f;
  float distance = half.z + std::max(fit / tan_half, 1e-3f);
  camera.znear = std::max(distance * 1e-3f, 1e-6f);
  camera.camera_to_world = mat4(1.0f);
  camera.camera_to_world[3] = vec4(centre.x, centre.y, centre.z + distance, 1.0f);
  return camera;
}

}  // namespace pbgi::scenes
