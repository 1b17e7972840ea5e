// The light a KHR_lights_punctual light sends to a point, for the path tracer's next-event
// estimation: the true punctual lights, where the PBGI solve substitutes small emitting disks
// (gi/light_samples.h: a point or spot light as a sphere of radius 1 % of the scene, a
// directional light as a disk 4 scene radii away whose rays spread up to 20 degrees). The
// difference between the two is part of the error the reference measures.
//
// Conventions (scenes::Light's units: 1 candela = 1 unit of radiant intensity, 1 lux = 1 unit
// of irradiance):
//  - Point light of intensity I at p: irradiance I / d^2 at normal incidence, d = |p - x|.
//  - Spot light: the same times gi::spot_attenuation of the angle to its axis.
//  - Directional light of illuminance E travelling along d: irradiance E from -d, from infinitely
//    far away.
//  - `range` is not applied, as in the PBGI solve (lights reach the whole scene).
//  - A scene with no light and no emissive material is lit by gi::default_light(), a directional
//    light, here as a true directional light (PathTracer adds it, as the renderer does).
#pragma once

#include "core/math.h"
#include "scenes/scene.h"

namespace pbgi::reference {

struct PunctualIncidence {
  vec3 to_light{0.0f, 0.0f, 1.0f};  // unit, from the point towards the light
  float distance = 0.0f;             // to the light; infinity for a directional light
  vec3 irradiance{0.0f};             // at normal incidence, before visibility
};

PunctualIncidence punctual_incidence(const scenes::Light& light, const vec3& point);

}  // namespace pbgi::reference
