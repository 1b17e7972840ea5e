// core/image_compare.h on synthetic images whose figures are known in closed form.
#include "core/image_compare.h"

#include <doctest/doctest.h>

#include <cmath>

namespace {

using pbgi::Image;
using pbgi::vec3;

// A smooth, lit, non-constant image: every pixel differs, none is black.
Image gradient(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.at(x, y) = vec3(0.1f + 0.01f * x, 0.2f + 0.005f * y, 0.05f + 0.002f * (x + y));
  return im;
}

Image constant(int w, int h, vec3 c) {
  Image im(w, h);
  for (auto& p : im.pixels) p = c;
  return im;
}

}  // namespace

TEST_CASE("Image comparison: identical images have no error and a mean ratio of 1") {
  const Image b = gradient(40, 24);
  const pbgi::ImageComparison c = pbgi::compare_images(b, b, {});
  REQUIRE(c.norm_b > 0.0);  // the reference is lit
  CHECK(c.pixels == 40u * 24u);
  CHECK(c.mean_ratio == 1.0);
  for (double r : c.channel_mean_ratio) CHECK(r == 1.0);
  CHECK(c.relative_l2 == 0.0);
  CHECK(c.exposure_scale == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(c.matched_relative_l2 == doctest::Approx(0.0));
  REQUIRE(!c.worst.empty());
  CHECK(c.worst[0].relative_error == 0.0);
}

TEST_CASE("Image comparison: twice as bright is a mean ratio of 2, relative L2 1, exposure-matched 0 at s = 1/2") {
  const Image b = gradient(40, 24);
  Image a = b;
  for (auto& p : a.pixels) p *= 2.0f;  // exact in binary floating point
  const pbgi::ImageComparison c = pbgi::compare_images(a, b, {});
  CHECK(c.mean_ratio == doctest::Approx(2.0).epsilon(1e-12));
  for (double r : c.channel_mean_ratio) CHECK(r == doctest::Approx(2.0).epsilon(1e-12));
  CHECK(c.relative_l2 == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(c.exposure_scale == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(c.matched_relative_l2 < 1e-7);
  // Every block is off by the same factor: relative error 1 in each.
  REQUIRE(c.worst.size() == 5u);
  for (const auto& r : c.worst) CHECK(r.relative_error == doctest::Approx(1.0).epsilon(1e-9));
}

TEST_CASE("Image comparison: one pixel off by 0.3 in red gives the closed-form L2 and is the worst block") {
  const Image b = constant(32, 32, vec3(0.5f));
  Image a = b;
  a.at(20, 5).x += 0.3f;  // in block x 16-32, y 0-16
  const double d = double(a.at(20, 5).x) - 0.5;
  const pbgi::ImageComparison c = pbgi::compare_images(a, b, {}, 16, 4);
  // ||B||^2 = 32 * 32 pixels * 3 channels * 0.25.
  CHECK(c.relative_l2 == doctest::Approx(d / std::sqrt(768.0)).epsilon(1e-12));
  const double mean_a = 0.5 + 0.2126 * d / 1024.0;
  CHECK(c.mean_ratio == doctest::Approx(mean_a / 0.5).epsilon(1e-12));
  CHECK(c.channel_mean_ratio[0] == doctest::Approx((0.5 * 1024 + d) / 512.0).epsilon(1e-12));
  CHECK(c.channel_mean_ratio[1] == 1.0);
  REQUIRE(c.worst.size() == 4u);
  CHECK(c.worst[0].rect.x0 == 16);
  CHECK(c.worst[0].rect.y0 == 0);
  CHECK(c.worst[0].rect.x1 == 32);
  CHECK(c.worst[0].rect.y1 == 16);
  CHECK(c.worst[0].pixels == 256u);
  // The block's ||B||^2 = 256 * 3 * 0.25.
  CHECK(c.worst[0].relative_error == doctest::Approx(d / std::sqrt(192.0)).epsilon(1e-12));
  for (std::size_t k = 1; k < 4; ++k) CHECK(c.worst[k].relative_error == 0.0);
  // The blocks without error keep their row-major order.
  CHECK(c.worst[1].rect.x0 == 0);
  CHECK(c.worst[1].rect.y0 == 0);
  CHECK(c.worst[2].rect.y0 == 16);
}

TEST_CASE("Image comparison: a masked-out difference does not count, and the worst block moves to the next one") {
  const Image b = gradient(48, 16);
  Image a = b;
  a.at(3, 3) = vec3(5.0f);    // block 0-16: left out below
  a.at(40, 8).y += 0.25f;     // block 32-48: counted
  std::vector<std::uint8_t> mask;
  pbgi::exclude_rect(mask, 48, 16, {0, 0, 8, 8});
  const pbgi::ImageComparison c = pbgi::compare_images(a, b, mask, 16, 3);
  CHECK(c.pixels == 48u * 16u - 64u);
  REQUIRE(c.relative_l2 > 0.0);
  REQUIRE(c.worst.size() == 3u);
  CHECK(c.worst[0].rect.x0 == 32);
  CHECK(c.worst[1].relative_error == 0.0);
  // With the bright pixel put back to B's value, the same mask gives the same figures: the
  // masked pixel did not count.
  Image a2 = a;
  a2.at(3, 3) = b.at(3, 3);
  const pbgi::ImageComparison c2 = pbgi::compare_images(a2, b, mask, 16, 3);
  CHECK(c2.relative_l2 == c.relative_l2);
  CHECK(c2.mean_ratio == c.mean_ratio);
  CHECK(c2.worst[0].relative_error == c.worst[0].relative_error);
  // Without the mask the bright pixel dominates.
  CHECK(pbgi::compare_images(a, b, {}, 16, 3).relative_l2 > 10 * c.relative_l2);
}

TEST_CASE("Image comparison: a dark block's noise is measured against the floor, not its own near-zero level") {
  Image b = constant(32, 16, vec3(1.0f));
  for (int y = 0; y < 16; ++y)
    for (int x = 16; x < 32; ++x) b.at(x, y) = vec3(0.0f);  // the right block is black
  Image a = b;
  a.at(20, 4) = vec3(0.001f);  // tiny noise in the black block
  const pbgi::ImageComparison c = pbgi::compare_images(a, b, {}, 16, 2);
  // rms |B| = sqrt(3 * 256 / 512); the floor is 1 % of it.
  CHECK(c.relative_floor == doctest::Approx(0.01 * std::sqrt(1.5)).epsilon(1e-12));
  REQUIRE(c.worst.size() == 2u);
  CHECK(c.worst[0].rect.x0 == 16);
  CHECK(std::isfinite(c.worst[0].relative_error));
  const double noise = std::sqrt(3.0) * double(0.001f);
  CHECK(c.worst[0].relative_error == doctest::Approx(noise / (c.relative_floor * 16.0)).epsilon(1e-9));
}

TEST_CASE("Image comparison: a black reference gives 0 for a black image and infinity otherwise") {
  const Image b = constant(8, 8, vec3(0.0f));
  const pbgi::ImageComparison same = pbgi::compare_images(b, b, {});
  CHECK(same.norm_b == 0.0);
  CHECK(same.relative_l2 == 0.0);
  Image a = b;
  a.at(1, 1) = vec3(0.5f);
  const pbgi::ImageComparison lit = pbgi::compare_images(a, b, {});
  CHECK(std::isinf(lit.relative_l2));
  CHECK(lit.mean_ratio == 0.0);
}

TEST_CASE("Image comparison: relative error per pixel, floored, and -1 where masked") {
  Image b = constant(4, 1, vec3(1.0f));
  b.at(3, 0) = vec3(0.0f);
  Image a = b;
  a.at(0, 0) = vec3(1.5f);
  a.at(3, 0) = vec3(0.1f, 0.0f, 0.0f);
  std::vector<std::uint8_t> mask(4, 1);
  mask[1] = 0;
  const std::vector<float> e = pbgi::relative_error_per_pixel(a, b, mask, 0.05);
  CHECK(e[0] == doctest::Approx(0.5));
  CHECK(e[1] == -1.0f);
  CHECK(e[2] == 0.0f);
  CHECK(e[3] == doctest::Approx(0.1 / 0.05));  // against the floor
}

TEST_CASE("Image comparison: the emitter mask covers a bright pixel and its 8 neighbours, in either image") {
  Image b = constant(6, 5, vec3(0.5f));
  Image a = b;
  b.at(2, 2) = vec3(0.5f, 17.0f, 0.5f);
  a.at(5, 0) = vec3(3.0f, 0.0f, 0.0f);  // a corner: the neighbourhood is clipped
  const std::vector<std::uint8_t> m = pbgi::emitter_mask(a, b, 1.0f);
  int masked = 0;
  for (auto v : m) masked += v == 0;
  CHECK(masked == 9 + 4);
  CHECK(m[2 * 6 + 2] == 0);
  CHECK(m[1 * 6 + 1] == 0);
  CHECK(m[3 * 6 + 3] == 0);
  CHECK(m[0 * 6 + 4] == 0);
  CHECK(m[4 * 6 + 0] == 1);
  CHECK(m[0] == 1);
}

TEST_CASE("Image comparison: exclude_rect clips to the image") {
  std::vector<std::uint8_t> mask;
  pbgi::exclude_rect(mask, 4, 3, {2, 1, 100, 100});
  REQUIRE(mask.size() == 12u);
  int cleared = 0;
  for (auto v : mask) cleared += v == 0;
  CHECK(cleared == 4);
  CHECK(mask[1 * 4 + 1] == 1);
  CHECK(mask[2 * 4 + 3] == 0);
}
