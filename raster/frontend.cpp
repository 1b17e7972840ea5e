#include "raster/frontend.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "raster/clip.h"

namespace pbgi::raster {
namespace {

constexpr std::uint32_t kPlaneBits = (1u << kPlaneCount) - 1;

// Tiles [tx0, tx1] x [ty0, ty1] under a pixel box.
TileRange tiles_of(const PixelBox& box, const TileGrid& grid) {
  if (grid.tile_shift >= 0)
    return {static_cast<std::uint16_t>(box.x0 >> grid.tile_shift), static_cast<std::uint16_t>(box.y0 >> grid.tile_shift),
            static_cast<std::uint16_t>(box.x1 >> grid.tile_shift), static_cast<std::uint16_t>(box.y1 >> grid.tile_shift)};
  const int ts = grid.tile_size;
  return {static_cast<std::uint16_t>(box.x0 / ts), static_cast<std::uint16_t>(box.y0 / ts),
          static_cast<std::uint16_t>(box.x1 / ts), static_cast<std::uint16_t>(box.y1 / ts)};
}

// snap() for a clipper output, which may lie a rounding error outside a plane. Returns false for
// a point that cannot be projected (w not positive, or far outside the fixed-point range: only
// possible for triangles passing within rounding error of the eye point).
bool snap_clipped(const ClipPoint& p, const Viewport& v, ScreenVertex& s) {
  if (!(p.w > 0)) return false;
  double xn = p.x / p.w, yn = p.y / p.w;
  double fx = std::floor((xn + 1.0) * v.sx + 0.5), fy = std::floor((1.0 - yn) * v.sy + 0.5);
  constexpr double kLimit = 1 << 24;
  if (!(std::fabs(fx) < kLimit && std::fabs(fy) < kLimit)) return false;
  s.x = static_cast<std::int32_t>(fx);
  s.y = static_cast<std::int32_t>(fy);
  s.z = static_cast<float>(p.z / p.w);
  s.inv_w = static_cast<float>(1.0 / p.w);
  return true;
}

// Clips one triangle, splits the polygon into a fan and sets up each piece.
void setup_clipped(const vec4& a, const vec4& b, const vec4& c, std::uint32_t planes, bool double_sided,
                   std::uint32_t id, const Viewport& viewport, std::vector<SetupTriangle>& out) {
  ClipPolygon poly = clip_triangle(to_clip_point(a), to_clip_point(b), to_clip_point(c), planes, viewport);
  if (poly.count < 3) return;
  ScreenVertex s[kMaxClipVertices];
  float bary[kMaxClipVertices][3];
  for (int i = 0; i < poly.count; ++i) {
    if (!snap_clipped(poly.v[i].p, viewport, s[i])) return;
    for (int k = 0; k < 3; ++k) bary[i][k] = static_cast<float>(poly.v[i].b[k]);
  }
  // Facing of the whole polygon (clipping with w > 0 keeps the original orientation).
  std::int64_t area2 = 0;
  for (int i = 1; i + 1 < poly.count; ++i) area2 += signed_area2(s[0], s[i], s[i + 1]);
  if (area2 == 0) return;
  bool front = area2 < 0;
  if (!front && !double_sided) return;
  for (int i = 1; i + 1 < poly.count; ++i) {
    const ScreenVertex piece[3] = {s[0], s[i], s[i + 1]};
    const float piece_bary[3][3] = {{bary[0][0], bary[0][1], bary[0][2]},
                                    {bary[i][0], bary[i][1], bary[i][2]},
                                    {bary[i + 1][0], bary[i + 1][1], bary[i + 1][2]}};
    SetupTriangle t;
    if (setup_triangle(piece, piece_bary, front, id, viewport.width, viewport.height, t)) out.push_back(t);
  }
}

}  // namespace

void project_vertices(std::span<const vec4> in, const Viewport& viewport, ProjectedVertex* out) {
  for (std::size_t i = 0; i < in.size(); ++i) {
    ClipPoint p = to_clip_point(in[i]);
    out[i].code = outcode(p, viewport);
    out[i].s = out[i].code == 0 ? snap(p, viewport) : ScreenVertex{};
  }
}

void bin_chunk(const DrawCall& draw, std::size_t draw_index, std::span<const ProjectedVertex> vertices,
                 std::size_t first, std::size_t count, std::uint32_t first_id, const Viewport& viewport,
                 const TileGrid& grid, BinScratch& scratch, Chunk& chunk) {
  chunk.draw = draw_index;
  chunk.indices = draw.indices;
  chunk.vertices = vertices;
  chunk.first = first;
  chunk.first_id = first_id;
  chunk.clipped.clear();
  scratch.binned.clear();
  // Find each triangle's (or piece's) tiles, in order.
  const std::size_t n = vertices.size();
  for (std::size_t tri = first; tri < first + count; ++tri) {
    std::uint32_t i0 = draw.indices[3 * tri], i1 = draw.indices[3 * tri + 1], i2 = draw.indices[3 * tri + 2];
    if (!(i0 < n && i1 < n && i2 < n)) {
      std::fprintf(stderr, "pbgi: triangle %zu has vertex indices %u %u %u, draw has %zu vertices\n", tri, i0, i1,
                   i2, n);
      PBGI_ASSERT(i0 < n && i1 < n && i2 < n);
    }
    const ProjectedVertex &p0 = vertices[i0], &p1 = vertices[i1], &p2 = vertices[i2];
    std::uint32_t any = p0.code | p1.code | p2.code;
    const auto offset = static_cast<std::uint16_t>(tri - first);
    if (any == 0) {
      // setup_triangle's acceptance: non-zero area, a facing that is drawn, a pixel in the box.
      const ScreenVertex s[3] = {p0.s, p1.s, p2.s};
      std::int64_t area2 = signed_area2(s[0], s[1], s[2]);
      if (area2 == 0 || (area2 > 0 && !draw.double_sided)) continue;
      const PixelBox box = pixel_box(s, viewport.width, viewport.height);
      if (!box.empty()) scratch.binned.push_back({tiles_of(box, grid), offset});
    } else if (!(any & kNonFiniteBit) && (p0.code & p1.code & p2.code & kPlaneBits) == 0) {
      const std::size_t pieces = chunk.clipped.size();
      setup_clipped(draw.clip_positions[i0], draw.clip_positions[i1], draw.clip_positions[i2], any & kPlaneBits,
                    draw.double_sided, first_id + static_cast<std::uint32_t>(offset), viewport, chunk.clipped);
      for (std::size_t i = pieces; i < chunk.clipped.size(); ++i) {
        const SetupTriangle& t = chunk.clipped[i];
        scratch.binned.push_back({tiles_of({t.px0, t.py0, t.px1, t.py1}, grid),
                                  static_cast<std::uint16_t>(kClippedEntry | i)});
      }
    }
  }
  chunk.binned = scratch.binned.size();

  // Bin: count per tile, prefix sum, fill (a counting sort that keeps order).
  const int tiles = grid.count();
  chunk.offsets.assign(static_cast<std::size_t>(tiles) + 1, 0);
  for (const BinScratch::Binned& b : scratch.binned)
    for (int ty = b.tiles.ty0; ty <= b.tiles.ty1; ++ty)
      for (int tx = b.tiles.tx0; tx <= b.tiles.tx1; ++tx) ++chunk.offsets[ty * grid.tiles_x + tx + 1];
  for (int i = 0; i < tiles; ++i) chunk.offsets[i + 1] += chunk.offsets[i];
  chunk.entries.resize(chunk.offsets[tiles]);
  scratch.cursor.assign(chunk.offsets.begin(), chunk.offsets.end() - 1);
  for (const BinScratch::Binned& b : scratch.binned)
    for (int ty = b.tiles.ty0; ty <= b.tiles.ty1; ++ty)
      for (int tx = b.tiles.tx0; tx <= b.tiles.tx1; ++tx) chunk.entries[scratch.cursor[ty * grid.tiles_x + tx]++] = b.entry;
}

void chunk_triangle(const Chunk& chunk, std::uint16_t entry, const Viewport& viewport, SetupTriangle& out) {
  if (entry & kClippedEntry) {
    out = chunk.clipped[entry & ~kClippedEntry];
    return;
  }
  const std::uint32_t* v = &chunk.indices[3 * (chunk.first + entry)];
  const ScreenVertex s[3] = {chunk.vertices[v[0]].s, chunk.vertices[v[1]].s, chunk.vertices[v[2]].s};
  const bool front = signed_area2(s[0], s[1], s[2]) < 0;
  const bool accepted = setup_triangle(s, nullptr, front, chunk.first_id + entry, viewport.width, viewport.height, out);
  PBGI_ASSERT(accepted);  // as bin_chunk found
}

}  // namespace pbgi::raster
