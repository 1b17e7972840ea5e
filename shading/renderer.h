// One frame from a scene: place samples, solve PBGI, rasterize in tiles, shade every pixel.
//
// The pipeline, and who owns each step:
//   1. gi/sample_placement.h  refines the scene's triangles; one sample per refined vertex;
//   2. gi/solver.h            three irradiance values per sample (W/m^2);
//   3. this file              the vertex stream: world position, frame, ir / pi per vertex;
//                             clip positions from shading/projection.h; one draw per primitive;
//   4. raster/rasterizer.h    visibility per tile (triangle id and barycentrics per pixel);
//   5. shading/shader.h       per pixel: interpolate the vertex stream, the talk's shader,
//                             plus the material's emitted radiance; background black.
// Determinism: each pixel is a pure function of its fragment and the vertex stream, and each
// tile writes only its own pixels, so the image is the same for any thread count.
#pragma once

#include <cstddef>
#include <functional>

#include "core/image.h"
#include "core/thread_pool.h"
#include "gi/solver.h"
#include "scenes/scene.h"

namespace pbgi::shading {

struct RenderSettings {
  int width = 512;
  int height = 512;
  std::size_t target_samples = 4096;
  gi::SolveOptions solve;
  // Apply the scene's group dependencies (slides 33-34); false (--no-groups) lets every sample
  // see every other, to measure the leaks they prevent. Replaces solve.dependencies when true.
  bool use_groups = true;
  int tile_size = 64;
  float exposure = 1.0f;
};

struct RenderStats {
  std::size_t samples = 0;
  std::size_t triangles = 0;  // rendered (refined) triangles
  int iterations = 0;
  float residual = 0;
  bool used_default_light = false;  // the scene emits no light: gi::default_light() lit it
  double placement_seconds = 0;
  double solve_seconds = 0;
  double raster_seconds = 0;  // rasterization and shading
};

struct RenderResult {
  Image image;
  RenderStats stats;
};

RenderResult render(const scenes::Scene& scene, const scenes::Camera& camera, const RenderSettings& settings,
                    ThreadPool& pool);

}  // namespace pbgi::shading
