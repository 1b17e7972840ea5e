// Public API (docs/library.md): write_image and the image readers.
//
// Image files: sRGB-encoded 8-bit PNG (core/png_codec.h, no image library) and linear float
// EXR (OpenImageIO, in a module loaded on first use: core/float_image_module.h).
//
// Files are written to a temporary name in the destination folder and renamed, so a failed or
// interrupted write never leaves a partial file under the requested name. EXR stores the float
// pixels losslessly (zip), so an EXR holds exactly the bits of the Image it was written from.
#pragma once

#include <string>

#include "core/image.h"

namespace pbgi {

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
// Reads a .exr (linear) or a .png (decoded from sRGB to linear) as linear RGB, to compare
// images; any other extension is an InputError.
Image read_linear_image(const std::string& path);

}  // namespace pbgi
