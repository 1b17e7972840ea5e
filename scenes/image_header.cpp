#include "scenes/image_header.h"

#include <cstring>

namespace pbgi::scenes {
namespace {

std::uint32_t big_endian(const unsigned char* p, int bytes) {
  std::uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value = value << 8 | p[i];
  return value;
}

bool is_start_of_frame(unsigned char marker) {
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

}  // namespace

std::optional<ImageHeader> read_image_header(const unsigned char* bytes, std::size_t size) {
  if (bytes == nullptr) return std::nullopt;
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size >= 25 && std::memcmp(bytes, png, 8) == 0 && std::memcmp(bytes + 12, "IHDR", 4) == 0)
    return ImageHeader{big_endian(bytes + 16, 4), big_endian(bytes + 20, 4), bytes[24] == 16};
  if (size < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8) return std::nullopt;
  std::size_t i = 2;
  while (i + 4 <= size) {
    if (bytes[i] != 0xFF) return std::nullopt;
    const unsigned char marker = bytes[i + 1];
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {  // no length
      i += 2;
      continue;
    }
    const std::size_t length = big_endian(bytes + i + 2, 2);
    if (is_start_of_frame(marker)) {
      if (i + 9 > size) return std::nullopt;
      return ImageHeader{big_endian(bytes + i + 7, 2), big_endian(bytes + i + 5, 2), false};
    }
    if (length < 2) return std::nullopt;
    i += 2 + length;
  }
  return std::nullopt;
}

}  // namespace pbgi::scenes
