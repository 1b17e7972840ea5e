// What the path tracer reads of a surface at a point: its frame, the Lambertian albedo and the
// emitted radiance, with the same colours the PBGI renderer uses there.
//
// Conventions
//  - Colours are the shader's and the PBGI samples': base colour = factor x texture x vertex
//    colour, metallic and roughness = factors x texture (scenes/material_textures.h), and the
//    albedo is scenes::lobe_model's diffuse colour: base colour x (1 - metallic), plus the
//    specular colour where the lobe is too rough for the specular term (roughness above about
//    0.84, so a rough metal reflects its colour diffusely). That is exactly what a PBGI sample
//    reflects (gi/sample_placement.cpp). The shader's specular lobe (slide 25) is not modelled:
//    on smooth materials the reference shows no highlight, and its light carries on diffusely
//    nowhere (docs/reference.md).
//  - Emission is radiance, emission factor x emissive texture, leaving the front, and the back
//    too when the material is double-sided.
//  - Translucent materials (Material::subsurface) are Lambertian with their albedo; baked
//    occlusion and normal textures are not used (the reference computes occlusion itself; the
//    shader uses normal maps only to weight its three irradiance values).
//  - uvs: RayScene::uv_sets() sets, zero for a set the primitive lacks, as the shader reads them.
//  - Normals: `geometric` is the unit triangle normal and `shading` the unit interpolated vertex
//    normal, both turned to the side the ray came from (so the back of a double-sided surface
//    is lit as its front); `shading` falls back to `geometric` when it points the other way.
#pragma once

#include <cstdint>

#include "core/math.h"
#include "reference/ray_scene.h"
#include "scenes/scene.h"

namespace pbgi::reference {

struct SurfacePoint {
  vec3 position{0.0f};
  vec3 geometric{0.0f, 0.0f, 1.0f};  // unit, towards the ray's origin
  vec3 shading{0.0f, 0.0f, 1.0f};    // unit, same side as geometric
  bool front = true;                 // the ray met the triangle's front
  const scenes::Material* material = nullptr;
};

// The point `hit` of `ray`.
SurfacePoint surface_at(const RayScene& scene, const Hit& hit, const vec3& ray_direction);

// Lambertian albedo and emitted radiance at barycentrics b of a triangle, for whichever side is
// seen (emission() is 0 on the back of a single-sided material: the caller checks the side).
struct SurfaceColours {
  vec3 albedo{0.0f};
  vec3 emission{0.0f};
};
SurfaceColours colours_at(const RayScene& scene, std::uint32_t primitive, std::uint32_t triangle, const float b[3]);
vec3 emission_at(const RayScene& scene, std::uint32_t primitive, std::uint32_t triangle, const float b[3]);

// The alpha test of a masked material (the renderer's): base alpha x texture alpha x vertex
// alpha >= cutoff (0.5 for BLEND). True for opaque materials.
bool alpha_passes(const RayScene& scene, std::uint32_t primitive, std::uint32_t triangle, const float b[3]);

}  // namespace pbgi::reference
