// The rasterizer benchmark: the workload of bench/llvmpipe/bench.c rendered with pbgi_raster and
// the project's shader, timed per frame like bench.c (clear + draw + finish: here one render()
// call, which includes shading every visible pixel once).
//
// Usage: raster_bench WIDTH HEIGHT GRID FRAMES [--threads N] [--no-shade] [--scalar-shader] [out.png]
// (--scalar-shader: each pixel through the scalar code, the lanes' baseline: the same image)
// Prints: pbgi-raster WxH tris=T frames=F threads=N median_ms=... min_ms=...
//         and a second line with the median split between front end, tiles and shading.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/detmath.h"
#include "core/error.h"
#include "core/fp_environment.h"
#include "core/image_io.h"
#include "core/thread_pool.h"
#include "core/vector_targets.h"
#include "raster/rasterizer.h"
#include "shading/shader.h"
#include "shading/shader_lanes.h"

namespace {

using namespace pbgi;

// Per-vertex attributes of bench.c (normal (0,0,1) and tangent (1,0,0) are constant).
// (Padded to 16 floats, so that the pixel lanes below interpolate a vertex as one 16-float vector)
struct alignas(64) Vertex {
  vec3 position;  // vW: the un-halved grid position
  vec2 uv;
  vec3 ir[3];
  float pad[2] = {0.0f, 0.0f};
};
static_assert(sizeof(Vertex) == 16 * sizeof(float));

// bench.c's texture: 256x256 RGBA8, used for both the normal map and the VtoIC map. Kept as bytes
// (256 KiB, cache-resident) and decoded through a table of byte / 255.
struct Texture {
  static constexpr int kSize = 256;
  std::vector<std::uint8_t> rgba;
  float unorm[256];

  Texture() : rgba(kSize * kSize * 4) {
    for (int i = 0; i < kSize * kSize; ++i) {
      rgba[4 * i] = static_cast<std::uint8_t>((i * 7) & 255);
      rgba[4 * i + 1] = static_cast<std::uint8_t>((i * 13) & 255);
      rgba[4 * i + 2] = 230;
      rgba[4 * i + 3] = 255;
    }
    for (int b = 0; b < 256; ++b) unorm[b] = static_cast<float>(b) / 255.0f;
  }

  // Exact floor for |f| < 2^31 without a libm call.
  static int floor_int(float f) {
    int i = static_cast<int>(f);
    return i - (f < static_cast<float>(i) ? 1 : 0);
  }

