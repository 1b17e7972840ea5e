#include "gi/placement_cache.h"

#include <cstring>

namespace pbgi::gi {
namespace {

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <class T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same_texture_ref(const scenes::TextureRef& a, const scenes::TextureRef& b) {
  return a.texture == b.texture && a.tex_coord == b.tex_coord && same_bytes(a.transform.offset, b.transform.offset) &&
         same_bytes(a.transform.scale, b.transform.scale) && same_bytes(a.transform.rotation, b.transform.rotation) &&
         a.transform.tex_coord == b.transform.tex_coord;
}

// What a sample reads from its material (gi/sample_placement.h): colours, factors and textures.
bool same_sample_material(const scenes::Material& a, const scenes::Material& b) {
  return same_bytes(a.base_colour, b.base_colour) && same_bytes(a.metallic, b.metallic) &&
         same_bytes(a.roughness, b.roughness) && same_bytes(a.emission, b.emission) &&
         a.double_sided == b.double_sided && same_texture_ref(a.base_colour_texture, b.base_colour_texture) &&
         same_texture_ref(a.emissive_texture, b.emissive_texture) &&
         same_texture_ref(a.metallic_roughness_texture, b.metallic_roughness_texture) &&
         a.phong.has_value() == b.phong.has_value() &&
         (!a.phong || (same_bytes(a.phong->specular, b.phong->specular) && same_bytes(a.phong->smoothness, b.phong->smoothness))) &&
         a.shadow_intensity == b.shadow_intensity && a.reflection_colour == b.reflection_colour;
}

bool same_materials(const scenes::Scene& scene, const std::vector<scenes::Material>& materials,
                    const std::vector<scenes::Texture>& textures) {
  if (scene.materials.size() != materials.size() || scene.textures.size() != textures.size()) return false;
  for (std::size_t m = 0; m < materials.size(); ++m)
    if (!same_sample_material(scene.materials[m], materials[m])) return false;
  for (std::size_t t = 0; t < textures.size(); ++t) {
    const scenes::Sampler &a = scene.textures[t].sampler, &b = textures[t].sampler;
    if (scene.textures[t].image != textures[t].image || a.wrap_s != b.wrap_s || a.wrap_t != b.wrap_t ||
        a.mag != b.mag || a.min != b.min)
      return false;
  }
  return true;
}

}  // namespace

bool same_placement_input(const scenes::Primitive& a, const scenes::Primitive& b) {
  if (a.material != b.material || a.group != b.group || a.animated != b.animated || a.uvs.size() != b.uvs.size())
    return false;
  for (std::size_t set = 0; set < a.uvs.size(); ++set)
    if (!same_bytes(a.uvs[set], b.uvs[set])) return false;
  return same_bytes(a.indices, b.indices) && same_bytes(a.positions, b.positions) &&
         same_bytes(a.normals, b.normals) && same_bytes(a.tangents, b.tangents) && same_bytes(a.colours, b.colours);
}

void PlacementCache::begin(const scenes::Scene& scene) {
  reused_ = placed_ = 0;
  if (entries_.size() != scene.primitives.size() || !same_materials(scene, materials_, textures_)) {
    entries_.assign(scene.primitives.size(), Entry{});
    materials_ = scene.materials;
    textures_ = scene.textures;
  }
}

const PlacementCache::Entry* PlacementCache::unchanged(std::size_t p, const scenes::Primitive& source) const {
  if (p >= entries_.size() || entries_[p].splits == 0 || !same_placement_input(entries_[p].source, source))
    return nullptr;
  return &entries_[p];
}

void PlacementCache::keep(std::size_t p, Entry entry) {
  entries_[p] = std::move(entry);
  ++placed_;
}

}  // namespace pbgi::gi
