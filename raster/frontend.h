// The front end: per-vertex projection, then per-chunk binning.
//
// Triangles are cut into chunks of consecutive triangles of one draw (kChunkTriangles, a fixed
// size independent of the thread count). Each chunk is binned independently and keeps its own
// bins in CSR form, so the concatenation over chunks in order is the submission order and the
// tiles can replay it without any merge.
//
// A bin entry is 2 bytes: the triangle's offset in its chunk, or kClippedEntry | i for the chunk's
// clipped piece i. Binning needs only a triangle's pixel box, so an unclipped triangle is set up
// when a tile replays it (chunk_triangle), once per tile it touches: setup is a pure function of
// the projected vertices, so every tile gets the same bits, and the front end keeps no
// SetupTriangle (about 150 bytes) per triangle. Clipped pieces, rare and costly to make, are kept
// set up.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "raster/clip.h"
#include "raster/project.h"
#include "raster/setup.h"

namespace pbgi::raster {

inline constexpr std::size_t kChunkTriangles = 4096;
inline constexpr std::size_t kVertexBlock = 8192;

struct ProjectedVertex {
  ScreenVertex s;      // valid only when code == 0
  std::uint32_t code;  // outcode(), see raster/project.h
};

struct TileGrid {
  int tile_size = 64;
  int tile_shift = 6;  // log2(tile_size), or -1 when tile_size is not a power of two
  int tiles_x = 0, tiles_y = 0;
  int count() const { return tiles_x * tiles_y; }
};

struct TileRange {
  std::uint16_t tx0, ty0, tx1, ty1;  // inclusive
};

inline constexpr std::uint16_t kClippedEntry = 0x8000;
static_assert(kChunkTriangles * (kMaxClipVertices - 2) <= kClippedEntry,
              "a chunk's triangle offsets and clipped pieces (a fan: at most kMaxClipVertices - 2 per triangle) fit an entry");

struct Chunk {
  std::size_t draw = 0;                        // index into the render's draws
  std::span<const std::uint32_t> indices;      // the draw's
  std::span<const ProjectedVertex> vertices;   // the draw's
  std::size_t first = 0;                       // the chunk's first triangle in its draw
  std::uint32_t first_id = 0;                  // and its global id
  std::vector<SetupTriangle> clipped;          // clipped triangles' pieces, in submission order
  std::vector<std::uint32_t> offsets;  // tile t's entries are entries[offsets[t] .. offsets[t + 1])
  std::vector<std::uint16_t> entries;  // in submission order within a tile
  std::size_t binned = 0;              // triangles and pieces that reached a bin
};

// A worker's scratch for binning one chunk at a time.
struct BinScratch {
  struct Binned {
    TileRange tiles;
    std::uint16_t entry;
  };
  std::vector<Binned> binned;
  std::vector<std::uint32_t> cursor;
};

void project_vertices(std::span<const vec4> in, const Viewport& viewport, ProjectedVertex* out);

// Bins triangles [first, first + count) of `draw` (draw number draw_index, projected to
// `vertices`; global ids start at first_id) into `chunk`. Clipping happens here for triangles
// with a vertex outside a plane.
void bin_chunk(const DrawCall& draw, std::size_t draw_index, std::span<const ProjectedVertex> vertices,
                 std::size_t first, std::size_t count, std::uint32_t first_id, const Viewport& viewport,
                 const TileGrid& grid, BinScratch& scratch, Chunk& chunk);

// The set-up triangle of one of the chunk's entries: the bits bin_chunk binned.
void chunk_triangle(const Chunk& chunk, std::uint16_t entry, const Viewport& viewport, SetupTriangle& out);

}  // namespace pbgi::raster
