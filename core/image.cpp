#include "core/image.h"

#include <algorithm>
#include <array>
#include <bit>

#include "core/detmath.h"

namespace pbgi {
namespace {

// encode_srgb8 as tables, exact because it is non-decreasing in its input (the pow branch is
// checked float by float in tests/core/image_test.cpp; the linear one is a product by a positive
// constant). first[k] is the smallest float that encodes to k or more; bucket[] holds the code of
// the smallest float of each run of 2^16 float bit patterns (about 1/128 of a binade), from which
// a lookup steps up over at most two thresholds.
constexpr std::uint32_t kZeroBelow = 0x39000000u;  // 2^-13: 12.92 * 255 * 2^-13 < 0.5 encodes to 0
constexpr std::uint32_t kOne = 0x3f800000u;        // 1.0f
constexpr std::size_t kBuckets = ((kOne - kZeroBelow) >> 16) + 1;

struct SrgbTables {
  std::array<float, 257> first{};  // first[256]: above every input, ends the step loop
  std::array<std::uint8_t, kBuckets> bucket{};

  SrgbTables() {
    for (int k = 1; k <= 255; ++k) {
      std::uint32_t lo = 0, hi = kOne;  // encode(lo) < k <= encode(hi)
      while (hi - lo > 1) {
        const std::uint32_t mid = lo + (hi - lo) / 2;
        (encode_srgb8(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
      }
      first[k] = std::bit_cast<float>(hi);
    }
    first[256] = 2.0f;
    for (std::size_t i = 0; i < kBuckets; ++i)
      bucket[i] = encode_srgb8(std::bit_cast<float>(kZeroBelow + (static_cast<std::uint32_t>(i) << 16)));
  }
};

const SrgbTables& srgb_tables() {
  static const SrgbTables tables;
  return tables;
}

}  // namespace

std::uint8_t encode_srgb8(float linear) {
  // NaN fails both comparisons and maps to 0, like negative values.
  float c = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f;
  float encoded = c <= 0.0031308f ? 12.92f * c : 1.055f * detmath::powf(c, 1.0f / 2.4f) - 0.055f;
  int q = static_cast<int>(encoded * 255.0f + 0.5f);
  return static_cast<std::uint8_t>(std::clamp(q, 0, 255));
}

std::uint8_t encode_srgb8_table(float linear) {
  const float c = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f;
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(c);
  if (bits < kZeroBelow) return 0;
  const SrgbTables& t = srgb_tables();
  int q = t.bucket[(bits - kZeroBelow) >> 16];
  while (c >= t.first[q + 1]) ++q;
  return static_cast<std::uint8_t>(q);
}

Image8 to_srgb8(const Image& image) {
  Image8 out{image.width, image.height, std::vector<std::uint8_t>(image.pixels.size() * 3)};
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) out.rgb[i * 3 + c] = encode_srgb8_table(image.pixels[i][c]);
  return out;
}

float decode_srgb8(std::uint8_t code) {
  const double c = code / 255.0;
  return static_cast<float>(c <= 0.04045 ? c / 12.92 : detmath::pow((c + 0.055) / 1.055, 2.4));
}

Image from_srgb8(const Image8& image) {
  std::array<float, 256> table;
  for (int k = 0; k < 256; ++k) table[k] = decode_srgb8(static_cast<std::uint8_t>(k));
  Image out(image.width, image.height);
  for (std::size_t i = 0; i < out.pixels.size(); ++i)
    out.pixels[i] = vec3(table[image.rgb[3 * i]], table[image.rgb[3 * i + 1]], table[image.rgb[3 * i + 2]]);
  return out;
}

}  // namespace pbgi
