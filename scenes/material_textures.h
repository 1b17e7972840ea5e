// A material's textured values at a point: factor x texture x vertex colour (glTF 2.0 spec
// 3.9.2). Used per vertex for the PBGI samples' reflectance and emission, and per pixel by the
// shader, so both see the same colours.
#pragma once

#include <cmath>
#include <cstddef>

#include "scenes/scene.h"

namespace pbgi::scenes {

// Whether a TextureRef has something to read at a point with uv_count uv sets.
inline bool has_texture(const Scene& scene, const TextureRef& ref, std::size_t uv_count) {
  if (ref.texture < 0) return false;
  const int set = ref.uv_set();
  return scene.textures[static_cast<std::size_t>(ref.texture)].image && set >= 0 && static_cast<std::size_t>(set) < uv_count;
}

// The texel a TextureRef reads at a point whose uv sets are uvs[0..uv_count): (1,1,1,1) when the
// material has no such texture, its image did not decode, or the uv set is missing.
inline vec4 sample_ref(const Scene& scene, const TextureRef& ref, const vec2* uvs, std::size_t uv_count, ColourSpace space) {
  if (!has_texture(scene, ref, uv_count)) return vec4(1.0f);
  const Texture& texture = scene.textures[static_cast<std::size_t>(ref.texture)];
  const int set = ref.uv_set();
  vec2 uv = ref.transform.is_identity() ? uvs[set] : ref.transform.apply(uvs[set]);
  return sample_texture(*texture.image, texture.sampler, uv, space);
}

// Colour textures (base colour, emissive) are sRGB.
inline vec4 sample_ref(const Scene& scene, const TextureRef& ref, const vec2* uvs, std::size_t uv_count) {
  return sample_ref(scene, ref, uvs, uv_count, ColourSpace::Srgb);
}

inline vec3 base_colour_at(const Scene& scene, const Material& m, const vec2* uvs, std::size_t uv_count, const vec4& colour) {
  return m.base_colour * vec3(sample_ref(scene, m.base_colour_texture, uvs, uv_count)) * vec3(colour);
}

// Metallic and roughness at a point: factors x the texture's B and G channels (linear).
inline vec2 metallic_roughness_at(const Scene& scene, const Material& m, const vec2* uvs, std::size_t uv_count) {
  vec4 t = sample_ref(scene, m.metallic_roughness_texture, uvs, uv_count, ColourSpace::Linear);
  return vec2(m.metallic * t.z, m.roughness * t.y);
}

// Baked occlusion (slide 35): 1 + strength (R - 1), 1 without a texture.
inline float occlusion_at(const Scene& scene, const Material& m, const vec2* uvs, std::size_t uv_count) {
  if (!has_texture(scene, m.occlusion_texture, uv_count)) return 1.0f;
  float r = sample_ref(scene, m.occlusion_texture, uvs, uv_count, ColourSpace::Linear).x;
  return 1.0f + m.occlusion_strength * (r - 1.0f);
}

// The tangent-space shading normal from the normal texture (glTF: xyz = 2 texel - 1, xy scaled
// by normal_scale, renormalised), or (0, 0, 1) without one.
inline vec3 tangent_space_normal_at(const Scene& scene, const Material& m, const vec2* uvs, std::size_t uv_count) {
  if (!has_texture(scene, m.normal_texture, uv_count)) return vec3(0, 0, 1);
  vec4 t = sample_ref(scene, m.normal_texture, uvs, uv_count, ColourSpace::Linear);
  vec3 n(vec3(t) * 2.0f - 1.0f);
  n.x *= m.normal_scale;
  n.y *= m.normal_scale;
  float len2 = glm::dot(n, n);
  return len2 > 0 ? n / std::sqrt(len2) : vec3(0, 0, 1);
}

inline vec3 emission_at(const Scene& scene, const Material& m, const vec2* uvs, std::size_t uv_count) {
  if (m.emission == vec3(0.0f)) return vec3(0.0f);
  return m.emission * vec3(sample_ref(scene, m.emissive_texture, uvs, uv_count));
}

}  // namespace pbgi::scenes
