#include "raster/setup.h"

#include <algorithm>

namespace pbgi::raster {
namespace {

struct Bounds {
  std::int32_t min_x, max_x, min_y, max_y;
};

Bounds bounds(const ScreenVertex v[3]) {
  return {std::min({v[0].x, v[1].x, v[2].x}), std::max({v[0].x, v[1].x, v[2].x}), std::min({v[0].y, v[1].y, v[2].y}),
          std::max({v[0].y, v[1].y, v[2].y})};
}

PixelBox box_of(const Bounds& b, int width, int height) {
  return {std::max((b.min_x - 128 + 255) >> kSubpixelBits, 0), std::max((b.min_y - 128 + 255) >> kSubpixelBits, 0),
          std::min((b.max_x - 128) >> kSubpixelBits, width - 1), std::min((b.max_y - 128) >> kSubpixelBits, height - 1)};
}

}  // namespace

PixelBox pixel_box(const ScreenVertex v[3], int width, int height) { return box_of(bounds(v), width, height); }

bool setup_triangle(const ScreenVertex vin[3], const float bary[3][3], bool front_facing, std::uint32_t triangle,
                    int width, int height, SetupTriangle& t) {
  std::int64_t area2 = signed_area2(vin[0], vin[1], vin[2]);
  if (area2 == 0 || (area2 < 0) != front_facing) return false;

  // Order the vertices so that the interior is on the positive side of every edge (area2 > 0).
  int order[3] = {0, 1, 2};
  if (area2 < 0) {
    order[1] = 2;
    order[2] = 1;
    area2 = -area2;
  }
  const ScreenVertex v[3] = {vin[order[0]], vin[order[1]], vin[order[2]]};

  const Bounds extent = bounds(v);
  const PixelBox box = box_of(extent, width, height);
  if (box.empty()) return false;
  t.px0 = box.x0, t.py0 = box.y0, t.px1 = box.x1, t.py1 = box.y1;

  // Edge functions, with the top-left bias: edge k runs from vertex k+1 to vertex k+2.
  t.bias_mask = 0;
  for (int k = 0; k < 3; ++k) {
    const ScreenVertex& vi = v[(k + 1) % 3];
    const ScreenVertex& vj = v[(k + 2) % 3];
    t.a[k] = vi.y - vj.y;
    t.b[k] = vj.x - vi.x;
    t.c[k] = static_cast<std::int64_t>(vj.y - vi.y) * vi.x - static_cast<std::int64_t>(vj.x - vi.x) * vi.y;
    bool top_left = t.a[k] > 0 || (t.a[k] == 0 && t.b[k] > 0);
    if (!top_left) {
      t.c[k] -= 1;
      t.bias_mask |= static_cast<std::uint8_t>(1u << k);
    }
  }

  // Depth plane z = z0 + lambda1 (z1 - z0) + lambda2 (z2 - z0), lambda_k = E_k / area2, in double,
  // rewritten per pixel step from the centre of the box's first pixel (px0, py0).
  double inv_area2 = 1.0 / static_cast<double>(area2);
  t.area2 = area2;
  t.inv_area2 = inv_area2;
  double dz1 = (static_cast<double>(v[1].z) - v[0].z) * inv_area2;
  double dz2 = (static_cast<double>(v[2].z) - v[0].z) * inv_area2;
  const std::int64_t ref_x = static_cast<std::int64_t>(t.px0) * 256 + 128;
  const std::int64_t ref_y = static_cast<std::int64_t>(t.py0) * 256 + 128;
  double e1 = static_cast<double>(t.a[1] * ref_x + t.b[1] * ref_y + t.c[1] + ((t.bias_mask >> 1) & 1));
  double e2 = static_cast<double>(t.a[2] * ref_x + t.b[2] * ref_y + t.c[2] + ((t.bias_mask >> 2) & 1));
  t.z_ref = static_cast<float>(v[0].z + (e1 * dz1 + e2 * dz2));
  t.dz_dx = static_cast<float>(256.0 * (t.a[1] * dz1 + t.a[2] * dz2));
  t.dz_dy = static_cast<float>(256.0 * (t.b[1] * dz1 + t.b[2] * dz2));

  t.triangle = triangle;
  // bary == nullptr: the original triangle itself (identity barycentrics, rows maybe swapped).
  const bool identity = bary == nullptr;
  for (int k = 0; k < 3; ++k) {
    t.inv_w[k] = v[k].inv_w;
    if (!identity)
      for (int j = 0; j < 3; ++j) t.bary[k][j] = bary[order[k]][j];
  }
  t.flags = static_cast<std::uint8_t>((front_facing ? kFrontFacing : 0) | (identity ? kPermutedIdentity : 0) |
                                      (identity && order[1] == 2 ? kSwapped : 0) |
                                      (v[0].inv_w == v[1].inv_w && v[1].inv_w == v[2].inv_w ? kAffine : 0) |
                                      (extent.max_x - extent.min_x < (1 << 14) && extent.max_y - extent.min_y < (1 << 14) ? kEdge32 : 0));
  return true;
}

}  // namespace pbgi::raster
