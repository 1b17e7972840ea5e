// Translucency from glTF (scenes/subsurface_material.h): the extras property and the
// KHR_materials_volume + KHR_materials_diffuse_transmission reading, and bad values as errors.
#include "scenes/subsurface_material.h"

#include <doctest/doctest.h>

#include <string>

#include "scenes/gltf_loader.h"
#include "scenes_test_util.h"

using namespace pbgi;
using scenes::test::error_of;

namespace {

scenes::Material load_material(const std::string& materials) { return scenes::test::load_first_material(materials, "slab.gltf"); }

std::string load_error(const std::string& materials) {
  return error_of([&] { load_material(materials); });
}

std::string extras(const std::string& body) { return "{\"extras\":{\"pbgi_subsurface\":{" + body + "}}}"; }

}  // namespace

TEST_CASE("Subsurface material: extras give sigma_s' = albedo / mfp and sigma_a = (1 - albedo) / mfp") {
  const scenes::Material m = load_material(extras("\"mean_free_path\":[0.5,0.25,2],\"albedo\":[0.5,1,0],\"ior\":1.4"));
  REQUIRE(m.subsurface);
  CHECK(m.subsurface->sigma_s_prime.x == doctest::Approx(1.0f));
  CHECK(m.subsurface->sigma_a.x == doctest::Approx(1.0f));
  CHECK(m.subsurface->sigma_s_prime.y == doctest::Approx(4.0f));
  CHECK(m.subsurface->sigma_a.y == 0.0f);
  CHECK(m.subsurface->sigma_s_prime.z == 0.0f);
  CHECK(m.subsurface->sigma_a.z == doctest::Approx(0.5f));
  CHECK(m.subsurface->eta == doctest::Approx(1.4f));
  CHECK(load_material(extras("\"mean_free_path\":[1,1,1],\"albedo\":[1,1,1]")).subsurface->eta == 1.3f);  // default
  CHECK(!load_material("{\"name\":\"opaque\"}").subsurface);
}

TEST_CASE("Subsurface material: diffuse transmission through a volume reads distance and colour") {
  const std::string dt = "\"KHR_materials_diffuse_transmission\":{\"diffuseTransmissionFactor\":1}";
  const std::string volume = "\"KHR_materials_volume\":{\"thicknessFactor\":0.1,\"attenuationDistance\":0.5,"
                             "\"attenuationColor\":[1,0.5,0.2]}";
  const scenes::Material m =
      load_material("{\"extensions\":{" + dt + "," + volume + ",\"KHR_materials_ior\":{\"ior\":1.33}}}");
  REQUIRE(m.subsurface);
  // sigma_t' = 1 / 0.5 = 2; albedo = 1 + ln(colour): 1, 0.30685, 0 (clamped from -0.609).
  const vec3 sigma_t = m.subsurface->sigma_a + m.subsurface->sigma_s_prime;
  CHECK(sigma_t.x == doctest::Approx(2.0f));
  CHECK(sigma_t.z == doctest::Approx(2.0f));
  CHECK(m.subsurface->sigma_s_prime.x == doctest::Approx(2.0f));
  CHECK(m.subsurface->sigma_s_prime.y == doctest::Approx(2.0f * 0.30685f).epsilon(1e-4));
  CHECK(m.subsurface->sigma_s_prime.z == 0.0f);
  CHECK(m.subsurface->eta == doctest::Approx(1.33f));
  // Either extension alone, or an infinite (absent) distance, is not a medium.
  CHECK(!load_material("{\"extensions\":{" + dt + "}}").subsurface);
  CHECK(!load_material("{\"extensions\":{" + volume + "}}").subsurface);
  CHECK(!load_material("{\"extensions\":{" + dt + ",\"KHR_materials_volume\":{}}}").subsurface);
  CHECK(!load_material("{\"extensions\":{\"KHR_materials_diffuse_transmission\":{}," + volume + "}}").subsurface);
}

TEST_CASE("Subsurface material: bad values are one InputError naming the file, material and property") {
  const std::string prefix = "slab.gltf: materials[0]: ";
  CHECK(load_error(extras("\"mean_free_path\":[0,1,1],\"albedo\":[1,1,1]")) ==
        prefix + "extras.pbgi_subsurface: mean_free_path must be > 0 and finite");
  CHECK(load_error(extras("\"mean_free_path\":[1,1,1],\"albedo\":[1.2,1,1]")) ==
        prefix + "extras.pbgi_subsurface: albedo must be in [0, 1]");
  CHECK(load_error(extras("\"mean_free_path\":[1,1],\"albedo\":[1,1,1]")) ==
        prefix + "extras.pbgi_subsurface: mean_free_path must be an array of 3 numbers");
  CHECK(load_error(extras("\"mean_free_path\":[1,\"a\",1],\"albedo\":[1,1,1]")) ==
        prefix + "extras.pbgi_subsurface: mean_free_path must be a number");
  CHECK(load_error(extras("\"albedo\":[1,1,1]")) == prefix + "extras.pbgi_subsurface: needs mean_free_path and albedo");
  CHECK(load_error(extras("\"mean_free_path\":[1,1,1],\"albedo\":[1,1,1],\"ior\":0.5")) ==
        prefix + "extras.pbgi_subsurface: ior must be in [1, 3]");
  CHECK(load_error("{\"extras\":{\"pbgi_subsurface\":7}}") == prefix + "extras.pbgi_subsurface: must be an object");
  const std::string dt = "\"KHR_materials_diffuse_transmission\":{\"diffuseTransmissionFactor\":0.5}";
  CHECK(load_error("{\"extensions\":{" + dt + ",\"KHR_materials_volume\":{\"attenuationDistance\":-1}}}") ==
        prefix + "KHR_materials_volume: attenuationDistance must be > 0");
  CHECK(load_error("{\"extensions\":{" + dt +
                   ",\"KHR_materials_volume\":{\"attenuationDistance\":1,\"attenuationColor\":[0,1,1]}}}") ==
        prefix + "KHR_materials_volume: attenuationColor must be in (0, 1]");
}
