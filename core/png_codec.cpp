#include "core/png_codec.h"

#include <zlib.h>

#include <cstdlib>
#include <cstring>

#include "core/error.h"

namespace {

// stb_image_write's deflate replaced by zlib's run-length mode (STBIW_ZLIB_COMPRESS): on
// Up-filtered renders it compresses within 1 % of zlib's default mode in half the time, and
// several times faster than stb's own deflate. The buffer is freed by stb with free().
unsigned char* zlib_compress(unsigned char* data, int length, int* out_length, int /*quality*/) {
  z_stream stream{};
  if (deflateInit2(&stream, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK) return nullptr;
  const uLong size = deflateBound(&stream, static_cast<uLong>(length));
  auto* out = static_cast<unsigned char*>(std::malloc(size));
  stream.next_in = data;
  stream.avail_in = static_cast<uInt>(length);
  stream.next_out = out;
  stream.avail_out = static_cast<uInt>(size);
  const bool done = out != nullptr && deflate(&stream, Z_FINISH) == Z_STREAM_END;
  *out_length = static_cast<int>(stream.total_out);
  deflateEnd(&stream);
  if (done) return out;
  std::free(out);
  return nullptr;
}

}  // namespace

// Both stb parts compiled privately (STATIC): Debian's libstb.so, which libtinygltf.so loads,
// exports the same names.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#define STBIW_ZLIB_COMPRESS zlib_compress
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_NO_HDR
#define STBI_NO_LINEAR
#define STBI_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <stb_image.h>
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace pbgi {
namespace {

constexpr int kUpFilter = 2;
// Set before main, never changed: the encoder reads it from any thread.
[[maybe_unused]] const int kFilterSet = (stbi_write_force_png_filter = kUpFilter);

}  // namespace

std::vector<std::uint8_t> encode_png8(const Image8& image) {
  int length = 0;
  unsigned char* png = stbi_write_png_to_mem(image.rgb.data(), image.width * 3, image.width, image.height, 3, &length);
  if (png == nullptr) throw std::bad_alloc();
  std::vector<std::uint8_t> bytes(png, png + length);
  std::free(png);
  return bytes;
}

Image8 decode_png8(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  const auto* data = bytes.data();
  const int length = static_cast<int>(bytes.size());
  if (stbi_is_16_bit_from_memory(data, length)) throw InputError(name + ": cannot read image: a 16-bit PNG (8-bit only)");
  int width = 0, height = 0, channels = 0;
  unsigned char* pixels = stbi_load_from_memory(data, length, &width, &height, &channels, 3);
  if (pixels == nullptr) throw InputError(name + ": cannot decode image: " + stbi_failure_reason());
  Image8 out{width, height, std::vector<std::uint8_t>(pixels, pixels + static_cast<std::size_t>(width) * height * 3)};
  stbi_image_free(pixels);
  return out;
}

}  // namespace pbgi
