// KHR_lights_punctual lights as emissive PBGI samples (the talk's art pipeline substitutes area
// lights for conventional lights, slide 35; here the substitution is automatic).
//
//  - Point light of intensity I: a small sphere of radius rho (1 % of the scene's bounding
//    radius) covered by kSamplesPerLight outward-facing disks. A Lambertian sphere of exitance B
//    has radiant intensity B rho^2 in every direction, so B = I / rho^2 keeps I.
//  - Spot light: the same sphere, each disk's exitance scaled by the glTF spot attenuation of its
//    normal's angle to the spot axis (KHR_lights_punctual's smooth cone falloff, squared).
//  - Directional light of illuminance E_v along d: a disk of radius 1.5 r facing -d at distance
//    4 r from the scene's centre (r the bounding radius), exitance B = E_v (D^2 + R^2) / R^2 so
//    the irradiance at the centre is E_v (coaxial disk form factor R^2 / (D^2 + R^2)). Its rays
//    spread up to 20 degrees: a soft directional light.
// The scene's extent is scenes::Scene::light_bounds(): for an animated glTF scene its bounds at
// time 0, so that the lights stay put while it animates (and a still and the same frame of a
// sequence see the same lights).
// Light samples reflect nothing and cast no negative light (shadow 0); they are not drawn.
// `range` is not applied yet (lights reach the whole scene).
//
// The default light, used when a scene has no emissive material and no light: a directional
// light of illuminance pi (a white surface facing it shows radiance 1) travelling along
// (-0.3, -0.8, -0.5) normalised: from above, over the left shoulder of a camera looking along -z.
#pragma once

#include <vector>

#include "gi/sample.h"
#include "scenes/scene.h"

namespace pbgi::gi {

inline constexpr int kSamplesPerLight = 64;

std::vector<Sample> light_samples(const scenes::Light& light, const scenes::Bounds& scene_bounds);

scenes::Light default_light();

// KHR_lights_punctual's spot attenuation for a direction at cos_angle to the spot's axis: the
// smooth falloff between the cones, squared (also used by the path-traced reference).
float spot_attenuation(const scenes::Light& light, float cos_angle);

// Whether the scene emits any light by itself (an emissive material in use, or a light).
bool scene_has_light(const scenes::Scene& scene);

}  // namespace pbgi::gi
