// A material's textured values at a point: factor x texture x vertex colour (glTF 2.0 spec
// 3.9.2). Used per vertex for the PBGI samples' reflectance and emission, and per pixel by the
// shader, so both see the same colours.
#pragma once

#include <cstddef>

#include "scenes/scene.h"

namespace pbgi::scenes {

// The texel a TextureRef reads at a point whose uv sets are uvs[0..uv_count): (1,1,1,1) when the
// material has no such texture, its image did not decode, or the uv set is missing.
inline vec4 sample_ref(const Scene& scene, const TextureRef& ref, const vec2* uvs, std::size_t uv_count) {
  if (ref.texture < 0) return vec4(1.0f);
  const Texture& texture = scene.textures[static_cast<std::size_t>(ref.texture)];
  const int set = ref.uv_set();
  if (!texture.image || set < 0 || static_cast<std::size_t>(set) >= uv_count) return vec4(1.0f);
  vec2 uv = ref.transform.is_identity() ? uvs[set] : ref.transform.apply(uvs[set]);
  return sample_texture(*texture.image, texture.sampler, uv, ColourSpace::Srgb);
}

inline vec3 base_colour_at(const Scene& scene, const Material& m, const vec2* uvs, std::size_t uv_count, const vec4& colour) {
  return m.base_colour * vec3(sample_ref(scene, m.base_colour_texture, uvs, uv_count)) * vec3(colour);
}

inline vec3 emission_at(const Scene& scene, const Material& m, const vec2* uvs, std::size_t uv_count) {
  if (m.emission == vec3(0.0f)) return vec3(0.0f);
  return m.emission * vec3(sample_ref(scene, m.emissive_texture, uvs, uv_count));
}

}  // namespace pbgi::scenes
