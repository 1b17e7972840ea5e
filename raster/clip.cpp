#include "raster/clip.h"

namespace pbgi::raster {
namespace {

// The point where the plane cuts the edge from `in` (distance d_in >= 0) to `out` (d_out < 0).
ClipVertex intersect(const ClipVertex& in, double d_in, const ClipVertex& out, double d_out) {
  double t = d_in / (d_in - d_out);
  ClipVertex r;
  r.p.x = in.p.x + t * (out.p.x - in.p.x);
  r.p.y = in.p.y + t * (out.p.y - in.p.y);
  r.p.z = in.p.z + t * (out.p.z - in.p.z);
  r.p.w = in.p.w + t * (out.p.w - in.p.w);
  for (int k = 0; k < 3; ++k) r.b[k] = in.b[k] + t * (out.b[k] - in.b[k]);
  return r;
}

}  // namespace

ClipPolygon clip_triangle(const ClipPoint& a, const ClipPoint& b, const ClipPoint& c, std::uint32_t planes,
                          const Viewport& viewport) {
  ClipPolygon polys[2];
  ClipPolygon* src = &polys[0];
  ClipPolygon* dst = &polys[1];
  src->v[0] = {a, {1, 0, 0}};
  src->v[1] = {b, {0, 1, 0}};
  src->v[2] = {c, {0, 0, 1}};
  src->count = 3;

  for (int plane = 0; plane < kPlaneCount; ++plane) {
    if (!(planes & (1u << plane))) continue;
    // Keep inside vertices, insert the crossing point on every edge that crosses the plane.
    dst->count = 0;
    double d[kMaxClipVertices];
    for (int i = 0; i < src->count; ++i) d[i] = plane_distance(src->v[i].p, plane, viewport);
    for (int i = 0; i < src->count; ++i) {
      int j = (i + 1 == src->count) ? 0 : i + 1;
      bool in_i = d[i] >= 0, in_j = d[j] >= 0;
      if (in_i) dst->v[dst->count++] = src->v[i];
      if (in_i && !in_j) dst->v[dst->count++] = intersect(src->v[i], d[i], src->v[j], d[j]);
      if (!in_i && in_j) dst->v[dst->count++] = intersect(src->v[j], d[j], src->v[i], d[i]);
    }
    if (dst->count < 3) {
      dst->count = 0;
      return *dst;
    }
    ClipPolygon* t = src;
    src = dst;
    dst = t;
  }
  return *src;
}

}  // namespace pbgi::raster
