#include "reference/punctual_lights.h"

#include <cmath>
#include <limits>

#include "gi/light_samples.h"

namespace pbgi::reference {

PunctualIncidence punctual_incidence(const scenes::Light& light, const vec3& point) {
  PunctualIncidence in;
  const vec3 power = light.colour * light.intensity;
  if (light.type == scenes::Light::Type::Directional) {
    in.to_light = -light.direction;
    in.distance = std::numeric_limits<float>::infinity();
    in.irradiance = power;
    return in;
  }
  const vec3 v = light.position - point;
  const float d2 = glm::dot(v, v);
  if (!(d2 > 0.0f)) return in;  // at the light itself: no defined direction, no light
  in.distance = std::sqrt(d2);
  in.to_light = v / in.distance;
  in.irradiance = power / d2;
  if (light.type == scenes::Light::Type::Spot) in.irradiance *= gi::spot_attenuation(light, glm::dot(-in.to_light, light.direction));
  return in;
}

}  // namespace pbgi::reference
