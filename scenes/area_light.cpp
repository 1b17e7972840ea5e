#include "scenes/area_light.h"

#include <cmath>

namespace pbgi::scenes {

void add_area_light(Scene& scene, const Camera& camera) {
  const Bounds bounds = scene.light_bounds();
  if (bounds.empty) return;
  constexpr float kPi = 3.14159265358979323846f;
  const vec3 centre = (bounds.lo + bounds.hi) * 0.5f;
  const float radius = 0.5f * glm::length(bounds.hi - bounds.lo);
  // Where it goes: above the camera, over its left shoulder, facing the centre.
  const vec3 eye(camera.camera_to_world[3]);
  const vec3 up = glm::normalize(vec3(camera.camera_to_world[1]));
  const vec3 right = glm::normalize(vec3(camera.camera_to_world[0]));
  const vec3 to_eye = glm::length(eye - centre) > 0 ? glm::normalize(eye - centre) : vec3(0, 0, 1);
  const vec3 w = glm::normalize(to_eye + 0.8f * up - 0.3f * right);
  const float distance = 2.5f * radius, side = 1.2f * radius;
  const vec3 light_centre = centre + w * distance;
  // The square's frame: normal -w, edges along u and v.
  const vec3 u = glm::normalize(glm::cross(up, w)), v = glm::cross(w, u);
  const vec3 a = u * (0.5f * side), b = v * (0.5f * side);
  Primitive light;
  light.name = "pbgi area light";
  light.positions = {light_centre - a - b, light_centre - a + b, light_centre + a + b, light_centre + a - b};
  light.normals.assign(4, -w);
  light.tangents.assign(4, vec4(u, 1.0f));
  light.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise seen from -w's side
  // Radiance for an irradiance of about pi at the centre.
  const float r2 = side * side / kPi;
  const float radiance = (distance * distance + r2) / r2;
  light.material = static_cast<std::uint32_t>(scene.materials.size());
  scene.materials.push_back(plain_material("pbgi area light", vec3(0.0f), 0.0f, 1.0f, vec3(radiance)));
  scene.primitives.push_back(std::move(light));
}

}  // namespace pbgi::scenes
