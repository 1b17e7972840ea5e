// Translucency from glTF: a material's dipole medium (scenes/scene.h's Subsurface).
//
// Two sources, the first found wins (docs/subsurface.md documents both):
//  1. extras {"pbgi_subsurface": {"mean_free_path": [r,g,b], "albedo": [r,g,b], "ior": 1.3}}:
//     mean_free_path = 1 / sigma_t' in scene units (> 0, finite), albedo = sigma_s' / sigma_t'
//     in [0, 1] (Jensen & Buhler 2002's reduced albedo alpha'), ior = eta in [1, 3] (default 1.3).
//     So sigma_s' = albedo / mean_free_path and sigma_a = (1 - albedo) / mean_free_path.
//  2. KHR_materials_diffuse_transmission (diffuseTransmissionFactor > 0: the surface lets light
//     through) together with KHR_materials_volume with a finite attenuationDistance. The volume
//     spec calls attenuationDistance "the average distance that light travels in the medium
//     before interacting with a particle" (a mean free path: sigma_t' = 1 / distance) and
//     attenuationColor the colour white light turns into by absorption over that distance
//     (Beer-Lambert: sigma_a = -ln(colour) / distance). Hence albedo = 1 + ln(colour), clamped
//     to [0, 1]; ior from KHR_materials_ior (default 1.5, the glTF default), clamped to [1, 3].
// A material with neither is opaque. Out-of-range or malformed values are InputErrors naming
// the material and the property.
#pragma once

#include <optional>
#include <string>

#include <tiny_gltf.h>

#include "scenes/scene.h"

namespace pbgi::scenes {

// `where` names the material in messages, e.g. "file.gltf: materials[2]".
std::optional<Subsurface> read_subsurface(const tinygltf::Material& material, const std::string& where);

// The medium of a reduced mean free path (1 / sigma_t', per channel) and reduced albedo alpha'.
Subsurface subsurface_from_mean_free_path(const vec3& mean_free_path, const vec3& albedo, float eta);

}  // namespace pbgi::scenes
