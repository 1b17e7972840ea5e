// tests scenes/subdivision/edge_rates.h: the adaptive rate follows the projected edge length.
#include <doctest/doctest.h>

#include "../scenes_test_util.h"
#include "scenes/subdivision/edge_rates.h"
#include "subdivision_test_util.h"

using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;

namespace {

pbgi::scenes::Camera camera_at_z(float z) {
  pbgi::scenes::Camera camera;
  camera.yfov = 1.0f;
  camera.camera_to_world[3] = pbgi::vec4(0, 0, z, 1);
  return camera;
}

}  // namespace

TEST_CASE("Edge rates: the adaptive rate is the projected length over the target, clamped") {
  const SubdivisionSurface surface(cube_cage());  // edges of length 2
  // An edge of the front face (z = 1) seen from z = 5: depth 4, f = 100 / tan 0.5 pixels.
  const double f = 100.0 / std::tan(0.5);
  const auto& base = surface.refiner().GetLevel(0);
  const EdgeRates rates = adaptive_edge_rates(surface, camera_at_z(5.0f), 200, {4.0f, 64});
  for (int e = 0; e < base.GetNumEdges(); ++e) {
    const auto ends = base.GetEdgeVertices(e);
    const double nearest_z = std::max(surface.cage().positions[ends[0]].z, surface.cage().positions[ends[1]].z);
    CAPTURE(e);
    CHECK(rates[e] == static_cast<int>(std::ceil(2.0 * f / (5.0 - nearest_z) / 4.0)));
  }
  // Farther away, fewer segments; a low cap and a close camera, the cap.
  const EdgeRates far_rates = adaptive_edge_rates(surface, camera_at_z(50.0f), 200, {4.0f, 64});
  for (std::size_t e = 0; e < rates.size(); ++e) CHECK(far_rates[e] < rates[e]);
  for (int r : adaptive_edge_rates(surface, camera_at_z(1.5f), 200, {4.0f, 5})) CHECK(r == 5);
  // An edge behind the camera is measured at the near plane: the cap again, never an error.
  for (int r : adaptive_edge_rates(surface, camera_at_z(0.0f), 200, {4.0f, 7})) CHECK(r == 7);
}

TEST_CASE("Edge rates: rates out of range are an error") {
  const SubdivisionSurface surface(cube_cage());
  using pbgi::scenes::test::error_of;
  CHECK(error_of([&] { uniform_edge_rates(surface, 0); }) == "cube.obj: tessellation rate 0 is out of range (1 to 64)");
  CHECK(error_of([&] { uniform_edge_rates(surface, 65); }) != "");
  CHECK(error_of([&] { adaptive_edge_rates(surface, camera_at_z(5.0f), 100, {0.0f, 8}); }) ==
        "cube.obj: pixels per segment must be a positive number");
  CHECK(error_of([&] { adaptive_edge_rates(surface, camera_at_z(5.0f), 100, {1.0f, 0}); }) != "");
}
