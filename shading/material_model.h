// glTF metallic-roughness mapped onto the talk's shading model (slides 23-25, 35).
//
//   diffuse colour   = base_colour * (1 - metallic)            (also the PBGI reflectance)
//   specular colour  = mix(0.04, base_colour, metallic)         (glTF's dielectric F0 is 0.04)
//   smoothness       = 2 / alpha^2 - 2, alpha = roughness^2     (the Phong exponent whose lobe
//                       matches a Beckmann/GGX lobe of that roughness; Walter et al. 2007, eq. 33)
// A lobe wider than smoothness 1 is the diffuse term's job, so below 1 the specular colour is 0
// (the default scene's roughness-1 walls are purely Lambertian, as in the reference scene).
// The exponent is capped at 10^4 (a mirror-like lobe).
#pragma once

#include <algorithm>

#include "scenes/scene.h"
#include "shading/shader.h"

namespace pbgi::shading {

// `base_colour` is the material's base colour at the point (factor x texture x vertex colour).
inline ShadingMaterial shading_material(const scenes::Material& m, const vec3& base_colour) {
  ShadingMaterial out;
  out.diffuse = base_colour * (1.0f - m.metallic);
  out.specular = vec3(0.04f) * (1.0f - m.metallic) + base_colour * m.metallic;
  float alpha = m.roughness * m.roughness;
  float alpha2 = alpha * alpha;
  out.smoothness = alpha2 > 0 ? std::min(2.0f / alpha2 - 2.0f, 1.0e4f) : 1.0e4f;
  if (out.smoothness < 1.0f) {
    out.smoothness = 1.0f;
    out.specular = vec3(0.0f);
  }
  return out;
}

inline ShadingMaterial shading_material(const scenes::Material& m) { return shading_material(m, m.base_colour); }

}  // namespace pbgi::shading
