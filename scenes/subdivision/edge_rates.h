// Tessellation rates per cage edge: how many segments the limit curve of each cage edge is cut
// into. The rate belongs to the edge, not to a face, so the two faces beside an edge always cut
// it the same way; with the shared boundary points of scenes/subdivision/limit_tessellation.h
// that keeps the tessellation free of cracks and T-junctions at any mix of rates.
//
// Adaptive rate (Bunnell's engines pick the tessellation from screen size, slide 18):
//   rate(edge) = clamp(ceil(L_pixels / pixels_per_segment), 1, max_rate),
//   L_pixels   = |a - b| * f / max(min(d_a, d_b), znear),  f = (height / 2) / tan(yfov / 2),
// where a, b are the edge's cage vertices and d their depth along the camera's view direction.
// The length is that of the cage edge seen at the depth of its nearer end: the limit surface
// lies inside the cage's hull, so this errs towards more segments, and it needs no clipping for
// edges behind the camera (they get the rate of an edge at the near plane, which max_rate caps).
// Orthographic cameras use f = height / (2 ymag) and no depth division.
#pragma once

#include <vector>

#include "scenes/scene.h"
#include "scenes/subdivision/subdivision_surface.h"

namespace pbgi::scenes::subdivision {

inline constexpr int kMaxEdgeRate = 64;

// Indexed by the cage edge (OpenSubdiv's base-level edge index).
using EdgeRates = std::vector<int>;

// Every edge cut into `rate` segments; throws InputError unless 1 <= rate <= kMaxEdgeRate.
EdgeRates uniform_edge_rates(const SubdivisionSurface& surface, int rate);

struct AdaptiveRateOptions {
  float pixels_per_segment = 4.0f;  // target length of one tessellated segment on screen
  int max_rate = kMaxEdgeRate;
};

// The rate above for an image of `height` pixels seen through `camera`; throws InputError for a
// pixels_per_segment that is not positive or a max_rate outside 1..kMaxEdgeRate.
EdgeRates adaptive_edge_rates(const SubdivisionSurface& surface, const Camera& camera, int height,
                              const AdaptiveRateOptions& options);

}  // namespace pbgi::scenes::subdivision
