// Per-pixel GI (shading/per_pixel_gi.h, slide 19) on scenes/per_pixel_floor: the floor under a
// small, low area light against the analytic irradiance there; only flagged pixels change;
// thread-count independence.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "core/thread_pool.h"
#include "scenes/gltf_loader.h"
#include "gi/solver.h"
#include "shading/per_pixel_gi.h"
#include "shading/projection.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

const std::string kFloor = PBGI_SOURCE_DIR "/scenes/per_pixel_floor/per_pixel_floor.gltf";

// Irradiance / pi under the centre of a square of half side a at height h emitting radiance L
// (the parallel-rectangle corner form factor, Howell's catalogue C-11, four corners).
double square_light_over_pi(double L, double a, double h) {
  const double x = a / h, s = std::sqrt(1 + x * x);
  const double corner = (2 * (x / s) * std::atan(x / s)) / (2 * std::numbers::pi);
  return L * 4 * corner;
}

struct Pixel {
  int x, y;
};

Pixel project(const scenes::Camera& camera, int width, int height, vec3 p) {
  const shading::Projection projection = shading::make_projection(camera, float(width) / float(height));
  const vec4 c = projection.world_to_clip * vec4(p, 1.0f);
  return {int(std::floor((c.x / c.w + 1) * width / 2)), int(std::floor((1 - c.y / c.w) * height / 2))};
}

shading::RenderSettings floor_settings(bool per_pixel) {
  shading::RenderSettings s;
  s.width = 128;
  s.height = 96;
  s.target_samples = 600;
  s.per_pixel = per_pixel;
  s.light_only = true;  // pixel = irradiance / pi
  return s;
}

// An n x n grid of receivers on the floor from `corner`, `step` apart, facing up.
std::vector<gi::Sample> floor_receivers(int n, vec3 corner, float step) {
  std::vector<gi::Sample> receivers;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      gi::Sample r;
      r.position = corner + vec3(step * float(i), 0.0f, step * float(j));
      r.normal = vec3(0, 1, 0);
      r.tangent = vec3(1, 0, 0);
      r.bitangent = vec3(0, 0, -1);
      receivers.push_back(r);
    }
  return receivers;
}

}  // namespace

TEST_CASE("Per-pixel GI: the pool under a small area light matches the analytic irradiance") {
  const scenes::Scene scene = scenes::load_gltf_file(kFloor, [](const std::string&) {});
  REQUIRE(scene.camera);
  ThreadPool pool(2);
  const Image per_pixel = shading::render(scene, *scene.camera, floor_settings(true), pool).image;
  const Image vertex = shading::render(scene, *scene.camera, floor_settings(false), pool).image;
  // The light: half side 0.08 at height 0.15, radiance 6 x (1, 0.9, 0.7); green channel.
  const double expected = square_light_over_pi(6 * 0.9, 0.08, 0.15);
  const Pixel centre = project(*scene.camera, 128, 96, vec3(0, 0, 0));
  const double got = per_pixel.at(centre.x, centre.y).y, interpolated = vertex.at(centre.x, centre.y).y;
  MESSAGE("under the light: analytic " << expected << ", per-pixel " << got << ", vertex-interpolated " << interpolated);
  // Measured: analytic 1.423, per-pixel 1.378 (3 % low: the light is 16 small quads sampled at
  // their corners), vertex-interpolated 0.621 (the floor's vertices are ~0.16 m apart).
  CHECK(std::fabs(got - expected) < 0.1 * expected);
  CHECK(interpolated < 0.7 * expected);
  // Only the floor (the flagged material) changes: the block's and the background's pixels do not.
  int changed = 0;
  for (std::size_t i = 0; i < per_pixel.pixels.size(); ++i)
    if (per_pixel.pixels[i] != vertex.pixels[i]) ++changed;
  CHECK(changed > 1000);
  const Pixel block = project(*scene.camera, 128, 96, vec3(0.35f, 0.12f, 0.1f));  // the block's top
  CHECK(per_pixel.at(block.x, block.y) == vertex.at(block.x, block.y));
}

TEST_CASE("Per-pixel GI: the same pixels for any thread count") {
  const scenes::Scene scene = scenes::load_gltf_file(kFloor, [](const std::string&) {});
  ThreadPool one(1), three(3);
  for (auto solver : {shading::RenderSettings::Solver::automatic, shading::RenderSettings::Solver::hierarchy}) {
    shading::RenderSettings settings = floor_settings(true);
    settings.solver = solver;
    const Image a = shading::render(scene, *scene.camera, settings, one).image;
    const Image b = shading::render(scene, *scene.camera, settings, three).image;
    REQUIRE(a.pixels.size() == b.pixels.size());
    CHECK(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(vec3)) == 0);
  }
}

