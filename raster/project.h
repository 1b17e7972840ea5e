// Projection of clip-space vertices to snapped window coordinates, and the clip planes.
//
// The planes, in the fixed order the clipper applies them; a point is inside a plane when its
// distance (computed in double exactly as plane_distance() does) is >= 0:
//   0 near       z
//   1 positive w w - kMinClipW
//   2 right      gx w - x      3 left    gx w + x
//   4 bottom     gy w - y      5 top     gy w + y     (NDC y up: +y is the image top)
// with gx = 1 + 2 kGuardBandPixels / width (so the plane lies kGuardBandPixels right of the image)
// and gy likewise. Points inside all planes snap to |Xs|, |Ys| < 2^23.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/math.h"
#include "raster/rasterizer.h"

namespace pbgi::raster {

inline constexpr int kPlaneCount = 6;
inline constexpr std::uint32_t kNonFiniteBit = 1u << kPlaneCount;

struct Viewport {
  int width = 0, height = 0;
  double gx = 1, gy = 1;        // guard-band plane factors
  double sx = 0, sy = 0;        // width * 128, height * 128: NDC to 8-bit fixed point
};

inline Viewport make_viewport(int width, int height) {
  Viewport v;
  v.width = width;
  v.height = height;
  v.gx = 1.0 + 2.0 * kGuardBandPixels / width;
  v.gy = 1.0 + 2.0 * kGuardBandPixels / height;
  v.sx = width * 128.0;
  v.sy = height * 128.0;
  return v;
}

// A clip-space point in double, as the clipper carries it.
struct ClipPoint {
  double x, y, z, w;
};

inline double plane_distance(const ClipPoint& p, int plane, const Viewport& v) {
  switch (plane) {
    case 0: return p.z;
    case 1: return p.w - kMinClipW;
    case 2: return v.gx * p.w - p.x;
    case 3: return v.gx * p.w + p.x;
    case 4: return v.gy * p.w - p.y;
    default: return v.gy * p.w + p.y;
  }
}

// Bit p set when the point is outside plane p; kNonFiniteBit when a coordinate is NaN or inf.
inline std::uint32_t outcode(const ClipPoint& p, const Viewport& v) {
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w))) return kNonFiniteBit;
  std::uint32_t code = 0;
  code |= (p.z < 0) ? 1u : 0u;
  code |= (p.w - kMinClipW < 0) ? 2u : 0u;
  code |= (v.gx * p.w - p.x < 0) ? 4u : 0u;
  code |= (v.gx * p.w + p.x < 0) ? 8u : 0u;
  code |= (v.gy * p.w - p.y < 0) ? 16u : 0u;
  code |= (v.gy * p.w + p.y < 0) ? 32u : 0u;
  return code;
}

// A vertex after the divide: snapped window position, z/w and 1/w.
struct ScreenVertex {
  std::int32_t x = 0, y = 0;  // 8-bit fixed point, see the conventions in rasterizer.h
  float z = 0;                // z/w
  float inv_w = 0;            // 1/w
};

// Only for points inside all planes (outcode 0).
inline ScreenVertex snap(const ClipPoint& p, const Viewport& v) {
  ScreenVertex s;
  double xn = p.x / p.w, yn = p.y / p.w;
  s.x = static_cast<std::int32_t>(std::floor((xn + 1.0) * v.sx + 0.5));
  s.y = static_cast<std::int32_t>(std::floor((1.0 - yn) * v.sy + 0.5));
  s.z = static_cast<float>(p.z / p.w);
  s.inv_w = static_cast<float>(1.0 / p.w);
  return s;
}

inline ClipPoint to_clip_point(const vec4& p) { return {p.x, p.y, p.z, p.w}; }

}  // namespace pbgi::raster
