// Homogeneous clipping of one triangle against the planes of raster/project.h.
//
// Sutherland-Hodgman (1974) over the planes in their fixed order. The intersection on an edge is
// always computed from its inside end towards its outside end, so an edge shared by two
// triangles is cut at bit-identical points whichever triangle (and direction) it comes from, and
// shared clipped edges stay watertight.
#pragma once

#include <cstdint>

#include "raster/project.h"

namespace pbgi::raster {

// A polygon vertex: its clip-space position and its barycentric coordinates with respect to the
// original triangle's vertices 0, 1, 2.
struct ClipVertex {
  ClipPoint p;
  double b[3];
};

// Each plane adds at most one vertex to a convex polygon.
inline constexpr int kMaxClipVertices = 3 + kPlaneCount;

struct ClipPolygon {
  ClipVertex v[kMaxClipVertices];
  int count = 0;
};

// Clips the triangle (a, b, c) against the planes whose bits are set in `planes`. Returns the
// convex polygon (count < 3 when nothing is left).
ClipPolygon clip_triangle(const ClipPoint& a, const ClipPoint& b, const ClipPoint& c, std::uint32_t planes,
                          const Viewport& viewport);

}  // namespace pbgi::raster
