// tests scenes/subdivision/cage_scene.h: an OBJ cage as the renderer's scene.
#include <doctest/doctest.h>

#include <cmath>

#include "scenes/subdivision/cage_scene.h"
#include "subdivision_test_util.h"

using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;

TEST_CASE("Cage scene: one primitive of the limit surface, framed, no lights") {
  const std::string path = kOsdAssets + "/shapes/catmark_torus.obj";
  CageSceneOptions options;
  options.uniform_rate = 3;
  const CageShot shot = cage_shot(path, 1.0f, 64, options, ignore_warning);
  REQUIRE(shot.scene.primitives.size() == 1);
  const pbgi::scenes::Primitive& p = shot.scene.primitives[0];
  CHECK(p.indices.size() == 32 * 9 * 2 * 3);
  CHECK(p.normals.size() == p.positions.size());
  CHECK(shot.scene.lights.empty());
  CHECK_FALSE(shot.scene.camera);
  CHECK(shot.scene.materials.size() == 1);
  // The camera frames the cage, which holds the limit surface: every vertex is in front of it.
  const pbgi::vec3 eye(shot.camera.camera_to_world[3]), forward = -pbgi::vec3(shot.camera.camera_to_world[2]);
  const float tan_half = std::tan(0.5f * shot.camera.yfov);
  for (const pbgi::vec3& v : p.positions) {
    const pbgi::vec3 to = v - eye;
    const float depth = glm::dot(to, forward);
    REQUIRE(depth > shot.camera.znear);
    const float sideways = glm::length(to - depth * forward);
    CHECK(sideways < depth * tan_half);  // inside the (square image's) cone of view
  }

  // Adaptive: a larger image cuts the same cage finer.
  options.uniform_rate = 0;
  const std::size_t small = cage_shot(path, 1.0f, 64, options, ignore_warning).scene.triangle_count();
  const std::size_t large = cage_shot(path, 1.0f, 512, options, ignore_warning).scene.triangle_count();
  CHECK(small < large);
}
