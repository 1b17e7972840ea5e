// raster/clip.h and the projection rules of raster/project.h: near-plane clipping with
// barycentrics of the original triangle, perspective-correct interpolation against analytic
// values, the guard band, and vertices that cannot be projected.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "raster_test_util.h"

namespace {

using namespace pbgi;
using namespace pbgi::raster;
using namespace pbgi::raster::test;

constexpr int W = 128, H = 128;

// Vulkan-style perspective: focal length 2, near 1, far 10 (z_clip = 0 at z_eye = -1).
vec4 project(double xe, double ye, double ze) {
  const double near = 1, far = 10;
  return vec4(static_cast<float>(2 * xe), static_cast<float>(2 * ye),
              static_cast<float>(far / (near - far) * ze + near * far / (near - far)), static_cast<float>(-ze));
}

// The barycentrics b of the clip-space triangle whose point sum_k b_k v_k projects to the centre
// of pixel (px, py): sum b = 1, sum b_k (x_k - xn w_k) = 0, sum b_k (y_k - yn w_k) = 0 (Cramer).
struct Analytic {
  double b[3];
  double depth;  // z/w of that point
};

Analytic analytic(const vec4 v[3], int px, int py, int width = W, int height = H) {
  double xn = (px + 0.5) / width * 2 - 1, yn = 1 - (py + 0.5) / height * 2;
  double m[3][3];
  for (int k = 0; k < 3; ++k) {
    m[0][k] = 1;
    m[1][k] = v[k].x - xn * v[k].w;
    m[2][k] = v[k].y - yn * v[k].w;
  }
  auto det3 = [](double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  double d = det3(m);
  Analytic r;
  for (int k = 0; k < 3; ++k) {
    double mk[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) mk[i][j] = j == k ? (i == 0 ? 1.0 : 0.0) : m[i][j];
    r.b[k] = det3(mk) / d;
  }
  double z = 0, w = 0;
  for (int k = 0; k < 3; ++k) {
    z += r.b[k] * v[k].z;
    w += r.b[k] * v[k].w;
  }
  r.depth = z / w;
  return r;
}

}  // namespace

TEST_CASE("Rasterizer: near-plane clipping keeps the visible part with original barycentrics") {
  // Vertex 2 lies behind the eye (w < 0); the triangle crosses z_clip = 0.
  const vec4 v[3] = {project(-1.2, -1.0, -2.0), project(1.2, -1.0, -2.0), project(0.0, 1.0, 0.5)};
  REQUIRE(v[2].w < 0);
  std::vector<vec4> pos(v, v + 3);
  std::vector<std::uint32_t> idx = {0, 1, 2};
  for (bool double_sided : {false, true}) {
    auto f = render_fragments(DrawCall{pos, idx, double_sided}, W, H);
    int covered = 0, interior = 0;
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        Analytic a = analytic(v, px, py);
        const Fragment& frag = f[py * W + px];
        bool inside = a.b[0] > 0 && a.b[1] > 0 && a.b[2] > 0;
        double z_clip = a.b[0] * v[0].z + a.b[1] * v[1].z + a.b[2] * v[2].z;
        INFO("pixel ", px, ",", py, " analytic b ", a.b[0], " ", a.b[1], " ", a.b[2], " z ", z_clip);
        if (frag.triangle == kNoTriangle) {
          // Whatever is clearly inside and in front of the near plane must be drawn.
          CHECK_FALSE((a.b[0] > 0.01 && a.b[1] > 0.01 && a.b[2] > 0.01 && z_clip > 0.01));
          continue;
        }
        ++covered;
        CHECK(frag.front_facing);
        CHECK(z_clip > -1e-3);  // only the part in front of the near plane
        CHECK((a.b[0] > -1e-3 && a.b[1] > -1e-3 && a.b[2] > -1e-3));
        interior += inside;
        for (int k = 0; k < 3; ++k) CHECK(std::fabs(frag.b[k] - a.b[k]) < 2e-3);
        CHECK(std::fabs(frag.depth - a.depth) < 1e-3);
      }
    CHECK(covered > 2000);
    CHECK(interior > 1900);
  }
}

