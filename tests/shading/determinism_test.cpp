// The product's promise: the same scene and settings give the same pixels for any thread count
// and tile size (compared as float bits of the linear image, before any encoding).
#include <doctest/doctest.h>

#include <cstring>
#include <string>

#include "core/thread_pool.h"
#include "scenes/default_scene.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

Image render_default(unsigned threads, int tile_size) {
  scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  shading::RenderSettings settings;
  settings.width = 96;  // deliberately not a multiple of any tile size, and not square
  settings.height = 72;
  settings.target_samples = 1200;
  settings.tile_size = tile_size;
  ThreadPool pool(threads);
  return shading::render(scene, *scene.camera, settings, pool).image;
}

bool bit_identical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(vec3)) == 0;
}

}  // namespace

TEST_CASE("Determinism: the default scene renders to identical pixels with 1, 2, 3 and 8 threads") {
  Image reference = render_default(1, 64);
  // Not trivially identical: the image has light in it.
  float brightest = 0;
  for (const auto& p : reference.pixels) brightest = std::max(brightest, p.x);
  CHECK(brightest > 0.1f);
  for (unsigned threads : {2u, 3u, 8u}) {
    CAPTURE(threads);
    CHECK(bit_identical(reference, render_default(threads, 64)));
  }
}

TEST_CASE("Determinism: tile size does not change the pixels") {
  Image reference = render_default(2, 64);
  CHECK(bit_identical(reference, render_default(2, 16)));
  CHECK(bit_identical(reference, render_default(3, 32)));
}