  // GL_LINEAR with GL_REPEAT: texel centres at (i + 0.5) / 256, weights from the fractional part.
  vec3 bilinear(vec2 st) const {
    float u = st.x * kSize - 0.5f, v = st.y * kSize - 0.5f;
    int iu = floor_int(u), iv = floor_int(v);
    float au = u - static_cast<float>(iu), av = v - static_cast<float>(iv);
    int i0 = iu & (kSize - 1), j0 = iv & (kSize - 1);
    int i1 = (i0 + 1) & (kSize - 1), j1 = (j0 + 1) & (kSize - 1);
    const std::uint8_t* t00 = &rgba[4 * (j0 * kSize + i0)];
    const std::uint8_t* t10 = &rgba[4 * (j0 * kSize + i1)];
    const std::uint8_t* t01 = &rgba[4 * (j1 * kSize + i0)];
    const std::uint8_t* t11 = &rgba[4 * (j1 * kSize + i1)];
    float out[3];
    for (int c = 0; c < 3; ++c) {
      float a = unorm[t00[c]], b = unorm[t10[c]], d = unorm[t01[c]], e = unorm[t11[c]];
      float bottom = a + (b - a) * au;
      float top = d + (e - d) * au;
      out[c] = bottom + (top - bottom) * av;
    }
    return vec3(out[0], out[1], out[2]);
  }
};

std::uint8_t to_unorm8(float c) {
  c = std::min(std::max(c, 0.0f), 1.0f);
  return static_cast<std::uint8_t>(c * 255.0f + 0.5f);
}

// The fragment shader below on up to kShadeLanes pixels of a row at once: each lane the bits of
// the scalar code (the same operations in the same order; shading::shade_lanes for the shader),
// in loops over lanes that compilers vectorise, compiled for AVX-512, AVX2 and the baseline.
constexpr int kLanes = shading::kShadeLanes;

struct BenchScene {
  const Vertex* verts;
  const std::uint32_t* indices;
  const std::uint32_t* texels;  // the texture as RGBA8 words (byte c at bits 8c)
  shading::ShadingMaterial material;
  vec3 eye;
};

// Texture::bilinear on lanes (the byte-to-float table is b / 255.0f, computed here)
[[gnu::always_inline]] inline void bilinear_lanes(const std::uint32_t* texels, const float* s, const float* t,
                                                  float (&out)[3][kLanes]) {
  constexpr int kSize = Texture::kSize;
  float au[kLanes], av[kLanes];
  std::uint32_t w00[kLanes], w10[kLanes], w01[kLanes], w11[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    const float u = s[l] * kSize - 0.5f, v = t[l] * kSize - 0.5f;
    const int tu = static_cast<int>(u), tv = static_cast<int>(v);
    const int iu = tu - (u < static_cast<float>(tu) ? 1 : 0), iv = tv - (v < static_cast<float>(tv) ? 1 : 0);
    au[l] = u - static_cast<float>(iu);
    av[l] = v - static_cast<float>(iv);
    const int i0 = iu & (kSize - 1), j0 = iv & (kSize - 1);
    const int i1 = (i0 + 1) & (kSize - 1), j1 = (j0 + 1) & (kSize - 1);
    w00[l] = texels[j0 * kSize + i0], w10[l] = texels[j0 * kSize + i1];
    w01[l] = texels[j1 * kSize + i0], w11[l] = texels[j1 * kSize + i1];
  }
  for (int c = 0; c < 3; ++c)
    for (int l = 0; l < kLanes; ++l) {
      auto unorm = [&](std::uint32_t w) { return static_cast<float>((w >> (8 * c)) & 255u) / 255.0f; };
      const float a = unorm(w00[l]), b = unorm(w10[l]), d = unorm(w01[l]), e = unorm(w11[l]);
      const float bottom = a + (b - a) * au[l];
      const float top = d + (e - d) * au[l];
      out[c][l] = bottom + (top - bottom) * av[l];
    }
}

[[gnu::always_inline]] inline void shade_chunk_body(const BenchScene& scene, const raster::Fragment* fragments,
                                                    int count, std::uint8_t* px, shading::ShadeBuild build) {
  // Each lane's vertices, interpolated as the scalar code does: the pixel's three vertices as
  // 16-float vectors, every attribute's (a b0 + b b1) + c b2 (glm's order) in three products and
  // two sums, then its 14 values into the lanes (uncovered lanes: triangle 0 with zero weights,
  // written as black)
  typedef float V16 __attribute__((vector_size(64)));
  bool covered[kLanes];
  float uv[2][kLanes], world[3][kLanes];
  shading::ShadeLanes in;
  for (int l = 0; l < kLanes; ++l) {
    const raster::Fragment* f = l < count ? &fragments[l] : nullptr;
    covered[l] = f && f->triangle != raster::kNoTriangle;
    const std::uint32_t tri = covered[l] ? f->triangle : 0;
    const float b0 = covered[l] ? f->b[0] : 0.0f, b1 = covered[l] ? f->b[1] : 0.0f, b2 = covered[l] ? f->b[2] : 0.0f;
    V16 v0, v1, v2;
    std::memcpy(&v0, &scene.verts[scene.indices[3 * tri]], sizeof(V16));
    std::memcpy(&v1, &scene.verts[scene.indices[3 * tri + 1]], sizeof(V16));
    std::memcpy(&v2, &scene.verts[scene.indices[3 * tri + 2]], sizeof(V16));
    const V16 mixed = (v0 * b0 + v1 * b1) + v2 * b2;
    float a[16];
    std::memcpy(a, &mixed, sizeof(a));
    world[0][l] = a[0], world[1][l] = a[1], world[2][l] = a[2];  // (Vertex: position, uv, ir)
    uv[0][l] = a[3], uv[1][l] = a[4];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) in.ir[k][c][l] = a[5 + 3 * k + c];
  }
  // nm = bilinear(uv); ic = bilinear(nm.xy) * 2 - 1/3
  float nm[3][kLanes], tex[3][kLanes];
  bilinear_lanes(scene.texels, uv[0], uv[1], nm);
  bilinear_lanes(scene.texels, nm[0], nm[1], tex);
  for (int c = 0; c < 3; ++c)
    for (int l = 0; l < kLanes; ++l) in.ic[c][l] = tex[c][l] * 2.0f - 1.0f / 3.0f;
  // view = normalize(world - eye): glm's w * (1 / sqrt(dot(w, w)))
  for (int l = 0; l < kLanes; ++l) {
    const float wx = world[0][l] - scene.eye.x, wy = world[1][l] - scene.eye.y, wz = world[2][l] - scene.eye.z;
    const float inv = 1.0f / std::sqrt((wx * wx + wy * wy) + wz * wz);
    in.vx[l] = wx * inv, in.vy[l] = wy * inv, in.vz[l] = wz * inv;
    in.tx[l] = 1.0f, in.ty[l] = 0.0f, in.tz[l] = 0.0f;
    in.bx[l] = 0.0f, in.by[l] = 1.0f, in.bz[l] = 0.0f;
    in.nx[l] = 0.0f, in.ny[l] = 0.0f, in.nz[l] = 1.0f;
    for (int c = 0; c < 3; ++c) {
      in.diffuse[c][l] = scene.material.diffuse[c];
      in.specular[c][l] = scene.material.specular[c];
    }
    in.smoothness[l] = scene.material.smoothness;
  }
  float colour[3][kLanes];
  shading::shade_lanes(in, kLanes, colour, build);
  // to_unorm8 per channel (std::max, then std::min, as written there), black where uncovered
  std::uint8_t out[3][kLanes];
  for (int c = 0; c < 3; ++c)
    for (int l = 0; l < kLanes; ++l) {
      float v = colour[c][l];
      v = v < 0.0f ? 0.0f : v;
      v = 1.0f < v ? 1.0f : v;
      out[c][l] = covered[l] ? static_cast<std::uint8_t>(static_cast<int>(v * 255.0f + 0.5f)) : 0;
    }
  for (int l = 0; l < count; ++l)
    for (int c = 0; c < 3; ++c) px[3 * l + c] = out[c][l];
}

