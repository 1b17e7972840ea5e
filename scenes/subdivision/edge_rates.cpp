#include "scenes/subdivision/edge_rates.h"

#include <algorithm>
#include <cmath>

#include "core/detmath.h"
#include "core/error.h"

namespace pbgi::scenes::subdivision {

EdgeRates uniform_edge_rates(const SubdivisionSurface& surface, int rate) {
  if (rate < 1 || rate > kMaxEdgeRate)
    throw InputError(surface.cage().source + ": tessellation rate " + std::to_string(rate) + " is out of range (1 to " +
                     std::to_string(kMaxEdgeRate) + ")");
  return EdgeRates(surface.refiner().GetLevel(0).GetNumEdges(), rate);
}

EdgeRates adaptive_edge_rates(const SubdivisionSurface& surface, const Camera& camera, int height,
                              const AdaptiveRateOptions& options) {
  if (!(options.pixels_per_segment > 0.0f) || !std::isfinite(options.pixels_per_segment))
    throw InputError(surface.cage().source + ": pixels per segment must be a positive number");
  if (options.max_rate < 1 || options.max_rate > kMaxEdgeRate)
    throw InputError(surface.cage().source + ": the largest tessellation rate must be from 1 to " + std::to_string(kMaxEdgeRate));

  const bool perspective = camera.type == Camera::Type::Perspective;
  const double focal = perspective ? 0.5 * height / detmath::tan(0.5 * camera.yfov) : 0.5 * height / camera.ymag;
  const dvec3 eye(camera.camera_to_world[3]);
  const dvec3 forward = -dvec3(camera.camera_to_world[2]);  // the camera looks along its local -z
  const auto depth = [&](const dvec3& p) { return std::max(glm::dot(p - eye, forward), static_cast<double>(camera.znear)); };

  const auto& level = surface.refiner().GetLevel(0);
  const std::vector<dvec3>& positions = surface.cage().positions;
  EdgeRates rates(level.GetNumEdges());
  for (int e = 0; e < level.GetNumEdges(); ++e) {
    const auto ends = level.GetEdgeVertices(e);
    const dvec3 a = positions[ends[0]], b = positions[ends[1]];
    double pixels = glm::length(a - b) * focal;
    if (perspective) pixels /= std::min(depth(a), depth(b));
    const double segments = std::ceil(pixels / options.pixels_per_segment);
    rates[e] = static_cast<int>(std::clamp(segments, 1.0, static_cast<double>(options.max_rate)));
  }
  return rates;
}

}  // namespace pbgi::scenes::subdivision
