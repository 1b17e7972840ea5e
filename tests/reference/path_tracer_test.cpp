// The path tracer against closed-form answers, and its determinism.
#include "reference/path_tracer.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "reference_test_util.h"
#include "scenes/default_scene.h"

namespace pbgi::reference {
namespace {
using namespace test;

constexpr double kPi = 3.14159265358979323846;

PathTraceSettings small_image(int side, int spp) {
  PathTraceSettings s;
  s.width = s.height = side;
  s.samples_per_pixel = spp;
  return s;
}

// Furnace: inside a closed cube whose every face emits radiance Le and reflects rho, the radiance
// is the same everywhere and solves L = Le + rho L: L = Le / (1 - rho). The estimator is unbiased,
// so the mean over the image is L up to its noise: the check allows 5 standard errors, measured
// from the pixels themselves (each pixel an independent mean of spp paths). Russian roulette,
// next-event estimation and its weighting against the lobe's sampling all take part: a wrong
// weight or density moves the mean by far more (dropping either strategy's half of the emission
// loses about a third of it).
TEST_CASE("Furnace (path traced): inside a closed emitting cube the mean radiance is Le / (1 - rho)") {
  const float rho = 0.5f, emitted = 1.0f;
  scenes::Scene scene = inward_cube();
  scene.materials.push_back(scenes::plain_material("furnace", vec3(rho), 0.0f, 1.0f, vec3(emitted)));
  // Looking along -z at a face, its edges and corners, from off the centre: from the centre some
  // pixel centres' rays meet the cube's edges exactly, where a point lies in both faces' planes
  // and loses the light through the other face's plane (reference/path_tracer.h, "Ray offsets")
  scenes::Camera camera;
  camera.yfov = 1.9f;
  camera.camera_to_world[3] = vec4(0.3f, 0.2f, 0.1f, 1.0f);
  ThreadPool pool(2);
  PathTraceStats stats;
  const Image image = path_trace(scene, camera, small_image(32, 64), pool, &stats);
  const double expected = emitted / (1.0 - rho);
  for (int c = 0; c < 3; ++c) {
    const MeanEstimate e = channel_mean(image, c);
    MESSAGE("channel " << c << ": mean " << e.mean << " +- " << e.standard_error << " (expected " << expected
                       << ", relative error " << (e.mean / expected - 1) << "), darkest pixel " << e.min);
    CHECK(e.min > 0.5 * expected);  // lit everywhere
    CHECK(e.standard_error > 0.0);
    CHECK(e.standard_error < 0.01 * expected);
    CHECK(std::fabs(e.mean - expected) < 5.0 * e.standard_error);
  }
  CHECK(stats.emissive_triangles == 24);
  CHECK_FALSE(stats.used_default_light);
}

// A white-ish floor under a coaxial Lambertian disk emitter of radius r at height h: the
// irradiance on the axis is pi L r^2 / (r^2 + h^2), so the floor shows rho L r^2 / (r^2 + h^2).
// The disk is black and single-sided, facing down; the camera looks down through its back
// (culled, as the rasterizer culls it) at a patch of floor r / 1000 wide around the axis.
TEST_CASE("Coaxial disk (path traced): the floor under a disk emitter shows rho L r^2 / (r^2 + h^2)") {
  const float r = 1.0f, h = 1.5f, radiance = 2.0f, rho = 0.8f;
  const int sides = 1024;
  scenes::Scene scene;
  scene.materials.push_back(scenes::plain_material("floor", vec3(rho), 0.0f, 1.0f));
  scene.materials.push_back(scenes::plain_material("light", vec3(0.0f), 0.0f, 1.0f, vec3(radiance)));
  scene.primitives.push_back(horizontal_square(0.0f, 10.0f, true, 0));
  scene.primitives.push_back(horizontal_disk_down(h, r, sides, 1));
  const scenes::Camera camera = looking_down(vec3(0, 3, 0), 1e-3f * r);
  ThreadPool pool(2);
  const Image image = path_trace(scene, camera, small_image(16, 64), pool);
  // The n-gon's irradiance: the disk's with r^2 scaled by its area ratio (to first order).
  const double area_ratio = sides / (2.0 * kPi) * std::sin(2.0 * kPi / sides);
  const double r2 = r * r * area_ratio;
  const double expected = rho * radiance * r2 / (r2 + h * h);
  const MeanEstimate e = channel_mean(image, 0);
  MESSAGE("floor under the disk: " << e.mean << " +- " << e.standard_error << ", expected " << expected
                                   << " (relative error " << (e.mean / expected - 1) << ")");
  CHECK(e.min > 0.5 * expected);
  CHECK(e.standard_error < 0.01 * expected);
  CHECK(std::fabs(e.mean - expected) < 5.0 * e.standard_error + 1e-4 * expected);
}

// Punctual lights have one strategy only (next-event estimation), and the floor's bounce leaves
// the scene: the floor's radiance is exact, rho / pi times the irradiance, for every sample.
TEST_CASE("Punctual lights (path traced): point, spot and directional light on a floor, exactly") {
  const float rho = 0.5f;
  scenes::Scene scene;
  scene.materials.push_back(scenes::plain_material("floor", vec3(rho), 0.0f, 1.0f));
  scene.primitives.push_back(horizontal_square(0.0f, 10.0f, true, 0));
  const scenes::Camera camera = looking_down(vec3(0, 5, 0), 1e-4f);
  ThreadPool pool(2);
  scenes::Light point;
  point.type = scenes::Light::Type::Point;
  point.intensity = 3.0f;
  point.position = vec3(0, 2, 0);
  scenes::Light spot = point;
  spot.type = scenes::Light::Type::Spot;
  spot.direction = vec3(0, -1, 0);
  scenes::Light sun;
  sun.type = scenes::Light::Type::Directional;
  sun.intensity = 2.0f;
  sun.direction = glm::normalize(vec3(0.6f, -0.8f, 0.0f));
  const struct {
    scenes::Light light;
    double irradiance;
  } cases[] = {{point, 3.0 / 4.0}, {spot, 3.0 / 4.0}, {sun, 2.0 * 0.8}};
  for (const auto& c : cases) {
    scene.lights = {c.light};
    const Image image = path_trace(scene, camera, small_image(4, 4), pool);
    const double expected = rho / kPi * c.irradiance;
    for (const vec3& p : image.pixels) CHECK(p.x == doctest::Approx(expected).epsilon(1e-5));
  }
  // And a scene with no light at all is lit by the renderer's default light, from above
  scene.lights.clear();
  PathTraceStats stats;
  const Image image = path_trace(scene, camera, small_image(4, 4), pool, &stats);
  CHECK(stats.used_default_light);
  CHECK(image.pixels[0].x > 0.0f);
}

// A black square between the disk and the floor puts the floor's centre in full shadow (nothing
// else lights it); the same square fully masked (base alpha below the cutoff) lets every ray
// through, camera rays and shadow rays alike, so the floor is exactly as bright as with no
// square (the same random streams: the very same paths, bit for bit). One camera looks down from
// above the square, one from between it and the floor.
TEST_CASE("Alpha mask (path traced): a masked occluder casts no shadow, an opaque one does") {
  const float h = 1.5f;
  auto scene_with = [&](bool blocker, scenes::Material::AlphaMode mode) {
    scenes::Scene scene;
    scene.materials.push_back(scenes::plain_material("floor", vec3(0.8f), 0.0f, 1.0f));
    scene.materials.push_back(scenes::plain_material("light", vec3(0.0f), 0.0f, 1.0f, vec3(1.0f)));
    scenes::Material square = scenes::plain_material("square", vec3(0.0f), 0.0f, 1.0f);
    square.alpha_mode = mode;
    square.base_alpha = 0.25f;
    square.double_sided = true;
    scene.materials.push_back(square);
    scene.primitives.push_back(horizontal_square(0.0f, 10.0f, true, 0));
    scene.primitives.push_back(horizontal_disk_down(h, 1.0f, 64, 1));
    if (blocker) scene.primitives.push_back(horizontal_square(0.5f, 3.0f, false, 2));
    return scene;
  };
  ThreadPool pool(2);
  const PathTraceSettings settings = small_image(8, 16);
  for (float eye : {3.0f, 0.25f}) {
    const scenes::Camera camera = looking_down(vec3(0, eye, 0), 1e-3f);
    const Image open = path_trace(scene_with(false, scenes::Material::AlphaMode::Opaque), camera, settings, pool);
    const Image masked = path_trace(scene_with(true, scenes::Material::AlphaMode::Mask), camera, settings, pool);
    const Image opaque = path_trace(scene_with(true, scenes::Material::AlphaMode::Opaque), camera, settings, pool);
    CHECK(open.pixels[0].x > 0.1f);
    CHECK(std::memcmp(open.pixels.data(), masked.pixels.data(), open.pixels.size() * sizeof(vec3)) == 0);
    CHECK(channel_mean(opaque, 0).mean == 0.0);
  }
}

// One thread or three: the same image, bit for bit (a fixed random stream per pixel and sample).
TEST_CASE("Determinism (path traced): the default Cornell box is the same bits for 1 and 3 threads") {
  const scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  REQUIRE(scene.camera);
  const PathTraceSettings settings = small_image(40, 8);
  ThreadPool one(1), three(3);
  const Image a = path_trace(scene, *scene.camera, settings, one);
  const Image b = path_trace(scene, *scene.camera, settings, three);
  const MeanEstimate e = channel_mean(a, 0);
  CHECK(e.mean > 0.05);  // lit
  REQUIRE(a.pixels.size() == b.pixels.size());
  CHECK(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(vec3)) == 0);
}

}  // namespace
}  // namespace pbgi::reference
