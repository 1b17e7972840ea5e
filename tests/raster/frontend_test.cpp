// The front end's bins (raster/frontend.h): every triangle that setup accepts is binned, in
// submission order, into exactly the tiles under its pixel box, and a bin entry gives back the
// bits setup_triangle makes from the triangle's projected vertices (clipped pieces as clipped).
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "raster/frontend.h"
#include "raster_test_util.h"

namespace {

using namespace pbgi;
using namespace pbgi::raster;
using namespace pbgi::raster::test;

bool same_bits(const SetupTriangle& a, const SetupTriangle& b) {
  const bool identity = (a.flags & kPermutedIdentity) != 0;
  return std::memcmp(a.c, b.c, sizeof a.c) == 0 && std::memcmp(a.a, b.a, sizeof a.a) == 0 &&
         std::memcmp(a.b, b.b, sizeof a.b) == 0 && a.area2 == b.area2 &&
         std::memcmp(&a.inv_area2, &b.inv_area2, sizeof a.inv_area2) == 0 && a.px0 == b.px0 && a.py0 == b.py0 &&
         a.px1 == b.px1 && a.py1 == b.py1 && std::memcmp(&a.z_ref, &b.z_ref, sizeof(float)) == 0 &&
         std::memcmp(&a.dz_dx, &b.dz_dx, sizeof(float)) == 0 && std::memcmp(&a.dz_dy, &b.dz_dy, sizeof(float)) == 0 &&
         a.triangle == b.triangle && a.flags == b.flags && a.bias_mask == b.bias_mask &&
         std::memcmp(a.inv_w, b.inv_w, sizeof a.inv_w) == 0 &&
         (identity || std::memcmp(a.bary, b.bary, sizeof a.bary) == 0);
}

}  // namespace

TEST_CASE("Front end: bins hold every accepted triangle in order in the tiles under its box, with its setup's bits") {
  const int W = 200, H = 120;  // tiles of 32 pixels: a partial last column and row
  const Viewport viewport = make_viewport(W, H);
  TileGrid grid;
  grid.tile_size = 32;
  grid.tile_shift = 5;
  grid.tiles_x = (W + 31) / 32;
  grid.tiles_y = (H + 31) / 32;

  // Random triangles: small and large, either winding, some crossing the near plane (clipped).
  Rng rng(7);
  std::vector<vec4> clip;
  std::vector<std::uint32_t> indices;
  const std::size_t triangles = 3000;
  for (std::size_t t = 0; t < triangles; ++t) {
    const double cx = rng.uniform(-20, W + 20), cy = rng.uniform(-20, H + 20);
    const double r = rng.integer(0, 3) == 0 ? rng.uniform(10, 120) : rng.uniform(0.2, 4);
    for (int k = 0; k < 3; ++k) {
      const double z = t % 17 == 0 && k == 0 ? -0.5 : 0.5;
      indices.push_back(static_cast<std::uint32_t>(clip.size()));
      clip.push_back(window_to_clip(cx + rng.uniform(-r, r), cy + rng.uniform(-r, r), W, H, z, rng.uniform(0.5, 2)));
    }
  }
  for (bool double_sided : {false, true}) {
    DrawCall draw{clip, indices, double_sided};
    std::vector<ProjectedVertex> vertices(clip.size());
    project_vertices(clip, viewport, vertices.data());
    BinScratch scratch;
    Chunk chunk;
    const std::size_t first = 5, count = triangles - 5;
    const std::uint32_t first_id = 100;
    bin_chunk(draw, 0, vertices, first, count, first_id, viewport, grid, scratch, chunk);

    // Each tile's entries: increasing triangle ids, each the setup of an unclipped triangle or a
    // clipped piece, which covers the tile.
    std::vector<std::vector<std::uint32_t>> tiles_of_triangle(triangles);
    std::size_t clipped_seen = 0;
    for (int tile = 0; tile < grid.count(); ++tile) {
      const int tx = tile % grid.tiles_x, ty = tile / grid.tiles_x;
      std::uint32_t last = 0;
      for (std::uint32_t i = chunk.offsets[tile]; i < chunk.offsets[tile + 1]; ++i) {
        SetupTriangle t;
        chunk_triangle(chunk, chunk.entries[i], viewport, t);
        CHECK(t.triangle >= last);
        last = t.triangle;
        CHECK((t.px0 >> 5 <= tx && tx <= t.px1 >> 5 && t.py0 >> 5 <= ty && ty <= t.py1 >> 5));
        const std::size_t tri = t.triangle - first_id + first;
        REQUIRE(tri < first + count);
        if (chunk.entries[i] & kClippedEntry) {
          ++clipped_seen;
          continue;
        }
        tiles_of_triangle[tri].push_back(static_cast<std::uint32_t>(tile));
        const ScreenVertex s[3] = {vertices[indices[3 * tri]].s, vertices[indices[3 * tri + 1]].s,
                                   vertices[indices[3 * tri + 2]].s};
        SetupTriangle expected;
        REQUIRE(setup_triangle(s, nullptr, signed_area2(s[0], s[1], s[2]) < 0, t.triangle, W, H, expected));
        CHECK(same_bits(t, expected));
      }
    }
    CHECK(clipped_seen > 0);
    // Every unclipped triangle that setup accepts, and only those, in every tile under its box.
    std::size_t accepted = 0;
    for (std::size_t tri = 0; tri < triangles; ++tri) {
      const ProjectedVertex* p[3] = {&vertices[indices[3 * tri]], &vertices[indices[3 * tri + 1]],
                                     &vertices[indices[3 * tri + 2]]};
      if (p[0]->code | p[1]->code | p[2]->code) continue;
      const ScreenVertex s[3] = {p[0]->s, p[1]->s, p[2]->s};
      const bool front = signed_area2(s[0], s[1], s[2]) < 0;
      SetupTriangle t;
      const bool binned = tri >= first && (front || double_sided) &&
                          setup_triangle(s, nullptr, front, static_cast<std::uint32_t>(tri), W, H, t);
      std::vector<std::uint32_t> expected;
      if (binned)
        for (int ty = t.py0 >> 5; ty <= t.py1 >> 5; ++ty)
          for (int tx = t.px0 >> 5; tx <= t.px1 >> 5; ++tx) expected.push_back(static_cast<std::uint32_t>(ty * grid.tiles_x + tx));
      INFO("triangle ", tri);
      CHECK(tiles_of_triangle[tri] == expected);
      accepted += binned;
    }
    CHECK(accepted > triangles / 4);
  }
}
