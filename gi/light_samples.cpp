#include "gi/light_samples.h"

#include <algorithm>
#include <cmath>

#include "core/detmath.h"
#include "scenes/tangent_frame.h"

namespace pbgi::gi {
namespace {

constexpr float kPi = 3.14159265358979323846f;

Sample disk(const vec3& position, const vec3& normal, float area, const vec3& exitance) {
  Sample s;
  s.position = position;
  s.normal = normal;
  s.tangent = scenes::tangent_from_normal(normal);
  s.bitangent = glm::cross(normal, s.tangent);
  s.area = area;
  s.reflectance = vec3(0.0f);
  s.shadow = 0.0f;
  s.emission = exitance;
  return s;
}

// Fibonacci sphere directions (Swinbank & Purser 2006): nearly uniform, deterministic.
vec3 sphere_direction(int i, int n) {
  const double golden_angle = 2.39996322972865332;  // pi (3 - sqrt 5)
  double z = 1.0 - (2.0 * i + 1.0) / n;
  double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  double phi = golden_angle * i;
  return vec3(static_cast<float>(r * detmath::cos(phi)), static_cast<float>(r * detmath::sin(phi)), static_cast<float>(z));
}

float bounding_radius(const scenes::Bounds& b) {
  if (b.empty) return 1.0f;
  vec3 half = (b.hi - b.lo) * 0.5f;
  return std::max(std::sqrt(glm::dot(half, half)), 1e-6f);
}

}  // namespace

float spot_attenuation(const scenes::Light& light, float cos_angle) {
  float cos_outer = static_cast<float>(detmath::cos(light.outer_cone));
  float cos_inner = static_cast<float>(detmath::cos(light.inner_cone));
  float scale = 1.0f / std::max(0.001f, cos_inner - cos_outer);
  float offset = -cos_outer * scale;
  float t = std::clamp(cos_angle * scale + offset, 0.0f, 1.0f);
  return t * t;
}

std::vector<Sample> light_samples(const scenes::Light& light, const scenes::Bounds& bounds) {
  std::vector<Sample> out;
  const float r = bounding_radius(bounds);
  const vec3 colour = light.colour * light.intensity;
  if (light.type == scenes::Light::Type::Directional) {
    // A square grid of disks covering a disk of radius R at distance D, facing along d.
    const vec3 centre = bounds.empty ? vec3(0.0f) : (bounds.lo + bounds.hi) * 0.5f;
    const float radius = 1.5f * r, distance = 4.0f * r;
    const vec3 exitance = colour * ((distance * distance + radius * radius) / (radius * radius));
    const vec3 d = light.direction;
    const vec3 t = scenes::tangent_from_normal(d), b = glm::cross(d, t);
    const vec3 origin = centre - d * distance;
    const int grid = 8;  // 8 x 8 cells, keep those inside the disk
    const float cell = 2.0f * radius / grid;
    std::vector<vec3> positions;
    for (int y = 0; y < grid; ++y)
      for (int x = 0; x < grid; ++x) {
        float u = (x + 0.5f) * cell - radius, v = (y + 0.5f) * cell - radius;
        if (u * u + v * v <= radius * radius) positions.push_back(origin + t * u + b * v);
      }
    // Share the disk's area among the cells kept, so the total area is exactly pi R^2.
    const float area = kPi * radius * radius / static_cast<float>(positions.size());
    for (const auto& p : positions) out.push_back(disk(p, d, area, exitance));
    return out;
  }
  const float rho = 0.01f * r;
  const float area = 4.0f * kPi * rho * rho / kSamplesPerLight;
  const vec3 exitance = colour / (rho * rho);
  float on_axis = 0.0f;  // the spot's intensity along its axis, per unit of exitance
  for (int i = 0; i < kSamplesPerLight; ++i) {
    vec3 n = sphere_direction(i, kSamplesPerLight);
    float attenuation = light.type == scenes::Light::Type::Spot ? spot_attenuation(light, glm::dot(n, light.direction)) : 1.0f;
    if (attenuation <= 0.0f) continue;
    out.push_back(disk(light.position + n * rho, n, area, exitance * attenuation));
    on_axis += attenuation * area * std::max(0.0f, glm::dot(n, light.direction)) / kPi;
  }
  // Each disk spreads its light over a cosine lobe, which blurs the cone; rescale so that the
  // intensity along the axis is the light's own (I = B rho^2 for the whole sphere, rho^2 = its
  // on-axis integral per unit exitance).
  if (light.type == scenes::Light::Type::Spot && on_axis > 0.0f)
    for (auto& sample : out) sample.emission *= (rho * rho) / on_axis;
  return out;
}

scenes::Light default_light() {
  scenes::Light light;
  light.type = scenes::Light::Type::Directional;
  light.name = "default light";
  light.intensity = kPi;
  // From above, over the left shoulder of a camera looking along -z (the default camera):
  // (-0.3, -0.8, -0.5) normalised, so floors and faces turned to the camera are both lit.
  light.direction = glm::normalize(vec3(-0.3f, -0.8f, -0.5f));
  return light;
}

bool scene_has_light(const scenes::Scene& scene) {
  if (!scene.lights.empty()) return true;
  for (const auto& p : scene.primitives) {
    const vec3& e = scene.materials[p.material].emission;
    if (e.x > 0 || e.y > 0 || e.z > 0) return true;
  }
  return false;
}

}  // namespace pbgi::gi
