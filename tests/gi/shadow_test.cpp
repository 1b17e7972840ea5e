// Shadows from negative light (slides 10 and 26): an occluder between an area light and a floor
// darkens the floor beneath it without any visibility test.
//
// Scene (z up): a 1 x 1 light at z = 2 facing down (8 x 8 samples, E = 10), a 4 x 4 floor at z = 0
// facing up (32 x 32 samples, rho = 0.5), and optionally a 1.5 x 1.5 occluder at z = 1 facing up
// (8 x 8 samples, rho = 0.5). Seen from the floor's centre the occluder (half-angle 36.9 deg)
// hides the whole light (14 deg): with true visibility the umbra is |x|, |y| <= 1 and the
// penumbra reaches the floor's edge at 2.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/thread_pool.h"
#include "gi/solver.h"
#include "gi_test_util.h"

namespace pbgi::gi {
namespace {
using namespace test;

constexpr int kFloorCells = 32;
constexpr float kFloorHalf = 2.0f;

struct ShadowScene {
  std::vector<Sample> samples;
  std::size_t floor_begin = 0;  // the floor's samples come first, row-major from (-2, -2)
};

ShadowScene shadow_scene(bool occluder, float occluder_shadow, float floor_rho = 0.5f, float occluder_rho = 0.5f) {
  ShadowScene scene;
  Sample floor;
  floor.reflectance = vec3(floor_rho);
  add_quad(scene.samples, {0, 0, 0}, {kFloorHalf, 0, 0}, {0, kFloorHalf, 0}, kFloorCells, kFloorCells, floor);
  Sample light;
  light.emission = vec3(10);
  light.shadow = 1;
  add_quad(scene.samples, {0, 0, 2}, {0, 0.5f, 0}, {0.5f, 0, 0}, 8, 8, light);  // facing -z
  if (occluder) {
    Sample blocker;
    blocker.reflectance = vec3(occluder_rho);
    blocker.shadow = occluder_shadow;
    add_quad(scene.samples, {0, 0, 1}, {0.75f, 0, 0}, {0, 0.75f, 0}, 8, 8, blocker);  // facing +z
  }
  return scene;
}

// Floor irradiance along the normal at cell (x, y) of the 32 x 32 grid.
float floor_value(const SolveResult& result, int x, int y) {
  return received_along_normal(result.irradiance[static_cast<std::size_t>(y) * kFloorCells + x]).x;
}
// The four cells around the floor's centre, averaged.
float floor_centre(const SolveResult& result) {
  const int c = kFloorCells / 2;
  return 0.25f * (floor_value(result, c - 1, c - 1) + floor_value(result, c, c - 1) +
                  floor_value(result, c - 1, c) + floor_value(result, c, c));
}

TEST_CASE("Shadow: an occluder darkens the floor beneath it, with shadow intensity 0 it does not") {
  ThreadPool pool(2);
  SolveOptions options;
  options.tolerance = 1e-5f;
  const SolveResult open = solve(shadow_scene(false, 1).samples, options, pool);
  const SolveResult shadowed = solve(shadow_scene(true, 1).samples, options, pool);
  const SolveResult no_shadow = solve(shadow_scene(true, 0).samples, options, pool);
  const float open_centre = floor_centre(open), shadowed_centre = floor_centre(shadowed);
  const float no_shadow_centre = floor_centre(no_shadow);
  // Far from the occluder: the middle of the floor's +x edge
  const float shadowed_edge = floor_value(shadowed, kFloorCells - 1, kFloorCells / 2);
  MESSAGE("floor centre: no occluder " << open_centre << ", occluder " << shadowed_centre
                                       << ", occluder with shadow 0 " << no_shadow_centre
                                       << "; floor edge with occluder " << shadowed_edge);
  // Measured: 0.012 under the occluder against 0.732 without it, 0.154 at the edge
  CHECK(shadowed_centre < 0.1f * open_centre);
  CHECK(shadowed_centre < shadowed_edge);
  CHECK(no_shadow_centre == approx_rel(open_centre, 1e-5));
}

// Direct light at a floor point with true visibility: light samples whose segment to the point
// crosses the occluder square (|x|, |y| <= 0.75 at z = 1) are dropped.
double ray_cast_direct(const std::vector<Sample>& samples, std::size_t light_begin, std::size_t light_end,
                       const Sample& floor_point) {
  double sum = 0;
  const dvec3 p(floor_point.position);
  for (std::size_t j = light_begin; j < light_end; ++j) {
    const Sample& light = samples[j];
    const dvec3 v = dvec3(light.position) - p;
    const double r2 = glm::dot(v, v);
    const dvec3 vhat = v / std::sqrt(r2);
    const double t = (1.0 - p.z) / v.z;
    const dvec3 hit = p + t * v;
    if (std::fabs(hit.x) <= 0.75 && std::fabs(hit.y) <= 0.75) continue;
    const double g = light.area * vhat.z / (std::numbers::pi * r2 + light.area);  // light faces -z
    sum += double(light.emission.x) * g * vhat.z;
  }
  return sum;
}

// Negative light is a Lambertian emitter of -R behind the occluder, not a blocked ray, so it
// cannot cancel direct light exactly (slide 26: "light leakage"): it is nearly exact under the
// occluder's middle and leaks light into the umbra's rim, where the shadow's negative light is
// spread over too wide a solid angle. The floor has rho = 0 here so only direct light and the
// shadow remain. Measured along the row y ~ 0: |ours - ray cast| = 0.012 at the centre (1.6% of
// the unoccluded 0.732), at most 0.19 (26%) at the umbra's rim x ~ 1.06. The bounds below catch
// a shadow that vanishes, doubles, or shifts.
TEST_CASE("Negative light: close to a ray-cast shadow under the occluder, leaking at the umbra's rim") {
  ThreadPool pool(2);
  const ShadowScene scene = shadow_scene(true, 1, /*floor_rho=*/0, /*occluder_rho=*/0);
  const std::size_t light_begin = kFloorCells * kFloorCells, light_end = light_begin + 64;
  SolveOptions options;
  options.tolerance = 1e-6f;
  const SolveResult result = solve(scene.samples, options, pool);
  const float open_centre = floor_centre(solve(shadow_scene(false, 1, 0, 0).samples, options, pool));
  double worst = 0, centre_error = 0;
  const int row = kFloorCells / 2;
  for (int x = 0; x < kFloorCells; ++x) {
    const std::size_t i = static_cast<std::size_t>(row) * kFloorCells + x;
    const double ours = received_along_normal(result.irradiance[i]).x;
    const double reference = ray_cast_direct(scene.samples, light_begin, light_end, scene.samples[i]);
    worst = std::max(worst, std::fabs(ours - reference));
    if (x == kFloorCells / 2) centre_error = std::fabs(ours - reference);
  }
  MESSAGE("|negative light - ray cast| at the centre " << centre_error << ", worst on the row " << worst
                                                        << ", unoccluded centre " << open_centre);
  CHECK(centre_error < 0.03 * open_centre);
  CHECK(worst < 0.3 * open_centre);
  CHECK(worst > 0.1 * open_centre);  // the leak is real: if it vanished, the reference is broken
}

}  // namespace
}  // namespace pbgi::gi
