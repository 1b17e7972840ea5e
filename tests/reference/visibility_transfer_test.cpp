// The PBGI transfer with ray-cast visibility against the PBGI brute force: the same where nothing
// is occluded, and a shadow where something is.
#include "reference/visibility_transfer.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "gi/sample_placement.h"
#include "reference_test_util.h"

namespace pbgi::reference {
namespace {
using namespace test;

// A white plate facing up under an emitting square facing down (and, with `blocker`, a grey
// square between them): the only pairs that exchange light see each other's fronts.
scenes::Scene plate_under_light(bool blocker) {
  scenes::Scene scene;
  scene.materials.push_back(scenes::plain_material("plate", vec3(0.7f), 0.0f, 1.0f));
  scene.materials.push_back(scenes::plain_material("light", vec3(0.3f), 0.0f, 1.0f, vec3(2.0f)));
  scene.materials.push_back(scenes::plain_material("blocker", vec3(0.5f), 0.0f, 1.0f));
  scene.primitives.push_back(horizontal_square(0.0f, 1.0f, true, 0));
  scene.primitives.push_back(horizontal_square(1.0f, 0.5f, false, 1));
  if (blocker) scene.primitives.push_back(horizontal_square(0.5f, 0.3f, false, 2));
  return scene;
}

float max_relative_difference(const std::vector<gi::SampleIrradiance>& a, const std::vector<gi::SampleIrradiance>& b,
                              float& largest) {
  float worst = 0;
  largest = 0;
  for (const auto& s : a)
    for (const vec3& v : s.ir) largest = std::max(largest, std::max(v.x, std::max(v.y, v.z)));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(a[i].ir[k][c] - b[i].ir[k][c]));
  return worst / largest;
}

TEST_CASE("Visibility transfer: where nothing occludes, the solve and the gather are the PBGI brute force's") {
  const scenes::Scene scene = plate_under_light(false);
  const gi::SampledScene sampled = gi::place_samples(scene, 600, {});
  REQUIRE(sampled.samples.size() > 300);
  ThreadPool pool(2);
  gi::SolveOptions options;
  options.fixed_iterations = 6;
  const VisibilityTransfer visibility(scene);
  const gi::SolveResult exact = visibility.solve(sampled.samples, options, pool, {}, {});
  const gi::SolveResult pbgi = gi::solve(sampled.samples, options, pool);
  float largest = 0;
  const float difference = max_relative_difference(exact.irradiance, pbgi.irradiance, largest);
  MESSAGE(sampled.samples.size() << " samples, " << visibility.rays() << " rays: largest value " << largest
                                  << ", largest difference / largest value " << difference);
  CHECK(largest > 0.5f);  // lit
  CHECK(difference < 1e-5f);
  CHECK(visibility.rays() > 0);
  // The same for receivers that did not take part (a gather at other points)
  std::vector<gi::Sample> receivers;
  for (float x : {-0.7f, 0.0f, 0.4f}) {
    gi::Sample r;
    r.position = vec3(x, 0.0f, 0.3f);
    r.normal = vec3(0, 1, 0);
    r.tangent = vec3(1, 0, 0);
    r.bitangent = vec3(0, 0, -1);
    receivers.push_back(r);
  }
  const auto exact_at = visibility.gather_at(receivers, sampled.samples, exact.irradiance, options, pool);
  const auto pbgi_at = gi::gather_at(receivers, sampled.samples, pbgi.irradiance, pool);
  CHECK(max_relative_difference(exact_at, pbgi_at, largest) < 1e-5f);
  CHECK(largest > 0.5f);
}

TEST_CASE("Visibility transfer: a blocker's shadow is exact where negative light only approximates it") {
  const scenes::Scene scene = plate_under_light(true);
  const gi::SampledScene sampled = gi::place_samples(scene, 800, {});
  ThreadPool pool(2);
  gi::SolveOptions options;
  options.fixed_iterations = 1;  // direct light only: no bounce, no negative light yet
  const VisibilityTransfer visibility(scene);
  const gi::SolveResult exact = visibility.solve(sampled.samples, options, pool, {}, {});
  const gi::SolveResult pbgi = gi::solve(sampled.samples, options, pool);
  // The plate's centre vertex (the fan's first vertex) is fully in the blocker's shadow:
  // the emitter's edge is seen at tan = 0.5 from it, the blocker covers up to tan = 0.6
  const std::size_t centre = sampled.first_sample[0];
  REQUIRE(sampled.samples[centre].position == vec3(0.0f));
  const vec3 lit = gi::received_along_normal(pbgi.irradiance[centre]);
  CHECK(lit.x > 0.5f);  // in PBGI's first iteration nothing casts a shadow
  CHECK(gi::received_along_normal(exact.irradiance[centre]).x == 0.0f);
  // And a 1 thread solve is the same bits
  ThreadPool one(1);
  const gi::SolveResult again = visibility.solve(sampled.samples, options, one, {}, {});
  REQUIRE(again.irradiance.size() == exact.irradiance.size());
  CHECK(std::memcmp(again.irradiance.data(), exact.irradiance.data(), exact.irradiance.size() * sizeof(gi::SampleIrradiance)) == 0);
}

}  // namespace
}  // namespace pbgi::reference
