// RenderSettings::light_only (--view irradiance): the image of the same irradiance on white
// Lambertian, non-emitting surfaces.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/thread_pool.h"
#include "scenes/default_scene.h"
#include "shading/renderer.h"

using namespace pbgi;

TEST_CASE("Light only: the same pixels as shading with every material white and non-emitting") {
  const scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  shading::RenderSettings settings;
  settings.width = 48;
  settings.height = 40;
  settings.target_samples = 600;
  ThreadPool pool(2);
  const shading::SolvedScene solved = shading::solve_scene(scene, settings, pool);

  scenes::Scene white = scene;
  for (auto& m : white.materials) {  // factors only: the default scene has no textures
    m.base_colour = vec3(1.0f);
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    m.emission = vec3(0.0f);
  }
  const Image oracle = shading::shade_scene(white, *scene.camera, solved.sampled, solved.irradiance, settings, pool);
  shading::RenderSettings light_only = settings;
  light_only.light_only = true;
  const Image image = shading::shade_scene(scene, *scene.camera, solved.sampled, solved.irradiance, light_only, pool);
  // Equal up to rounding: the white copy still multiplies by the interpolated vertex colour
  // (white, but its barycentric sum rounds a few ulps below 1 at some pixels); light_only does not.
  REQUIRE(image.pixels.size() == oracle.pixels.size());
  float worst = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::fabs(image.pixels[i][c] - oracle.pixels[i][c]) / std::max(oracle.pixels[i][c], 1e-6f));
  CHECK(worst < 1e-5f);  // a few ulps

  // Not the shaded image: the walls lose their colour and the area light its emission.
  const Image shaded = shading::shade_scene(scene, *scene.camera, solved.sampled, solved.irradiance, settings, pool);
  CHECK(image.pixels != shaded.pixels);
  auto brightest = [](const Image& i) {
    float b = 0;
    for (const auto& p : i.pixels) b = std::max(b, p.x);
    return b;
  };
  CHECK(brightest(image) < brightest(shaded));
}
