// glTF metallic-roughness mapped onto the talk's shading model (slides 23-25, 35). Shared by the
// shader (shading/material_model.h) and the PBGI samples' reflectance (gi/sample_placement.cpp),
// so what a surface reflects in the solve is what it shows.
//
//   specular colour  = mix(0.04, base_colour, metallic)         (glTF's dielectric F0 is 0.04)
//   smoothness       = 2 / alpha^2 - 2, alpha = roughness^2     (the Phong exponent whose lobe
//                       matches a Beckmann/GGX lobe of that roughness; Walter et al. 2007, eq. 33)
//   diffuse colour   = base_colour * (1 - metallic)
// A lobe wider than smoothness 1 (roughness above about 0.84) is the diffuse term's job: there
// the specular colour moves into the diffuse colour and the specular term is 0. So the default
// scene's roughness-1 walls are purely Lambertian, and a fully rough metal (the glTF default
// material) reflects its colour diffusely instead of rendering black.
// The exponent is capped at 10^4 (a mirror-like lobe).
//
// OBJ's MTL materials (scenes/mtl_material.h) give the lobe in the talk's own terms instead
// (Material::phong): diffuse colour = base_colour (Kd), specular colour = Ks, smoothness = Ns,
// with the same cap, and below smoothness 1 the specular colour added to the diffuse one.
#pragma once

#include <algorithm>
#include <optional>

#include "core/math.h"

namespace pbgi::scenes {

struct LobeModel {
  vec3 diffuse;
  vec3 specular;
  float smoothness;
};

inline LobeModel lobe_model(const vec3& base_colour, float metallic, float roughness) {
  LobeModel out;
  out.diffuse = base_colour * (1.0f - metallic);
  out.specular = vec3(0.04f) * (1.0f - metallic) + base_colour * metallic;
  float alpha = roughness * roughness;
  float alpha2 = alpha * alpha;
  out.smoothness = alpha2 > 0 ? std::min(2.0f / alpha2 - 2.0f, 1.0e4f) : 1.0e4f;
  if (out.smoothness < 1.0f) {
    out.smoothness = 1.0f;
    out.diffuse += metallic > 0.0f ? out.specular : vec3(0.0f);
    out.specular = vec3(0.0f);
  }
  return out;
}

struct PhongLobe {
  vec3 specular{0.0f};
  float smoothness = 1.0f;  // the Phong exponent
};

inline LobeModel lobe_model(const vec3& base_colour, const PhongLobe& phong) {
  LobeModel out{base_colour, phong.specular, std::min(phong.smoothness, 1.0e4f)};
  if (out.smoothness < 1.0f) {
    out.smoothness = 1.0f;
    out.diffuse += out.specular;
    out.specular = vec3(0.0f);
  }
  return out;
}

// A material's lobe: its Phong lobe when it has one, else its metallic-roughness one.
inline LobeModel lobe_model(const vec3& base_colour, float metallic, float roughness, const std::optional<PhongLobe>& phong) {
  return phong ? lobe_model(base_colour, *phong) : lobe_model(base_colour, metallic, roughness);
}

}  // namespace pbgi::scenes