void shade_chunk_baseline(const BenchScene& scene, const raster::Fragment* fragments, int count, std::uint8_t* px) {
  shade_chunk_body(scene, fragments, count, px, shading::ShadeBuild::baseline);
}
#if defined(__x86_64__) || defined(__i386__)
PBGI_TARGET_AVX2_BEGIN
void shade_chunk_avx2(const BenchScene& scene, const raster::Fragment* fragments, int count, std::uint8_t* px) {
  shade_chunk_body(scene, fragments, count, px, shading::ShadeBuild::avx2);
}
PBGI_TARGET_END
PBGI_TARGET_AVX512_BEGIN
void shade_chunk_avx512(const BenchScene& scene, const raster::Fragment* fragments, int count, std::uint8_t* px) {
  shade_chunk_body(scene, fragments, count, px, shading::ShadeBuild::avx512);
}
PBGI_TARGET_END
#endif
using ShadeChunkFn = void (*)(const BenchScene&, const raster::Fragment*, int, std::uint8_t*);
ShadeChunkFn pick_shade_chunk() {
#if defined(__x86_64__) || defined(__i386__)
  switch (shading::pick_shade_build(shading::ShadeBuild::best)) {
    case shading::ShadeBuild::avx512: return shade_chunk_avx512;
    case shading::ShadeBuild::avx2: return shade_chunk_avx2;
    default: break;
  }
#endif
  return shade_chunk_baseline;
}

