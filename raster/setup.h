// Triangle setup: from three snapped vertices to the integer edge functions, the pixel bounding
// box, the depth plane and the data the resolve step needs for barycentrics. A pure function of
// its arguments: the front end bins by the box alone and each tile sets up the triangles it
// replays (raster/frontend.h), so every tile sees the same bits.
#pragma once

#include <cstdint>

#include "raster/project.h"

namespace pbgi::raster {

inline constexpr std::uint8_t kFrontFacing = 1;
inline constexpr std::uint8_t kPermutedIdentity = 2;  // bary is the identity with rows 1, 2 maybe swapped
inline constexpr std::uint8_t kSwapped = 4;           // ... and they are
inline constexpr std::uint8_t kAffine = 8;            // equal 1/w at the vertices: b = lambda
// Vertex extents below 2^14 (64 pixels) on both axes: at any pixel centre within 8 pixels of the
// bounding box, |E| < 2 * 2^14 * (2^14 + 2^11) < 2^30, so edge functions fit in 32 bits.
inline constexpr std::uint8_t kEdge32 = 16;

struct SetupTriangle {
  // Edge k is opposite vertex k, E_k(p) = a[k] pX + b[k] pY + c[k] at pixel centre p in 8-bit fixed
  // point, with the top-left bias (0 or -1) already in c[k]: the centre is covered iff all three
  // are >= 0. Unbiased E_k / area2 is the screen-space barycentric of vertex k.
  std::int64_t c[3];
  std::int32_t a[3], b[3];
  std::int64_t area2;               // = sum of the three unbiased edge functions, > 0
  double inv_area2;                 // 1 / area2
  std::int32_t px0, py0, px1, py1;  // inclusive pixel bounding box, clamped to the image
  // Depth at pixel (x, y): z = z_ref + float(x - px0) * dz_dx + float(y - py0) * dz_dy, evaluated
  // in float in this order (the plane through the vertices' z/w, in pixel steps from px0, py0).
  float z_ref, dz_dx, dz_dy;
  std::uint32_t triangle;   // global id
  std::uint8_t flags;       // kFrontFacing, kPermutedIdentity, kSwapped, kAffine, kEdge32
  std::uint8_t bias_mask;   // bit k set when edge k carries the -1 bias
  // Resolve: 1/w of the three vertices and their barycentrics w.r.t. the original triangle
  // (bary is left unset with kPermutedIdentity).
  float inv_w[3];
  float bary[3][3];
};

// The pixels whose centres (256 px + 128) lie within the snapped vertices' bounding box, clamped
// to the image, inclusive; empty when x0 > x1 or y0 > y1. Binning needs only this of the setup.
struct PixelBox {
  std::int32_t x0, y0, x1, y1;
  bool empty() const { return x0 > x1 || y0 > y1; }
};
PixelBox pixel_box(const ScreenVertex v[3], int width, int height);

// Sets up the triangle (v0, v1, v2) with original-triangle barycentrics bary[k] for vertex k;
// bary == nullptr means the identity (v is the original triangle, unclipped).
// `front_facing` is the facing of the whole original triangle (sign of area2 < 0); pieces whose
// own snapped orientation disagrees with it (slivers flipped by snapping) or have zero area are
// rejected, as are pieces whose bounding box holds no pixel centre. Returns false when rejected.
bool setup_triangle(const ScreenVertex v[3], const float bary[3][3], bool front_facing, std::uint32_t triangle,
                    int width, int height, SetupTriangle& out);

// Twice the signed area of the snapped triangle in window coordinates (Y down): negative for a
// front-facing (counter-clockwise in NDC) triangle.
inline std::int64_t signed_area2(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2) {
  return static_cast<std::int64_t>(v1.x - v0.x) * (v2.y - v0.y) -
         static_cast<std::int64_t>(v2.x - v0.x) * (v1.y - v0.y);
}

}  // namespace pbgi::raster
