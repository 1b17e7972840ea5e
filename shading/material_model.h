// A material as the shader's: scenes/material_model.h's lobe model (glTF metallic-roughness, or
// OBJ's Phong lobe).
#pragma once

#include "scenes/material_model.h"
#include "scenes/scene.h"
#include "shading/shader.h"

namespace pbgi::shading {

// The values at a point: base colour (factor x texture x vertex colour), metallic and roughness
// (factors x the metallic-roughness texture's B and G).
inline ShadingMaterial shading_material(const vec3& base_colour, float metallic, float roughness,
                                       const std::optional<scenes::PhongLobe>& phong = std::nullopt) {
  scenes::LobeModel lobe = scenes::lobe_model(base_colour, metallic, roughness, phong);
  ShadingMaterial out;
  out.diffuse = lobe.diffuse;
  out.specular = lobe.specular;
  out.smoothness = lobe.smoothness;
  return out;
}

inline ShadingMaterial shading_material(const scenes::Material& m) {
  return shading_material(m.base_colour, m.metallic, m.roughness, m.phong);
}

}  // namespace pbgi::shading
