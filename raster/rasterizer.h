// The tile rasterizer: coverage, depth and perspective-correct barycentrics, deterministic for any
// thread count and tile size.
//
// Conventions
//  - Clip space as Vulkan/D3D: a point is visible when -w <= x <= w, -w <= y <= w, 0 <= z <= w.
//  - NDC y points up; image row 0 is the top row. Window coordinates in pixels:
//        X = (x/w + 1) * width / 2,   Y = (1 - y/w) * height / 2
//    so X grows to the right and Y grows downwards. Pixel (px, py) has its centre at
//    (px + 0.5, py + 0.5).
//  - Vertices are snapped to fixed point with kSubpixelBits = 8 fractional bits:
//        Xs = floor((x/w + 1) * (width * 128) + 0.5),   Ys = floor((1 - y/w) * (height * 128) + 0.5)
//    evaluated in double (x/w a correctly rounded double division). Pixel centres are at
//    (256 px + 128, 256 py + 128) in these units.
//  - Winding: counter-clockwise in NDC (x right, y up), i.e. clockwise on the image, is front-facing
//    (glTF/OpenGL). Back faces are culled unless DrawCall::double_sided.
//  - Coverage is decided in integers: for each edge the edge function
//        E(p) = (Xj - Xi)(pY - Yi) - (Yj - Yi)(pX - Xi)
//    (64-bit; vertices ordered so the interior is E > 0) is evaluated exactly at pixel centres.
//  - Fill rule: top-left, as an integer bias (-1 on edges that are neither top nor left). With Y
//    pointing down, a "top" edge is exactly horizontal with the triangle's interior below it
//    (larger Y); a "left" edge is not horizontal and has the interior to its right (larger X).
//    A pixel centre exactly on an edge is covered only if that edge is a top or left edge, so an
//    edge shared by two triangles covers each pixel centre on it exactly once.
//  - Depth: z/w, interpolated linearly in screen space, test LESS against a buffer cleared to 1.
//    Ties keep the earlier triangle (submission order). z/w >= 1 never passes, so there is no
//    far clip. Fragment::depth is clamped to >= 0 (rounding can dip below a z = 0 vertex).
//  - Clipping, in homogeneous space before the divide: the near plane z >= 0, the plane
//    w >= kMinClipW, and guard-band planes |x| <= gx w, |y| <= gy w whose window-space edges lie
//    kGuardBandPixels outside the image (raster/project.h). Only triangles with a vertex outside
//    a plane are clipped; the pieces (a fan of the clipped polygon) carry barycentric coordinates
//    of the original triangle. Triangles entirely outside any plane, with zero snapped area, or
//    with a non-finite vertex coordinate (NaN or inf) produce no coverage; so does a clipped
//    polygon with a vertex that cannot be projected (only for triangles through the eye point).
//  - Barycentrics are perspective-correct: b_k/w and 1/w are linear in screen space; Fragment::b
//    refers to the original triangle's vertices 0, 1, 2 as given by the index buffer.
//  - Alpha test (DrawCall::keep, for glTF alphaMode MASK) is part of visibility, since shading
//    comes after it: for each pixel of a draw with keep that passes coverage and the depth test,
//    keep(keep_context, triangle, b) is called with the triangle's global id and the bits
//    Fragment::b would hold there; false discards the fragment (no depth or winner write), so
//    triangles behind it show through. Called only for such pixels, in no particular order across
//    tiles and concurrently from worker threads; it must be a pure function of its
//    arguments and the data keep_context points to (read-only for the whole render), and must not
//    throw. count_coverage() ignores keep. The renderer (shading/renderer.cpp) treats alphaMode
//    BLEND as MASK with cutoff 0.5: PBGI needs opaque surfaces, there is no sorted transparency.
//  - Size limits: width and height in [1, kMaxImageSize]; with the guard band, snapped coordinates
//    stay within +-2^23 and edge functions within 2^50, so 64-bit arithmetic is exact.
//    tile_size must be a multiple of 8 in [8, 256].
//  - Determinism: every tile replays its bin in submission order with one writer per pixel; all
//    float arithmetic is a fixed function of (triangle, pixel), never incremental across pixels.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/math.h"
#include "core/thread_pool.h"

