// The talk's shader (slides 23-25) and the material mapping.
#include "shading/shader.h"

#include <doctest/doctest.h>

#include "gi/irradiance_basis.h"
#include "shading/material_model.h"

using namespace pbgi;

namespace {
const shading::SurfaceFrame kFrame{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
}

TEST_CASE("Shader: with a flat normal the diffuse term is the colour times the average of the three values") {
  vec3 ir[3] = {vec3(0.3f, 0.6f, 0.9f), vec3(0.6f, 0.3f, 0.0f), vec3(0.0f, 0.3f, 0.6f)};
  shading::ShadingMaterial m;
  m.diffuse = vec3(0.5f, 1.0f, 0.25f);
  m.specular = vec3(0.0f);
  vec3 c = shading::shade(kFrame, vec3(0, 0, 1), ir, shading::flat_irradiance_coefficients(), m);
  CHECK(c.x == doctest::Approx(0.5f * 0.3f));
  CHECK(c.y == doctest::Approx(1.0f * 0.4f));
  CHECK(c.z == doctest::Approx(0.25f * 0.5f));
}

TEST_CASE("Shader: the flat coefficients agree with gi's irradiance coefficients of the normal") {
  vec3 flat = gi::irradiance_coefficients(vec3(0, 0, 1));
  for (int k = 0; k < 3; ++k) CHECK(flat[k] == doctest::Approx(shading::flat_irradiance_coefficients()[k]));
}

TEST_CASE("Shader: specular peaks when the view is along a reflection vector r_k, and only ir_k lights it") {
  vec3 ir[3] = {vec3(1.0f), vec3(0.0f), vec3(0.0f)};
  shading::ShadingMaterial m;
  m.diffuse = vec3(0.0f);
  m.specular = vec3(0.5f);
  m.smoothness = 64.0f;
  const float* r1 = shading::kReflection[0];
  vec3 along_r1(r1[0], r1[1], r1[2]);
  vec3 peak = shading::shade(kFrame, along_r1, ir, vec3(1.0f / 3), m);
  CHECK(peak.x == doctest::Approx(0.5f).epsilon(1e-5));
  // The same view lit only by ir_2: r1 . r2 = 0.25, and 0.25^64 is nothing.
  vec3 ir2[3] = {vec3(0.0f), vec3(1.0f), vec3(0.0f)};
  CHECK(shading::shade(kFrame, along_r1, ir2, vec3(1.0f / 3), m).x < 1e-30f);
  // Away from r1 by 0.2 rad the lobe falls off as cos^64.
  vec3 off = glm::normalize(along_r1 + vec3(0.2f, 0.0f, 0.0f) * 0.7f);
  float cosine = glm::dot(off, along_r1);
  float expected = 0.5f * static_cast<float>(std::pow(static_cast<double>(cosine), 64.0));
  CHECK(shading::shade(kFrame, off, ir, vec3(1.0f / 3), m).x == doctest::Approx(expected).epsilon(1e-5));
}

TEST_CASE("Shader: the reflection vectors are the three basis directions mirrored about the normal") {
  for (int k = 0; k < 3; ++k) {
    CHECK(shading::kReflection[k][0] == doctest::Approx(-gi::kBasisDirections[k].x));
    CHECK(shading::kReflection[k][1] == doctest::Approx(-gi::kBasisDirections[k].y));
    CHECK(shading::kReflection[k][2] == doctest::Approx(gi::kBasisDirections[k].z));
  }
}

TEST_CASE("Material model: rough dielectrics are Lambertian, metals take their base colour as specular") {
  scenes::Material rough = scenes::plain_material("rough", vec3(0.7f), 0.0f, 1.0f);
  shading::ShadingMaterial a = shading::shading_material(rough);
  CHECK(a.diffuse.x == doctest::Approx(0.7f));
  CHECK(a.specular.x == 0.0f);
  scenes::Material metal = scenes::plain_material("metal", vec3(0.9f, 0.6f, 0.2f), 1.0f, 0.3f);
  shading::ShadingMaterial b = shading::shading_material(metal);
  CHECK(b.diffuse.x == 0.0f);
  CHECK(b.specular.y == doctest::Approx(0.6f));
  // alpha = 0.09: exponent 2 / alpha^2 - 2.
  CHECK(b.smoothness == doctest::Approx(2.0f / (0.09f * 0.09f) - 2.0f));
  // A fully rough metal (the glTF default material) reflects its colour diffusely, not black.
  shading::ShadingMaterial c = shading::shading_material(scenes::plain_material("default", vec3(1.0f), 1.0f, 1.0f));
  CHECK(c.diffuse.x == doctest::Approx(1.0f));
  CHECK(c.specular.x == 0.0f);
}
