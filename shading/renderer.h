// Public API (docs/library.md): RenderSettings, solve_scene, shade_scene, render.
//
// One frame from a scene: place samples, solve PBGI, rasterize in tiles, shade every pixel.
//
// The pipeline, and who owns each step:
//   1. gi/sample_placement.h  refines the scene's triangles; one sample per refined vertex;
//                             a subdivision cage solves on its faces (gi/cage_samples.h); or
//                             gi/proxy_placement.h: samples on proxies (RenderSettings::proxy_ratio);
//   2. gi/hierarchical_solver.h three irradiance values per sample (W/m^2), or the brute-force
//                             gi/solver.h (RenderSettings::solver; automatic by sample count);
//   3. this file              the vertex stream: world position, frame, ir / pi per vertex;
//                             clip positions from shading/projection.h; one draw per primitive;
//   4. raster/rasterizer.h    visibility per tile (triangle id and barycentrics per pixel);
//   5. shading/shader.h       per pixel: interpolate the vertex stream (or, for materials
//                             flagged per pixel, gather at the pixel: shading/per_pixel_gi.h),
//                             the talk's shader, plus the material's emitted radiance; background black.
// render() runs all five; steps 1-2 (solve_scene) and 3-5 (shade_scene) are also callable alone,
// so an image can be made from any per-sample irradiance (after each iteration, say) without
// placing the samples again.
// Determinism: each pixel is a pure function of its fragment and the vertex stream, and each
// tile writes only its own pixels, so the image is the same for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/image.h"
#include "core/thread_pool.h"
#include "gi/proxy_placement.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "gi/transfer.h"
#include "raster/rasterizer.h"
#include "scenes/scene.h"

