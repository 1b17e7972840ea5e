// The public behaviour of raster/rasterizer.h: facing and culling, the depth test and its ties,
// triangle numbering across draws, the callback contract and determinism.
#include <doctest/doctest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <set>

#include "core/error.h"
#include "raster/tile.h"
#include "raster_test_util.h"

namespace {

using namespace pbgi;
using namespace pbgi::raster;
using namespace pbgi::raster::test;

constexpr int W = 64, H = 64;

// A triangle over the image centre, counter-clockwise in NDC (front-facing) at constant depth.
std::vector<vec4> front_triangle(double z, double w = 1.0) {
  return {window_to_clip(8, 56, W, H, z, w), window_to_clip(56, 56, W, H, z, w), window_to_clip(32, 8, W, H, z, w)};
}

bool same_fragment(const Fragment& a, const Fragment& b) {
  return a.triangle == b.triangle && std::memcmp(a.b, b.b, sizeof a.b) == 0 &&
         std::memcmp(&a.depth, &b.depth, sizeof a.depth) == 0 && a.front_facing == b.front_facing;
}

}  // namespace

TEST_CASE("Rasterizer: back faces are culled unless double-sided, front_facing reports the side") {
  std::vector<vec4> pos = front_triangle(0.5);
  std::vector<std::uint32_t> ccw = {0, 1, 2}, cw = {0, 2, 1};
  const std::size_t centre = 40 * W + 32;

  auto f = render_fragments(DrawCall{pos, ccw, false}, W, H);
  CHECK(f[centre].triangle == 0);
  CHECK(f[centre].front_facing);

  f = render_fragments(DrawCall{pos, cw, false}, W, H);
  for (const Fragment& x : f) REQUIRE(x.triangle == kNoTriangle);

  f = render_fragments(DrawCall{pos, cw, true}, W, H);
  CHECK(f[centre].triangle == 0);
  CHECK_FALSE(f[centre].front_facing);
  // Barycentrics still refer to the index buffer's order: vertex 0 of the draw is pos[0].
  auto g = render_fragments(DrawCall{pos, ccw, true}, W, H);
  CHECK(f[centre].b[0] == doctest::Approx(g[centre].b[0]));
  CHECK(f[centre].b[1] == doctest::Approx(g[centre].b[2]));
  CHECK(f[centre].b[2] == doctest::Approx(g[centre].b[1]));
}

TEST_CASE("Rasterizer: depth test keeps the nearer triangle in either submission order") {
  std::vector<vec4> pos = front_triangle(0.7);
  std::vector<vec4> near = front_triangle(0.2);
  pos.insert(pos.end(), near.begin(), near.end());
  const std::size_t centre = 40 * W + 32;
  for (bool near_first : {false, true}) {
    std::vector<std::uint32_t> idx = near_first ? std::vector<std::uint32_t>{3, 4, 5, 0, 1, 2}
                                                : std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5};
    auto f = render_fragments(DrawCall{pos, idx, false}, W, H);
    CHECK(f[centre].triangle == (near_first ? 0u : 1u));
    CHECK(f[centre].depth == doctest::Approx(0.2));
  }
  // Everything at depth >= 1 fails LESS against the cleared buffer.
  std::vector<vec4> far = front_triangle(1.0);
  std::vector<std::uint32_t> idx = {0, 1, 2};
  auto f = render_fragments(DrawCall{far, idx, false}, W, H);
  CHECK(f[centre].triangle == kNoTriangle);
  CHECK(f[centre].depth == 1.0f);
}

TEST_CASE("Rasterizer: exact depth ties keep the first submitted triangle, ids count across draws") {
  std::vector<vec4> pos = front_triangle(0.5);
  std::vector<std::uint32_t> twice = {0, 1, 2, 0, 1, 2};
  std::vector<std::uint32_t> once = {0, 1, 2};
  DrawCall draws[2] = {DrawCall{pos, twice, false}, DrawCall{pos, once, false}};
  auto f = render_fragments(draws, W, H);
  int covered = 0;
  for (const Fragment& x : f)
    if (x.triangle != kNoTriangle) {
      CHECK(x.triangle == 0u);
      ++covered;
    }
  CHECK(covered > 500);
  // The second draw's triangle is global id 2.
  std::vector<vec4> nearer = front_triangle(0.25);
  DrawCall second_only[2] = {DrawCall{pos, twice, false}, DrawCall{nearer, once, false}};
  f = render_fragments(second_only, W, H);
  CHECK(f[40 * W + 32].triangle == 2u);
}

