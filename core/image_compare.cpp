#include "core/image_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace pbgi {
namespace {

double luminance(const vec3& p) { return 0.2126 * p.x + 0.7152 * p.y + 0.0722 * p.z; }

double squared_norm(const vec3& p) {
  const double x = p.x, y = p.y, z = p.z;
  return x * x + y * y + z * z;
}

// |s a - b|^2, in double.
double squared_distance(const vec3& a, const vec3& b, double s = 1.0) {
  const double x = s * a.x - b.x, y = s * a.y - b.y, z = s * a.z - b.z;
  return x * x + y * y + z * z;
}

// num / den, with 0 / 0 = 0 and x / 0 = infinity: a black reference matched by a black image is
// no error, anything else is all error.
double ratio(double num, double den) {
  if (den > 0.0) return num / den;
  return num > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

bool compared(const std::vector<std::uint8_t>& mask, std::size_t i) { return mask.empty() || mask[i] != 0; }

}  // namespace

ImageComparison compare_images(const Image& a, const Image& b, const std::vector<std::uint8_t>& mask, int block,
                               int worst_count) {
  PBGI_ASSERT(a.width == b.width && a.height == b.height);
  PBGI_ASSERT(mask.empty() || mask.size() == b.pixels.size());
  PBGI_ASSERT(block >= 1 && worst_count >= 0);
  ImageComparison c;

  // Sums over the compared pixels, in pixel order.
  double sum_ya = 0, sum_yb = 0, sum_a[3] = {}, sum_b[3] = {};
  double aa = 0, ab = 0, bb = 0, diff = 0;
  for (std::size_t i = 0; i < b.pixels.size(); ++i) {
    if (!compared(mask, i)) continue;
    const vec3& pa = a.pixels[i];
    const vec3& pb = b.pixels[i];
    ++c.pixels;
    sum_ya += luminance(pa);
    sum_yb += luminance(pb);
    for (int k = 0; k < 3; ++k) {
      sum_a[k] += pa[k];
      sum_b[k] += pb[k];
      aa += double(pa[k]) * pa[k];
      ab += double(pa[k]) * pb[k];
    }
    bb += squared_norm(pb);
    diff += squared_distance(pa, pb);
  }
  if (c.pixels == 0) return c;
  const double n = static_cast<double>(c.pixels);
  c.mean_luminance_a = sum_ya / n;
  c.mean_luminance_b = sum_yb / n;
  c.mean_ratio = c.mean_luminance_b > 0 ? c.mean_luminance_a / c.mean_luminance_b : 0.0;
  for (int k = 0; k < 3; ++k) c.channel_mean_ratio[k] = sum_b[k] > 0 ? sum_a[k] / sum_b[k] : 0.0;
  c.norm_b = std::sqrt(bb);
  c.relative_l2 = ratio(std::sqrt(diff), c.norm_b);

  // Exposure match: ||sA - B||^2 = s^2 <A,A> - 2 s <A,B> + <B,B> is least at s = <A,B> / <A,A>.
  // The residual is summed again rather than taken from the expanded form, which cancels badly
  // when A is close to B.
  c.exposure_scale = aa > 0 ? ab / aa : 1.0;
  double matched = 0;
  for (std::size_t i = 0; i < b.pixels.size(); ++i)
    if (compared(mask, i)) matched += squared_distance(a.pixels[i], b.pixels[i], c.exposure_scale);
  c.matched_relative_l2 = ratio(std::sqrt(matched), c.norm_b);
  c.relative_floor = kRelativeFloor * std::sqrt(bb / n);

  // Blocks from the top-left, each with its floored relative error.
  std::vector<RegionError> regions;
  for (int by = 0; by < b.height; by += block)
    for (int bx = 0; bx < b.width; bx += block) {
      RegionError r;
      r.rect = {bx, by, std::min(bx + block, b.width), std::min(by + block, b.height)};
      double d = 0, nb = 0, ya = 0, yb = 0;
      for (int y = r.rect.y0; y < r.rect.y1; ++y)
        for (int x = r.rect.x0; x < r.rect.x1; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * b.width + x;
          if (!compared(mask, i)) continue;
          ++r.pixels;
          d += squared_distance(a.pixels[i], b.pixels[i]);
          nb += squared_norm(b.pixels[i]);
          ya += luminance(a.pixels[i]);
          yb += luminance(b.pixels[i]);
        }
      if (r.pixels == 0) continue;
      const double floor_sq = c.relative_floor * c.relative_floor * static_cast<double>(r.pixels);
      r.relative_error = ratio(std::sqrt(d), std::sqrt(std::max(nb, floor_sq)));
      r.mean_ratio = yb > 0 ? ya / yb : 0.0;
      regions.push_back(r);
    }
  // Worst first; stable, so equal errors keep their row-major order.
  std::stable_sort(regions.begin(), regions.end(),
                   [](const RegionError& l, const RegionError& r) { return l.relative_error > r.relative_error; });
  if (regions.size() > static_cast<std::size_t>(worst_count)) regions.resize(static_cast<std::size_t>(worst_count));
  c.worst = std::move(regions);
  return c;
}

std::vector<float> relative_error_per_pixel(const Image& a, const Image& b, const std::vector<std::uint8_t>& mask,
                                            double floor) {
  PBGI_ASSERT(a.width == b.width && a.height == b.height);
  std::vector<float> error(b.pixels.size(), -1.0f);
  for (std::size_t i = 0; i < b.pixels.size(); ++i) {
    if (!compared(mask, i)) continue;
    const double den = std::max(std::sqrt(squared_norm(b.pixels[i])), floor);
    error[i] = static_cast<float>(ratio(std::sqrt(squared_distance(a.pixels[i], b.pixels[i])), den));
  }
  return error;
}

std::vector<std::uint8_t> emitter_mask(const Image& a, const Image& b, float threshold) {
  PBGI_ASSERT(a.width == b.width && a.height == b.height);
  const int w = b.width, h = b.height;
  auto bright = [&](const vec3& p) { return p.x > threshold || p.y > threshold || p.z > threshold; };
  std::vector<std::uint8_t> mask(b.pixels.size(), 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!bright(a.pixels[i]) && !bright(b.pixels[i])) continue;
      for (int yy = std::max(y - 1, 0); yy <= std::min(y + 1, h - 1); ++yy)
        for (int xx = std::max(x - 1, 0); xx <= std::min(x + 1, w - 1); ++xx)
          mask[static_cast<std::size_t>(yy) * w + xx] = 0;
    }
  return mask;
}

void exclude_rect(std::vector<std::uint8_t>& mask, int width, int height, const PixelRect& rect) {
  if (mask.empty()) mask.assign(static_cast<std::size_t>(width) * height, 1);
  PBGI_ASSERT(mask.size() == static_cast<std::size_t>(width) * height);
  for (int y = std::max(rect.y0, 0); y < std::min(rect.y1, height); ++y)
    for (int x = std::max(rect.x0, 0); x < std::min(rect.x1, width); ++x)
      mask[static_cast<std::size_t>(y) * width + x] = 0;
}

}  // namespace pbgi
