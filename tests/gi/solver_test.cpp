// The solver against the literal equations, its iteration control, and determinism.
#include "gi/solver.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/thread_pool.h"
#include "gi_test_util.h"

namespace pbgi::gi {
namespace {
using namespace test;

TEST_CASE("Solver: matches the literal equations evaluated in double") {
  // 301 samples: not a multiple of the 8 lanes or of the receiver blocks
  const std::vector<Sample> samples = random_scene(301, 1);
  ThreadPool pool(2);
  const std::vector<SampleIrradiance> initial = some_initial(samples.size());
  SolveOptions options;
  options.fixed_iterations = 3;
  const SolveResult result = solve(samples, options, pool, {}, initial);
  const std::vector<Ir3> reference = reference_solve(samples, 3, to_reference(initial));
  // Float sums of ~300 terms with cancellation (negative light): ~1e-6 of the largest value
  const double error = max_abs_difference(result.irradiance, reference), scale = max_abs(reference);
  MESSAGE("largest |float - double| = " << error << " of values up to " << scale);
  CHECK(scale > 0.1);
  CHECK(error < 1e-5 * scale);
}

TEST_CASE("Convergence: stops at the first iteration whose residual is below the tolerance") {
  Sample material;
  material.reflectance = vec3(0.7f, 0.5f, 0.3f);
  material.emission = vec3(1);
  const std::vector<Sample> samples = inward_cube(5, material);
  ThreadPool pool(2);
  SolveOptions options;
  options.tolerance = 1e-4f;
  const SolveResult result = solve(samples, options, pool);
  MESSAGE("rho 0.7 furnace: " << result.stats.iterations << " iterations, residual " << result.stats.residual);
  CHECK(result.stats.residual < options.tolerance);
  CHECK(result.stats.iterations > 5);
  CHECK(result.stats.iterations < options.max_iterations);
  CHECK(result.stats.seconds > 0);
  // One iteration fewer was not converged yet
  SolveOptions fewer;
  fewer.fixed_iterations = result.stats.iterations - 1;
  const SolveResult before = solve(samples, fewer, pool);
  CHECK(before.stats.residual >= options.tolerance);
  // The iteration cap is honoured
  SolveOptions capped;
  capped.max_iterations = 3;
  capped.tolerance = 1e-9f;
  CHECK(solve(samples, capped, pool).stats.iterations == 3);
}

TEST_CASE("Convergence: fixed_iterations runs exactly N iterations and reports each") {
  const std::vector<Sample> samples = random_scene(100, 2);
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 6;
  options.tolerance = 10.0f;  // would stop after one iteration without fixed_iterations
  std::vector<int> seen;
  std::vector<SampleIrradiance> last;
  const SolveResult result = solve(samples, options, pool, [&](int iteration, std::span<const SampleIrradiance> ir) {
    seen.push_back(iteration);
    last.assign(ir.begin(), ir.end());
  });
  CHECK(result.stats.iterations == 6);
  CHECK(seen == std::vector<int>{1, 2, 3, 4, 5, 6});
  CHECK(bit_identical(last, result.irradiance));
}

TEST_CASE("Convergence: iteration 1 is direct light from emitters only, iteration 2 adds more") {
  const std::vector<Sample> samples = random_scene(200, 3);
  ThreadPool pool(2);
  SolveOptions one;
  one.fixed_iterations = 1;
  const SolveResult first = solve(samples, one, pool);
  // Direct light alone: the same scene without reflection and shadows, in double
  std::vector<Sample> emitters_only = samples;
  for (Sample& s : emitters_only) {
    s.reflectance = vec3(0);
    s.shadow = 0;
  }
  const std::vector<Ir3> direct = reference_solve(emitters_only, 1);
  CHECK(max_abs_difference(first.irradiance, direct) < 1e-5 * max_abs(direct));
  SolveOptions two;
  two.fixed_iterations = 2;
  const SolveResult second = solve(samples, two, pool);
  CHECK(max_abs_difference(second.irradiance, direct) > 1e-3 * max_abs(direct));
}

TEST_CASE("Convergence: starting from a converged result, one iteration suffices") {
  Sample material;
  material.reflectance = vec3(0.6f);
  material.emission = vec3(2);
  const std::vector<Sample> samples = inward_cube(5, material);
  ThreadPool pool(2);
  SolveOptions options;
  options.tolerance = 1e-5f;
  const SolveResult cold = solve(samples, options, pool);
  options.tolerance = 1e-4f;
  const SolveResult warm = solve(samples, options, pool, {}, cold.irradiance);
  CHECK(cold.stats.iterations > 10);
  CHECK(warm.stats.iterations == 1);
  CHECK(warm.stats.residual < 1e-4f);
}

// A closed room (floor, ceiling, four walls, rho 0.5) lit by a small downward light under the
// ceiling, with a two-sided occluder slab above the floor's middle.
std::vector<Sample> shadowed_room() {
  std::vector<Sample> s;
  Sample wall;
  wall.reflectance = vec3(0.5f);
  add_quad(s, {0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 16, 16, wall);      // floor, +z
  add_quad(s, {0, 0, 2}, {0, 2, 0}, {2, 0, 0}, 16, 16, wall);      // ceiling, -z
  add_quad(s, {-2, 0, 1}, {0, 2, 0}, {0, 0, 1}, 16, 8, wall);      // +x
  add_quad(s, {2, 0, 1}, {0, 0, 1}, {0, 2, 0}, 16, 8, wall);       // -x
  add_quad(s, {0, -2, 1}, {0, 0, 1}, {2, 0, 0}, 16, 8, wall);      // +y
  add_quad(s, {0, 2, 1}, {2, 0, 0}, {0, 0, 1}, 16, 8, wall);       // -y
  add_quad(s, {0, 0, 1.0f}, {0.75f, 0, 0}, {0, 0.75f, 0}, 6, 6, wall);  // slab top, +z
  add_quad(s, {0, 0, 0.98f}, {0, 0.75f, 0}, {0.75f, 0, 0}, 6, 6, wall); // slab bottom, -z
  Sample light;
  light.emission = vec3(10);
  add_quad(s, {0, 0, 1.95f}, {0, 0.5f, 0}, {0.5f, 0, 0}, 6, 6, light);  // facing -z
  return s;
}

// Measured on this room: with plain Jacobi the floor under the slab changes direction at every
// one of its first 8 iteration-to-iteration changes (shadows overshoot, then the negative light of
// surfaces that received too little light overshoots back) and converges in 20 iterations; with
// damping 0.6 (Bunnell 2005's blend) it changes direction once and takes 28. Both reach the same
// fixed point.
TEST_CASE("Damping: negative light makes plain Jacobi oscillate, damped Jacobi reaches the same fixed point") {
  const std::vector<Sample> samples = shadowed_room();
  const std::size_t centre = 7 * 16 + 7;  // a floor cell under the slab
  ThreadPool pool(2);
  const auto sign_flips = [&](float damping, SolveResult& result) {
    SolveOptions options;
    options.tolerance = 1e-6f;
    options.damping = damping;
    std::vector<float> history{0};
    result = solve(samples, options, pool, [&](int, std::span<const SampleIrradiance> ir) {
      history.push_back(received_along_normal(ir[centre]).x);
    });
    int flips = 0;
    for (std::size_t k = 2; k < history.size() && k < 10; ++k)
      flips += (history[k] - history[k - 1]) * (history[k - 1] - history[k - 2]) < 0;
    return flips;
  };
  SolveResult plain, damped;
  const int plain_flips = sign_flips(1.0f, plain), damped_flips = sign_flips(0.6f, damped);
  MESSAGE("first 8 changes at the floor centre: " << plain_flips << " sign flips plain (" << plain.stats.iterations
                                                  << " iterations), " << damped_flips << " damped 0.6 ("
                                                  << damped.stats.iterations << " iterations)");
  CHECK(plain.stats.residual < 1e-6f);
  CHECK(damped.stats.residual < 1e-6f);
  CHECK(plain_flips >= 6);
  CHECK(damped_flips <= 1);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, double(std::fabs(plain.irradiance[i].ir[k].x - damped.irradiance[i].ir[k].x)));
      scale = std::max(scale, double(std::fabs(plain.irradiance[i].ir[k].x)));
    }
  CHECK(worst < 1e-4 * scale);
}

TEST_CASE("Determinism: bit-identical results for pools of 1, 2, 3 and 8 threads") {
  const std::vector<Sample> samples = random_scene(1003, 4);
  const std::vector<SampleIrradiance> initial = some_initial(samples.size());
  SolveOptions options;
  options.fixed_iterations = 4;
  options.damping = 0.7f;
  ThreadPool one(1);
  const SolveResult expected = solve(samples, options, one, {}, initial);
  for (unsigned threads : {2u, 3u, 8u}) {
    ThreadPool pool(threads);
    CAPTURE(threads);
    const SolveResult got = solve(samples, options, pool, {}, initial);
    CHECK(bit_identical(got.irradiance, expected.irradiance));
    CHECK(got.stats.residual == expected.stats.residual);
  }
}

TEST_CASE("Determinism: every kernel width gives exactly the scalar kernel's bits, with and without groups") {
  std::vector<int> widths = {4, 0};
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) widths.push_back(8);
  else MESSAGE("no AVX2 on this CPU: only the 4-wide kernel exists here");
#endif
  const std::vector<Sample> samples = with_groups(random_scene(517, 5), 3);
  const std::vector<SampleIrradiance> initial = some_initial(samples.size());
  ThreadPool pool(2);
  for (const GroupDependencies& dependencies : {GroupDependencies{}, mixed_dependencies()}) {
    CAPTURE(dependencies.weight.size());
    SolveOptions options;
    options.fixed_iterations = 3;
    options.dependencies = dependencies;
    options.vector_width = 1;
    const SolveResult scalar = solve(samples, options, pool, {}, initial);
    for (int width : widths) {
      CAPTURE(width);
      options.vector_width = width;
      CHECK(bit_identical(scalar.irradiance, solve(samples, options, pool, {}, initial).irradiance));
    }
  }
}

