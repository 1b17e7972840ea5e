// Group dependencies in the brute-force solver (slides 33-34, gi/group_dependencies.h): against
// the literal weighted equations, the no-table path bit for bit, and determinism.
#include <doctest/doctest.h>

#include <vector>

#include "core/thread_pool.h"
#include "gi/solver.h"
#include "gi_test_util.h"

namespace pbgi::gi {
namespace {
using namespace test;

TEST_CASE("Groups: the solve matches the literal weighted equations evaluated in double") {
  const std::vector<Sample> samples = with_groups(random_scene(301, 1), 3);
  ThreadPool pool(2);
  const std::vector<SampleIrradiance> initial = some_initial(samples.size());
  SolveOptions options;
  options.fixed_iterations = 3;
  options.dependencies = mixed_dependencies();
  const SolveResult result = solve(samples, options, pool, {}, initial);
  const std::vector<Ir3> reference = reference_solve(samples, 3, to_reference(initial), options.dependencies);
  const double error = max_abs_difference(result.irradiance, reference), scale = max_abs(reference);
  MESSAGE("largest |float - double| = " << error << " of values up to " << scale);
  CHECK(scale > 0.1);
  CHECK(error < 1e-5 * scale);
  // The weights matter: the unweighted equations are far from the result
  const std::vector<Ir3> unweighted = reference_solve(samples, 3, to_reference(initial));
  CHECK(max_abs_difference(result.irradiance, unweighted) > 1e-2 * scale);
}

TEST_CASE("Groups: gather_at weights what each receiver gathers by its group") {
  const std::vector<Sample> samples = with_groups(random_scene(203, 2), 3);
  ThreadPool pool(2);
  const std::vector<SampleIrradiance> solved = some_initial(samples.size());
  const GroupDependencies dependencies = mixed_dependencies();
  const std::vector<SampleIrradiance> got = gather_at(samples, samples, solved, pool, dependencies);
  const std::vector<Ir3> reference = reference_step(samples, to_reference(solved), dependencies);
  CHECK(max_abs_difference(got, reference) < 1e-5 * max_abs(reference));
}

TEST_CASE("Groups: an empty table and a table of ones give exactly the bits of the solve without groups") {
  const std::vector<Sample> grouped = with_groups(random_scene(301, 3), 3);
  std::vector<Sample> ungrouped = grouped;
  for (Sample& s : ungrouped) s.group = 0;
  const std::vector<SampleIrradiance> initial = some_initial(grouped.size());
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 3;
  const SolveResult plain = solve(ungrouped, options, pool, {}, initial);
  CHECK(bit_identical(plain.irradiance, solve(grouped, options, pool, {}, initial).irradiance));
  options.dependencies = GroupDependencies::uniform(3);
  CHECK(bit_identical(plain.irradiance, solve(grouped, options, pool, {}, initial).irradiance));
  CHECK(bit_identical(gather_at(ungrouped, ungrouped, initial, pool),
                      gather_at(grouped, grouped, initial, pool, GroupDependencies::uniform(3))));
}

TEST_CASE("Groups: bit-identical results for pools of 1 and 3 threads") {
  const std::vector<Sample> samples = with_groups(random_scene(517, 4), 3);
  const std::vector<SampleIrradiance> initial = some_initial(samples.size());
  SolveOptions options;
  options.fixed_iterations = 3;
  options.dependencies = mixed_dependencies();
  ThreadPool one(1), three(3);
  CHECK(bit_identical(solve(samples, options, one, {}, initial).irradiance,
                      solve(samples, options, three, {}, initial).irradiance));
}

TEST_CASE("Groups: a group that depends on nothing with light receives exactly zero") {
  // Group 1 has no emitters of its own and weight 0 on group 0, which holds every emitter
  std::vector<Sample> samples = with_groups(random_scene(160, 5), 2);
  for (Sample& s : samples)
    if (s.group == 1) s.emission = vec3(0);
  GroupDependencies dependencies;
  dependencies.groups = 2;
  dependencies.weight = {1.0f, 1.0f, 0.0f, 1.0f};
  ThreadPool pool(2);
  SolveOptions options;
  options.dependencies = dependencies;
  const SolveResult result = solve(samples, options, pool);
  double group0 = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const vec3 r = received_along_normal(result.irradiance[i]);
    if (samples[i].group == 1) {
      CHECK(r == vec3(0));
    } else {
      group0 += std::fabs(r.x) + std::fabs(r.y) + std::fabs(r.z);
    }
  }
  CHECK(group0 > 0);
}

}  // namespace
}  // namespace pbgi::gi
