// The three tangent-space irradiance values (gi/irradiance_basis.h, slide 20): the constants,
// the values the solver produces for a single emitter, and reading them for a tilted normal.
#include "gi/irradiance_basis.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/thread_pool.h"
#include "gi/solver.h"
#include "gi_test_util.h"

namespace pbgi::gi {
namespace {
using namespace test;

// Constants are O(1): doctest::Approx's default scale makes these absolute tolerances.
TEST_CASE("Irradiance basis: constants match their definition and the slide's reflection vectors") {
  // The slide-25 vectors, as printed
  const vec3 slide_r[3] = {{-0.7071f, 0, 0.7071f}, {0.35355f, -0.61237f, 0.7071f}, {0.35355f, 0.61237f, 0.7071f}};
  vec3 sum_u(0);
  for (int k = 0; k < 3; ++k) {
    const double phi = k * 2.0 * std::numbers::pi / 3.0;
    const vec3 d = kBasisDirections[k];
    CHECK(d.x == doctest::Approx(std::sin(std::numbers::pi / 4) * std::cos(phi)).epsilon(1e-7));
    CHECK(d.y == doctest::Approx(std::sin(std::numbers::pi / 4) * std::sin(phi)).epsilon(1e-7));
    CHECK(d.z == doctest::Approx(std::cos(std::numbers::pi / 4)).epsilon(1e-7));
    CHECK(kBasisCos[k] == doctest::Approx(std::cos(phi)).epsilon(1e-7));
    CHECK(kBasisSin[k] == doctest::Approx(std::sin(phi)).epsilon(1e-7));
    CHECK(glm::length(d) == doctest::Approx(1.0).epsilon(1e-7));
    // r_k is d_k mirrored about the normal, and equals the slide's vector to its 4-5 digits
    const vec3 r = kBasisReflections[k];
    CHECK(r == vec3(-d.x, -d.y, d.z));
    for (int c = 0; c < 3; ++c) CHECK(r[c] == doctest::Approx(slide_r[k][c]).epsilon(1e-4));
    sum_u += vec3(kBasisCos[k], kBasisSin[k], 0);
  }
  CHECK(std::fabs(sum_u.x) < 1e-7f);
  CHECK(std::fabs(sum_u.y) < 1e-7f);
}

TEST_CASE("Irradiance basis: a flat normal averages, a basis direction picks its own value") {
  const vec3 flat = irradiance_coefficients(vec3(0, 0, 1));
  for (int k = 0; k < 3; ++k) CHECK(flat[k] == doctest::Approx(1.0 / 3.0).epsilon(1e-7));
  // E(d_k) = ir_k / sqrt(2): the coefficients of d_k are (1/sqrt 2) e_k
  for (int k = 0; k < 3; ++k) {
    const vec3 c = irradiance_coefficients(kBasisDirections[k]);
    for (int m = 0; m < 3; ++m) CHECK(c[m] == doctest::Approx(m == k ? std::sqrt(0.5) : 0.0).epsilon(1e-6).scale(1));
  }
}

// A receiver with an arbitrary frame and one emitter in its front hemisphere.
struct SingleEmitter {
  std::vector<Sample> samples;
  dvec3 vhat;     // receiver to emitter
  dvec3 B;        // the emitter's exitance
  double g = 0;   // disk-to-point transfer
  double ci = 0;  // receiver cosine
};

SingleEmitter single_emitter() {
  SingleEmitter s;
  Sample receiver;
  receiver.position = vec3(0.3f, -0.2f, 0.1f);
  set_frame(receiver, vec3(0.2f, 0.3f, 0.9f));
  receiver.area = 0.01f;
  Sample emitter;
  // 35 degrees off the normal, at a tangential azimuth of ~50 degrees
  const dvec3 n(receiver.normal), t(receiver.tangent), b(receiver.bitangent);
  const double theta = 35 * std::numbers::pi / 180, phi = 50 * std::numbers::pi / 180;
  const dvec3 dir = std::sin(theta) * (std::cos(phi) * t + std::sin(phi) * b) + std::cos(theta) * n;
  emitter.position = receiver.position + vec3(1.7 * dir);
  set_frame(emitter, -vec3(dir) + vec3(0.2f, -0.1f, 0.05f));  // facing back, tilted
  emitter.area = 0.05f;
  emitter.emission = vec3(1, 2, 3);
  s.samples = {receiver, emitter};
  const dvec3 v = dvec3(emitter.position) - dvec3(receiver.position);
  const double r2 = glm::dot(v, v);
  s.vhat = v / std::sqrt(r2);
  s.B = dvec3(emitter.emission);
  s.g = emitter.area * -glm::dot(dvec3(emitter.normal), s.vhat) / (std::numbers::pi * r2 + emitter.area);
  s.ci = glm::dot(n, s.vhat);
  return s;
}

TEST_CASE("Three values: a single emitter gives sqrt(2) (d_k . v) B g, averaging to E_n") {
  ThreadPool pool(1);
  const SingleEmitter scene = single_emitter();
  SolveOptions options;
  options.fixed_iterations = 1;
  const SampleIrradiance got = solve(scene.samples, options, pool).irradiance[0];
  const Sample& receiver = scene.samples[0];
  for (int k = 0; k < 3; ++k) {
    const double cos_k = glm::dot(reference_direction(receiver, k), scene.vhat);
    for (int c = 0; c < 3; ++c)
      CHECK(got.ir[k][c] == approx_rel(std::sqrt(2.0) * cos_k * scene.B[c] * scene.g, 1e-5));
  }
  // The three values differ (the emitter is off-axis) but average to the normal irradiance
  CHECK(got.ir[0].x != approx_rel(got.ir[1].x, 1e-2));
  const vec3 en = received_along_normal(got);
  for (int c = 0; c < 3; ++c) CHECK(en[c] == approx_rel(scene.B[c] * scene.g * scene.ci, 1e-5));
}

TEST_CASE("Three values: irradiance_coefficients recovers the irradiance along a tilted normal") {
  ThreadPool pool(1);
  const SingleEmitter scene = single_emitter();
  SolveOptions options;
  options.fixed_iterations = 1;
  const SampleIrradiance got = solve(scene.samples, options, pool).irradiance[0];
  const Sample& receiver = scene.samples[0];
  const dvec3 t(receiver.tangent), b(receiver.bitangent), n(receiver.normal);
  // Shading normals tilted up to 60 degrees at several azimuths, all facing the emitter
  int tested = 0;
  for (double theta_deg : {0.0, 20.0, 40.0, 60.0})
    for (double phi_deg : {0.0, 45.0, 100.0, 200.0, 300.0}) {
      const double theta = theta_deg * std::numbers::pi / 180, phi = phi_deg * std::numbers::pi / 180;
      const dvec3 d_ts(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const dvec3 d_world = d_ts.x * t + d_ts.y * b + d_ts.z * n;
      const double cos_d = glm::dot(d_world, scene.vhat);
      if (cos_d <= 0.05) continue;  // the linear model is exact only without clamping
      ++tested;
      const vec3 e = irradiance_along(got.ir, vec3(d_ts));
      for (int c = 0; c < 3; ++c)
        CHECK(e[c] == approx_rel(scene.B[c] * scene.g * cos_d, 1e-5));
    }
  CHECK(tested >= 15);
}

}  // namespace
}  // namespace pbgi::gi
