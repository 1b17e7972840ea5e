#include "raster/rasterizer.h"

#include <algorithm>
#include <chrono>
#include <string>

#include "core/error.h"
#include "raster/frontend.h"
#include "raster/tile.h"

namespace pbgi::raster {

struct TileRasterizer::Scratch {
  struct ChunkJob {
    std::size_t draw, first, count;
    std::uint32_t first_id;
  };
  struct VertexJob {
    std::size_t draw, first, count;
  };
  struct Worker {
    BinScratch bins;
    std::vector<float> depth;
    std::vector<std::uint32_t> winner;
    // The tile's set-up triangles, for the resolve (compact_replayed): the first `replayed_count`
    // (the vector only grows, so that entries are not cleared each tile).
    std::vector<SetupTriangle> replayed;
    std::size_t replayed_count = 0;
    std::vector<std::uint32_t> slot;      // compact_replayed's scratch
    std::vector<Fragment> fragments;
    std::vector<std::uint32_t> count;
    double shade_seconds = 0;
  };
  // Projected vertices per distinct vertex array: draws that share one clip_positions span (the
  // renderer's draws all index one stream) share one projection, so the front end's cost is
  // O(vertices + triangles), not O(draws x vertices).
  std::vector<std::vector<ProjectedVertex>> vertices;
  std::vector<std::size_t> draw_vertices;  // per draw: its entry of vertices
  std::vector<VertexJob> vertex_jobs;
  std::vector<ChunkJob> chunk_jobs;
  std::vector<Chunk> chunks;
  std::vector<Worker> workers;
};

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void check_options(const RasterOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > kMaxImageSize || o.height > kMaxImageSize)
    throw InputError("raster: image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " outside 1.." + std::to_string(kMaxImageSize));
  if (o.tile_size < 8 || o.tile_size > 256 || o.tile_size % kBlockSize != 0)
    throw InputError("raster: tile size " + std::to_string(o.tile_size) + " is not a multiple of 8 in 8..256");
}

TileRect tile_rect(const TileGrid& grid, std::size_t tile, const RasterOptions& o) {
  int tx = static_cast<int>(tile % grid.tiles_x), ty = static_cast<int>(tile / grid.tiles_x);
  TileRect r;
  r.x0 = tx * grid.tile_size;
  r.y0 = ty * grid.tile_size;
  r.x1 = std::min(r.x0 + grid.tile_size, o.width);
  r.y1 = std::min(r.y0 + grid.tile_size, o.height);
  return r;
}

}  // namespace

TileRasterizer::TileRasterizer() : scratch_(std::make_unique<Scratch>()) {}
TileRasterizer::~TileRasterizer() = default;

