// glTF metallic-roughness as the shader's material: scenes/material_model.h's lobe model.
#pragma once

#include "scenes/material_model.h"
#include "scenes/scene.h"
#include "shading/shader.h"

namespace pbgi::shading {

// The values at a point: base colour (factor x texture x vertex colour), metallic and roughness
// (factors x the metallic-roughness texture's B and G).
inline ShadingMaterial shading_material(const vec3& base_colour, float metallic, float roughness) {
  scenes::LobeModel lobe = scenes::lobe_model(base_colour, metallic, roughness);
  ShadingMaterial out;
  out.diffuse = lobe.diffuse;
  out.specular = lobe.specular;
  out.smoothness = lobe.smoothness;
  return out;
}

inline ShadingMaterial shading_material(const scenes::Material& m) {
  return shading_material(m.base_colour, m.metallic, m.roughness);
}

}  // namespace pbgi::shading
