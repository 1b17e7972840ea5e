#include "shading/sample_view.h"

#include <cmath>
#include <vector>

#include "core/detmath.h"
#include "core/error.h"
#include "raster/rasterizer.h"
#include "shading/projection.h"

namespace pbgi::shading {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr float kInvPi = 0.318309886183790671538f;

// The disks as triangle fans: disk d (in drawing order) owns vertices d * (K + 1) .. (centre
// first, then the rim counter-clockwise about the normal) and triangles d * K ...
struct DiskMesh {
  std::vector<std::uint32_t> order;  // sample index of each disk, culled disks first
  std::size_t culled = 0;            // how many of them are drawn with back faces culled
  std::vector<vec4> clip;
  std::vector<std::uint32_t> indices;
};

// Which surface samples have a back twin (gi/sample_placement.h): those are drawn one-sided.
std::vector<bool> has_back_twin(const gi::SampledScene& sampled) {
  std::vector<bool> twin(sampled.light_sample_begin, false);
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    if (sampled.back_first_sample[p] == gi::kNoBackSamples) continue;
    const std::size_t n = sampled.primitives[p].positions.size();
    for (std::size_t v = 0; v < n; ++v) {
      twin[sampled.first_sample[p] + v] = true;
      twin[sampled.back_first_sample[p] + v] = true;
    }
  }
  return twin;
}

DiskMesh build_disks(const gi::SampledScene& sampled, const mat4& world_to_clip) {
  DiskMesh mesh;
  // Drawing order: the one-sided disks, then the two-sided ones, each in sample order.
  const std::vector<bool> twin = has_back_twin(sampled);
  for (std::uint32_t i = 0; i < sampled.light_sample_begin; ++i)
    if (twin[i]) mesh.order.push_back(i);
  mesh.culled = mesh.order.size();
  for (std::uint32_t i = 0; i < sampled.light_sample_begin; ++i)
    if (!twin[i]) mesh.order.push_back(i);

  // Rim directions, and the rim radius for which the K-gon has the disk's area:
  // A = K/2 R^2 times the sine of 2 pi / K.
  vec2 rim[kDiskSegments];
  for (int k = 0; k < kDiskSegments; ++k) {
    const double angle = kTwoPi * k / kDiskSegments;
    rim[k] = vec2(static_cast<float>(detmath::cos(angle)), static_cast<float>(detmath::sin(angle)));
  }
  const float polygon_area_per_r2 = 0.5f * kDiskSegments * static_cast<float>(detmath::sin(kTwoPi / kDiskSegments));

  for (std::uint32_t sample : mesh.order) {
    const gi::Sample& s = sampled.samples[sample];
    const float radius = std::sqrt(s.area / polygon_area_per_r2);
    const auto base = static_cast<std::uint32_t>(mesh.clip.size());
    mesh.clip.push_back(world_to_clip * vec4(s.position, 1.0f));
    for (const vec2& d : rim) {
      const vec3 p = s.position + radius * (d.x * s.tangent + d.y * s.bitangent);
      mesh.clip.push_back(world_to_clip * vec4(p, 1.0f));
    }
    for (std::uint32_t k = 0; k < kDiskSegments; ++k) {
      mesh.indices.push_back(base);
      mesh.indices.push_back(base + 1 + k);
      mesh.indices.push_back(base + 1 + (k + 1) % kDiskSegments);
    }
  }
  return mesh;
}

}  // namespace

Image render_sample_view(const gi::SampledScene& sampled, std::span<const gi::SampleIrradiance> irradiance,
                         const scenes::Camera& camera, const RenderSettings& settings, ThreadPool& pool) {
  PBGI_ASSERT(irradiance.size() == sampled.samples.size());
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const DiskMesh mesh = build_disks(sampled, make_projection(camera, aspect).world_to_clip);

  // Each disk's flat colour, in drawing order.
  std::vector<vec3> colour(mesh.order.size());
  for (std::size_t d = 0; d < mesh.order.size(); ++d)
    colour[d] = gi::received_along_normal(irradiance[mesh.order[d]]) * kInvPi * settings.exposure;

  // Two draws over one vertex array: one-sided disks, then two-sided ones.
  const std::size_t culled_indices = mesh.culled * kDiskSegments * 3;
  raster::DrawCall draws[2];
  draws[0].clip_positions = draws[1].clip_positions = mesh.clip;
  draws[0].indices = std::span<const std::uint32_t>(mesh.indices).first(culled_indices);
  draws[1].indices = std::span<const std::uint32_t>(mesh.indices).subspan(culled_indices);
  draws[1].double_sided = true;

  // Rasterize; every pixel takes its disk's colour.
  Image image(settings.width, settings.height);
  auto shade_tile = [&](const raster::TileView& tile, unsigned) {
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x) {
        const raster::Fragment& f = tile.fragments[y * tile.stride + x];
        image.at(tile.x0 + x, tile.y0 + y) = f.triangle == raster::kNoTriangle ? vec3(0.0f) : colour[f.triangle / kDiskSegments];
      }
  };
  rasterize(draws, settings, pool, shade_tile);
  return image;
}

}  // namespace pbgi::shading