int run(int argc, char** argv) {
  if (std::string problem = floating_point_environment_problem(); !problem.empty()) throw InputError(problem);
  std::vector<std::string> positional;
  unsigned threads = 2;
  bool no_shade = false, scalar_shader = false;
  std::string out_png;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      threads = static_cast<unsigned>(std::atoi(argv[++i]));
    } else if (a == "--no-shade") {
      no_shade = true;
    } else if (a == "--scalar-shader") {
      scalar_shader = true;
    } else if (a.size() > 4 && a.substr(a.size() - 4) == ".png") {
      out_png = a;
    } else {
      positional.push_back(a);
    }
  }
  int W = positional.size() > 0 ? std::atoi(positional[0].c_str()) : 1920;
  int H = positional.size() > 1 ? std::atoi(positional[1].c_str()) : 1080;
  int G = positional.size() > 2 ? std::atoi(positional[2].c_str()) : 317;
  int F = positional.size() > 3 ? std::atoi(positional[3].c_str()) : 20;
  if (W < 1 || H < 1 || G < 1 || F < 1 || threads < 1)
    throw InputError(
        "usage: raster_bench WIDTH HEIGHT GRID FRAMES [--threads N] [--no-shade] [--scalar-shader] [out.png]");

  // The grid of bench.c; z from the deterministic sine and cosine.
  const int nv = (G + 1) * (G + 1);
  std::vector<vec4> clip(nv);
  std::vector<Vertex> verts(nv);
  for (int j = 0; j <= G; ++j)
    for (int i = 0; i <= G; ++i) {
      float u = static_cast<float>(i) / G, w = static_cast<float>(j) / G;
      float z = 0.3f * detmath::sinf(u * 20) * detmath::cosf(w * 17);
      Vertex& v = verts[j * (G + 1) + i];
      v.position = vec3(u * 2 - 1, w * 2 - 1, z);
      v.uv = vec2(u * 4, w * 4);
      v.ir[0] = vec3(u, w, 0.5f);
      v.ir[1] = vec3(w, 0.5f, u);
      v.ir[2] = vec3(0.2f, 0.3f, 0.4f);
      // bench.c draws depth z/2 in GL's [-1, 1]; GL's window depth (z/2 + 1)/2 is our clip z (w = 1).
      clip[j * (G + 1) + i] = vec4(v.position.x, v.position.y, z * 0.25f + 0.5f, 1.0f);
    }
  std::vector<std::uint32_t> indices;
  indices.reserve(static_cast<std::size_t>(G) * G * 6);
  for (int j = 0; j < G; ++j)
    for (int i = 0; i < G; ++i) {
      std::uint32_t a = j * (G + 1) + i, b = a + 1, c = a + G + 1, d = c + 1;
      for (std::uint32_t k : {a, b, d, a, d, c}) indices.push_back(k);
    }
  const std::size_t triangles = indices.size() / 3;

  Texture tex;
  shading::ShadingMaterial material;
  material.diffuse = vec3(0.7f);
  material.specular = vec3(0.04f);
  material.smoothness = 16.0f;
  const shading::SurfaceFrame frame{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
  const vec3 eye(0.0f, 0.0f, -3.0f);

  Image8 image;
  image.width = W;
  image.height = H;
  image.rgb.assign(static_cast<std::size_t>(W) * H * 3, 0);
  std::vector<std::uint64_t> touched(threads, 0);

  std::vector<std::uint32_t> texels(Texture::kSize * Texture::kSize);
  std::memcpy(texels.data(), tex.rgba.data(), tex.rgba.size());  // (little-endian: byte c at bits 8c)
  const BenchScene bench_scene{verts.data(), indices.data(), texels.data(), material, eye};
  const ShadeChunkFn shade_chunk = pick_shade_chunk();

  // The fragment shader of bench.c on each visible pixel.
  raster::ShadeTileFn shade = [&](const raster::TileView& tile, unsigned worker) {
    for (int y = 0; y < tile.height; ++y) {
      std::uint8_t* row = image.rgb.data() + (static_cast<std::size_t>(tile.y0 + y) * W + tile.x0) * 3;
      if (!no_shade && !scalar_shader) {
        for (int x = 0; x < tile.width; x += kLanes)
          shade_chunk(bench_scene, &tile.fragments[y * tile.stride + x], std::min(kLanes, tile.width - x), row + 3 * x);
        continue;
      }
      for (int x = 0; x < tile.width; ++x) {
        const raster::Fragment& f = tile.fragments[y * tile.stride + x];
        std::uint8_t* px = row + 3 * x;
        if (f.triangle == raster::kNoTriangle) {
          px[0] = px[1] = px[2] = 0;
          continue;
        }
        if (no_shade) {
          touched[worker] += f.triangle;
          continue;
        }
        const Vertex& v0 = verts[indices[3 * f.triangle]];
        const Vertex& v1 = verts[indices[3 * f.triangle + 1]];
        const Vertex& v2 = verts[indices[3 * f.triangle + 2]];
        const float b0 = f.b[0], b1 = f.b[1], b2 = f.b[2];
        vec2 uv = v0.uv * b0 + v1.uv * b1 + v2.uv * b2;
        vec3 world = v0.position * b0 + v1.position * b1 + v2.position * b2;
        vec3 ir[3];
        for (int k = 0; k < 3; ++k) ir[k] = v0.ir[k] * b0 + v1.ir[k] * b1 + v2.ir[k] * b2;
        vec3 nm = tex.bilinear(uv);
        vec3 ic = tex.bilinear(vec2(nm.x, nm.y)) * 2.0f - vec3(1.0f / 3.0f);
        vec3 view = glm::normalize(world - eye);
        vec3 c = shading::shade(frame, view, ir, ic, material);
        px[0] = to_unorm8(c.x);
        px[1] = to_unorm8(c.y);
        px[2] = to_unorm8(c.z);
      }
    }
  };

  ThreadPool pool(threads);
  raster::TileRasterizer rasterizer;
  raster::DrawCall draw{clip, indices, false};
  raster::RasterOptions options;
  options.width = W;
  options.height = H;

  // Two warm-up frames, then F timed ones (as bench.c).
  std::vector<double> total, front, tiles, shading_part;
  for (int f = 0; f < F + 2; ++f) {
    auto t0 = std::chrono::steady_clock::now();
    rasterizer.render(std::span(&draw, 1), options, pool, shade);
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (f < 2) continue;
    const raster::RasterStats& s = rasterizer.last_stats();
    total.push_back(dt);
    front.push_back(s.setup_seconds);
    tiles.push_back(s.tiles_seconds);
    shading_part.push_back(s.shade_seconds);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2] * 1e3;
  };
  double min_ms = *std::min_element(total.begin(), total.end()) * 1e3;
  std::printf("pbgi-raster %dx%d tris=%zu frames=%d threads=%u median_ms=%.2f min_ms=%.2f%s\n", W, H, triangles, F,
              threads, median(total), min_ms, scalar_shader ? " [--scalar-shader]" : "");
  std::printf("pbgi-raster split (medians): front_end_ms=%.2f tiles_ms=%.2f (of which shading ~%.2f) binned=%zu%s\n",
              median(front), median(tiles), median(shading_part), rasterizer.last_stats().setup_triangles,
              no_shade ? " [--no-shade]" : "");
  if (!out_png.empty()) write_png8(out_png, image);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raster_bench: %s\n", e.what());
    return 1;
  }
}
