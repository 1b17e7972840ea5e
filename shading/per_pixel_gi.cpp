#include "shading/per_pixel_gi.h"

#include "core/error.h"

namespace pbgi::shading {

PixelGather gather_per_pixel(std::span<const gi::Sample> receivers, std::span<const std::uint8_t> wanted,
                             std::span<const gi::Sample> samples, std::span<const gi::SampleIrradiance> solved,
                             const gi::GroupDependencies& dependencies, ThreadPool& pool) {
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
  // Gather from every sample.
  out.irradiance = gi::gather_at(compact, samples, solved, pool, dependencies);
  for (auto& value : out.irradiance)
    for (auto& ir : value.ir) ir *= kInvPi;
  return out;
}

}  // namespace pbgi::shading
