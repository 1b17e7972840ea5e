// Coverage of raster/setup.h and raster/tile.h: the fill rule, watertightness of shared edges and
// closed meshes, and agreement with a naive scalar rasterizer.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>

#include "core/detmath.h"
#include "raster_test_util.h"

namespace {

using namespace pbgi;
using namespace pbgi::raster;
using namespace pbgi::raster::test;

// Window position in 1/256 pixel units, snapped exactly for power-of-two image sizes.
struct Snapped {
  std::int64_t x, y;
};

vec4 clip_of(Snapped s, int w, int h) { return window_to_clip(s.x / 256.0, s.y / 256.0, w, h); }

std::int64_t orient(Snapped a, Snapped b, std::int64_t px, std::int64_t py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

// Adds triangle (a, b, c), reordered to be front-facing (counter-clockwise in NDC = negative
// window-space area with Y down).
void add_front(std::vector<vec4>& pos, std::vector<std::uint32_t>& idx, Snapped a, Snapped b, Snapped c, int w,
               int h) {
  if (orient(a, b, c.x, c.y) > 0) std::swap(b, c);
  for (Snapped s : {a, b, c}) {
    idx.push_back(static_cast<std::uint32_t>(pos.size()));
    pos.push_back(clip_of(s, w, h));
  }
}

}  // namespace

TEST_CASE("Rasterizer: top-left rule covers centres on top and left edges only") {
  // The square [2.5, 6.5]^2 (pixel-centre corners) split along its anti-diagonal. Upper-left
  // triangle: top edge y = 2.5 and left edge x = 2.5 are in, the diagonal (a right edge) is out.
  // Lower-right triangle: the diagonal is its left edge (in); its right and bottom edges are out.
  const int W = 16, H = 16;
  auto at = [](double x, double y) { return Snapped{static_cast<std::int64_t>(x * 256), static_cast<std::int64_t>(y * 256)}; };
  for (bool flip_winding : {false, true}) {
    std::vector<vec4> pos;
    std::vector<std::uint32_t> idx;
    add_front(pos, idx, at(2.5, 2.5), at(6.5, 2.5), at(2.5, 6.5), W, H);
    if (flip_winding) std::swap(idx[1], idx[2]);
    DrawCall upper{pos, idx, true};
    auto count = count_coverage(upper, W, H);
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        bool expected = px >= 2 && py >= 2 && px + py < 8;
        INFO("upper triangle, pixel ", px, ",", py, " flip ", flip_winding);
        CHECK(count[py * W + px] == (expected ? 1u : 0u));
      }

    pos.clear();
    idx.clear();
    add_front(pos, idx, at(6.5, 2.5), at(6.5, 6.5), at(2.5, 6.5), W, H);
    if (flip_winding) std::swap(idx[1], idx[2]);
    DrawCall lower{pos, idx, true};
    count = count_coverage(lower, W, H);
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        bool expected = px <= 5 && py <= 5 && px + py >= 8;
        INFO("lower triangle, pixel ", px, ",", py, " flip ", flip_winding);
        CHECK(count[py * W + px] == (expected ? 1u : 0u));
      }
  }
}

