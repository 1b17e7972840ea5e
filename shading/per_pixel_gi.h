// Per-pixel PBGI (Bunnell 2010, slide 19): for surfaces the artist flags
// (scenes::Material::per_pixel_gi, glTF extras.pbgi_per_pixel), the three irradiance values are
// gathered at every pixel from the sample cloud instead of interpolated from the vertices.
//
// Conventions:
//  - Receivers are the visible pixels' surface points with their shading frames (interpolated
//    normal and tangent, flipped on the back of a double-sided surface), found by a first
//    rasterization pass; they gather, in pixel order, from every sample with its solved values
//    (gi::gather_at, the brute-force gather: deterministic for any thread count, one writer per
//    receiver) with the scene's group dependencies. The talk's artist-chosen subset of samples is
//    not implemented: all samples are gathered.
//  - Values are stored divided by pi, as the vertex stream carries them (shading/shader.h).
//  - Cost: a second rasterization plus (pixels x samples) transfers; see the README.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "gi/group_dependencies.h"
#include "gi/sample.h"
#include "gi/solver.h"

namespace pbgi::shading {

inline constexpr std::uint32_t kNotGathered = 0xffffffffu;

struct PixelGather {
  std::vector<std::uint32_t> slot;               // per pixel: index into irradiance, or kNotGathered
  std::vector<gi::SampleIrradiance> irradiance;  // ir / pi, one per gathered pixel
};

// receivers[p] is pixel p's receiver where wanted[p] != 0.
PixelGather gather_per_pixel(std::span<const gi::Sample> receivers, std::span<const std::uint8_t> wanted,
                             std::span<const gi::Sample> samples, std::span<const gi::SampleIrradiance> solved,
                             const gi::GroupDependencies& dependencies, ThreadPool& pool);

}  // namespace pbgi::shading
