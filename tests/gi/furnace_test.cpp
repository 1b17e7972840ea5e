// Furnace: a closed box whose every sample emits E and reflects rho. Nothing is occluded, so the
// negative light must cancel nothing, and the solution is known in closed form.
//
// Derivation. R_i = sum_j G_ij B_j with G_ij = g_ij c_i >= 0 (gi/solver.h) and B_j = E + rho R_j
// (every sample j that a receiver sees in a convex enclosure shows it its front). If every row sum
// F_i = sum_j G_ij were 1 (a closed enclosure with exact form factors), the uniform R = F (E +
// rho R) gives R = E / (1 - rho) and B = E + rho R = E / (1 - rho): with E = 1, rho = 0.5, R = B =
// 2. The disk approximation makes F_i differ from 1. Because G >= 0, Jacobi from R = 0 is
// monotone and, with F_min <= F_i <= F_max, R_i lies between E F_min / (1 - rho F_min) and
// E F_max / (1 - rho F_max); so B_i = E / (1 - rho F) lies between E / (1 - rho F_min) and
// E / (1 - rho F_max), a relative deviation from E / (1 - rho) of rho (F - 1) / (1 - rho F)
// ~= rho dF / (1 - rho). The test measures F_i, checks the solved B against that bound, and
// checks the solved R against the exact fixed point of the discrete system (solved in double
// by the reference solver of gi_test_util.h) to float accuracy.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/thread_pool.h"
#include "gi/solver.h"
#include "gi_test_util.h"

namespace pbgi::gi {
namespace {
using namespace test;

constexpr float kRho = 0.5f, kE = 1.0f;

std::vector<Sample> furnace(int n, float shadow) {
  Sample material;
  material.reflectance = vec3(kRho);
  material.emission = vec3(kE);
  material.shadow = shadow;
  return inward_cube(n, material);
}

TEST_CASE("Furnace: a closed box converges to E / (1 - rho) within the form-factor error") {
  const int n = 8;  // 384 samples
  const std::vector<Sample> samples = furnace(n, 1.0f);
  ThreadPool pool(2);

  // Row sums of the discrete transfer and the bounds they imply
  const std::vector<double> F = form_factor_row_sums(samples);
  const double f_min = *std::min_element(F.begin(), F.end()), f_max = *std::max_element(F.begin(), F.end());
  const double b_exact = kE / (1 - kRho);
  const double b_low = kE / (1 - kRho * f_min), b_high = kE / (1 - kRho * f_max);
  const double bound = std::max(std::fabs(b_low / b_exact - 1), std::fabs(b_high / b_exact - 1));
  MESSAGE("form-factor row sums in [" << f_min << ", " << f_max << "]; B must lie in [" << b_low << ", "
                                      << b_high << "], i.e. within " << bound << " of E/(1-rho) = " << b_exact);
  // Measured on this 8x8-per-face grid: F in [0.962, 0.998] (the disks lose a little near the
  // edges and corners). A wrong g, cosine or hemisphere test would leave this range.
  CHECK(f_min > 0.95);
  CHECK(f_max < 1.01);

  SolveOptions options;
  options.tolerance = 1e-6f;
  const SolveResult result = solve(samples, options, pool);
  CHECK(result.stats.residual < options.tolerance);
  // No negative light reaches a receiver here, so every absolute row sum is rho F_i <= 0.51:
  // the row-sum bound (gi/solver.h) must leave the furnace exact
  CHECK(result.stats.bounded_rows == 0);
  MESSAGE("converged in " << result.stats.iterations << " iterations, residual " << result.stats.residual);

  // The exact fixed point of the same discrete system, in double (contraction factor rho F_max)
  const std::vector<Ir3> exact = reference_solve(samples, 80);
  double worst_fixed_point = 0, worst_bound = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const vec3 r = received_along_normal(result.irradiance[i]);
    const double b = kE + kRho * r.x;
    // Float slack: the solver's sums are accurate to ~1e-6 relative
    CHECK(b >= b_low * (1 - 1e-5));
    CHECK(b <= b_high * (1 + 1e-5));
    CHECK(std::fabs(b / b_exact - 1) <= bound * (1 + 1e-4) + 1e-5);
    worst_bound = std::max(worst_bound, std::fabs(b / b_exact - 1));
    for (int c = 0; c < 3; ++c) {
      CHECK(r[c] == approx_rel(exact[i].along_normal()[c], 1e-5));
      worst_fixed_point = std::max(worst_fixed_point, std::fabs(r[c] / exact[i].along_normal()[c] - 1));
    }
  }
  MESSAGE("largest |B/(E/(1-rho)) - 1| = " << worst_bound << "; largest relative difference from the "
                                           << "discrete fixed point = " << worst_fixed_point);
}

TEST_CASE("Furnace: negative light cancels nothing in a convex enclosure") {
  // Every receiver sees only fronts, so the shadow intensity must not change a single bit
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 10;
  const SolveResult with_shadow = solve(furnace(6, 1.0f), options, pool);
  const SolveResult without = solve(furnace(6, 0.0f), options, pool);
  REQUIRE(with_shadow.irradiance.size() == without.irradiance.size());
  CHECK(std::memcmp(with_shadow.irradiance.data(), without.irradiance.data(),
                    without.irradiance.size() * sizeof(SampleIrradiance)) == 0);
}

}  // namespace
}  // namespace pbgi::gi
