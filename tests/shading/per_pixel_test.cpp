// Per-pixel GI (shading/per_pixel_gi.h, slide 19) on scenes/per_pixel_floor: the floor under a
// small, low area light against the analytic irradiance there; only flagged pixels change;
// thread-count independence.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "core/thread_pool.h"
#include "scenes/gltf_loader.h"
#include "shading/projection.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

const std::string kFloor = PBGI_SOURCE_DIR "/scenes/per_pixel_floor/per_pixel_floor.gltf";

// Irradiance / pi under the centre of a square of half side a at height h emitting radiance L
// (the parallel-rectangle corner form factor, Howell's catalogue C-11, four corners).
double square_light_over_pi(double L, double a, double h) {
  const double x = a / h, s = std::sqrt(1 + x * x);
  const double corner = (2 * (x / s) * std::atan(x / s)) / (2 * std::numbers::pi);
  return L * 4 * corner;
}

struct Pixel {
  int x, y;
};

Pixel project(const scenes::Camera& camera, int width, int height, vec3 p) {
  const shading::Projection projection = shading::make_projection(camera, float(width) / float(height));
  const vec4 c = projection.world_to_clip * vec4(p, 1.0f);
  return {int(std::floor((c.x / c.w + 1) * width / 2)), int(std::floor((1 - c.y / c.w) * height / 2))};
}

shading::RenderSettings floor_settings(bool per_pixel) {
  shading::RenderSettings s;
  s.width = 128;
  s.height = 96;
  s.target_samples = 600;
  s.per_pixel = per_pixel;
  s.light_only = true;  // pixel = irradiance / pi
  return s;
}

}  // namespace

TEST_CASE("Per-pixel GI: the pool under a small area light matches the analytic irradiance") {
  const scenes::Scene scene = scenes::load_gltf_file(kFloor, [](const std::string&) {});
  REQUIRE(scene.camera);
  ThreadPool pool(2);
  const Image per_pixel = shading::render(scene, *scene.camera, floor_settings(true), pool).image;
  const Image vertex = shading::render(scene, *scene.camera, floor_settings(false), pool).image;
  // The light: half side 0.08 at height 0.15, radiance 6 x (1, 0.9, 0.7); green channel.
  const double expected = square_light_over_pi(6 * 0.9, 0.08, 0.15);
  const Pixel centre = project(*scene.camera, 128, 96, vec3(0, 0, 0));
  const double got = per_pixel.at(centre.x, centre.y).y, interpolated = vertex.at(centre.x, centre.y).y;
  MESSAGE("under the light: analytic " << expected << ", per-pixel " << got << ", vertex-interpolated " << interpolated);
  // Measured: analytic 1.423, per-pixel 1.378 (3 % low: the light is 16 small quads sampled at
  // their corners), vertex-interpolated 0.621 (the floor's vertices are ~0.16 m apart).
  CHECK(std::fabs(got - expected) < 0.1 * expected);
  CHECK(interpolated < 0.7 * expected);
  // Only the floor (the flagged material) changes: the block's and the background's pixels do not.
  int changed = 0;
  for (std::size_t i = 0; i < per_pixel.pixels.size(); ++i)
    if (per_pixel.pixels[i] != vertex.pixels[i]) ++changed;
  CHECK(changed > 1000);
  const Pixel block = project(*scene.camera, 128, 96, vec3(0.35f, 0.12f, 0.1f));  // the block's top
  CHECK(per_pixel.at(block.x, block.y) == vertex.at(block.x, block.y));
}

TEST_CASE("Per-pixel GI: the same pixels for any thread count") {
  const scenes::Scene scene = scenes::load_gltf_file(kFloor, [](const std::string&) {});
  ThreadPool one(1), three(3);
  const Image a = shading::render(scene, *scene.camera, floor_settings(true), one).image;
  const Image b = shading::render(scene, *scene.camera, floor_settings(true), three).image;
  REQUIRE(a.pixels.size() == b.pixels.size());
  CHECK(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(vec3)) == 0);
}
