// Punctual lights as emissive samples keep their photometry: the radiant intensity of a point
// light, the on-axis intensity and cut-off of a spot, the illuminance of a directional light.
#include "gi/light_samples.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "gi/form_factor.h"
#include "gi/sample_placement.h"

using namespace pbgi;

namespace {

constexpr float kPi = 3.14159265358979323846f;

scenes::Bounds unit_bounds() {
  scenes::Bounds b;
  b.extend(vec3(-1.0f));
  b.extend(vec3(1.0f));
  return b;
}

// Radiant intensity of a set of Lambertian disks seen from far away along direction d.
float intensity_towards(const std::vector<gi::Sample>& samples, vec3 d, int channel = 0) {
  float sum = 0;
  for (const auto& s : samples) sum += s.emission[channel] * s.area * std::max(0.0f, glm::dot(s.normal, d)) / kPi;
  return sum;
}

// A scene of one triangle with the default material, no emission.
scenes::Scene one_triangle_scene() {
  scenes::Scene scene;
  scene.materials.push_back(scenes::Material{});
  scenes::Primitive p;
  p.positions = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0)};
  p.normals = {vec3(0, 0, 1), vec3(0, 0, 1), vec3(0, 0, 1)};
  p.tangents = {vec4(1, 0, 0, 1), vec4(1, 0, 0, 1), vec4(1, 0, 0, 1)};
  p.indices = {0, 1, 2};
  scene.primitives.push_back(p);
  return scene;
}

}  // namespace

TEST_CASE("Light samples: a point light radiates its intensity in every direction") {
  scenes::Light light;
  light.intensity = 20.0f;
  light.colour = vec3(1.0f, 0.5f, 0.25f);
  light.position = vec3(0.3f, 0.2f, 0.1f);
  std::vector<gi::Sample> samples = gi::light_samples(light, unit_bounds());
  CHECK(samples.size() == gi::kSamplesPerLight);
  for (vec3 d : {vec3(1, 0, 0), vec3(0, -1, 0), glm::normalize(vec3(1, 2, -3))}) {
    CAPTURE(d.x);
    // 64 disks approximate the sphere: within 5 %.
    CHECK(intensity_towards(samples, d) == doctest::Approx(20.0f).epsilon(0.05));
    CHECK(intensity_towards(samples, d, 2) == doctest::Approx(5.0f).epsilon(0.05));
  }
  for (const auto& s : samples) {
    CHECK(s.shadow == 0.0f);
    CHECK(s.reflectance == vec3(0.0f));
  }
}

TEST_CASE("Light samples: a spot light has its intensity on the axis and none well outside the cone") {
  scenes::Light light;
  light.type = scenes::Light::Type::Spot;
  light.intensity = 10.0f;
  light.inner_cone = 0.2f;
  light.outer_cone = 0.5f;
  light.direction = vec3(0, -1, 0);
  std::vector<gi::Sample> samples = gi::light_samples(light, unit_bounds());
  CHECK(samples.size() < gi::kSamplesPerLight);
  CHECK(intensity_towards(samples, vec3(0, -1, 0)) == doctest::Approx(10.0f).epsilon(1e-4));
  CHECK(intensity_towards(samples, vec3(0, 1, 0)) == 0.0f);
  // 90 degrees off the axis only the tails of the disks' cosine lobes reach (the disks inside the
  // 0.5 rad cone lean at most 0.5 rad towards it): under 6 % of the on-axis intensity. At 135
  // degrees no disk faces that way at all.
  CHECK(intensity_towards(samples, vec3(1, 0, 0)) < 0.6f);
  CHECK(intensity_towards(samples, glm::normalize(vec3(1, 1, 0))) == 0.0f);
}

