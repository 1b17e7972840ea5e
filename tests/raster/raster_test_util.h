// Helpers shared by the rasterizer tests: rendering into a whole-image fragment array, placing
// vertices at window positions, a deterministic random generator, and the naive oracle.
#pragma once

#include <cmath>
#include <span>
#include <utility>
#include <cstdint>
#include <vector>

#include "core/thread_pool.h"
#include "raster/rasterizer.h"

namespace pbgi::raster::test {

// Whole-image fragments, row-major.
inline std::vector<Fragment> render_fragments(std::span<const DrawCall> draws, int width, int height,
                                              unsigned threads = 1, int tile_size = 64) {
  ThreadPool pool(threads);
  TileRasterizer rasterizer;
  std::vector<Fragment> image(static_cast<std::size_t>(width) * height);
  RasterOptions options{width, height, tile_size};
  rasterizer.render(draws, options, pool, [&](const TileView& tile, unsigned) {
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x)
        image[static_cast<std::size_t>(tile.y0 + y) * width + tile.x0 + x] = tile.fragments[y * tile.stride + x];
  });
  return image;
}

inline std::vector<Fragment> render_fragments(const DrawCall& draw, int width, int height, unsigned threads = 1,
                                              int tile_size = 64) {
  return render_fragments(std::span(&draw, 1), width, height, threads, tile_size);
}

inline std::vector<std::uint32_t> count_coverage(std::span<const DrawCall> draws, int width, int height,
                                                 unsigned threads = 1, int tile_size = 64) {
  ThreadPool pool(threads);
  TileRasterizer rasterizer;
  return rasterizer.count_coverage(draws, RasterOptions{width, height, tile_size}, pool);
}

inline std::vector<std::uint32_t> count_coverage(const DrawCall& draw, int width, int height) {
  return count_coverage(std::span(&draw, 1), width, height);
}

// Clip-space position of window point (X, Y) (pixels, Y down) at depth z/w and the given w.
// With power-of-two image sizes and X, Y multiples of 1/256 the snap is exact.
inline vec4 window_to_clip(double X, double Y, int width, int height, double z = 0.5, double w = 1.0) {
  double xn = X / width * 2.0 - 1.0, yn = 1.0 - Y / height * 2.0;
  return vec4(static_cast<float>(xn * w), static_cast<float>(yn * w), static_cast<float>(z * w),
              static_cast<float>(w));
}

// splitmix64: a pure function of the state sequence, the same on every platform.
struct Rng {
  std::uint64_t state;
  explicit Rng(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
};

// The naive scalar rasterizer written from the conventions in raster/rasterizer.h, for triangles
// that need no clipping (all vertices with w > 0 inside the guard band).
struct OracleTriangle {
  std::int64_t x[3], y[3];  // snapped
  double z[3], inv_w[3];
  std::int64_t area2;       // window coordinates, Y down: < 0 is front-facing
};

inline OracleTriangle oracle_setup(const vec4 v[3], int width, int height) {
  OracleTriangle t;
  for (int k = 0; k < 3; ++k) {
    double xn = static_cast<double>(v[k].x) / v[k].w, yn = static_cast<double>(v[k].y) / v[k].w;
    t.x[k] = static_cast<std::int64_t>(std::floor((xn + 1.0) * (width * 128.0) + 0.5));
    t.y[k] = static_cast<std::int64_t>(std::floor((1.0 - yn) * (height * 128.0) + 0.5));
    t.z[k] = static_cast<double>(v[k].z) / v[k].w;
    t.inv_w[k] = 1.0 / v[k].w;
  }
  t.area2 = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
  return t;
}

// Edge function of the edge i -> j at point (px, py), positive inside a triangle with area2 > 0.
inline std::int64_t oracle_edge(const OracleTriangle& t, int i, int j, std::int64_t px, std::int64_t py) {
  return (t.x[j] - t.x[i]) * (py - t.y[i]) - (t.y[j] - t.y[i]) * (px - t.x[i]);
}

struct OracleSample {
  bool covered = false;
  double b[3] = {0, 0, 0};  // perspective-correct
  double depth = 0;
};

// Coverage at pixel (px, py) with the top-left rule, evaluated directly at the pixel centre.
inline OracleSample oracle_sample(const OracleTriangle& t, int px, int py) {
  OracleSample s;
  if (t.area2 == 0) return s;
  int order[3] = {0, 1, 2};
  if (t.area2 < 0) std::swap(order[1], order[2]);
  std::int64_t cx = 256 * static_cast<std::int64_t>(px) + 128, cy = 256 * static_cast<std::int64_t>(py) + 128;
  double lambda[3];
  double area = static_cast<double>(t.area2 < 0 ? -t.area2 : t.area2);
  for (int k = 0; k < 3; ++k) {
    int i = order[(k + 1) % 3], j = order[(k + 2) % 3];
    std::int64_t e = oracle_edge(t, i, j, cx, cy);
    // Gradient of the edge function: (y_i - y_j, x_j - x_i). Top: horizontal, interior below (Y
    // down); left: interior to the right.
    std::int64_t gx = t.y[i] - t.y[j], gy = t.x[j] - t.x[i];
    bool top_left = gx > 0 || (gx == 0 && gy > 0);
    if (e < 0 || (e == 0 && !top_left)) return s;
    lambda[order[k]] = static_cast<double>(e) / area;
  }
  s.covered = true;
  double q[3], sum = 0;
  for (int k = 0; k < 3; ++k) {
    q[k] = lambda[k] * t.inv_w[k];
    sum += q[k];
  }
  for (int k = 0; k < 3; ++k) s.b[k] = q[k] / sum;
  s.depth = lambda[0] * t.z[0] + lambda[1] * t.z[1] + lambda[2] * t.z[2];
  return s;
}

// Appends `count` random triangles for a width x height image: mostly small and medium, every
// 50th huge (guard-band clipping), every 17th with vertices behind the near plane, random w.
inline void append_random_triangles(Rng& rng, int count, int width, int height, std::vector<vec4>& positions,
                                    std::vector<std::uint32_t>& indices) {
  for (int t = 0; t < count; ++t) {
    double size = t % 50 == 0 ? rng.uniform(100, 3000) : t % 3 == 0 ? rng.uniform(0.2, 4) : rng.uniform(4, 60);
    double cx = rng.uniform(-30, width + 30), cy = rng.uniform(-30, height + 30);
    for (int k = 0; k < 3; ++k) {
      double wk = rng.uniform(0.3, 5.0);
      double z = t % 17 == 0 ? rng.uniform(-0.8, 1.0) : rng.uniform(0.0, 1.0);
      indices.push_back(static_cast<std::uint32_t>(positions.size()));
      positions.push_back(window_to_clip(cx + rng.uniform(-size, size), cy + rng.uniform(-size, size), width, height, z, wk));
    }
  }
}

}  // namespace pbgi::raster::test
