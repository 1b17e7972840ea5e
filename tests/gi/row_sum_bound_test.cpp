// The absolute row-sum bound (gi/solver.h "Absolute row sums", gi/gather_scaling.h): a case like
// Khronos BoxAnimated's that diverged without it converges with it, in both solvers; direct light
// is not scaled; receivers within the bound keep their bits.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/thread_pool.h"
#include "gi/gather_scaling.h"
#include "gi/hierarchical_solver.h"
#include "gi/solver.h"
#include "gi_test_util.h"

namespace pbgi::gi {
namespace {
using namespace test;

constexpr float kRho = 0.8f;

// A thin two-sided slab between a floor and a ceiling, each gap 0.01, sampled by aligned 5 x 5
// grids of unit-area disks (radius 0.56, 56 times the gap), as BoxAnimated's inner box sits in
// its outer box's hollow. A floor sample sees the slab bottom's front and the ceiling's front
// (rho each) and the slab top's back (shadow 1), each with a form factor of almost 1: an
// absolute row sum near 2.6 with a net sum near 1. The mode where floor and ceiling (and slab
// bottom and top) are opposite has the eigenvalue (-rho - sqrt(rho^2 + 4 rho (rho + 1))) / 2
// = -1.67: the iteration diverges without the bound. The floor emits 1, so that mode is excited.
std::vector<Sample> sandwich() {
  Sample floor_material;
  floor_material.reflectance = vec3(kRho);
  floor_material.emission = vec3(1.0f);
  Sample material;
  material.reflectance = vec3(kRho);
  std::vector<Sample> out;
  const float gap = 0.01f;
  const vec3 centre(2.5f, 2.5f, 0.0f), hu(2.5f, 0, 0), hv(0, 2.5f, 0), up(0, 0, 1);
  add_quad(out, centre, hu, hv, 5, 5, floor_material);                // floor, facing +z
  add_quad(out, centre + gap * up, hv, hu, 5, 5, material);           // slab bottom, -z
  add_quad(out, centre + 2.0f * gap * up, hu, hv, 5, 5, material);    // slab top, +z
  add_quad(out, centre + 3.0f * gap * up, hv, hu, 5, 5, material);    // ceiling, -z
  return out;
}

float max_abs_value(const std::vector<SampleIrradiance>& values) {
  float m = 0;
  for (const SampleIrradiance& s : values)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) m = std::max(m, std::fabs(s.ir[k][c]));
  return m;
}

using Solver = SolveResult (*)(std::span<const Sample>, const SolveOptions&, ThreadPool&);
SolveResult brute(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool) {
  return solve(samples, options, pool);
}
SolveResult hierarchy(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool) {
  return HierarchicalSolver().solve(samples, options, pool);
}
const std::pair<std::string, Solver> kSolvers[] = {{"brute force", brute}, {"hierarchy", hierarchy}};

TEST_CASE("Row-sum bound: a thin slab between two walls diverged without the bound and converges with it") {
  const std::vector<Sample> samples = sandwich();
  ThreadPool pool(2);
  for (const auto& entry : kSolvers) {
    // (Not a structured binding: CAPTURE's lambda cannot capture one before Clang 16)
    const std::string& name = entry.first;
    const Solver solver = entry.second;
    CAPTURE(name);
    // Without the bound: the largest value grows by about 1.67 per iteration
    SolveOptions unbounded;
    unbounded.row_sum_bound = RowSumBound::Never;
    unbounded.fixed_iterations = 60;
    const SolveResult diverged = solver(samples, unbounded, pool);
    SolveOptions one_iteration;
    one_iteration.fixed_iterations = 1;
    const float direct = max_abs_value(solver(samples, one_iteration, pool).irradiance);
    MESSAGE(name << " without the bound: max |E| " << max_abs_value(diverged.irradiance) << " after 60 iterations"
                 << " (direct light " << direct << "), bounded rows " << diverged.stats.bounded_rows);
    CHECK(diverged.stats.bounded_rows == 0);
    CHECK(max_abs_value(diverged.irradiance) > 1e6f * direct);

    // With it: the floor and ceiling rows are bounded, the slab's are not (they see one front
    // each); Gershgorin with row sums <= 63/64 keeps every value within 64 times the direct light
    SolveOptions always;
    always.row_sum_bound = RowSumBound::Always;
    const SolveResult converged = solver(samples, always, pool);
    MESSAGE(name << " with the bound: " << converged.stats.iterations << " iterations, residual "
                 << converged.stats.residual << ", bounded rows " << converged.stats.bounded_rows << " of "
                 << samples.size() << ", max |E| " << max_abs_value(converged.irradiance));
    CHECK(converged.stats.residual < SolveOptions{}.tolerance);
    CHECK(converged.stats.bounded_rows == 50);
    CHECK(max_abs_value(converged.irradiance) < direct / (1.0f - kRowSumBound));
    for (const SampleIrradiance& s : converged.irradiance) CHECK(std::isfinite(received_along_normal(s).x));
    CHECK(converged.stats.row_sums_bounded);
    CHECK(converged.stats.discarded_iterations == 0);

    // The default (WhereDiverging): the unbounded attempt is seen to diverge at iteration 8 and
    // the solve starts again with the bound: the bits of Always
    const SolveResult adaptive = solver(samples, SolveOptions{}, pool);
    CHECK(adaptive.stats.row_sums_bounded);
    CHECK(adaptive.stats.discarded_iterations == 8);
    CHECK(adaptive.stats.iterations == converged.stats.iterations);
    CHECK(bit_identical(adaptive.irradiance, converged.irradiance));
  }
}

TEST_CASE("Row-sum bound: where the unbounded iteration converges, the default solve has no bound") {
  // The Cornell box's case (gi/solver.h "Divergence"): rows above the bound in an iteration that
  // converges without it. The sandwich at rho = 0.3 keeps the unbounded spectral radius below 1
  // (the mode's eigenvalue (-rho - sqrt(rho^2 + 4 rho (rho + 1))) / 2 = -0.82): Always bounds
  // its floor and ceiling, the default leaves them.
  std::vector<Sample> samples = sandwich();
  for (Sample& s : samples) s.reflectance = vec3(0.3f);
  ThreadPool pool(2);
  for (const auto& entry : kSolvers) {
    const std::string& name = entry.first;
    const Solver solver = entry.second;
    CAPTURE(name);
    SolveOptions always, never;
    always.row_sum_bound = RowSumBound::Always;
    never.row_sum_bound = RowSumBound::Never;
    const SolveResult with = solver(samples, always, pool), without = solver(samples, never, pool);
    const SolveResult adaptive = solver(samples, SolveOptions{}, pool);
    MESSAGE(name << ": bounded " << with.stats.bounded_rows << " rows, " << with.stats.iterations
                 << " iterations; unbounded " << without.stats.iterations << " iterations");
    REQUIRE(with.stats.bounded_rows > 0);
    REQUIRE(without.stats.residual < never.tolerance);
    CHECK_FALSE(adaptive.stats.row_sums_bounded);
    CHECK(adaptive.stats.discarded_iterations == 0);
    CHECK(adaptive.stats.bounded_rows == 0);
    CHECK(bit_identical(adaptive.irradiance, without.irradiance));
    // The bound takes light from the floor: the unbounded (default) floor is brighter
    double floor_with = 0, floor_without = 0;
    for (std::size_t i = 0; i < 25; ++i) {
      floor_with += received_along_normal(with.irradiance[i]).x;
      floor_without += received_along_normal(without.irradiance[i]).x;
    }
    CHECK(floor_without > floor_with);
  }
}

TEST_CASE("Row-sum bound: direct light is not scaled") {
  // Iteration 1 from R = 0 is direct light only: the same with and without the bound (up to the
  // rounding of bounce G + (scale - bounce) D, with G = D), while iteration 2 differs
  const std::vector<Sample> samples = sandwich();
  ThreadPool pool(2);
  for (const auto& entry : kSolvers) {
    // (Not a structured binding: CAPTURE's lambda cannot capture one before Clang 16)
    const std::string& name = entry.first;
    const Solver solver = entry.second;
    CAPTURE(name);
    SolveOptions bounded, unbounded;
    bounded.row_sum_bound = RowSumBound::Always;
    bounded.fixed_iterations = unbounded.fixed_iterations = 1;
    unbounded.row_sum_bound = RowSumBound::Never;
    const SolveResult with = solver(samples, bounded, pool), without = solver(samples, unbounded, pool);
    const double direct = max_abs_value(without.irradiance);
    REQUIRE(direct > 0.5);
    CHECK(max_abs_difference(with.irradiance, to_reference(without.irradiance)) <= 1e-6 * direct);
    bounded.fixed_iterations = unbounded.fixed_iterations = 2;
    const SolveResult with2 = solver(samples, bounded, pool), without2 = solver(samples, unbounded, pool);
    CHECK(max_abs_difference(with2.irradiance, to_reference(without2.irradiance)) > 0.01 * direct);
  }
}

// Two facing 6 x 6 grids of unit disks 0.05 apart, reflecting 0.9 (tests/gi/solver_test.cpp
// "Form-factor sums"): net sums above 3, so the net scaling applies, but no negative light, so
// every absolute row sum is 0.9 after it; and, far from them (a receiver that sees the grids'
// backs and fronts in its hemisphere would gather 1.9 times their form factor), a random scene
// whose sums are small.
std::vector<Sample> within_bound_scene() {
  std::vector<Sample> samples = random_scene(150, 11);
  Sample material;
  material.reflectance = vec3(0.9f);
  material.emission = vec3(1.0f);
  const std::size_t grids = samples.size();
  add_quad(samples, {0.75f, 0.75f, 20.0f}, {0.9f, 0, 0}, {0, 0.9f, 0}, 6, 6, material);
  add_quad(samples, {0.75f, 0.75f, 20.05f}, {0, 0.9f, 0}, {0.9f, 0, 0}, 6, 6, material);
  for (std::size_t i = grids; i < samples.size(); ++i) samples[i].area = 1.0f;
  return samples;
}

TEST_CASE("Row-sum bound: where every row sum is within the bound the bits are those without it") {
  const std::vector<Sample> samples = within_bound_scene();
  ThreadPool pool(2);
  SolveOptions bounded, unbounded;
  bounded.row_sum_bound = RowSumBound::Always;
  unbounded.row_sum_bound = RowSumBound::Never;
  const SolveResult brute_with = solve(samples, bounded, pool), brute_without = solve(samples, unbounded, pool);
  CHECK(brute_with.stats.bounded_rows == 0);
  CHECK(brute_with.stats.iterations > 5);
  CHECK(bit_identical(brute_with.irradiance, brute_without.irradiance));
  HierarchicalSolver tree_with, tree_without;
  const SolveResult hierarchy_with = tree_with.solve(samples, bounded, pool);
  const SolveResult hierarchy_without = tree_without.solve(samples, unbounded, pool);
  CHECK(hierarchy_with.stats.bounded_rows == 0);
  CHECK(bit_identical(hierarchy_with.irradiance, hierarchy_without.irradiance));
  // gather_at: the same
  const std::vector<Sample> receivers = random_scene(40, 12);
  CHECK(bit_identical(gather_at(receivers, samples, brute_with.irradiance, pool, {}, 0, true),
                      gather_at(receivers, samples, brute_with.irradiance, pool, {}, 0, false)));
  CHECK(bit_identical(tree_with.gather_at(receivers, samples, hierarchy_with.irradiance, bounded, pool),
                      tree_with.gather_at(receivers, samples, hierarchy_with.irradiance, unbounded, pool)));
}

TEST_CASE("Row-sum bound: one gather changes exactly the bounded receivers") {
  // The sandwich next to the scene within the bound (far apart, so each sees little of the
  // other): gathering the same solved values, a receiver either keeps its bits or is bounded
  std::vector<Sample> samples = within_bound_scene();
  for (Sample s : sandwich()) {
    s.position += vec3(20.0f, 0.0f, 0.0f);
    samples.push_back(s);
  }
  ThreadPool pool(2);
  SolveOptions always;
  always.row_sum_bound = RowSumBound::Always;
  const SolveResult solved = solve(samples, always, pool);
  CHECK(solved.stats.bounded_rows == 50);
  const std::vector<SampleIrradiance> with = gather_at(samples, samples, solved.irradiance, pool, {}, 0, true);
  const std::vector<SampleIrradiance> without = gather_at(samples, samples, solved.irradiance, pool, {}, 0, false);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    changed += !bit_identical({with[i]}, {without[i]});
  CHECK(changed == solved.stats.bounded_rows);
}

TEST_CASE("Gather scaling: the net scale, the bound, and the direct light kept") {
  // Row sums as the row-sum gather returns them: channel 0 net, channel 1 absolute
  auto row_sums = [](float net, float absolute) {
    SampleIrradiance s;
    for (int k = 0; k < 3; ++k) s.ir[k] = vec3(net, absolute, 0.0f);
    return s;
  };
  GatherScaling scaling(3, true);
  scaling.measure(0, row_sums(0.7f, 0.9f));  // within both: untouched
  scaling.measure(1, row_sums(2.0f, 1.5f));  // net 2 halves the absolute sum to 0.75: scale only
  scaling.measure(2, row_sums(0.8f, 3.0f));  // bounded: bounce times (63/64) / 3
  const std::vector<std::size_t>& bounded = scaling.collect_bounded();
  REQUIRE(bounded == std::vector<std::size_t>{2});
  SampleIrradiance direct;
  for (int k = 0; k < 3; ++k) direct.ir[k] = vec3(1.0f, 2.0f, 3.0f);
  scaling.set_direct(2, direct);

  SampleIrradiance g;
  for (int k = 0; k < 3; ++k) g.ir[k] = vec3(5.0f, -1.0f, 0.25f);
  SampleIrradiance g0 = g, g1 = g, g2 = g;
  scaling.apply(0, g0);
  scaling.apply(1, g1);
  scaling.apply(2, g2);
  CHECK(bit_identical({g0}, {g}));
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) {
      CHECK(g1.ir[k][c] == g.ir[k][c] * 0.5f);
      const double bounce = kRowSumBound / 3.0;
      CHECK(g2.ir[k][c] == doctest::Approx(direct.ir[k][c] + bounce * (g.ir[k][c] - direct.ir[k][c])).epsilon(1e-6));
    }
}

}  // namespace
}  // namespace pbgi::gi
