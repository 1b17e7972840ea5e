// The dipole profile (gi/dipole.h) against Jensen et al. 2001's closed forms and numerical
// integration in double.
#include "gi/dipole.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "gi_test_util.h"

using namespace pbgi;
using gi::test::approx_rel;

namespace {

// Composite Simpson's rule on [a, b] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

// Integral over the plane of 2 pi r R_d(r) dr: out to where the profile is negligible, with
// steps well below both length scales (z_r and 1 / sigma_tr).
double plane_integral(const gi::Dipole& d) {
  const double reach = 40.0 / d.sigma_tr + 40.0 * d.z_v;
  return simpson([&](double r) { return 2.0 * std::numbers::pi * r * gi::dipole_profile(d, r); }, 0.0, reach, 400000);
}

}  // namespace

TEST_CASE("Dipole: F_dr is the fit with eta squared (not the -1.440/ior*ior bug)") {
  CHECK(gi::diffuse_fresnel_reflectance(1.0) == doctest::Approx(0.0016).epsilon(1e-3));
  // -1.440/1.69 + 0.710/1.3 + 0.668 + 0.0636 * 1.3 = 0.444763; the bug gives -1.440 + 0.546 + ... = -0.143.
  CHECK(gi::diffuse_fresnel_reflectance(1.3) == doctest::Approx(0.444763).epsilon(1e-5));
}

TEST_CASE("Dipole: the profile integrated over the plane is the closed-form total diffuse reflectance") {
  for (double eta : {1.0, 1.3, 1.5})
    for (double alpha : {0.2, 0.5, 0.8, 0.95, 0.99}) {
      const double sigma_t = 3.0;  // any scale: R_d total depends on alpha' and eta only
      const gi::Dipole d = gi::make_dipole((1.0 - alpha) * sigma_t, alpha * sigma_t, eta);
      const double closed = gi::total_diffuse_reflectance(alpha, eta);
      CAPTURE(eta);
      CAPTURE(alpha);
      CHECK(plane_integral(d) == approx_rel(closed, 0.01));    // the brief: within 1 %
      CHECK(plane_integral(d) == approx_rel(closed, 1e-5));    // in fact to integration accuracy
      CHECK(gi::dipole_disk_integral(d, 0.0, 1e9) == approx_rel(closed, 1e-9));  // the disk form's limit
    }
}

TEST_CASE("Dipole: the disk integral is the profile integrated over the disk, A R_d(h) when small") {
  const gi::Dipole d = gi::make_dipole(0.4, 2.0, 1.3);
  for (double h : {0.0, 0.1, 0.7, 3.0})
    for (double rho : {0.05, 0.5, 2.0}) {
      const double numeric = simpson(
          [&](double s) { return 2.0 * std::numbers::pi * s * gi::dipole_profile(d, std::sqrt(s * s + h * h)); }, 0.0,
          rho, 20000);
      CAPTURE(h);
      CAPTURE(rho);
      CHECK(gi::dipole_disk_integral(d, h, rho) == approx_rel(numeric, 1e-7));
      CHECK(gi::dipole_disk_integral(d, h, rho) <= std::numbers::pi * rho * rho * gi::dipole_profile(d, h));
    }
  const double rho = 1e-3, h = 0.5;
  CHECK(gi::dipole_disk_integral(d, h, rho) ==
        approx_rel(std::numbers::pi * rho * rho * gi::dipole_profile(d, h), 1e-5));
}

TEST_CASE("Dipole: exitance_to_radiance integrates over the hemisphere to 1 (energy kept)") {
  // integral of L cos over the hemisphere = 2 pi integral_0^1 L(mu) mu dmu; the F_dr fit is good
  // to about a per cent, hence the tolerance.
  for (double eta : {1.1, 1.3, 1.5, 2.0}) {
    const double total =
        simpson([&](double mu) { return 2.0 * std::numbers::pi * gi::exitance_to_radiance(mu, eta) * mu; }, 0.0, 1.0, 2000);
    CAPTURE(eta);
    CHECK(total == doctest::Approx(1.0).epsilon(0.02));
  }
  CHECK(gi::fresnel_transmittance(0.0, 1.3) == doctest::Approx(0.0));
  // Normal incidence: 1 - ((eta - 1) / (eta + 1))^2.
  CHECK(gi::fresnel_transmittance(1.0, 1.5) == doctest::Approx(0.96).epsilon(1e-12));
}

TEST_CASE("Dipole: the profile's derivatives are its central differences") {
  for (const gi::Dipole& d : {gi::make_dipole(0.5, 50.0, 1.3), gi::make_dipole(8.0, 50.0, 1.3),
                              gi::make_dipole(0.02, 1.0, 1.5)}) {
    for (double r : {0.001, 0.01, 0.05, 0.2, 1.0, 3.0}) {
      CAPTURE(d.sigma_tr);
      CAPTURE(r);
      double value, first, second;
      gi::dipole_profile_derivatives(d, r, value, first, second);
      CHECK(value == gi::dipole_profile(d, r));
      const double h = std::max(1e-5 * r, 1e-6);
      const double up = gi::dipole_profile(d, r + h), down = gi::dipole_profile(d, r - h);
      CHECK(first == approx_rel((up - down) / (2.0 * h), 1e-6));
      double first_up, first_down, unused;
      gi::dipole_profile_derivatives(d, r + h, unused, first_up, unused);
      gi::dipole_profile_derivatives(d, r - h, unused, first_down, unused);
      CHECK(second == approx_rel((first_up - first_down) / (2.0 * h), 1e-6));
    }
  }
}
