// 8-bit RGB PNG in memory: stb_image_write with zlib's deflate (run-length mode), and stb_image
// to decode.
//
// The program's common path (a PNG per render) goes through here and links no image library:
// process start-up stays a few milliseconds (bench/startup_bench.sh). Every row uses PNG's "Up"
// filter: stb's per-row filter search costs more than the deflate itself, and on renders Up
// compresses about as well (a 1280x720 CesiumMan frame: 73.8 KB, OpenImageIO's libpng 71.6 KB).
// The bytes are a pure function of the pixels and the zlib version; decoded pixels are exactly
// the image's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"

namespace pbgi {

// The PNG file's bytes for `image` (8-bit RGB, non-interlaced).
std::vector<std::uint8_t> encode_png8(const Image8& image);

// Decodes an 8-bit PNG (grey, palette or alpha become RGB; alpha is dropped). Throws InputError
// naming `name` for a corrupt file or a 16-bit one.
Image8 decode_png8(const std::vector<std::uint8_t>& bytes, const std::string& name);

}  // namespace pbgi
