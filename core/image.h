// Images: linear float RGB in memory, written as sRGB-encoded 8-bit PNG or linear float EXR.
//
// Conventions: row 0 is the top row; pixel (x, y) is data[y * width + x]; values are linear
// radiance in the scene's units (1.0 = white at exposure 1). Files are written to a temporary
// name in the destination folder and renamed, so a failed or interrupted write never leaves a
// partial file under the requested name.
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
Image8 to_srgb8(const Image& image);

enum class ImageFormat { Png, Exr };
// Picks the format from the file extension (.png or .exr, any case); throws InputError otherwise.
ImageFormat image_format_for(const std::string& path);

// Writes atomically (temporary file + rename). Throws InputError naming the path on failure.
void write_image(const std::string& path, const Image& image);
void write_png8(const std::string& path, const Image8& image);

// Reads a PNG as decoded 8-bit RGB (for golden comparisons). Throws InputError on failure.
Image8 read_png8(const std::string& path);
// Reads an EXR or any float image as linear RGB. Throws InputError on failure.
Image read_float_image(const std::string& path);

}  // namespace pbgi
