// render_hash: renders every scene of golden/manifest.txt and prints hashes of its pixels, for
// the determinism matrix (tests/determinism/matrix.sh).
//
//   render_hash SOURCE_DIR THREADS...
// prints one line per scene and thread count:
//   <scene> threads=<n> png=<hash of the 8-bit sRGB pixels> exr=<hash of the float bits>
// The 8-bit pixels are exactly what the PNG stores and decodes to, and the float bits are what
// the EXR stores (tests/core/image_test.cpp checks both round trips), so equal hashes mean equal
// decoded images. It needs no image library, so it cross-builds for other architectures.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "tests/golden_scene.h"

namespace {

// FNV-1a, 64 bits.
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h = 14695981039346656037ull) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: render_hash SOURCE_DIR THREADS...\n");
    return 2;
  }
  try {
    std::vector<pbgi::testing::GoldenScene> scenes = pbgi::testing::read_golden_manifest(argv[1]);
    for (const auto& g : scenes)
      for (int a = 2; a < argc; ++a) {
        unsigned threads = static_cast<unsigned>(std::stoul(argv[a]));
        pbgi::Image image = pbgi::testing::render_golden_scene(g, threads);
        pbgi::Image8 encoded = pbgi::to_srgb8(image);
        // Hash floats as their bit patterns, little-endian, independent of the host's layout.
        std::uint64_t float_hash = 14695981039346656037ull;
        for (const auto& p : image.pixels)
          for (int c = 0; c < 3; ++c) {
            std::uint32_t bits;
            std::memcpy(&bits, &p[c], 4);
            unsigned char le[4] = {static_cast<unsigned char>(bits), static_cast<unsigned char>(bits >> 8),
                                   static_cast<unsigned char>(bits >> 16), static_cast<unsigned char>(bits >> 24)};
            float_hash = fnv1a(le, 4, float_hash);
          }
        std::printf("%s threads=%u png=%016llx exr=%016llx\n", g.name.c_str(), threads,
                    static_cast<unsigned long long>(fnv1a(encoded.rgb.data(), encoded.rgb.size())),
                    static_cast<unsigned long long>(float_hash));
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_hash: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
