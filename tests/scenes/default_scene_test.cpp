// The embedded Cornell box matches the published data it cites (scenes/cornell/README.md).
#include "scenes/default_scene.h"

#include <doctest/doctest.h>

#include <string>
#include <vector>

using namespace pbgi;

namespace {
scenes::Scene load_quietly() {
  std::vector<std::string> warnings;
  scenes::Scene scene = scenes::load_default_scene([&](const std::string& w) { warnings.push_back(w); });
  CHECK(warnings.empty());
  return scene;
}
}  // namespace

TEST_CASE("Default scene: the Cornell camera at (278, 273, -800) mm looking along +z with a 35 mm lens on 25 mm film") {
  scenes::Scene scene = load_quietly();
  REQUIRE(scene.camera.has_value());
  const scenes::Camera& camera = *scene.camera;
  vec3 eye(camera.camera_to_world[3]);
  CHECK(eye.x == doctest::Approx(0.278));
  CHECK(eye.y == doctest::Approx(0.273));
  CHECK(eye.z == doctest::Approx(-0.800));
  vec3 forward = -vec3(camera.camera_to_world[2]);
  CHECK(forward.z == doctest::Approx(1.0));
  vec3 up(camera.camera_to_world[1]);
  CHECK(up.y == doctest::Approx(1.0));
  // tan(yfov / 2) = (25 / 2) / 35.
  CHECK(camera.yfov == doctest::Approx(0.68597).epsilon(1e-4));
}

TEST_CASE("Default scene: reflectances and the area light as published") {
  scenes::Scene scene = load_quietly();
  auto material = [&](const std::string& name) -> const scenes::Material& {
    for (const auto& m : scene.materials)
      if (m.name == name) return m;
    FAIL("no material " << name);
    return scene.materials[0];
  };
  CHECK(material("white").base_colour.x == doctest::Approx(0.725f));
  CHECK(material("white").base_colour.z == doctest::Approx(0.68f));
  CHECK(material("red").base_colour.y == doctest::Approx(0.065f));
  CHECK(material("green").base_colour.z == doctest::Approx(0.091f));
  CHECK(material("white").metallic == 0.0f);
  vec3 light = material("light").emission;
  CHECK(light.x == doctest::Approx(17.0f));
  CHECK(light.y == doctest::Approx(12.0f));
  CHECK(light.z == doctest::Approx(4.0f));
}

TEST_CASE("Default scene: walls face into the room, the light faces down, and the room has the published size") {
  scenes::Scene scene = load_quietly();
  CHECK(scene.primitives.size() == 8);
  CHECK(scene.triangle_count() == 2 * (5 + 5 + 5 + 1));
  const vec3 room_centre(0.278f, 0.2744f, 0.2796f);
  for (const auto& p : scene.primitives) {
    const std::string& name = scene.materials[p.material].name;
    for (std::size_t t = 0; t < p.indices.size(); t += 3) {
      vec3 a = p.positions[p.indices[t]], b = p.positions[p.indices[t + 1]], c = p.positions[p.indices[t + 2]];
      vec3 geometric = glm::cross(b - a, c - a);
      // Winding agrees with the stored normal (counter-clockwise seen from the front).
      CHECK(glm::dot(geometric, p.normals[p.indices[t]]) > 0);
      if (name == "red" || name == "green") CHECK(glm::dot(geometric, room_centre - a) > 0);
      if (name == "light") CHECK(p.normals[p.indices[t]].y == doctest::Approx(-1.0f));
    }
  }
  scenes::Bounds b = scene.bounds();
  CHECK(b.lo.x == doctest::Approx(0.0f));
  CHECK(b.hi.x == doctest::Approx(0.556f));
  CHECK(b.hi.y == doctest::Approx(0.5488f));
  CHECK(b.hi.z == doctest::Approx(0.5592f));
}
