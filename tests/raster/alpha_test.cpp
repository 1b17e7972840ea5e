// The alpha test of raster/rasterizer.h (DrawCall::keep): discarded fragments leave the depth
// buffer alone, keep sees exactly Fragment::b, only for pixels that pass coverage and depth, and
// the result does not depend on the thread count or tile size.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <mutex>
#include <tuple>

#include "raster_test_util.h"

namespace {

using namespace pbgi;
using namespace pbgi::raster;
using namespace pbgi::raster::test;

constexpr int W = 64, H = 64;

bool same_fragment(const Fragment& a, const Fragment& b) {
  return a.triangle == b.triangle && std::memcmp(a.b, b.b, sizeof a.b) == 0 &&
         std::memcmp(&a.depth, &b.depth, sizeof a.depth) == 0 && a.front_facing == b.front_facing;
}

std::size_t mismatches(const std::vector<Fragment>& a, const std::vector<Fragment>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += !same_fragment(a[i], b[i]);
  return n;
}

bool keep_all(const void*, std::uint32_t, const float*) { return true; }
bool keep_b1_at_most_half(const void*, std::uint32_t, const float b[3]) { return !(b[1] > 0.5f); }
// A checkerboard in barycentric space: cuts every triangle, including clipped pieces.
bool keep_checker(const void*, std::uint32_t triangle, const float b[3]) {
  int u = static_cast<int>(b[0] * 6.0f), v = static_cast<int>(b[1] * 6.0f);
  return ((u + v + static_cast<int>(triangle)) & 1) == 0;
}

// A front-facing triangle over most of the image at constant depth, w = wk at each vertex.
std::vector<vec4> big_triangle(double z, double w0 = 1.0, double w1 = 1.0, double w2 = 1.0) {
  return {window_to_clip(4, 60, W, H, z, w0), window_to_clip(60, 60, W, H, z, w1), window_to_clip(32, 4, W, H, z, w2)};
}

// Two triangles covering the whole image at depth z.
std::vector<vec4> full_quad(double z) {
  return {window_to_clip(0, 0, W, H, z), window_to_clip(0, H, W, H, z), window_to_clip(W, H, W, H, z),
          window_to_clip(W, 0, W, H, z)};
}

// Records every call (the test's keep is impure on purpose, under a lock).
struct CallLog {
  std::mutex mutex;
  std::vector<std::tuple<std::uint32_t, std::array<float, 3>>> calls;
  static bool keep(const void* context, std::uint32_t triangle, const float b[3]) {
    auto& log = *static_cast<CallLog*>(const_cast<void*>(context));
    std::lock_guard lock(log.mutex);
    log.calls.push_back({triangle, {b[0], b[1], b[2]}});
    return true;
  }
};

// Bit-exact ordering of (triangle, b) for comparing multisets.
auto bits_of(const std::tuple<std::uint32_t, std::array<float, 3>>& c) {
  std::array<std::uint32_t, 4> k{std::get<0>(c), 0, 0, 0};
  std::memcpy(&k[1], std::get<1>(c).data(), 3 * sizeof(float));
  return k;
}

// The random scene of the determinism test in rasterizer_test.cpp, smaller: every size,
// perspective, near-plane crossings, back faces, over two draws.
struct RandomScene {
  std::vector<vec4> pos[2];
  std::vector<std::uint32_t> idx[2];
  static constexpr int w = 301, h = 203;
  RandomScene() {
    Rng rng(4242);
    for (int d = 0; d < 2; ++d) append_random_triangles(rng, 1200, w, h, pos[d], idx[d]);
  }
  std::array<DrawCall, 2> draws(KeepFn keep0, KeepFn keep1) const {
    return {DrawCall{pos[0], idx[0], false, keep0}, DrawCall{pos[1], idx[1], true, keep1}};
  }
};

}  // namespace

TEST_CASE("Alpha test: discarded pixels show the triangle behind and write no depth") {
  std::vector<vec4> near = big_triangle(0.2, 1.0, 2.0, 4.0);  // perspective: b is not affine
  std::vector<vec4> far = full_quad(0.7);
  std::vector<std::uint32_t> tri = {0, 1, 2}, quad = {0, 1, 2, 0, 2, 3};
  const auto plain_near = render_fragments(DrawCall{near, tri, false}, W, H);
  for (bool near_first : {true, false}) {
    DrawCall masked{near, tri, false, keep_b1_at_most_half};
    DrawCall back{far, quad, false};
    DrawCall draws[2] = {near_first ? masked : back, near_first ? back : masked};
    const std::uint32_t near_id = near_first ? 0u : 2u;
    auto f = render_fragments(draws, W, H);
    auto behind = render_fragments(std::span(&back, 1), W, H);
    int kept = 0, discarded = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Fragment& n = plain_near[i];
      INFO("pixel ", i % W, ",", i / W, " near first ", near_first);
      if (n.triangle != kNoTriangle && !(n.b[1] > 0.5f)) {
        ++kept;
        CHECK(f[i].triangle == near_id);
        CHECK(std::memcmp(f[i].b, n.b, sizeof n.b) == 0);
        CHECK(f[i].depth == n.depth);
      } else {
        discarded += n.triangle != kNoTriangle;
        // The quad, exactly as without the near triangle (its ids are 0, 1 or 1, 2).
        REQUIRE(f[i].triangle != kNoTriangle);
        CHECK(f[i].triangle - (near_first ? 1u : 0u) == behind[i].triangle);
        CHECK(std::memcmp(f[i].b, behind[i].b, sizeof f[i].b) == 0);
        CHECK(f[i].depth == behind[i].depth);
      }
    }
    CHECK(kept > 300);
    CHECK(discarded > 300);
  }
}