TEST_CASE("Solver: degenerate inputs") {
  ThreadPool pool(2);
  SolveOptions options;
  const SolveResult empty = solve({}, options, pool);
  CHECK(empty.irradiance.empty());
  CHECK(empty.stats.iterations == 0);
  // A lone emitter receives nothing; coincident samples do not see each other
  Sample lone;
  lone.area = 1;
  lone.emission = vec3(1);
  const std::vector<Sample> pair{lone, lone};
  const SolveResult result = solve(pair, options, pool);
  CHECK(result.stats.iterations == 1);
  CHECK(result.stats.residual == 0);
  for (const SampleIrradiance& s : result.irradiance)
    for (const vec3& v : s.ir) CHECK(v == vec3(0));
}

TEST_CASE("Form-factor sums: disks larger than their distance are scaled to a sum of 1, so the solve converges") {
  // Two facing 6 x 6 grids of unit disks 0.05 apart: each receiver's disk-approximation sum is
  // far above 1 (the disk opposite alone gives 1 / (1 + pi 0.0025)), which made plain Jacobi
  // diverge before the scaling. Both grids reflect 0.9 and emit 1.
  std::vector<Sample> samples;
  for (int side = 0; side < 2; ++side)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) {
        Sample s;
        s.position = vec3(x * 0.3f, y * 0.3f, side * 0.05f);
        s.normal = vec3(0, 0, side ? -1.0f : 1.0f);
        s.tangent = vec3(1, 0, 0);
        s.bitangent = glm::cross(s.normal, s.tangent);
        s.area = 1.0f;
        s.reflectance = vec3(0.9f);
        s.emission = vec3(1.0f);
        samples.push_back(s);
      }
  ThreadPool pool(2);
  SolveOptions options;
  options.max_iterations = 400;
  const SolveResult result = solve(samples, options, pool);
  CHECK(result.stats.iterations < 400);
  CHECK(result.stats.residual < options.tolerance);
  // With every form-factor sum at most 1, nothing can exceed the closed-enclosure value E / (1 - rho).
  for (const auto& s : result.irradiance) {
    CHECK(received_along_normal(s).x <= 1.0f / (1.0f - 0.9f) * 1.0001f);
    CHECK(received_along_normal(s).x > 0.0f);
  }
}

}  // namespace
}  // namespace pbgi::gi