namespace pbgi::raster {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::uint32_t kNoTriangle = 0xffffffffu;
inline constexpr int kMaxImageSize = 16384;
inline constexpr int kGuardBandPixels = 8192;
inline constexpr double kMinClipW = 1e-20;

// Alpha test of a draw (see the conventions): true keeps the fragment of global triangle id
// `triangle` with barycentrics b of the original triangle, false discards it.
using KeepFn = bool (*)(const void* context, std::uint32_t triangle, const float b[3]);

struct DrawCall {
  std::span<const vec4> clip_positions;    // per vertex, homogeneous clip space
  std::span<const std::uint32_t> indices;  // three per triangle
  bool double_sided = false;               // false: back faces are culled (glTF doubleSided)
  // Optional alpha test; nullptr keeps every fragment. Cost: the draw's triangles take a scalar
  // path with one call and a barycentric evaluation per pixel that passes depth; draws without it
  // run the unchanged vectorised path.
  KeepFn keep = nullptr;
  const void* keep_context = nullptr;      // passed to keep
};

struct Fragment {                        // the visible surface at one pixel after the depth test
  std::uint32_t triangle = kNoTriangle;  // global id: triangles numbered across all draws in submission order
  float b[3] = {0, 0, 0};                // perspective-correct barycentrics of the ORIGINAL triangle's vertices
  float depth = 1.0f;                    // z/w in [0, 1], 0 nearest
  bool front_facing = true;
};

struct TileView {
  int x0, y0, width, height;  // tile rectangle in image pixels
  const Fragment* fragments;  // fragments[y * stride + x], local coordinates
  int stride;
};

struct RasterOptions {
  int width = 0, height = 0;
  int tile_size = 64;
};

using ShadeTileFn = std::function<void(const TileView& tile, unsigned worker)>;

// Time spent in the stages of the last render() call, in seconds (wall clock of the calling
// thread; the tile stage includes the shade_tile callbacks, reported separately as summed
// per-tile time divided by the pool size).
struct RasterStats {
  double setup_seconds = 0;  // vertex projection, clipping and binning
  double tiles_seconds = 0;  // tile triangle setup, rasterization, resolve and shading
  double shade_seconds = 0;  // approximate share of tiles_seconds spent in shade_tile
  std::size_t setup_triangles = 0;  // triangles (or clipped pieces) that reached a bin
};

class TileRasterizer {  // holds scratch memory between frames
 public:
  TileRasterizer();
  ~TileRasterizer();
  TileRasterizer(const TileRasterizer&) = delete;
  TileRasterizer& operator=(const TileRasterizer&) = delete;

  // Bins all triangles (in submission order) to tiles, then renders whole tiles on the pool; for
  // each tile, after its visibility is final, calls shade_tile exactly once on the thread that
  // rendered it (tiles with no triangle included). shade_tile may write only the tile's own
  // pixels and must not use `pool` (ThreadPool is not reentrant). Throws InputError for an image
  // size or tile size outside the limits above; a triangle index out of range of its draw's
  // vertices fails PBGI_ASSERT.
  void render(std::span<const DrawCall> draws, const RasterOptions& options, ThreadPool& pool,
              const ShadeTileFn& shade_tile);

  // Test support: the same projection, clipping, setup, binning and coverage code without the
  // depth test. Returns, for every pixel (row-major, width * height), how many triangles cover it.
  std::vector<std::uint32_t> count_coverage(std::span<const DrawCall> draws, const RasterOptions& options,
                                            ThreadPool& pool);

  const RasterStats& last_stats() const { return stats_; }

  struct Scratch;  // defined in rasterizer.cpp

 private:
  std::unique_ptr<Scratch> scratch_;
  RasterStats stats_;
};

}  // namespace pbgi::raster
