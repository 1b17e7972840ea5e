// Per-pixel PBGI (Bunnell 2010, slide 19): for surfaces the artist flags
// (scenes::Material::per_pixel_gi, glTF extras.pbgi_per_pixel), the three irradiance values are
// gathered at every pixel from the sample cloud instead of interpolated from the vertices.
//
// Conventions:
//  - Receivers are the visible pixels' surface points with their shading frames (interpolated
//    normal and tangent, flipped on the back of a double-sided surface), found by a first
//    rasterization pass; they gather, in pixel order, from every sample with its solved values
//    with the scene's group dependencies: by brute force (gi::gather_at), or through a cluster
//    tree over the sources (gi::HierarchicalSolver::gather_at) when the solve's choice of solver
//    would take the hierarchy for that many samples. Both are deterministic for any thread
//    count, one writer per receiver.
//  - Sources (slide 19: "from the samples the artist marks as important, or all"): when any
//    material has extras.pbgi_per_pixel_source (scenes::Material::per_pixel_source), pixels
//    gather only from the samples of primitives with a marked material (front and back) and of
//    the punctual lights, with the values the solve left them (which came from every sample);
//    otherwise from all samples. Per pixel the cost is then proportional to the marked samples.
//  - Values are stored divided by pi, as the vertex stream carries them (shading/shader.h).
//  - Cost: a second rasterization plus (pixels x samples) transfers by brute force, about
//    (pixels x log samples) through the tree; see docs/proxies-and-per-pixel-gi.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "gi/group_dependencies.h"
#include "gi/sample.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "gi/transfer.h"
#include "scenes/scene.h"

namespace pbgi::shading {

inline constexpr std::uint32_t kNotGathered = 0xffffffffu;

struct PixelGather {
  std::vector<std::uint32_t> slot;               // per pixel: index into irradiance, or kNotGathered
  std::vector<gi::SampleIrradiance> irradiance;  // ir / pi, one per gathered pixel
};

// The samples per-pixel GI gathers from, and their solved values (one per sampled.samples).
struct PixelSources {
  std::vector<gi::Sample> samples;
  std::vector<gi::SampleIrradiance> solved;
};
PixelSources per_pixel_sources(const scenes::Scene& scene, const gi::SampledScene& sampled,
                               std::span<const gi::SampleIrradiance> solved);

// receivers[p] is pixel p's receiver where wanted[p] != 0. With `transfer`, through it (with
// `dependencies`); else with `hierarchy` (its dependencies and hierarchy options), through a
// tree built on the samples; else by brute force with `dependencies`.
PixelGather gather_per_pixel(std::span<const gi::Sample> receivers, std::span<const std::uint8_t> wanted,
                             std::span<const gi::Sample> samples, std::span<const gi::SampleIrradiance> solved,
                             const gi::GroupDependencies& dependencies, ThreadPool& pool,
                             const gi::SolveOptions* hierarchy = nullptr, const gi::Transfer* transfer = nullptr);

}  // namespace pbgi::shading
