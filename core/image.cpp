#include "core/image.h"

#include <algorithm>

#include "core/detmath.h"

namespace pbgi {

std::uint8_t encode_srgb8(float linear) {
  // NaN fails both comparisons and maps to 0, like negative values.
  float c = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f;
  float encoded = c <= 0.0031308f ? 12.92f * c : 1.055f * detmath::powf(c, 1.0f / 2.4f) - 0.055f;
  int q = static_cast<int>(encoded * 255.0f + 0.5f);
  return static_cast<std::uint8_t>(std::clamp(q, 0, 255));
}

Image8 to_srgb8(const Image& image) {
  Image8 out{image.width, image.height, std::vector<std::uint8_t>(image.pixels.size() * 3)};
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) out.rgb[i * 3 + c] = encode_srgb8(image.pixels[i][c]);
  return out;
}

}  // namespace pbgi