TEST_CASE("Rasterizer: shared edge is covered exactly once") {
  const int W = 128, H = 64;
  Rng rng(7);
  int on_edge_pixels = 0;
  for (int pair = 0; pair < 400; ++pair) {
    // Vertex placement: arbitrary 1/256 positions, pixel centres (edges through many centres),
    // and axis-aligned shared edges.
    int mode = pair % 4;
    auto random_point = [&](bool centre) {
      if (centre)
        return Snapped{256 * rng.integer(-4, W + 4) + 128, 256 * rng.integer(-4, H + 4) + 128};
      return Snapped{rng.integer(-1024, 256 * W + 1024), rng.integer(-1024, 256 * H + 1024)};
    };
    Snapped a = random_point(mode != 0), c = random_point(mode != 0), b, d;
    if (mode == 2) c.y = a.y;  // horizontal shared edge
    if (mode == 3) c.x = a.x;  // vertical shared edge
    if (a.x == c.x && a.y == c.y) continue;
    b = random_point(mode == 1);
    d = random_point(mode == 1);
    std::int64_t sb = orient(a, c, b.x, b.y), sd = orient(a, c, d.x, d.y);
    if (sb == 0 || sd == 0 || (sb > 0) == (sd > 0)) continue;  // need b and d on opposite sides

    std::vector<vec4> pos;
    std::vector<std::uint32_t> idx;
    add_front(pos, idx, a, b, c, W, H);
    add_front(pos, idx, a, c, d, W, H);
    DrawCall draw{pos, idx, false};
    auto count = count_coverage(draw, W, H);
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        std::int64_t cx = 256 * px + 128, cy = 256 * py + 128;
        unsigned n = count[py * W + px];
        INFO("pair ", pair, " pixel ", px, ",", py, " a=", a.x, ",", a.y, " c=", c.x, ",", c.y);
        REQUIRE(n <= 1u);
        // A centre on the open segment a-c is interior to the union: covered exactly once.
        if (orient(a, c, cx, cy) == 0) {
          std::int64_t along = (cx - a.x) * (c.x - a.x) + (cy - a.y) * (c.y - a.y);
          std::int64_t len2 = (c.x - a.x) * (c.x - a.x) + (c.y - a.y) * (c.y - a.y);
          if (along > 0 && along < len2) {
            ++on_edge_pixels;
            CHECK(n == 1u);
          }
        }
      }
  }
  CHECK(on_edge_pixels > 1000);  // the cases above really put pixel centres on shared edges
}

TEST_CASE("Rasterizer: a fan around a vertex covers its interior exactly once") {
  const int W = 64, H = 64;
  Rng rng(11);
  for (int fan = 0; fan < 60; ++fan) {
    bool centred = fan % 2 == 0;  // centre vertex exactly on a pixel centre (the hard case)
    Snapped c = centred ? Snapped{256 * 32 + 128, 256 * 32 + 128} : Snapped{rng.integer(7000, 9000), rng.integer(7000, 9000)};
    int n = rng.integer(3, 16);
    std::vector<double> angles;
    for (int i = 0; i < n; ++i) angles.push_back(rng.uniform(0, 2 * detmath::kPi));
    std::sort(angles.begin(), angles.end());
    std::vector<Snapped> rim;
    for (double t : angles) {
      double r = rng.uniform(6, 28) * 256;
      Snapped p{c.x + static_cast<std::int64_t>(r * detmath::cos(t)), c.y + static_cast<std::int64_t>(r * detmath::sin(t))};
      if (fan % 3 == 0) p = Snapped{(p.x & ~255) + 128, (p.y & ~255) + 128};  // rim on pixel centres too
      rim.push_back(p);
    }
    // The fan must be star-shaped around c: consecutive rim points strictly counter-clockwise.
    bool valid = true;
    for (int i = 0; i < n; ++i) valid &= orient(c, rim[i], rim[(i + 1) % n].x, rim[(i + 1) % n].y) > 0;
    if (!valid) continue;
    std::vector<vec4> pos;
    std::vector<std::uint32_t> idx;
    for (int i = 0; i < n; ++i) add_front(pos, idx, c, rim[i], rim[(i + 1) % n], W, H);
    DrawCall draw{pos, idx, false};
    auto count = count_coverage(draw, W, H);
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        std::int64_t cx = 256 * px + 128, cy = 256 * py + 128;
        // Interior: inside a closed fan triangle and not on its rim edge.
        bool interior = false;
        for (int i = 0; i < n && !interior; ++i) {
          Snapped p = rim[i], q = rim[(i + 1) % n];
          bool closed = orient(c, p, cx, cy) >= 0 && orient(p, q, cx, cy) >= 0 && orient(q, c, cx, cy) >= 0;
          interior = closed && orient(p, q, cx, cy) != 0;
        }
        INFO("fan ", fan, " pixel ", px, ",", py);
        REQUIRE(count[py * W + px] <= 1u);
        if (interior) CHECK(count[py * W + px] == 1u);
      }
    if (centred) CHECK(count[32 * W + 32] == 1u);
  }
}