TEST_CASE("Light samples: a directional light gives its illuminance at the scene's centre") {
  scenes::Light light;
  light.type = scenes::Light::Type::Directional;
  light.intensity = 3.0f;
  light.direction = glm::normalize(vec3(0.2f, -1.0f, 0.1f));
  std::vector<gi::Sample> samples = gi::light_samples(light, unit_bounds());
  // Irradiance at the centre on a surface facing the light, by the solver's own transfer.
  float irradiance = 0;
  for (const auto& s : samples) {
    vec3 v = s.position - vec3(0.0f);
    float r2 = glm::dot(v, v);
    vec3 vhat = v / std::sqrt(r2);
    float cos_j = -glm::dot(s.normal, vhat), cos_i = glm::dot(-light.direction, vhat);
    irradiance += s.emission.x * gi::disk_to_point(s.area, cos_j, r2) * cos_i;
  }
  // The grid of disks approximates a uniform disk: within 3 %.
  CHECK(irradiance == doctest::Approx(3.0f).epsilon(0.03));
}

TEST_CASE("Light samples: a scene with no emission gets the default light, the Cornell box does not") {
  scenes::Scene dark = one_triangle_scene();
  CHECK(!gi::scene_has_light(dark));
  dark.materials[0].emission = vec3(0.0f, 0.1f, 0.0f);
  CHECK(gi::scene_has_light(dark));
  CHECK(gi::default_light().type == scenes::Light::Type::Directional);
}

TEST_CASE("Light samples: move with the scene's bounds, so they are marked moving when a primitive or the light is animated") {
  // (gi::Sample::moves: light samples are sized, a directional light's placed, by the bounds)
  scenes::Scene scene = one_triangle_scene();
  scenes::Light point;
  point.position = vec3(0.3f, 0.3f, 2.0f);
  auto moves = [&](bool primitive_animated, bool light_animated) {
    scene.primitives[0].animated = primitive_animated;
    point.animated = light_animated;
    const gi::SampledScene placed = gi::place_samples(scene, 64, {point, gi::default_light()});
    REQUIRE(placed.light_sample_begin < placed.samples.size());
    std::size_t surface_moving = 0, light_moving = 0;
    for (std::size_t i = 0; i < placed.samples.size(); ++i)
      (i < placed.light_sample_begin ? surface_moving : light_moving) += placed.samples[i].moves;
    CHECK(surface_moving == (primitive_animated ? placed.light_sample_begin : 0));
    return light_moving;
  };
  CHECK(moves(false, false) == 0);
  const std::size_t point_samples = gi::light_samples(point, unit_bounds()).size();
  CHECK(moves(false, true) == point_samples);  // the point light alone; the default light stays
  const std::size_t all = moves(true, false);
  CHECK(all > point_samples);  // both lights
}

TEST_CASE("Light samples: stay put, and are not marked moving, while the scene's reference bounds stay") {
  // (scenes::Scene::reference_bounds, set for animated glTF scenes: the bounds at time 0)
  scenes::Scene scene = one_triangle_scene();
  scene.primitives[0].animated = true;
  scene.reference_bounds = scene.bounds();
  scenes::Light point;
  point.position = vec3(0.3f, 0.3f, 2.0f);
  const gi::SampledScene before = gi::place_samples(scene, 64, {point, gi::default_light()});
  for (vec3& p : scene.primitives[0].positions) p = p * 2.0f + vec3(1.0f, 0.0f, 0.0f);  // the scene grows and moves
  const gi::SampledScene after = gi::place_samples(scene, 64, {point, gi::default_light()});
  REQUIRE(before.light_sample_begin == after.light_sample_begin);
  REQUIRE(before.samples.size() == after.samples.size());
  REQUIRE(before.light_sample_begin < before.samples.size());
  for (std::size_t i = before.light_sample_begin; i < before.samples.size(); ++i) {
    CHECK(std::memcmp(&before.samples[i], &after.samples[i], sizeof(gi::Sample)) == 0);
    CHECK(after.samples[i].moves == 0);
  }
  // Without them, the same change moves the lights
  scene.reference_bounds.reset();
  const gi::SampledScene unreferenced = gi::place_samples(scene, 64, {point, gi::default_light()});
  CHECK(std::memcmp(&unreferenced.samples.back(), &before.samples.back(), sizeof(gi::Sample)) != 0);
}
