// Rasterizing set-up triangles into one tile's local buffers, and resolving the visible surface
// into Fragments.
//
// Per triangle: its bounding box is clipped to the tile; a small box (at most kSmallBox pixels
// on a side) is scanned directly; a larger one is walked in 8x8 blocks aligned to the image,
// each block trivially rejected (some edge negative at all four corners), trivially accepted (all
// edges non-negative at all corners: no edge tests inside) or scanned. Triangles less than 64
// pixels across (kEdge32) scan 8 pixels a row in 32-bit integers, others one pixel at a time in
// 64-bit. Edge functions step incrementally in exact integers; depth is a fixed float function of
// the pixel's edge values, so every path gives the same bits.
#pragma once

#include <cstdint>

#include "raster/rasterizer.h"
#include "raster/setup.h"

namespace pbgi::raster {

inline constexpr int kBlockSize = 8;
inline constexpr int kSmallBox = 8;
inline constexpr std::uint32_t kNoWinner = 0xffffffffu;
// A tile compacts the set-up triangles it keeps for the resolve each time it has replayed this
// many more (raster/rasterizer.cpp).
inline constexpr std::size_t kCompactReplayed = 16384;
// Buffers are allocated with this many extra entries: scan8's masked lanes may run past the end.
inline constexpr int kBufferPadding = kBlockSize;

struct TileRect {
  int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1), image coordinates
};

// Local buffers of one tile; pixel (x, y) of the image is at index (y - rect.y0) * stride + (x - rect.x0).
struct DepthTarget {
  TileRect rect;
  int stride;
  float* depth;                    // cleared to 1
  std::uint32_t* winner;           // index into the tile's replayed triangles, cleared to kNoWinner
};

struct CountTarget {
  TileRect rect;
  int stride;
  std::uint32_t* count;            // cleared to 0
};

// Depth test LESS; on pass the pixel's depth is replaced and its winner set to `id` (the
// triangle's position in the tile's replay order).
void rasterize_depth(const SetupTriangle& t, std::uint32_t id, const DepthTarget& target);
// The same with an alpha test (DrawCall::keep): a pixel that passes coverage and the depth test is
// written only if keep(keep_context, t.triangle, b) returns true, b being the pixel's Fragment::b.
void rasterize_depth(const SetupTriangle& t, std::uint32_t id, const DepthTarget& target, KeepFn keep,
                     const void* keep_context);
// No depth test and no alpha test: every covered pixel's count is incremented (test support).
void rasterize_count(const SetupTriangle& t, const CountTarget& target);

// Fragments for the tile from its final depth and winners (perspective-correct barycentrics);
// triangles[target.winner[i]] is pixel i's triangle.
void resolve_tile(const DepthTarget& target, const SetupTriangle* triangles, Fragment* fragments);

}  // namespace pbgi::raster
