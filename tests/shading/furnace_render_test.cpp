// End-to-end furnace: the whole pipeline (placement, solver, vertex stream, rasterizer, shader)
// keeps its units. Inside a closed cube whose faces all emit radiance Le and reflect rho, the
// exact radiance everywhere is Le / (1 - rho): exitance B = pi Le + rho R with R = B (the
// enclosure's form factors sum to 1), so B = pi Le / (1 - rho) and the shader's diffuse
// rho * R / pi plus the emitted Le is Le / (1 - rho).
//
// Tolerance: the disk approximation makes each sample's form-factor sum differ from 1 (most at
// edges and corners, where neighbouring disks on the adjacent face are close); a row-sum error
// dF changes the result by about rho dF / (1 - rho) relative. tests/gi/ measures the row sums;
// at this density they are within a few per cent, so the image is checked to 4 % on average and
// 8 % at any pixel.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/thread_pool.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

scenes::Scene inward_cube(float rho, float emitted) {
  scenes::Scene scene;
  scenes::Material m = scenes::plain_material("furnace", vec3(rho), 0.0f, 1.0f, vec3(emitted));
  scene.materials.push_back(m);
  // For each axis and side: the face at coordinate +-1 whose normal points inwards.
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f}) {
      scenes::Primitive p;
      p.name = "face";
      vec3 n(0.0f);
      n[axis] = -side;
      vec3 u(0.0f), v(0.0f);
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      vec3 centre = -n;
      vec3 corners[4] = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
      for (const auto& c : corners) {
        p.positions.push_back(c);
        p.normals.push_back(n);
        p.tangents.push_back(vec4(u, 1.0f));
      }
      // Wind counter-clockwise seen from inside (from the side n points to).
      bool ccw = glm::dot(glm::cross(corners[1] - corners[0], corners[2] - corners[0]), n) > 0;
      if (ccw) p.indices = {0, 1, 2, 0, 2, 3};
      else p.indices = {0, 2, 1, 0, 3, 2};
      scene.primitives.push_back(p);
    }
  return scene;
}

}  // namespace

TEST_CASE("Furnace (rendered): inside a closed emitting cube every pixel is Le / (1 - rho)") {
  const float rho = 0.5f, emitted = 1.0f;
  scenes::Scene scene = inward_cube(rho, emitted);
  scenes::Camera camera;  // at the centre, looking along -z
  camera.yfov = 1.2f;
  camera.znear = 0.01f;
  shading::RenderSettings settings;
  settings.width = 48;
  settings.height = 48;
  settings.target_samples = 1500;
  ThreadPool pool(2);
  shading::RenderResult r = shading::render(scene, camera, settings, pool);
  const float expected = emitted / (1.0f - rho);
  double sum = 0, worst = 0;
  for (const auto& p : r.image.pixels)
    for (int c = 0; c < 3; ++c) {
      double rel = std::fabs(p[c] - expected) / expected;
      sum += rel;
      worst = std::max(worst, rel);
    }
  double mean = sum / (3.0 * r.image.pixels.size());
  MESSAGE("furnace render: mean relative error " << mean << ", worst " << worst << ", " << r.stats.samples
                                                 << " samples, " << r.stats.iterations << " iterations");
  CHECK(mean < 0.04);
  CHECK(worst < 0.08);
}
