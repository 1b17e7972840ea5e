// Texture images: decoding (stb_image), glTF samplers, and deterministic texel lookups.
//
// Conventions:
//  - Storage: 8-bit RGBA as the file stores it, row 0 = the image's first (top) row, 4 bytes per
//    texel, no padding. Images are forced to 4 channels on decode (grey -> rgb, missing alpha = 255);
//    16-bit PNGs are reduced to 8 bits by stb (high byte).
//  - Formats: PNG and JPEG only, the two image types glTF 2.0 core allows. Others (and HDR, whose
//    8-bit conversion would call libm pow) are rejected as undecodable. At most kMaxTextureSize
//    texels per side.
//  - uv: glTF's, origin at the top-left corner of the image, u to the right, v down. Texel (i, j)
//    (column i, row j) has its centre at ((i + 0.5) / w, (j + 0.5) / h), as in OpenGL.
//  - Wrap modes act on integer texel indices, as OpenGL does (GL 4.6 spec 8.14.2): Repeat is
//    i mod w, MirroredRepeat reflects every other period, ClampToEdge clamps to [0, w - 1].
//  - Colour: an Srgb texture's r, g, b are decoded to linear (IEC 61966-2-1) BEFORE filtering,
//    through an exact 256-entry table built with detmath::pow; alpha is always linear (a / 255).
//  - Filtering: no mipmaps. sample_texture uses the sampler's magnification filter everywhere
//    (without screen-space derivatives there is no minification to detect); mipmap minification
//    filters map to their base filter. For surfaces that cover many texels use average_texture or
//    box_filter_texture instead.
//  - Determinism: coordinates are reduced and scaled in double (exact for a float uv and sizes up
//    to 2^14), the bilinear blend is evaluated in float in one fixed order, averages are summed
//    in double in row-major order. A non-finite u or v is treated as 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

inline constexpr int kMaxTextureSize = 16384;  // texels per side

struct TextureImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row-major from the top row
};

// Decodes a PNG or JPEG from memory. Throws InputError "<what>: cannot decode image: <reason>"
// (the reason is stb_image's, or "no data", or a size over kMaxTextureSize), and first, from the
// size its header claims (scenes/image_header.h), memory::OverBudget when decoding it on top of `other_bytes` (the
// textures already kept) would be over the memory budget (core/memory_budget.h).
TextureImage decode_texture(const unsigned char* bytes, std::size_t size, const std::string& what,
                            std::uint64_t other_bytes = 0);

enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };  // glTF 10497, 33071, 33648
enum class Filter { Nearest, Linear };                    // glTF 9728, 9729 (and the mipmap ones)

struct Sampler {
  Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;  // s along u, t along v
  Filter mag = Filter::Linear, min = Filter::Linear;
};

// A Sampler from glTF's integer enums; -1 (undefined) gives the default (repeat, linear: the
// spec's "auto filtering"). Any other unknown value throws InputError "<what>: invalid ...".
Sampler sampler_from_gltf(int mag_filter, int min_filter, int wrap_s, int wrap_t,
                          const std::string& what = "sampler");

enum class ColourSpace { Linear, Srgb };

// sRGB electro-optical transfer function, IEC 61966-2-1: c <= 0.04045 ? c / 12.92
// : ((c + 0.055) / 1.055)^2.4, for the 8-bit code `code`, evaluated in double with detmath::pow
// and rounded once to float. srgb_to_linear(0) == 0, srgb_to_linear(255) == 1.
float srgb_to_linear(std::uint8_t code);

// Texel (x, y) decoded, with no wrapping (x, y must be inside the image).
vec4 fetch_texel(const TextureImage& image, int x, int y, ColourSpace space);

// The texture at uv with the sampler's wrap modes and its magnification filter.
vec4 sample_texture(const TextureImage& image, const Sampler& sampler, vec2 uv, ColourSpace space);
// The same with an explicit filter.
vec4 sample_texture(const TextureImage& image, const Sampler& sampler, vec2 uv, ColourSpace space, Filter filter);

// The mean of all texels (decoded, so linear): what a PBGI sample of a large area would see.
vec4 average_texture(const TextureImage& image, ColourSpace space);

// A box filter over the uv rectangle [uv_lo, uv_hi] (corners in either order): the mean of the
// texels whose centres lie inside it, each texel index wrapped by the sampler, so a rectangle
// spanning several periods counts every texel the right number of times and ClampToEdge repeats
// the edge texels. Texel centres are counted whole (no partial coverage at the rectangle's
// border). A rectangle that contains no texel centre (smaller than a texel) gives sample_texture
// at its centre with Filter::Linear. Non-finite corners give sample_texture at uv (0, 0).
vec4 box_filter_texture(const TextureImage& image, const Sampler& sampler, vec2 uv_lo, vec2 uv_hi,
                        ColourSpace space);

}  // namespace pbgi::scenes