TEST_CASE("Rasterizer: a closed jittered grid covers its rectangle exactly once") {
  // A rectangle with sides on pixel boundaries, tessellated as a grid whose inner vertices are
  // jittered by up to 0.2 cells (boundary vertices slide along their side) and whose cells split
  // on random diagonals.
  const int W = 128, H = 128;
  const int nx = 13, ny = 11;
  const std::int64_t x0 = 256 * 5, x1 = 256 * 121, y0 = 256 * 9, y1 = 256 * 117;
  Rng rng(3);
  for (int trial = 0; trial < 8; ++trial) {
    std::vector<Snapped> grid((nx + 1) * (ny + 1));
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        double fx = static_cast<double>(i) / nx, fy = static_cast<double>(j) / ny;
        double jx = (i == 0 || i == nx) ? 0 : rng.uniform(-0.2, 0.2) / nx;
        double jy = (j == 0 || j == ny) ? 0 : rng.uniform(-0.2, 0.2) / ny;
        Snapped s{x0 + static_cast<std::int64_t>((fx + jx) * (x1 - x0)), y0 + static_cast<std::int64_t>((fy + jy) * (y1 - y0))};
        if (trial % 2 == 1) s = Snapped{(s.x & ~255) + 128, (s.y & ~255) + 128};  // vertices on pixel centres
        if (i == 0) s.x = x0;
        if (i == nx) s.x = x1;
        if (j == 0) s.y = y0;
        if (j == ny) s.y = y1;
        grid[j * (nx + 1) + i] = s;
      }
    std::vector<vec4> pos;
    std::vector<std::uint32_t> idx;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        Snapped a = grid[j * (nx + 1) + i], b = grid[j * (nx + 1) + i + 1];
        Snapped c = grid[(j + 1) * (nx + 1) + i], d = grid[(j + 1) * (nx + 1) + i + 1];
        // Jitter below a quarter cell keeps every cell convex, so neither diagonal folds.
        REQUIRE((orient(a, b, d.x, d.y) > 0 && orient(a, d, c.x, c.y) > 0 && orient(a, b, c.x, c.y) > 0 &&
                 orient(b, d, c.x, c.y) > 0));
        if (rng.next() & 1) {
          add_front(pos, idx, a, b, d, W, H);
          add_front(pos, idx, a, d, c, W, H);
        } else {
          add_front(pos, idx, a, b, c, W, H);
          add_front(pos, idx, b, d, c, W, H);
        }
      }
    DrawCall draw{pos, idx, false};
    auto count = count_coverage(draw, W, H);
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        std::int64_t cx = 256 * px + 128, cy = 256 * py + 128;
        bool inside = cx > x0 && cx < x1 && cy > y0 && cy < y1;
        INFO("trial ", trial, " pixel ", px, ",", py);
        CHECK(count[py * W + px] == (inside ? 1u : 0u));
      }
    // The same mesh wound the other way is entirely culled.
    for (std::size_t t = 0; t < idx.size(); t += 3) std::swap(idx[t + 1], idx[t + 2]);
    auto culled = count_coverage(draw, W, H);
    CHECK(std::count(culled.begin(), culled.end(), 0u) == W * H);
  }
}

