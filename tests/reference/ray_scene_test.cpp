// The ray scene's rules for sides and its hit records.
#include "reference/ray_scene.h"

#include <doctest/doctest.h>

#include "reference/surface.h"
#include "reference_test_util.h"

namespace pbgi::reference {
namespace {
using namespace test;

scenes::Scene one_square(bool up, bool double_sided) {
  scenes::Scene scene;
  scenes::Material m = scenes::plain_material("square", vec3(0.5f), 0.0f, 1.0f);
  m.double_sided = double_sided;
  scene.materials.push_back(m);
  scene.primitives.push_back(horizontal_square(1.0f, 1.0f, up, 0));
  return scene;
}

const Ray kDown{vec3(0.25f, 3.0f, 0.5f), vec3(0, -1, 0), 0.0f, 100.0f};

TEST_CASE("RayScene: a single-sided triangle's back is invisible to camera rays and blocks every other ray") {
  const scenes::Scene facing_up = one_square(true, false), facing_down = one_square(false, false);
  const RayScene up(facing_up), down(facing_down);
  // Seen from the front: a hit for every kind of ray, 2 units away
  for (RayKind kind : {RayKind::camera, RayKind::secondary}) {
    const std::optional<Hit> hit = up.intersect(kDown, kind);
    REQUIRE(hit);
    CHECK(hit->t == doctest::Approx(2.0));
    CHECK(surface_at(up, *hit, kDown.direction).front);
  }
  // Seen from the back: culled for the camera, a (black-backed) hit otherwise
  CHECK_FALSE(down.intersect(kDown, RayKind::camera));
  const std::optional<Hit> back = down.intersect(kDown, RayKind::secondary);
  REQUIRE(back);
  CHECK_FALSE(surface_at(down, *back, kDown.direction).front);
  CHECK(up.occluded(kDown));
  CHECK(down.occluded(kDown));
  // Short of the square: nothing
  CHECK_FALSE(up.occluded(Ray{kDown.origin, kDown.direction, 0.0f, 1.9f}));
}

TEST_CASE("RayScene: a double-sided triangle is seen from both sides, its normal turned to the ray") {
  const scenes::Scene scene = one_square(false, true);
  const RayScene rays(scene);
  const std::optional<Hit> hit = rays.intersect(kDown, RayKind::camera);
  REQUIRE(hit);
  const SurfacePoint s = surface_at(rays, *hit, kDown.direction);
  CHECK_FALSE(s.front);
  CHECK(s.geometric.y == doctest::Approx(1.0f));
  CHECK(s.shading.y == doctest::Approx(1.0f));
  // The hit point from the exact barycentrics
  CHECK(s.position.x == doctest::Approx(0.25f));
  CHECK(s.position.y == doctest::Approx(1.0f));
  CHECK(s.position.z == doctest::Approx(0.5f));
  CHECK(hit->b[0] + hit->b[1] + hit->b[2] == doctest::Approx(1.0f));
}

}  // namespace
}  // namespace pbgi::reference