// Front end shared by render() and count_coverage(): projection, setup and binning into
// scratch_->chunks, in submission order.
static TileGrid run_front_end(TileRasterizer::Scratch& s, std::span<const DrawCall> draws, const RasterOptions& o,
                              ThreadPool& pool, RasterStats& stats) {
  check_options(o);
  Viewport viewport = make_viewport(o.width, o.height);
  TileGrid grid;
  grid.tile_size = o.tile_size;
  grid.tile_shift = -1;
  for (int shift = 3; shift <= 8; ++shift)
    if (o.tile_size == 1 << shift) grid.tile_shift = shift;
  grid.tiles_x = (o.width + o.tile_size - 1) / o.tile_size;
  grid.tiles_y = (o.height + o.tile_size - 1) / o.tile_size;

  // Plan the jobs: vertex blocks and triangle chunks, numbering triangles across draws.
  s.draw_vertices.assign(draws.size(), 0);
  s.vertex_jobs.clear();
  s.chunk_jobs.clear();
  std::size_t arrays = 0;
  std::uint64_t next_id = 0;
  for (std::size_t d = 0; d < draws.size(); ++d) {
    const DrawCall& draw = draws[d];
    PBGI_ASSERT(draw.indices.size() % 3 == 0);
    // The same array as an earlier draw (consecutive draws, as the renderer submits them).
    if (d > 0 && draw.clip_positions.data() == draws[d - 1].clip_positions.data() &&
        draw.clip_positions.size() == draws[d - 1].clip_positions.size()) {
      s.draw_vertices[d] = s.draw_vertices[d - 1];
    } else {
      s.draw_vertices[d] = arrays++;
      if (s.vertices.size() < arrays) s.vertices.resize(arrays);
      s.vertices[arrays - 1].resize(draw.clip_positions.size());
      for (std::size_t v = 0; v < draw.clip_positions.size(); v += kVertexBlock)
        s.vertex_jobs.push_back({d, v, std::min(kVertexBlock, draw.clip_positions.size() - v)});
    }
    std::size_t triangles = draw.indices.size() / 3;
    for (std::size_t t = 0; t < triangles; t += kChunkTriangles)
      s.chunk_jobs.push_back({d, t, std::min(kChunkTriangles, triangles - t), static_cast<std::uint32_t>(next_id + t)});
    next_id += triangles;
  }
  PBGI_ASSERT(next_id < kNoTriangle);
  if (s.chunks.size() < s.chunk_jobs.size()) s.chunks.resize(s.chunk_jobs.size());

  // Project vertices.
  pool.parallel_for(s.vertex_jobs.size(), [&](std::size_t j, unsigned) {
    const auto& job = s.vertex_jobs[j];
    project_vertices(draws[job.draw].clip_positions.subspan(job.first, job.count), viewport,
                     s.vertices[s.draw_vertices[job.draw]].data() + job.first);
  });
  // Bin each chunk.
  s.workers.resize(std::max<std::size_t>(s.workers.size(), pool.size()));
  pool.parallel_for(s.chunk_jobs.size(), [&](std::size_t j, unsigned worker) {
    const auto& job = s.chunk_jobs[j];
    bin_chunk(draws[job.draw], job.draw, s.vertices[s.draw_vertices[job.draw]], job.first, job.count, job.first_id,
                viewport, grid, s.workers[worker].bins, s.chunks[j]);
  });
  stats.setup_triangles = 0;
  for (std::size_t j = 0; j < s.chunk_jobs.size(); ++j) stats.setup_triangles += s.chunks[j].binned;
  return grid;
}

// Calls fn(chunk index, entry) for the tile's bin entries in submission order.
template <class Fn>
static void for_each_entry(const TileRasterizer::Scratch& s, std::size_t tile, Fn&& fn) {
  for (std::size_t c = 0; c < s.chunk_jobs.size(); ++c) {
    const Chunk& chunk = s.chunks[c];
    for (std::uint32_t i = chunk.offsets[tile]; i < chunk.offsets[tile + 1]; ++i)
      fn(static_cast<std::uint32_t>(c), chunk.entries[i]);
  }
}

// Keeps, in order, only the replayed triangles that win a pixel, and renumbers the winners. Run
// when a tile has replayed kCompactReplayed more since the last time, so a tile's scratch holds at
// most kCompactReplayed + its pixel count of triangles however many its bins hold. Ids only name
// triangles (the depth test never compares them), so the renumbering changes no fragment.
static void compact_replayed(TileRasterizer::Scratch::Worker& w, std::size_t pixels) {
  w.slot.assign(w.replayed_count, kNoWinner);
  for (std::size_t i = 0; i < pixels; ++i)
    if (w.winner[i] != kNoWinner) w.slot[w.winner[i]] = 0;
  std::uint32_t kept = 0;
  for (std::size_t j = 0; j < w.replayed_count; ++j)
    if (w.slot[j] != kNoWinner) {
      w.slot[j] = kept;
      w.replayed[kept++] = w.replayed[j];
    }
  w.replayed_count = kept;
  for (std::size_t i = 0; i < pixels; ++i)
    if (w.winner[i] != kNoWinner) w.winner[i] = w.slot[w.winner[i]];
}