TEST_CASE("Rasterizer: perspective-correct barycentrics match the analytic value") {
  // An unclipped triangle with w from 1 to 8: screen-space (affine) barycentrics would be off by
  // far more than the tolerance.
  const vec4 v[3] = {project(-1.5, -1.5, -1.5), project(1.5, -1.5, -1.5), project(0.0, 12.0, -12.0)};
  std::vector<vec4> pos(v, v + 3);
  std::vector<std::uint32_t> idx = {0, 1, 2};
  auto f = render_fragments(DrawCall{pos, idx, true}, W, H);
  double worst = 0, worst_affine_gap = 0;
  OracleTriangle t = oracle_setup(v, W, H);
  for (int py = 0; py < H; ++py)
    for (int px = 0; px < W; ++px) {
      const Fragment& frag = f[py * W + px];
      if (frag.triangle == kNoTriangle) continue;
      Analytic a = analytic(v, px, py);
      OracleSample s = oracle_sample(t, px, py);
      for (int k = 0; k < 3; ++k) {
        worst = std::max(worst, std::fabs(frag.b[k] - a.b[k]));
        // The screen-space (affine) barycentric lambda_k = b_k w_k / sum_j b_j w_j.
        double affine = s.b[k] * v[k].w / (s.b[0] * v[0].w + s.b[1] * v[1].w + s.b[2] * v[2].w);
        worst_affine_gap = std::max(worst_affine_gap, std::fabs(affine - a.b[k]));
      }
      CHECK(std::fabs(frag.depth - a.depth) < 1e-4);
    }
  CHECK(worst < 1e-3);
  CHECK(worst_affine_gap > 0.1);  // the check above can tell perspective from affine
  // The pixel just below-right of the image centre, against the analytic solve.
  Analytic centre = analytic(v, 64, 64);
  const Fragment& c = f[64 * W + 64];
  CHECK(c.triangle == 0u);
  for (int k = 0; k < 3; ++k) CHECK(c.b[k] == doctest::Approx(centre.b[k]).epsilon(1e-3));
}

TEST_CASE("Rasterizer: a quad crossing the near plane stays watertight along its diagonal") {
  // Plane z_e = -2 + 1.5 y_e over x_e, y_e in [-1, 1] x [-1, 2]; visible where z_e <= -1.
  auto corner = [](double x, double y) { return project(x, y, -2 + 1.5 * y); };
  std::vector<vec4> pos = {corner(-1, -1), corner(1, -1), corner(1, 2), corner(-1, 2)};
  std::vector<std::uint32_t> idx = {0, 1, 2, 0, 2, 3};
  auto count = count_coverage(DrawCall{pos, idx, false}, W, H);
  int interior = 0;
  for (int py = 0; py < H; ++py)
    for (int px = 0; px < W; ++px) {
      double xn = (px + 0.5) / W * 2 - 1, yn = 1 - (py + 0.5) / H * 2;
      // Eye ray (xn/2, yn/2, -1) t meets the plane at t = 2 / (1 + 0.75 yn).
      double denom = 1 + 0.75 * yn, t = 2 / denom;
      double xe = xn / 2 * t, ye = yn / 2 * t;
      const double m = 0.02;
      bool inside = denom > 0 && xe > -1 + m && xe < 1 - m && ye > -1 + m && ye < 2.0 / 3.0 - m;
      bool outside = denom <= 0 || xe < -1 - m || xe > 1 + m || ye < -1 - m || ye > 2.0 / 3.0 + m;
      unsigned n = count[py * W + px];
      INFO("pixel ", px, ",", py, " eye ", xe, ",", ye);
      REQUIRE(n <= 1u);
      if (inside) {
        CHECK(n == 1u);
        ++interior;
      }
      if (outside) CHECK(n == 0u);
    }
  CHECK(interior > 3000);
}