TEST_CASE("Rasterizer: a tessellated sphere covers its silhouette exactly once") {
  // Unit sphere at eye-space (0, 0, -4) under a Vulkan-style perspective (focal length 2, near 1,
  // far 10). Its silhouette is a circle of NDC radius 2 tan(asin(1/4)) = 0.5164.
  const int W = 128, H = 128;
  const int rings = 32, segments = 64;
  std::vector<vec4> pos;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      double theta = detmath::kPi * r / rings, phi = 2 * detmath::kPi * s / segments;
      double xe = detmath::sin(theta) * detmath::cos(phi), ye = detmath::cos(theta);
      double ze = -4.0 + detmath::sin(theta) * detmath::sin(phi);
      double near = 1, far = 10;
      pos.push_back(vec4(static_cast<float>(2 * xe), static_cast<float>(2 * ye),
                         static_cast<float>(far / (near - far) * ze + near * far / (near - far)),
                         static_cast<float>(-ze)));
    }
  std::vector<std::uint32_t> idx;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      std::uint32_t a = r * (segments + 1) + s, b = a + 1, c = a + segments + 1, d = c + 1;
      for (std::uint32_t k : {a, c, d, a, d, b}) idx.push_back(k);
    }
  DrawCall front{pos, idx, false};
  auto count = count_coverage(front, W, H);
  std::vector<std::uint32_t> reversed = idx;
  for (std::size_t t = 0; t < reversed.size(); t += 3) std::swap(reversed[t + 1], reversed[t + 2]);
  DrawCall back{pos, reversed, false};
  auto back_count = count_coverage(back, W, H);

  const double radius = 0.5163977794943222 * W / 2;  // pixels
  int covered = 0;
  for (int py = 0; py < H; ++py)
    for (int px = 0; px < W; ++px) {
      double dx = px + 0.5 - W / 2.0, dy = py + 0.5 - H / 2.0, r = std::sqrt(dx * dx + dy * dy);
      unsigned n = count[py * W + px];
      INFO("pixel ", px, ",", py, " r=", r);
      REQUIRE(n <= 1u);
      if (r < radius - 1.0) CHECK(n == 1u);
      if (r > radius + 0.5) CHECK(n == 0u);
      // The far side, seen from inside out, covers exactly the same pixels.
      CHECK(back_count[py * W + px] == n);
      covered += n;
    }
  CHECK(covered > 3000);
}

TEST_CASE("Rasterizer: random triangles agree with a naive scalar rasterizer") {
  // Non-power-of-two image: snapping is not exact, the oracle applies the documented formula.
  const int W = 200, H = 120;
  Rng rng(2024);
  int covered_total = 0;
  for (int n = 0; n < 300; ++n) {
    // Sizes from sub-pixel to three times the image (block path, partly off screen).
    double size = n % 5 == 0 ? rng.uniform(100, 600) : n % 5 == 1 ? rng.uniform(0.3, 3) : rng.uniform(3, 40);
    double cx = rng.uniform(-20, W + 20), cy = rng.uniform(-20, H + 20);
    vec4 v[3];
    double common_w = n % 3 == 0 ? rng.uniform(0.5, 4.0) : 0;  // equal w: the affine resolve path
    for (auto& p : v) {
      double w = common_w > 0 ? common_w : rng.uniform(0.5, 4.0);  // perspective
      p = window_to_clip(cx + rng.uniform(-size, size), cy + rng.uniform(-size, size), W, H, rng.uniform(0, 1), w);
    }
    std::vector<vec4> pos(v, v + 3);
    std::vector<std::uint32_t> idx = {0, 1, 2};
    DrawCall draw{pos, idx, true};
    auto count = count_coverage(draw, W, H);
    auto frags = render_fragments(draw, W, H);
    OracleTriangle t = oracle_setup(v, W, H);
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        OracleSample s = oracle_sample(t, px, py);
        const Fragment& f = frags[py * W + px];
        INFO("triangle ", n, " pixel ", px, ",", py);
        REQUIRE(count[py * W + px] == (s.covered ? 1u : 0u));
        REQUIRE((f.triangle == 0) == s.covered);
        if (!s.covered) continue;
        ++covered_total;
        CHECK(f.front_facing == (t.area2 < 0));
        CHECK(std::fabs(f.depth - s.depth) < 1e-5);  // float plane evaluation, steep gradients
        for (int k = 0; k < 3; ++k) CHECK(std::fabs(f.b[k] - s.b[k]) < 2e-6);
      }
  }
  CHECK(covered_total > 100000);
}
