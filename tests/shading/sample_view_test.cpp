// shading/sample_view.h: each surface sample drawn as a disk of its area, in the flat colour of
// the light it received; both sides; light samples not drawn; the same for any thread count.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/thread_pool.h"
#include "scenes/default_scene.h"
#include "shading/sample_view.h"

using namespace pbgi;

namespace {

constexpr float kPi = 3.14159265358979323846f;

// A 2 x 2 window onto z = 0 .. -10 from the origin, looking along -z; or from z = -10 along +z.
scenes::Camera orthographic_camera(bool from_behind) {
  scenes::Camera camera;
  camera.type = scenes::Camera::Type::Orthographic;
  camera.znear = 0.01f;
  camera.zfar = 20.0f;
  if (from_behind) {
    camera.camera_to_world[0] = vec4(-1, 0, 0, 0);
    camera.camera_to_world[2] = vec4(0, 0, -1, 0);
    camera.camera_to_world[3] = vec4(0, 0, -10, 1);
  }
  return camera;
}

gi::Sample disk(vec3 position, float radius, float z_sign) {
  gi::Sample s;
  s.position = position;
  s.normal = vec3(0, 0, z_sign);
  s.bitangent = vec3(0, z_sign, 0);
  s.area = kPi * radius * radius;
  return s;
}

gi::SampleIrradiance uniform(vec3 along_normal) { return {{along_normal, along_normal, along_normal}}; }

// One surface sample at z = -5 facing +z (radius 0.5) and, behind the camera's view of it, a
// large punctual-light sample that must not be drawn. With `twin`, the surface is double-sided:
// sample 1 is the back twin, facing -z.
struct OneDisk {
  gi::SampledScene sampled;
  std::vector<gi::SampleIrradiance> irradiance;
  explicit OneDisk(bool twin) {
    scenes::Primitive prim;
    prim.positions = {vec3(0, 0, -5)};
    sampled.primitives.push_back(prim);
    sampled.first_sample = {0};
    sampled.back_first_sample = {twin ? 1u : gi::kNoBackSamples};
    sampled.samples.push_back(disk(vec3(0, 0, -5), 0.5f, 1.0f));
    irradiance.push_back(uniform(vec3(2 * kPi, kPi, 0)));
    if (twin) {
      sampled.samples.push_back(disk(vec3(0, 0, -5), 0.5f, -1.0f));
      irradiance.push_back(uniform(vec3(0, 0, 4 * kPi)));
    }
    sampled.light_sample_begin = sampled.samples.size();
    sampled.samples.push_back(disk(vec3(0, 0, -2), 10.0f, 1.0f));
    irradiance.push_back(uniform(vec3(100.0f)));
  }
};

shading::RenderSettings settings_64() {
  shading::RenderSettings settings;
  settings.width = settings.height = 64;
  settings.tile_size = 16;
  settings.exposure = 0.5f;
  return settings;
}

}  // namespace

TEST_CASE("Sample view: a disk covers its area in its irradiance / pi times exposure") {
  OneDisk scene(false);
  ThreadPool pool(2);
  Image image = shading::render_sample_view(scene.sampled, scene.irradiance, orthographic_camera(false),
                                            settings_64(), pool);
  const vec3 centre = image.at(32, 32);
  CHECK(centre.x == doctest::Approx(1.0f));
  CHECK(centre.y == doctest::Approx(0.5f));
  CHECK(centre.z == 0.0f);
  CHECK(image.at(0, 0) == vec3(0.0f));  // background; the light sample is not drawn
  int covered = 0;
  for (const auto& p : image.pixels) covered += p != vec3(0.0f) ? 1 : 0;
  const float pixel_area = (2.0f / 64) * (2.0f / 64);
  CHECK(covered * pixel_area == doctest::Approx(kPi * 0.25f).epsilon(0.03));
}

TEST_CASE("Sample view: a one-sided sample shows from behind, a double-sided surface shows each side sample") {
  ThreadPool pool(1);
  OneDisk single(false), twin(true);
  auto centre = [&](const OneDisk& d, bool from_behind) {
    return shading::render_sample_view(d.sampled, d.irradiance, orthographic_camera(from_behind), settings_64(), pool)
        .at(32, 32);
  };
  CHECK(centre(single, true).x == doctest::Approx(1.0f));
  CHECK(centre(twin, false).x == doctest::Approx(1.0f));
  CHECK(centre(twin, true).x == 0.0f);
  CHECK(centre(twin, true).z == doctest::Approx(2.0f));
}

TEST_CASE("Sample view: the default scene's disks are the same for 1 and 3 threads") {
  scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  shading::RenderSettings settings;
  settings.width = 80;
  settings.height = 60;
  settings.target_samples = 600;
  settings.solve.fixed_iterations = 4;
  ThreadPool one(1), three(3);
  shading::SolvedScene solved = shading::solve_scene(scene, settings, one);
  Image a = shading::render_sample_view(solved.sampled, solved.irradiance, *scene.camera, settings, one);
  Image b = shading::render_sample_view(solved.sampled, solved.irradiance, *scene.camera, settings, three);
  CHECK(a.pixels == b.pixels);
  int lit = 0;
  for (const auto& p : a.pixels) lit += p.x > 0.01f ? 1 : 0;
  CHECK(lit > 80 * 60 / 2);
}
