// tests scenes/subdivision/cage_scene.h: an OBJ cage as the renderer's scene.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "scenes/subdivision/cage_scene.h"
#include "subdivision_test_util.h"

using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;

TEST_CASE("Cage scene: the limit surface with GI on its cage and an area light, framed") {
  const std::string path = kOsdAssets + "/shapes/catmark_torus.obj";
  CageSceneOptions options;
  options.uniform_rate = 3;
  const CageShot shot = cage_shot(path, 1.0f, 64, options, ignore_warning);
  REQUIRE(shot.scene.primitives.size() == 2);
  const pbgi::scenes::Primitive& p = shot.scene.primitives[0];
  CHECK(p.indices.size() == 32 * 9 * 2 * 3);
  CHECK(p.normals.size() == p.positions.size());
  REQUIRE(p.cage_gi);
  CHECK(p.cage_gi->samples.size() == 32);
  CHECK(p.cage_gi->to_render_vertices.rows() == p.positions.size());
  CHECK(shot.scene.lights.empty());
  CHECK_FALSE(shot.scene.camera);
  REQUIRE(shot.scene.materials.size() == 2);
  // The area light faces the cage and emits.
  const pbgi::scenes::Primitive& light = shot.scene.primitives[1];
  CHECK(shot.scene.materials[light.material].emission == pbgi::vec3(6.0f));
  const pbgi::scenes::Bounds bounds = cage_bounds(read_obj_cage_file(path, ignore_warning));
  const pbgi::vec3 centre = 0.5f * (bounds.lo + bounds.hi);
  const pbgi::vec3 a = light.positions[0], b = light.positions[1], c = light.positions[2];
  CHECK(glm::dot(glm::cross(b - a, c - a), centre - a) > 0.0f);
  options.gi_on_cage = false;
  CHECK_FALSE(cage_shot(path, 1.0f, 64, options, ignore_warning).scene.primitives[0].cage_gi);
  options.gi_on_cage = true;
  // The camera frames the cage, which holds the limit surface: every vertex is in front of it.
  const pbgi::vec3 eye(shot.camera.camera_to_world[3]), forward = -pbgi::vec3(shot.camera.camera_to_world[2]);
  // (The light lies outside the view, as documented.)
  for (const pbgi::vec3& v : light.positions) {
    const pbgi::vec3 to = v - eye;
    const float depth = glm::dot(to, forward);
    CHECK(glm::length(to - depth * forward) > depth * std::tan(0.5f * shot.camera.yfov));
  }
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

TEST_CASE("Cage scene: tessellated on a thread pool, the same scene bit for bit") {
  const std::string path = kOsdAssets + "/shapes/catmark_pawn.obj";
  CageSceneOptions options;
  options.uniform_rate = 4;
  pbgi::ThreadPool three(3);
  const CageShot alone = cage_shot(path, 1.0f, 64, options, ignore_warning);
  const CageShot pooled = cage_shot(path, 1.0f, 64, options, ignore_warning, &three);
  const pbgi::scenes::Primitive& a = alone.scene.primitives[0];
  const pbgi::scenes::Primitive& b = pooled.scene.primitives[0];
  REQUIRE(a.positions.size() == b.positions.size());
  CHECK(a.indices == b.indices);
  CHECK(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(pbgi::vec3)) == 0);
  CHECK(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(pbgi::vec3)) == 0);
  CHECK(std::memcmp(a.tangents.data(), b.tangents.data(), a.tangents.size() * sizeof(pbgi::vec4)) == 0);
}