TEST_CASE("Rasterizer: triangles beyond the guard band are clipped, not dropped or wrapped") {
  // A triangle with vertices up to 1e30 in NDC whose edges still cross the image: each pixel
  // centre on the correct side of the true edges is covered, with affine barycentrics (w = 1).
  const vec4 huge[3] = {vec4(-1e6f, -1e6f, 0.5f, 1), vec4(1e30f, -1e6f, 0.5f, 1), vec4(-1e6f, 0.3f, 0.5f, 1)};
  std::vector<vec4> pos(huge, huge + 3);
  std::vector<std::uint32_t> idx = {0, 1, 2};
  auto f = render_fragments(DrawCall{pos, idx, true}, W, H);
  int covered = 0;
  for (int py = 0; py < H; ++py)
    for (int px = 0; px < W; ++px) {
      double yn = 1 - (py + 0.5) / H * 2;
      const Fragment& frag = f[py * W + px];
      INFO("pixel ", px, ",", py);
      // The edge from vertex 1 to 2 is (to double precision) the line y = 0.3 inside the image.
      if (yn < 0.3 - 0.01) CHECK(frag.triangle == 0u);
      if (yn > 0.3 + 0.01) CHECK(frag.triangle == kNoTriangle);
      if (frag.triangle != 0) continue;
      ++covered;
      Analytic a = analytic(huge, px, py);
      for (int k = 0; k < 3; ++k) CHECK(std::fabs(frag.b[k] - a.b[k]) < 1e-5);
      CHECK(frag.depth == doctest::Approx(0.5));
    }
  CHECK(covered > W * H / 2);

  // Entirely outside one guard-band plane, or entirely behind the eye: nothing.
  std::vector<vec4> away = {vec4(1e6f, 0, 0.5f, 1), vec4(2e6f, 1, 0.5f, 1), vec4(1e6f, 1e6f, 0.5f, 1),
                            project(-1, -1, 2), project(1, -1, 2), project(0, 1, 3)};
  std::vector<std::uint32_t> two = {0, 1, 2, 3, 4, 5};
  auto count = count_coverage(DrawCall{away, two, true}, W, H);
  for (unsigned n : count) REQUIRE(n == 0u);
}

TEST_CASE("Rasterizer: NaN and infinite vertices never crash or produce coverage") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<vec4> pos = {window_to_clip(10, 100, W, H), window_to_clip(100, 100, W, H), window_to_clip(50, 10, W, H)};
  std::vector<std::uint32_t> idx;
  for (vec4 bad : {vec4(nan, 0, 0.5f, 1), vec4(0, 0, 0.5f, nan), vec4(inf, 0, 0.5f, 1), vec4(0, -inf, 0.5f, 1),
                   vec4(nan, nan, nan, nan), vec4(0, 0, 0, 0), vec4(0, 0, 1, 0)}) {
    // The bad vertex in each position, triangles otherwise covering the centre.
    std::uint32_t b = static_cast<std::uint32_t>(pos.size());
    pos.push_back(bad);
    for (std::uint32_t t : {b, 1u, 2u, 0u, b, 2u, 0u, 1u, b}) idx.push_back(t);
  }
  for (bool double_sided : {false, true}) {
    auto count = count_coverage(DrawCall{pos, idx, double_sided}, W, H);
    // Only triangles with a (0,0,0,0) or (0,0,1,0) vertex may cover anything (their projections
    // degenerate to a point or a clipped sliver); the non-finite ones never do.
    std::vector<std::uint32_t> finite_idx(idx.begin() + 4 * 9, idx.end());
    auto allowed = count_coverage(DrawCall{pos, finite_idx, double_sided}, W, H);
    for (std::size_t i = 0; i < count.size(); ++i) REQUIRE(count[i] == allowed[i]);
    // A valid triangle in the same draw still renders.
    std::vector<std::uint32_t> with_valid = idx;
    for (std::uint32_t t : {0u, 1u, 2u}) with_valid.push_back(t);
    auto f = render_fragments(DrawCall{pos, with_valid, double_sided}, W, H);
    CHECK(f[60 * W + 50].triangle == with_valid.size() / 3 - 1);
  }
}
