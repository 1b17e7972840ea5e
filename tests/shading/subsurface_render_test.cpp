// Subsurface scattering through the whole pipeline (gi/subsurface.h's fourth colour, carried in
// the vertex stream and shaded by shading/shader.h): scenes/translucent's slabs, lit from behind
// only (the fill light removed), seen from their unlit side.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "core/thread_pool.h"
#include "scenes/gltf_loader.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

scenes::Scene back_lit_slabs() {
  scenes::Scene scene = scenes::load_gltf_file(PBGI_SOURCE_DIR "/scenes/translucent/translucent_slabs.gltf",
                                               [](const std::string&) {});
  std::erase_if(scene.primitives, [&](const scenes::Primitive& p) { return scene.materials[p.material].name == "fill_light"; });
  return scene;
}

Image render(const scenes::Scene& scene, unsigned threads) {
  shading::RenderSettings settings;
  settings.width = 96;
  settings.height = 64;
  settings.target_samples = 1500;
  ThreadPool pool(threads);
  return shading::render(scene, *scene.camera, settings, pool).image;
}

// The mean over a 9 x 9 window, well inside a slab's image.
vec3 window_mean(const Image& image, int cx, int cy) {
  vec3 sum(0.0f);
  for (int y = cy - 4; y <= cy + 4; ++y)
    for (int x = cx - 4; x <= cx + 4; ++x) sum += image.at(x, y);
  return sum / 81.0f;
}

}  // namespace

TEST_CASE("Subsurface (rendered): a back-lit translucent slab glows on its unlit side, its opaque twin stays black") {
  const scenes::Scene scene = back_lit_slabs();
  const Image image = render(scene, 2);
  // The camera (0, 0, 3), yfov 0.65, aspect 1.5 sees the slab centres x = -0.5 and +0.5 at
  // pixels 32 and 64 of 96, both at row 32.
  const vec3 translucent = window_mean(image, 32, 32);
  const vec3 opaque = window_mean(image, 64, 32);
  MESSAGE("unlit side radiance: translucent " << translucent.x << " " << translucent.y << " " << translucent.z
                                             << ", opaque " << opaque.x << " " << opaque.y << " " << opaque.z);
  // Red scatters farthest (albedo 0.99), blue least (0.8): a warm glow.
  CHECK(translucent.x > 0.1f);
  CHECK(translucent.x > translucent.y);
  CHECK(translucent.y > translucent.z);
  // No light reaches the camera side of an opaque slab: exactly 0 with the brute-force solver;
  // the hierarchy's far field leaves round-off of the cancelling positive and negative light
  // (measured 1e-13), twelve orders below the translucent glow.
  for (int c = 0; c < 3; ++c) CHECK(std::fabs(opaque[c]) < 1e-9f);
  // The same bits with one thread.
  const Image one = render(scene, 1);
  CHECK(std::memcmp(one.pixels.data(), image.pixels.data(), image.pixels.size() * sizeof(vec3)) == 0);
}

TEST_CASE("Subsurface (rendered): without its medium the translucent slab is as black as its twin, a front light shows both") {
  scenes::Scene scene = back_lit_slabs();
  for (auto& m : scene.materials) m.subsurface.reset();
  const Image image = render(scene, 2);
  CHECK(window_mean(image, 32, 32) == vec3(0.0f));
  // The windows do look at the slabs: with the front fill light back, both show.
  const Image lit = render(scenes::load_gltf_file(PBGI_SOURCE_DIR "/scenes/translucent/translucent_slabs.gltf",
                                                  [](const std::string&) {}),
                           2);
  CHECK(window_mean(lit, 32, 32).x > 0.0f);
  CHECK(window_mean(lit, 64, 32).x > 0.0f);
}