void TileRasterizer::render(std::span<const DrawCall> draws, const RasterOptions& options, ThreadPool& pool,
                            const ShadeTileFn& shade_tile) {
  Scratch& s = *scratch_;
  auto t0 = Clock::now();
  TileGrid grid = run_front_end(s, draws, options, pool, stats_);
  stats_.setup_seconds = seconds_since(t0);

  auto t1 = Clock::now();
  const Viewport viewport = make_viewport(options.width, options.height);
  const std::size_t pixels = static_cast<std::size_t>(grid.tile_size) * grid.tile_size;
  for (auto& w : s.workers) {
    w.depth.resize(pixels + kBufferPadding);
    w.winner.resize(pixels + kBufferPadding);
    w.fragments.resize(pixels);
    w.shade_seconds = 0;
  }
  pool.parallel_for(grid.count(), [&](std::size_t tile, unsigned worker) {
    Scratch::Worker& w = s.workers[worker];
    DepthTarget target{tile_rect(grid, tile, options), grid.tile_size, w.depth.data(), w.winner.data()};
    // Clear, replay the bin in submission order, resolve, shade.
    std::fill(w.depth.begin(), w.depth.end(), 1.0f);
    std::fill(w.winner.begin(), w.winner.end(), kNoWinner);
    w.replayed_count = 0;
    std::size_t compact_at = kCompactReplayed;
    for_each_entry(s, tile, [&](std::uint32_t c, std::uint16_t entry) {
      const Chunk& chunk = s.chunks[c];
      const DrawCall& draw = draws[chunk.draw];
      const auto id = static_cast<std::uint32_t>(w.replayed_count);
      if (w.replayed.size() == w.replayed_count) w.replayed.emplace_back();
      SetupTriangle& t = w.replayed[w.replayed_count++];
      chunk_triangle(chunk, entry, viewport, t);
      if (draw.keep)
        rasterize_depth(t, id, target, draw.keep, draw.keep_context);
      else
        rasterize_depth(t, id, target);
      if (w.replayed_count == compact_at) {
        compact_replayed(w, pixels);
        compact_at = w.replayed_count + kCompactReplayed;
      }
    });
    resolve_tile(target, w.replayed.data(), w.fragments.data());
    auto shade_start = Clock::now();
    const TileRect& r = target.rect;
    shade_tile(TileView{r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0, w.fragments.data(), grid.tile_size}, worker);
    w.shade_seconds += seconds_since(shade_start);
  });
  stats_.tiles_seconds = seconds_since(t1);
  double shade = 0;
  for (const auto& w : s.workers) shade += w.shade_seconds;
  stats_.shade_seconds = shade / pool.size();
}

std::vector<std::uint32_t> TileRasterizer::count_coverage(std::span<const DrawCall> draws,
                                                          const RasterOptions& options, ThreadPool& pool) {
  Scratch& s = *scratch_;
  TileGrid grid = run_front_end(s, draws, options, pool, stats_);
  std::vector<std::uint32_t> image(static_cast<std::size_t>(options.width) * options.height, 0);
  const std::size_t pixels = static_cast<std::size_t>(grid.tile_size) * grid.tile_size;
  const Viewport viewport = make_viewport(options.width, options.height);
  for (auto& w : s.workers) w.count.resize(pixels + kBufferPadding);
  pool.parallel_for(grid.count(), [&](std::size_t tile, unsigned worker) {
    Scratch::Worker& w = s.workers[worker];
    CountTarget target{tile_rect(grid, tile, options), grid.tile_size, w.count.data()};
    std::fill(w.count.begin(), w.count.end(), 0u);
    for_each_entry(s, tile, [&](std::uint32_t c, std::uint16_t entry) {
      SetupTriangle t;
      chunk_triangle(s.chunks[c], entry, viewport, t);
      rasterize_count(t, target);
    });
    const TileRect& r = target.rect;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x)
        image[static_cast<std::size_t>(y) * options.width + x] = w.count[(y - r.y0) * grid.tile_size + (x - r.x0)];
  });
  return image;
}

}  // namespace pbgi::raster