TEST_CASE("Alpha test: identical fragments for any thread count and tile size") {
  const RandomScene scene;
  auto draws = scene.draws(keep_checker, keep_b1_at_most_half);
  auto reference = render_fragments(draws, scene.w, scene.h, 1, 64);
  // The test really discards: the result differs from the unmasked draws.
  auto unmasked = render_fragments(scene.draws(nullptr, nullptr), scene.w, scene.h, 1, 64);
  CHECK(mismatches(reference, unmasked) > static_cast<std::size_t>(scene.w * scene.h / 10));
  for (unsigned threads : {1u, 2u, 3u, 8u})
    for (int tile : {16, 64}) {
      INFO("threads ", threads, " tile ", tile);
      CHECK(mismatches(render_fragments(draws, scene.w, scene.h, threads, tile), reference) == 0u);
    }
}

TEST_CASE("Alpha test: keep always true gives the same fragments as no keep") {
  const RandomScene scene;
  auto plain = render_fragments(scene.draws(nullptr, nullptr), scene.w, scene.h, 1, 64);
  auto keep = scene.draws(keep_all, keep_all);
  for (unsigned threads : {1u, 3u})
    for (int tile : {16, 64}) {
      INFO("threads ", threads, " tile ", tile);
      CHECK(mismatches(render_fragments(keep, scene.w, scene.h, threads, tile), plain) == 0u);
    }
}

TEST_CASE("Alpha test: keep is called once per pixel that passes coverage and depth, with Fragment::b") {
  // An unclipped perspective triangle, and one crossing the near plane (clipped into pieces).
  std::vector<vec4> perspective = big_triangle(0.5, 1.0, 3.0, 0.5);
  std::vector<vec4> clipped = {window_to_clip(4, 60, W, H, 0.5, 1.0), window_to_clip(60, 50, W, H, 0.6, 2.0),
                               window_to_clip(20, 2, W, H, -0.6, 1.5)};
  std::vector<std::uint32_t> tri = {0, 1, 2};
  for (const auto* pos : {&perspective, &clipped}) {
    for (unsigned threads : {1u, 3u}) {
      CallLog log;
      DrawCall draw{*pos, tri, false, CallLog::keep, &log};
      auto f = render_fragments(draw, W, H, threads, 16);
      // Covered pixels (coverage alone) and the fragments, against the calls made.
      auto count = count_coverage(DrawCall{*pos, tri, false}, W, H);
      std::vector<std::array<std::uint32_t, 4>> expected, got;
      for (std::size_t i = 0; i < f.size(); ++i) {
        REQUIRE(count[i] == (f[i].triangle != kNoTriangle ? 1u : 0u));
        if (f[i].triangle != kNoTriangle) expected.push_back(bits_of({f[i].triangle, {f[i].b[0], f[i].b[1], f[i].b[2]}}));
      }
      for (const auto& c : log.calls) got.push_back(bits_of(c));
      std::sort(expected.begin(), expected.end());
      std::sort(got.begin(), got.end());
      INFO("clipped ", pos == &clipped, " threads ", threads);
      CHECK(expected.size() > 500);
      CHECK(got == expected);
    }
  }

  // Behind an opaque occluder submitted first, only the pixels that pass the depth test call keep.
  std::vector<vec4> occluder = {window_to_clip(0, 0, W, H, 0.1), window_to_clip(0, H, W, H, 0.1),
                                window_to_clip(W / 2, H, W, H, 0.1)};
  CallLog log;
  DrawCall draws[2] = {DrawCall{occluder, tri, false}, DrawCall{perspective, tri, false, CallLog::keep, &log}};
  auto f = render_fragments(draws, W, H);
  std::size_t visible = 0, covered = 0;
  for (const Fragment& x : f) visible += x.triangle == 1u;
  for (std::uint32_t c : count_coverage(DrawCall{perspective, tri, false}, W, H)) covered += c;
  CHECK(visible > 300);
  CHECK(visible < covered - 100);
  CHECK(log.calls.size() == visible);
}
