// The dipole diffusion profile of a translucent medium (Jensen, Marschner, Levoy and Hanrahan
// 2001, "A Practical Model for Subsurface Light Transport"; used point-based by Jensen & Buhler
// 2002, "A Rapid Hierarchical Rendering Technique for Translucent Materials").
//
// Conventions:
//  - Lengths in scene units, coefficients in 1 / scene unit, one Dipole per colour channel.
//  - R_d(r) is the radiant exitance at distance r from where unit power enters a semi-infinite
//    medium (1 / scene unit^2):
//        R_d(r) = alpha'/(4 pi) [ z_r (1 + sigma_tr d_r) e^{-sigma_tr d_r} / d_r^3
//                               + z_v (1 + sigma_tr d_v) e^{-sigma_tr d_v} / d_v^3 ]
//    with sigma_t' = sigma_a + sigma_s', alpha' = sigma_s' / sigma_t',
//    sigma_tr = sqrt(3 sigma_a sigma_t'), z_r = 1 / sigma_t', z_v = z_r (1 + 4A/3),
//    d = sqrt(r^2 + z^2), A = (1 + F_dr) / (1 - F_dr) and F_dr the diffuse Fresnel reflectance.
//  - F_dr(eta) = -1.440 / eta^2 + 0.710 / eta + 0.668 + 0.0636 eta (Egan and Hilgeman's fit, as
//    Jensen 2001 quotes it): the reflectance of the boundary for diffuse light from *inside*
//    (it includes total internal reflection; 0.445 at eta 1.3). Note eta^2: a public
//    implementation's `-1.440f/ior*ior` computes -1.440 instead.
//  - Exponentials come from core/detmath.h; everything is evaluated in double, so results are
//    the same bits everywhere.
#pragma once

#include "scenes/scene.h"

namespace pbgi::gi {

struct Dipole {
  double alpha_prime = 0;  // reduced albedo sigma_s' / sigma_t'
  double sigma_tr = 0;     // effective transport coefficient
  double z_r = 0, z_v = 0; // depths of the real source and height of the virtual one
};

double diffuse_fresnel_reflectance(double eta);  // F_dr
Dipole make_dipole(double sigma_a, double sigma_s_prime, double eta);

// R_d(r), 1 / scene unit^2.
double dipole_profile(const Dipole& d, double r);
// R_d(r) and its first and second derivatives in r (closed forms, the same exponentials): for a
// cluster of sources' second-order term (gi/subsurface.h).
void dipole_profile_derivatives(const Dipole& d, double r, double& value, double& first, double& second);

// The profile integrated over a disk of radius rho whose centre lies at distance h from the
// receiver along the disk's axis: integral over s in [0, rho] of 2 pi s R_d(sqrt(s^2 + h^2)).
// Closed form (d/ds of -e^{-sigma d}/d is s (1 + sigma d) e^{-sigma d} / d^3):
//   (alpha'/2) sum over z in {z_r, z_v} of z [ e^{-sigma e}/e - e^{-sigma f}/f ],
//   e = sqrt(z^2 + h^2), f = sqrt(z^2 + h^2 + rho^2).
// It is at most pi rho^2 R_d(h) and equals it as rho/h -> 0; rho -> infinity at h = 0 gives the
// total diffuse reflectance.
double dipole_disk_integral(const Dipole& d, double h, double rho);

// Jensen 2001's closed-form total diffuse reflectance, the profile integrated over the plane:
//   R_d = (alpha'/2) (1 + e^{-(4/3) A sqrt(3 (1 - alpha'))}) e^{-sqrt(3 (1 - alpha'))}.
double total_diffuse_reflectance(double alpha_prime, double eta);

// Fresnel transmittance of an unpolarised ray crossing the boundary at cosine cos_theta
// (measured outside) between outside (index 1) and the medium (index eta).
double fresnel_transmittance(double cos_theta, double eta);

// The radiance leaving the surface towards a viewer at cosine cos_theta, per unit radiant
// exitance M_o of the dipole: F_t(eta, cos_theta) / (pi eta^2 (1 - F_dr)). The exitance leaves
// with the angular distribution of the Fresnel transmittance, normalised so that it integrates
// over the hemisphere (times the cosine) back to M_o: the hemispherical transmittance seen from
// outside is 1 - F_dr,outside = eta^2 (1 - F_dr) (reciprocity), and F_dr above is from inside.
double exitance_to_radiance(double cos_theta, double eta);

// Per colour channel, from the material's medium.
struct DipoleRgb {
  Dipole channel[3];
  float eta = 1.3f;
};
DipoleRgb make_dipole(const scenes::Subsurface& medium);

}  // namespace pbgi::gi