TEST_CASE("Rasterizer: shade_tile runs once per tile and tiles partition the image") {
  const int w = 150, h = 70, tile = 32;
  ThreadPool pool(3);
  TileRasterizer r;
  std::vector<vec4> pos = front_triangle(0.5);
  std::vector<std::uint32_t> idx = {0, 1, 2};
  DrawCall draw{pos, idx, false};
  std::mutex m;
  std::vector<int> owner(w * h, 0);
  std::set<std::pair<int, int>> tiles;
  r.render(std::span(&draw, 1), RasterOptions{w, h, tile}, pool, [&](const TileView& t, unsigned worker) {
    CHECK(worker < pool.size());
    std::lock_guard lock(m);
    CHECK(tiles.insert({t.x0, t.y0}).second);
    for (int y = 0; y < t.height; ++y)
      for (int x = 0; x < t.width; ++x) ++owner[(t.y0 + y) * w + t.x0 + x];
  });
  CHECK(tiles.size() == 5u * 3u);
  for (int n : owner) REQUIRE(n == 1);
}

TEST_CASE("Rasterizer: bad image or tile sizes are input errors") {
  ThreadPool pool(1);
  TileRasterizer r;
  auto none = [](const TileView&, unsigned) {};
  CHECK_THROWS_AS(r.render({}, RasterOptions{0, 10, 64}, pool, none), InputError);
  CHECK_THROWS_AS(r.render({}, RasterOptions{kMaxImageSize + 1, 10, 64}, pool, none), InputError);
  CHECK_THROWS_AS(r.render({}, RasterOptions{10, 10, 20}, pool, none), InputError);
}

TEST_CASE("Rasterizer: identical fragments for any thread count and tile size") {
  // A few thousand triangles of every kind: tiny to huge, perspective, crossing the near plane,
  // outside the guard band, back-facing, double-sided and not, over two draws.
  const int w = 301, h = 203;
  Rng rng(99);
  std::vector<vec4> pos[2];
  std::vector<std::uint32_t> idx[2];
  for (int d = 0; d < 2; ++d) {
    append_random_triangles(rng, 2500, w, h, pos[d], idx[d]);
  }
  DrawCall draws[2] = {DrawCall{pos[0], idx[0], false}, DrawCall{pos[1], idx[1], true}};
  auto reference = render_fragments(draws, w, h, 1, 64);
  int covered = 0;
  for (const Fragment& f : reference) covered += f.triangle != kNoTriangle;
  CHECK(covered > w * h / 2);
  for (unsigned threads : {1u, 2u, 3u, 8u})
    for (int tile : {16, 24, 32, 64}) {  // 24: the non-power-of-two binning path
      auto f = render_fragments(draws, w, h, threads, tile);
      std::size_t mismatches = 0, first = 0;
      for (std::size_t i = 0; i < f.size(); ++i)
        if (!same_fragment(f[i], reference[i]) && mismatches++ == 0) first = i;
      INFO("threads ", threads, " tile ", tile, " first mismatch at pixel ", first % w, ",", first / w);
      CHECK(mismatches == 0u);
    }
}

TEST_CASE("Rasterizer: a tile replaying more triangles than it keeps set up gives the fragments of small tiles") {
  // Layers of small triangles at random depths over one 64-pixel tile: its bin holds several
  // times kCompactReplayed, so it compacts what it keeps for the resolve; 8-pixel tiles hold a
  // few hundred each and never do.
  Rng rng(5);
  std::vector<vec4> pos;
  std::vector<std::uint32_t> idx;
  const std::size_t count = 3 * kCompactReplayed + 1000;
  for (std::size_t t = 0; t < count; ++t) {
    const double cx = rng.uniform(0, W), cy = rng.uniform(0, H), z = rng.uniform(0.0, 1.0), w = rng.uniform(0.5, 2.0);
    for (int k = 0; k < 3; ++k) {
      idx.push_back(static_cast<std::uint32_t>(pos.size()));
      pos.push_back(window_to_clip(cx + rng.uniform(-3, 3), cy + rng.uniform(-3, 3), W, H, z, w));
    }
  }
  const DrawCall draw{pos, idx, true};
  ThreadPool pool(1);
  TileRasterizer counter;
  counter.render(std::span(&draw, 1), RasterOptions{W, H, 64}, pool, [](const TileView&, unsigned) {});
  REQUIRE(counter.last_stats().setup_triangles > 2 * kCompactReplayed);
  const auto one_tile = render_fragments(draw, W, H, 1, 64);
  const auto small_tiles = render_fragments(draw, W, H, 2, 8);
  std::size_t mismatches = 0, covered = 0;
  for (std::size_t i = 0; i < one_tile.size(); ++i) {
    mismatches += !same_fragment(one_tile[i], small_tiles[i]);
    covered += one_tile[i].triangle != kNoTriangle;
  }
  CHECK(mismatches == 0u);
  CHECK(covered == one_tile.size());
}
