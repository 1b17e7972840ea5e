#include "raster/tile.h"

#include <algorithm>

namespace pbgi::raster {
namespace {

constexpr std::int64_t kPixel = 1 << kSubpixelBits;
constexpr std::int64_t kHalfPixel = kPixel / 2;

// Edge k at the centre of pixel (x, y).
inline std::int64_t edge_at(const SetupTriangle& t, int k, int x, int y) {
  return t.a[k] * (x * kPixel + kHalfPixel) + t.b[k] * (y * kPixel + kHalfPixel) + t.c[k];
}

// Fragment::b of triangle t at the centre of pixel (x, y): a fixed function of (t, x, y), shared
// by the resolve and the alpha test so both see the same bits.
inline void barycentrics_at(const SetupTriangle& t, int x, int y, float b[3]) {
  // Unbiased edge functions; the third from the identity E0 + E1 + E2 = area2.
  std::int64_t e[3];
  e[0] = edge_at(t, 0, x, y) + (t.bias_mask & 1);
  e[1] = edge_at(t, 1, x, y) + ((t.bias_mask >> 1) & 1);
  e[2] = t.area2 - e[0] - e[1];
  const std::uint8_t flags = t.flags;
  if ((flags & (kPermutedIdentity | kAffine)) == (kPermutedIdentity | kAffine)) {
    // Equal w at the vertices: the screen-space barycentrics lambda_k = E_k / area2.
    const bool swapped = (flags & kSwapped) != 0;
    b[0] = static_cast<float>(static_cast<double>(e[0]) * t.inv_area2);
    b[1] = static_cast<float>(static_cast<double>(swapped ? e[2] : e[1]) * t.inv_area2);
    b[2] = static_cast<float>(static_cast<double>(swapped ? e[1] : e[2]) * t.inv_area2);
  } else {
    // Perspective-correct barycentrics: lambda_k / w_k is linear in screen space.
    double q[3];
    for (int k = 0; k < 3; ++k) q[k] = static_cast<double>(e[k]) * static_cast<double>(t.inv_w[k]);
    double inv_sum = 1.0 / (q[0] + q[1] + q[2]);
    if (flags & kPermutedIdentity) {
      const bool swapped = (flags & kSwapped) != 0;
      b[0] = static_cast<float>(q[0] * inv_sum);
      b[1] = static_cast<float>((swapped ? q[2] : q[1]) * inv_sum);
      b[2] = static_cast<float>((swapped ? q[1] : q[2]) * inv_sum);
    } else {
      // A clipped piece: map to the original triangle's vertices.
      for (int j = 0; j < 3; ++j)
        b[j] = static_cast<float>((q[0] * t.bary[0][j] + q[1] * t.bary[1][j] + q[2] * t.bary[2][j]) * inv_sum);
    }
  }
}

// The scans call op.lane(i, covered, float(x - px0), float(y - py0)) for local pixel index i and
// pixel (x, y): a fixed function of the pixel, whichever scan runs. Ops are branch-free on
// `covered`: small triangles cover about half of their box in no predictable pattern.

// Any triangle, any box [x0, x1] x [y0, y1] (inclusive): 64-bit edge functions, one pixel at a time.
template <class Op>
inline void scan64(const SetupTriangle& t, int x0, int y0, int x1, int y1, Op& op) {
  std::int64_t row0 = edge_at(t, 0, x0, y0), row1 = edge_at(t, 1, x0, y0), row2 = edge_at(t, 2, x0, y0);
  const std::int64_t sx0 = t.a[0] * kPixel, sx1 = t.a[1] * kPixel, sx2 = t.a[2] * kPixel;
  const std::int64_t sy0 = t.b[0] * kPixel, sy1 = t.b[1] * kPixel, sy2 = t.b[2] * kPixel;
  for (int y = y0; y <= y1; ++y) {
    std::int64_t e0 = row0, e1 = row1, e2 = row2;
    int i = op.index(x0, y);
    const float fy = static_cast<float>(y - t.py0);
    for (int x = x0; x <= x1; ++x, ++i) {
      op.lane(i, (e0 | e1 | e2) >= 0, static_cast<float>(x - t.px0), fy);
      e0 += sx0;
      e1 += sx1;
      e2 += sx2;
    }
    row0 += sy0;
    row1 += sy1;
    row2 += sy2;
  }
}

// A box of width w <= 8 from (x0, y0), h rows, as 8 fixed lanes per row, which GCC vectorises.
// Lanes >= w are masked off; they read and write back their own values in the buffer padding or
// the next row. kEdges: test kEdge32 triangles' edge functions in 32 bits (exact, see setup.h);
// otherwise the whole box is known to be covered (a trivially accepted block).
template <bool kEdges, class Op>
inline void scan8(const SetupTriangle& t, int x0, int y0, int w, int h, Op& op) {
  std::int32_t r0 = 0, r1 = 0, r2 = 0, sx0 = 0, sx1 = 0, sx2 = 0, sy0 = 0, sy1 = 0, sy2 = 0;
  if (kEdges) {
    r0 = static_cast<std::int32_t>(edge_at(t, 0, x0, y0));
    r1 = static_cast<std::int32_t>(edge_at(t, 1, x0, y0));
    r2 = static_cast<std::int32_t>(edge_at(t, 2, x0, y0));
    sx0 = t.a[0] * kPixel, sx1 = t.a[1] * kPixel, sx2 = t.a[2] * kPixel;
    sy0 = t.b[0] * kPixel, sy1 = t.b[1] * kPixel, sy2 = t.b[2] * kPixel;
  }
  const int dx0 = x0 - t.px0;
  for (int row = 0; row < h; ++row) {
    int i = op.index(x0, y0 + row);
    const float fy = static_cast<float>(y0 + row - t.py0);
    for (int x = 0; x < kBlockSize; ++x) {
      bool covered = x < w;
      if (kEdges) covered &= ((r0 + x * sx0) | (r1 + x * sx1) | (r2 + x * sx2)) >= 0;
      op.lane(i + x, covered, static_cast<float>(dx0 + x), fy);
    }
    r0 += sy0;
    r1 += sy1;
    r2 += sy2;
  }
}

template <class Op>
void rasterize(const SetupTriangle& t, const TileRect& rect, Op& op) {
  // Bounding box clipped to the tile, inclusive.
  int x0 = std::max(t.px0, rect.x0), x1 = std::min(t.px1, rect.x1 - 1);
  int y0 = std::max(t.py0, rect.y0), y1 = std::min(t.py1, rect.y1 - 1);
  if (x0 > x1 || y0 > y1) return;
  const bool edge32 = (t.flags & kEdge32) != 0;
  if (x1 - x0 < kSmallBox && y1 - y0 < kSmallBox) {
    if (edge32)
      scan8<true>(t, x0, y0, x1 - x0 + 1, y1 - y0 + 1, op);
    else
      scan64(t, x0, y0, x1, y1, op);
    return;
  }
  // Walk 8x8 blocks aligned to the image grid; classify each by its corner pixel centres.
  constexpr std::int64_t kSpan = (kBlockSize - 1) * kPixel;
  std::int64_t max_dx[3], max_dy[3], min_dx[3], min_dy[3], bsx[3], bsy[3];
  for (int k = 0; k < 3; ++k) {
    max_dx[k] = std::max<std::int64_t>(t.a[k], 0) * kSpan;
    max_dy[k] = std::max<std::int64_t>(t.b[k], 0) * kSpan;
    min_dx[k] = std::min<std::int64_t>(t.a[k], 0) * kSpan;
    min_dy[k] = std::min<std::int64_t>(t.b[k], 0) * kSpan;
    bsx[k] = t.a[k] * (kBlockSize * kPixel);
    bsy[k] = t.b[k] * (kBlockSize * kPixel);
  }
  int bx_first = x0 & ~(kBlockSize - 1), by_first = y0 & ~(kBlockSize - 1);
  std::int64_t brow[3];
  for (int k = 0; k < 3; ++k) brow[k] = edge_at(t, k, bx_first, by_first);
  for (int by = by_first; by <= y1; by += kBlockSize) {
    std::int64_t e[3] = {brow[0], brow[1], brow[2]};
    for (int bx = bx_first; bx <= x1; bx += kBlockSize) {
      bool reject = false, accept = true;
      for (int k = 0; k < 3; ++k) {
        reject |= e[k] + max_dx[k] + max_dy[k] < 0;
        accept &= e[k] + min_dx[k] + min_dy[k] >= 0;
      }
      if (!reject) {
        int sx0 = std::max(bx, x0), sx1 = std::min(bx + kBlockSize - 1, x1);
        int sy0 = std::max(by, y0), sy1 = std::min(by + kBlockSize - 1, y1);
        if (accept)
          scan8<false>(t, sx0, sy0, sx1 - sx0 + 1, sy1 - sy0 + 1, op);
        else if (edge32)
          scan8<true>(t, sx0, sy0, sx1 - sx0 + 1, sy1 - sy0 + 1, op);
        else
          scan64(t, sx0, sy0, sx1, sy1, op);
      }
      for (int k = 0; k < 3; ++k) e[k] += bsx[k];
    }
    for (int k = 0; k < 3; ++k) brow[k] += bsy[k];
  }
}

struct DepthOp {
  float* depth;
  std::uint32_t* winner;
  int stride, ox, oy;
  std::uint32_t id;
  float z_ref, dz_dx, dz_dy;
  int index(int x, int y) const { return (y - oy) * stride + (x - ox); }
  void lane(int i, bool covered, float fx, float fy) {
    float z = z_ref + fx * dz_dx + fy * dz_dy;
    bool pass = covered & (z < depth[i]);
    depth[i] = pass ? z : depth[i];
    winner[i] = pass ? id : winner[i];
  }
};

// DepthOp with an alpha test: a pixel that passes coverage and depth is written only if
// keep(context, triangle, b) accepts it. Branches per pixel, so only alpha-tested draws use it.
struct KeepDepthOp {
  float* depth;
  std::uint32_t* winner;
  int stride, ox, oy;
  std::uint32_t id;
  const SetupTriangle* t;
  KeepFn keep;
  const void* context;
  int index(int x, int y) const { return (y - oy) * stride + (x - ox); }
  void lane(int i, bool covered, float fx, float fy) {
    float z = t->z_ref + fx * t->dz_dx + fy * t->dz_dy;
    if (!(covered && z < depth[i])) return;
    // fx, fy are the exact integer offsets from (px0, py0) (pixel counts below 2^24).
    float b[3];
    barycentrics_at(*t, t->px0 + static_cast<int>(fx), t->py0 + static_cast<int>(fy), b);
    if (!keep(context, t->triangle, b)) return;
    depth[i] = z;
    winner[i] = id;
  }
};

struct CountOp {
  std::uint32_t* count;
  int stride, ox, oy;
  int index(int x, int y) const { return (y - oy) * stride + (x - ox); }
  void lane(int i, bool covered, float, float) { count[i] += covered ? 1u : 0u; }
};

}  // namespace

void rasterize_depth(const SetupTriangle& t, std::uint32_t id, const DepthTarget& target) {
  DepthOp op{target.depth, target.winner, target.stride, target.rect.x0, target.rect.y0,
             id,           t.z_ref,       t.dz_dx,       t.dz_dy};
  rasterize(t, target.rect, op);
}

void rasterize_depth(const SetupTriangle& t, std::uint32_t id, const DepthTarget& target, KeepFn keep,
                     const void* keep_context) {
  KeepDepthOp op{target.depth, target.winner, target.stride, target.rect.x0, target.rect.y0, id, &t, keep, keep_context};
  rasterize(t, target.rect, op);
}

void rasterize_count(const SetupTriangle& t, const CountTarget& target) {
  CountOp op{target.count, target.stride, target.rect.x0, target.rect.y0};
  rasterize(t, target.rect, op);
}

void resolve_tile(const DepthTarget& target, const SetupTriangle* triangles, Fragment* fragments) {
  const TileRect& r = target.rect;
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) {
      int i = (y - r.y0) * target.stride + (x - r.x0);
      Fragment& f = fragments[i];
      if (target.winner[i] == kNoWinner) {
        f = Fragment{};
        continue;
      }
      const SetupTriangle* t = &triangles[target.winner[i]];
      const std::uint8_t flags = t->flags;
      barycentrics_at(*t, x, y, f.b);
      f.triangle = t->triangle;
      f.depth = std::max(target.depth[i], 0.0f);
      f.front_facing = (flags & kFrontFacing) != 0;
    }
  }
}

}  // namespace pbgi::raster
