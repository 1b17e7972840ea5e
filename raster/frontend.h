// The front end: per-vertex projection, then per-chunk triangle setup and binning.
//
// Triangles are cut into chunks of consecutive triangles of one draw (kChunkTriangles, a fixed
// size independent of the thread count). Each chunk is set up independently and keeps its own
// bins in CSR form, so the concatenation over chunks in order is the submission order and the
// tiles can replay it without any merge.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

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

struct Chunk {
  std::vector<SetupTriangle> triangles;
  std::vector<TileRange> tile_ranges;  // scratch: per triangle
  std::vector<std::uint32_t> offsets;  // tile t's entries are items[offsets[t] .. offsets[t + 1])
  std::vector<std::uint32_t> items;    // indices into triangles, ascending within a tile
  std::vector<std::uint32_t> cursor;   // scratch for the fill pass
};

void project_vertices(std::span<const vec4> in, const Viewport& viewport, ProjectedVertex* out);

// Sets up triangles [first, first + count) of one draw (global ids start at first_id) and bins
// them. Clipping happens here for triangles with a vertex outside a plane.
void setup_chunk(std::span<const std::uint32_t> indices, std::span<const ProjectedVertex> vertices,
                 std::span<const vec4> clip_positions, bool double_sided, std::size_t first, std::size_t count,
                 std::uint32_t first_id, const Viewport& viewport, const TileGrid& grid, Chunk& chunk);

}  // namespace pbgi::raster
