#include "gi/dipole.h"

#include <algorithm>
#include <cmath>

#include "core/detmath.h"

namespace pbgi::gi {
namespace {

// One source of the dipole integrated over a disk: z [e^{-sigma e}/e - e^{-sigma f}/f].
double source_disk_term(double sigma_tr, double z, double h, double rho) {
  const double e = std::sqrt(z * z + h * h);
  const double f = std::sqrt(z * z + h * h + rho * rho);
  return z * (detmath::exp(-sigma_tr * e) / e - detmath::exp(-sigma_tr * f) / f);
}

// One source of the profile: z (1 + sigma d) e^{-sigma d} / d^3.
double source_term(double sigma_tr, double z, double r) {
  const double d = std::sqrt(r * r + z * z);
  return z * (1.0 + sigma_tr * d) * detmath::exp(-sigma_tr * d) / (d * d * d);
}

// One source of the profile and its first two derivatives in r: with d = sqrt(r^2 + z^2) and
// g(d) = (1 + sigma d) e^{-sigma d} / d^3,
//   g'(d)  = -(sigma^2 d^2 + 3 sigma d + 3) e^{-sigma d} / d^4,
//   g''(d) = (sigma^3 d^3 + 5 sigma^2 d^2 + 12 sigma d + 12) e^{-sigma d} / d^5,
//   dF/dr = g' r / d,   d2F/dr2 = g'' r^2 / d^2 + g' z^2 / d^3   (F(r) = z g(d(r))).
void source_term_derivatives(double sigma, double z, double r, double& value, double& first, double& second) {
  const double d = std::sqrt(r * r + z * z);
  const double e = detmath::exp(-sigma * d);
  const double s = sigma * d;
  const double d2 = d * d, d3 = d2 * d;
  const double g1 = -((s * s + 3.0 * s) + 3.0) * e / (d3 * d);
  const double g2 = (((s * s * s + 5.0 * s * s) + 12.0 * s) + 12.0) * e / (d3 * d2);
  value = z * (1.0 + s) * e / (d * d * d);  // (source_term's operations: the same bits)
  first = z * (g1 * r / d);
  second = z * (g2 * (r * r) / d2 + g1 * (z * z) / d3);
}

}  // namespace

void dipole_profile_derivatives(const Dipole& d, double r, double& value, double& first, double& second) {
  constexpr double kInv4Pi = 1.0 / (4.0 * detmath::kPi);
  double v_r, f_r, s_r, v_v, f_v, s_v;
  source_term_derivatives(d.sigma_tr, d.z_r, r, v_r, f_r, s_r);
  source_term_derivatives(d.sigma_tr, d.z_v, r, v_v, f_v, s_v);
  const double scale = d.alpha_prime * kInv4Pi;
  value = scale * (v_r + v_v);
  first = scale * (f_r + f_v);
  second = scale * (s_r + s_v);
}

// Jensen et al. 2001, section 2.4 (Egan and Hilgeman's fit): note the square in eta^2.
double diffuse_fresnel_reflectance(double eta) { return -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta; }

// Jensen et al. 2001, section 2.4: the dipole's sources and the transport coefficient.
Dipole make_dipole(double sigma_a, double sigma_s_prime, double eta) {
  const double sigma_t_prime = sigma_a + sigma_s_prime;
  const double f_dr = diffuse_fresnel_reflectance(eta);
  const double a = (1.0 + f_dr) / (1.0 - f_dr);
  Dipole d;
  d.alpha_prime = sigma_s_prime / sigma_t_prime;
  d.sigma_tr = std::sqrt(3.0 * sigma_a * sigma_t_prime);
  d.z_r = 1.0 / sigma_t_prime;
  d.z_v = d.z_r * (1.0 + 4.0 * a / 3.0);
  return d;
}

DipoleRgb make_dipole(const scenes::Subsurface& medium) {
  DipoleRgb out;
  for (int c = 0; c < 3; ++c) out.channel[c] = make_dipole(medium.sigma_a[c], medium.sigma_s_prime[c], medium.eta);
  out.eta = medium.eta;
  return out;
}

double dipole_profile(const Dipole& d, double r) {
  constexpr double kInv4Pi = 1.0 / (4.0 * detmath::kPi);
  return d.alpha_prime * kInv4Pi * (source_term(d.sigma_tr, d.z_r, r) + source_term(d.sigma_tr, d.z_v, r));
}

double dipole_disk_integral(const Dipole& d, double h, double rho) {
  return 0.5 * d.alpha_prime *
         (source_disk_term(d.sigma_tr, d.z_r, h, rho) + source_disk_term(d.sigma_tr, d.z_v, h, rho));
}

// Jensen et al. 2001, equation 6 (the profile integrated over the plane).
double total_diffuse_reflectance(double alpha_prime, double eta) {
  const double f_dr = diffuse_fresnel_reflectance(eta);
  const double a = (1.0 + f_dr) / (1.0 - f_dr);
  const double s = std::sqrt(3.0 * (1.0 - alpha_prime));
  return 0.5 * alpha_prime * (1.0 + detmath::exp(-4.0 / 3.0 * a * s)) * detmath::exp(-s);
}

// Fresnel's equations for unpolarised light (Born and Wolf): the mean of the s and p
// reflectances, transmittance = 1 - reflectance.
double fresnel_transmittance(double cos_theta, double eta) {
  const double cos_i = std::clamp(cos_theta, 0.0, 1.0);
  const double sin_t2 = (1.0 - cos_i * cos_i) / (eta * eta);
  if (sin_t2 >= 1.0) return 0.0;  // total internal reflection (eta < 1 only)
  const double cos_t = std::sqrt(1.0 - sin_t2);
  const double r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  const double r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 1.0 - 0.5 * (r_s * r_s + r_p * r_p);
}

double exitance_to_radiance(double cos_theta, double eta) {
  const double outside_transmittance = eta * eta * (1.0 - diffuse_fresnel_reflectance(eta));
  return fresnel_transmittance(cos_theta, eta) / (detmath::kPi * outside_transmittance);
}

}  // namespace pbgi::gi
