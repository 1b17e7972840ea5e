// Public API (docs/library.md): Image, the renderer's output.
//
// Images in memory: linear float RGB, and its sRGB-encoded 8-bit form. Reading and writing
// files is core/image_io.h (kept apart so the renderer links no file code).
//
// Conventions: row 0 is the top row; pixel (x, y) is pixels[y * width + x]; values are linear
// radiance in the scene's units (1.0 = white at exposure 1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace pbgi {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<vec3> pixels;  // linear RGB

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, vec3(0)) {}
  vec3& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const vec3& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

// 8-bit pixels as stored in a PNG: RGB interleaved, row 0 at the top.
struct Image8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

// sRGB transfer function (IEC 61966-2-1) with the project's deterministic pow, clamped to
// [0, 1], quantised with round-to-nearest.
std::uint8_t encode_srgb8(float linear);
// encode_srgb8 through tables built on first use: the same value for every float, several times
// faster. to_srgb8 encodes with it.
std::uint8_t encode_srgb8_table(float linear);
Image8 to_srgb8(const Image& image);
// The inverse transfer function: an 8-bit sRGB code as linear [0, 1] (detmath's pow), and an
// 8-bit image as linear RGB (to compare a PNG with a linear image).
float decode_srgb8(std::uint8_t code);
Image from_srgb8(const Image8& image);

}  // namespace pbgi
