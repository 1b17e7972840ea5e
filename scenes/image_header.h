// The size a PNG or JPEG header claims, read from the header alone: what the memory budget
// judges before a texture is decoded (scenes/texture.h). stb_image cannot say it for the images
// that matter here: its stbi_info refuses a PNG over 2^30 bytes of pixels as "too large" without
// reporting the size.
//
// PNG: the IHDR chunk, which the format puts first (width, height, bit depth). JPEG: the first
// start-of-frame marker (SOF0..SOF15 but DHT, JPG and DAC), segments skipped by their lengths.
// Nothing is checked beyond what it takes to read those fields: the decoder judges the rest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace pbgi::scenes {

struct ImageHeader {
  std::uint32_t width = 0, height = 0;
  bool sixteen_bit = false;  // a 16-bit PNG (stb decodes it at 16 bits, then reduces)
};

// nullopt: not a PNG or JPEG, or too short to hold the header.
std::optional<ImageHeader> read_image_header(const unsigned char* bytes, std::size_t size);

}  // namespace pbgi::scenes