// With the hierarchical solver the pixels gather through a tree over the sources: close to the
// brute-force gather from the same solved samples, not the same bits.
TEST_CASE("Per-pixel GI: through the hierarchy, close to the brute-force gather") {
  scenes::Scene scene = scenes::load_gltf_file(kFloor, [](const std::string&) {});
  ThreadPool pool(2);
  const shading::SolvedScene solved = shading::solve_scene(scene, floor_settings(true), pool);
  const std::vector<gi::Sample> receivers = floor_receivers(16, vec3(-0.4f, 0.0f, -0.4f), 0.05f);
  const std::vector<std::uint8_t> wanted(receivers.size(), 1);
  const shading::PixelSources all = shading::per_pixel_sources(scene, solved.sampled, solved.irradiance);
  const shading::PixelGather brute = shading::gather_per_pixel(receivers, wanted, all.samples, all.solved, {}, pool);
  const gi::SolveOptions options;
  const shading::PixelGather tree =
      shading::gather_per_pixel(receivers, wanted, all.samples, all.solved, {}, pool, &options);
  double mean = 0, rms = 0;
  bool identical = true;
  for (std::size_t i = 0; i < receivers.size(); ++i) {
    const vec3 b = gi::received_along_normal(brute.irradiance[i]), t = gi::received_along_normal(tree.irradiance[i]);
    mean += b.y;
    rms += double(t.y - b.y) * double(t.y - b.y);
    identical = identical && std::memcmp(&brute.irradiance[i], &tree.irradiance[i], sizeof(gi::SampleIrradiance)) == 0;
  }
  mean /= double(receivers.size());
  rms = std::sqrt(rms / double(receivers.size())) / mean;
  MESSAGE("per-pixel gather through the hierarchy: RMS difference " << 100 * rms << " % of the mean");
  CHECK(rms < 0.02);
  CHECK_FALSE(identical);
}

// Artist-marked sources (extras.pbgi_per_pixel_source): with only the red block marked, pixels
// gather from the block's samples (and the punctual lights') alone. Oracle: gi::gather_at over
// the samples picked by their red reflectance, a property the selection code does not use.
TEST_CASE("Per-pixel GI: with marked sources, pixels gather from the marked samples only") {
  scenes::Scene scene = scenes::load_gltf_file(kFloor, [](const std::string&) {});
  ThreadPool pool(2);
  const shading::SolvedScene solved = shading::solve_scene(scene, floor_settings(true), pool);
  const gi::SampledScene& sampled = solved.sampled;
  // Receivers on the floor around the block, facing up.
  const std::vector<gi::Sample> receivers = floor_receivers(8, vec3(-0.2f, 0.0f, -0.3f), 0.1f);
  const std::vector<std::uint8_t> wanted(receivers.size(), 1);
  // No mark: every sample is a source.
  const shading::PixelSources all = shading::per_pixel_sources(scene, sampled, solved.irradiance);
  CHECK(all.samples.size() == sampled.samples.size());
  const shading::PixelGather from_all = shading::gather_per_pixel(receivers, wanted, all.samples, all.solved, {}, pool);
  // Mark the block's material (materials[1], "red").
  REQUIRE(scene.materials[1].name == "red");
  scene.materials[1].per_pixel_source = true;
  const shading::PixelSources marked = shading::per_pixel_sources(scene, sampled, solved.irradiance);
  const shading::PixelGather from_marked =
      shading::gather_per_pixel(receivers, wanted, marked.samples, marked.solved, {}, pool);
  const vec3 red_reflectance = sampled.samples[sampled.first_sample[1]].reflectance;
  std::vector<gi::Sample> oracle_samples;
  std::vector<gi::SampleIrradiance> oracle_solved;
  for (std::size_t i = 0; i < sampled.samples.size(); ++i)
    if (sampled.samples[i].reflectance == red_reflectance || i >= sampled.light_sample_begin) {
      oracle_samples.push_back(sampled.samples[i]);
      oracle_solved.push_back(solved.irradiance[i]);
    }
  CHECK(marked.samples.size() == oracle_samples.size());
  CHECK(oracle_samples.size() == sampled.primitives[1].positions.size() + (sampled.samples.size() - sampled.light_sample_begin));
  std::vector<gi::SampleIrradiance> oracle = gi::gather_at(receivers, oracle_samples, oracle_solved, pool);
  int differ_from_all = 0;
  for (std::size_t p = 0; p < receivers.size(); ++p) {
    for (int k = 0; k < 3; ++k) {
      const vec3 expected = oracle[p].ir[k] * 0.318309886183790671538f;
      CHECK(from_marked.irradiance[from_marked.slot[p]].ir[k] == expected);
    }
    differ_from_all += from_marked.irradiance[from_marked.slot[p]].ir[0] != from_all.irradiance[from_all.slot[p]].ir[0];
  }
  // The light is not marked: without it the floor gets only the block's bounce, far less.
  CHECK(differ_from_all == int(receivers.size()));
  CHECK(from_marked.irradiance[0].ir[0].y < 0.5f * from_all.irradiance[0].ir[0].y);
}