namespace pbgi::shading {

struct FrameCoherence;

// The automatic solver choice is made per stage on the work it would do. Brute force costs one
// transfer per (receiver, source) pair per pass; the hierarchy about receivers times the logarithm
// of the sources, plus its tree. Brute force is exact, and below kHierarchyFromPairs pairs per pass
// it is affordable: the solve of the default scene's 4 054 samples takes 8.6 ms an iteration, the
// hierarchy 2.4 ms with its 0.56 % RMS error (docs/hierarchy.md), which would change
// every golden image; from it on the hierarchy, 13x faster per iteration at 10 000 samples and 150x
// at 100 000 (bench/hierarchy_bench). So the solve of n samples takes the hierarchy from n = 8 192
// on, and the final gather at r render vertices from r x n pairs, as does per-pixel GI at its
// pixels.
inline constexpr std::size_t kHierarchyFromSamples = 8192;
inline constexpr std::uint64_t kHierarchyFromPairs = std::uint64_t{kHierarchyFromSamples} * kHierarchyFromSamples;

struct RenderSettings {
  int width = 512;
  int height = 512;
  std::size_t target_samples = 4096;
  gi::SolveOptions solve;
  // Which solver, for the solve and for every gather: the O(n^2) brute force (gi/solver.h), the
  // hierarchical one (gi/hierarchical_solver.h, accuracy set by solve.hierarchy), or automatic:
  // per stage, brute force below kHierarchyFromPairs pairs (uses_hierarchy), else the hierarchy.
  enum class Solver { automatic, hierarchy, brute_force };
  Solver solver = Solver::automatic;
  // Apply the scene's group dependencies (slides 33-34); false (--no-groups) lets every sample
  // see every other, to measure the leaks they prevent. Replaces solve.dependencies when true.
  bool use_groups = true;
  int tile_size = 64;
  float exposure = 1.0f;
  // Light only (--view irradiance): every surface white Lambertian (diffuse 1, no specular, no
  // texture colour, no emission), keeping normal maps, occlusion and alpha masks, so a pixel
  // shows the irradiance it receives / pi.
  bool light_only = false;
  // Proxy meshes (slide 36, gi/proxy_placement.h): > 0 solves at the vertices of proxies keeping
  // about this fraction of each mesh's triangles and up-samples to the unrefined render meshes;
  // target_samples is then not used. 0: uniform refinement (gi/sample_placement.h).
  float proxy_ratio = 0.0f;
  // Keeps proxies and up-sampling data between frames (may be null: rebuilt every frame).
  std::shared_ptr<gi::ProxyCache> proxy_cache;
  // Replaces the PBGI transfer (negative light) in the solve and in every gather, e.g. with
  // reference/visibility_transfer.h's ray-cast visibility (--transfer visibility); `solver`
  // then does not apply. Null: the PBGI transfer.
  std::shared_ptr<const gi::Transfer> transfer;
  // Per-pixel GI (slide 19) for materials with extras.pbgi_per_pixel; false (--no-per-pixel)
  // interpolates vertex values everywhere. Costs a second rasterization and one brute-force
  // gather over every sample per such pixel (docs/proxies-and-per-pixel-gi.md).
  bool per_pixel = true;
};

// Whether a stage in which `receivers` gather from `sources` runs through the hierarchy.
bool uses_hierarchy(RenderSettings::Solver solver, std::size_t receivers, std::size_t sources);

struct RenderStats {
  std::size_t samples = 0;
  std::size_t triangles = 0;  // rendered (refined) triangles
  int iterations = 0;
  float residual = 0;
  std::size_t bounded_rows = 0;  // samples whose bounce the row-sum bound scales (gi/solver.h)
  int discarded_iterations = 0;  // of an unbounded attempt that diverged (gi/solver.h "Divergence")
  bool used_default_light = false;  // the scene emits no light: gi::default_light() lit it
  bool warm_start = false;          // the solve started from the last frame's (FrameCoherence)
  std::size_t reused_primitives = 0;  // primitives copied from the last frame's placement
  double placement_seconds = 0;
  double solve_seconds = 0;
  double gather_seconds = 0;  // the final gather at render vertices, part of solve_seconds
  double raster_seconds = 0;  // rasterization and shading
  double shade_seconds = 0;   // the shader's share of raster_seconds (raster::RasterStats)
};

struct RenderResult {
  Image image;
  RenderStats stats;
};

// Steps 1-2: the scene's samples and their irradiance.
struct SolvedScene {
  gi::SampledScene sampled;
  std::vector<gi::SampleIrradiance> irradiance;  // one per sampled.samples entry, W/m^2
  // One per sampled.solve_samples entry when the solve ran on them (else empty): shade_scene
  // computes a translucent cage's subsurface colour on its face samples from these.
  std::vector<gi::SampleIrradiance> solve_irradiance;
  RenderStats stats;                             // placement and solve figures filled in
};

// Called after each solver iteration n = 1, 2, ... with that iteration's irradiance for every
// sample of sampled.samples (when the solve ran on a subset, already gathered at every vertex)
// and per sampled.solve_samples entry (`solved`; empty when the solve ran on every sample).
// The last call's values are exactly SolvedScene::irradiance and solve_irradiance.
using SceneIterationCallback =
    std::function<void(int iteration, const gi::SampledScene& sampled, std::span<const gi::SampleIrradiance> irradiance,
                       std::span<const gi::SampleIrradiance> solved)>;

// With `coherence` (shading/frame_coherence.h), the solve continues from that state's last frame
// and updates it; without, every call is independent (and gives the same bits as before).
SolvedScene solve_scene(const scenes::Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                        const SceneIterationCallback& on_iteration = {}, FrameCoherence* coherence = nullptr);

// Steps 3-5: the image of `sampled` (placed from `scene`) lit by `irradiance` (one per sample).
// `solved` (one per sampled.solve_samples entry, SolvedScene::solve_irradiance) is required when
// a subdivision cage is translucent: its subsurface colour is computed on the face samples.
// With `stats`, adds the shader's time to stats->shade_seconds.
Image shade_scene(const scenes::Scene& scene, const scenes::Camera& camera, const gi::SampledScene& sampled,
                  std::span<const gi::SampleIrradiance> irradiance, const RenderSettings& settings, ThreadPool& pool,
                  std::span<const gi::SampleIrradiance> solved = {}, RenderStats* stats = nullptr);

// Steps 4-5 for any draws: rasterizes them at the settings' size and tile size, calling
// shade_tile once per tile (raster/rasterizer.h). Shared by shade_scene and the sample view.
// With `stats`, the rasterizer's figures for this pass (raster::TileRasterizer::last_stats()).
void rasterize(std::span<const raster::DrawCall> draws, const RenderSettings& settings, ThreadPool& pool,
               const raster::ShadeTileFn& shade_tile, raster::RasterStats* stats = nullptr);

// Triangles drawn for `sampled`: its refined primitives' triangles.
std::size_t rendered_triangles(const gi::SampledScene& sampled);

RenderResult render(const scenes::Scene& scene, const scenes::Camera& camera, const RenderSettings& settings,
                    ThreadPool& pool);

}  // namespace pbgi::shading
