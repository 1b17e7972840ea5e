#include "shading/per_pixel_gi.h"

#include <algorithm>

#include "core/error.h"
#include "gi/hierarchical_solver.h"

namespace pbgi::shading {

PixelSources per_pixel_sources(const scenes::Scene& scene, const gi::SampledScene& sampled,
                               std::span<const gi::SampleIrradiance> solved) {
  PBGI_ASSERT(solved.size() == sampled.samples.size());
  PixelSources out;
  bool any_marked = false;
  for (const scenes::Material& m : scene.materials) any_marked = any_marked || m.per_pixel_source;
  if (!any_marked) {
    out.samples.assign(sampled.samples.begin(), sampled.samples.end());
    out.solved.assign(solved.begin(), solved.end());
    return out;
  }
  // Marked primitives' samples (fronts, then backs, as placed), then the punctual lights'.
  std::vector<std::uint8_t> keep(sampled.samples.size(), 0);
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    if (!scene.materials[sampled.primitives[p].material].per_pixel_source) continue;
    const std::size_t vertices = sampled.primitives[p].positions.size();
    for (std::uint32_t first : {sampled.first_sample[p], sampled.back_first_sample[p]})
      if (first != gi::kNoBackSamples) std::fill_n(keep.begin() + first, vertices, std::uint8_t{1});
  }
  std::fill(keep.begin() + static_cast<std::ptrdiff_t>(sampled.light_sample_begin), keep.end(), std::uint8_t{1});
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) {
      out.samples.push_back(sampled.samples[i]);
      out.solved.push_back(solved[i]);
    }
  return out;
}

PixelGather gather_per_pixel(std::span<const gi::Sample> receivers, std::span<const std::uint8_t> wanted,
                             std::span<const gi::Sample> samples, std::span<const gi::SampleIrradiance> solved,
                             const gi::GroupDependencies& dependencies, ThreadPool& pool,
                             const gi::SolveOptions* hierarchy, const gi::Transfer* transfer) {
  PBGI_ASSERT(receivers.size() == wanted.size());
  constexpr float kInvPi = 0.318309886183790671538f;
  PixelGather out;
  out.slot.assign(receivers.size(), kNotGathered);
  // Compact the wanted pixels in pixel order.
  std::vector<gi::Sample> compact;
  for (std::size_t p = 0; p < receivers.size(); ++p)
    if (wanted[p]) {
      out.slot[p] = static_cast<std::uint32_t>(compact.size());
      compact.push_back(receivers[p]);
    }
  // Gather from every sample (through the given transfer, or a cluster tree over them when
  // `hierarchy` is given).
  if (transfer) {
    gi::SolveOptions options;
    options.dependencies = dependencies;
    out.irradiance = transfer->gather_at(compact, samples, solved, options, pool);
  } else if (hierarchy) {
    gi::HierarchicalSolver tree;
    tree.fit(samples, *hierarchy);
    out.irradiance = tree.gather_at(compact, samples, solved, *hierarchy, pool);
  } else {
    out.irradiance = gi::gather_at(compact, samples, solved, pool, dependencies);
  }
  for (auto& value : out.irradiance)
    for (auto& ir : value.ir) ir *= kInvPi;
  return out;
}

}  // namespace pbgi::shading
