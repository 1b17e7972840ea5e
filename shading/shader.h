// The talk's per-pixel surface shader (Bunnell 2010, slides 23-25), on the CPU.
//
// Conventions:
//  - ir[k] are the sample's three irradiance values divided by pi (so a white Lambertian surface
//    reflects radiance ir), for the three tangent-space directions d_k of gi/irradiance_basis.h.
//  - The slide's r_k are the *reflection* vectors of those directions: d_k mirrored about the
//    normal, at azimuths -180, -60, +60 degrees and 45 degrees from the normal.
//  - `view` is the unit vector from the surface point to the eye, in world space (the slide's
//    normalize(worldSpacePosition) read in a view space where it points at the eye; with it,
//    dot(v, r_k) is the Phong lobe of the light along d_k).
//  - ic are the three irradiance coefficients of the shading normal (slide 23's VtoICmap lookup);
//    with no normal map they are (1/3, 1/3, 1/3): the average.
//  - Output is linear radiance; emission is added by the caller.
//  - Translucent materials (scenes::Material::subsurface): the diffuse term is the dipole's
//    exitance M_o (gi/subsurface.h, the fourth colour), seen through the boundary as
//    subsurface_radiance; the caller sets the diffuse colour to 0 so light is not counted twice
//    (the dipole already is the medium's diffuse reflection, and its albedo carries the colour).
#pragma once

#include "core/detmath.h"
#include "core/math.h"
#include "gi/dipole.h"

namespace pbgi::shading {

// Slide 25's reflection vectors in tangent space (tangent, bitangent, normal components).
inline constexpr float kReflection[3][3] = {
    {-0.70710678f, 0.0f, 0.70710678f},
    {0.35355339f, -0.61237244f, 0.70710678f},
    {0.35355339f, 0.61237244f, 0.70710678f},
};

struct SurfaceFrame {
  vec3 tangent;    // unit
  vec3 bitangent;  // unit
  vec3 normal;     // unit
};

struct ShadingMaterial {
  vec3 diffuse{0.8f};
  vec3 specular{0.04f};
  float smoothness = 16.0f;  // the specular exponent of slide 25
};

inline vec3 flat_irradiance_coefficients() { return vec3(1.0f / 3.0f); }

// Slide 25: diffuse from the coefficient-weighted irradiance values, specular from the three
// values treated as directional lights in tangent space.
inline vec3 shade(const SurfaceFrame& frame, const vec3& view, const vec3 ir[3], const vec3& ic,
                  const ShadingMaterial& material) {
  vec3 diffuse = material.diffuse * (ir[0] * ic.x + ir[1] * ic.y + ir[2] * ic.z);
  // View vector in tangent space.
  float vt = glm::dot(view, frame.tangent);
  float vb = glm::dot(view, frame.bitangent);
  float vn = glm::dot(view, frame.normal);
  vec3 specular(0.0f);
  for (int k = 0; k < 3; ++k) {
    float cosine = vt * kReflection[k][0] + vb * kReflection[k][1] + vn * kReflection[k][2];
    if (cosine > 0.0f) specular += ir[k] * detmath::powf(cosine, material.smoothness);
  }
  return diffuse + material.specular * specular;
}

// Jensen & Buhler 2002, section 4: the radiance of a translucent surface from its dipole exitance
// M_o (W/m^2), leaving with the angular distribution of the Fresnel transmittance
// (gi/dipole.h's exitance_to_radiance: F_t(eta, n.v) M_o / (pi eta^2 (1 - F_dr))).
inline vec3 subsurface_radiance(const vec3& exitance, const SurfaceFrame& frame, const vec3& view, float eta) {
  return exitance * static_cast<float>(gi::exitance_to_radiance(glm::dot(frame.normal, view), eta));
}

}  // namespace pbgi::shading
