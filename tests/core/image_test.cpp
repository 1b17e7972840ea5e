#include "core/image_io.h"

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "core/error.h"

using namespace pbgi;

TEST_CASE("Image: sRGB encoding follows IEC 61966-2-1 and clamps") {
  CHECK(encode_srgb8(0.0f) == 0);
  CHECK(encode_srgb8(1.0f) == 255);
  CHECK(encode_srgb8(7.0f) == 255);
  CHECK(encode_srgb8(-1.0f) == 0);
  CHECK(encode_srgb8(std::nanf("")) == 0);
  CHECK(encode_srgb8(0.0031308f * 0.5f) == 5);  // linear segment: 12.92 * 0.0015654 * 255 = 5.16
  for (int i = 1; i < 255; ++i) {
    // Decoding the 8-bit value and encoding it again gives the same value.
    double c = i / 255.0;
    double linear = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    CHECK(encode_srgb8(static_cast<float>(linear)) == i);
  }
}

TEST_CASE("Image: sRGB decoding is the standard's inverse, and from_srgb8 decodes every channel") {
  for (int i = 0; i < 256; ++i) {
    const double c = i / 255.0;
    const double linear = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    CHECK(decode_srgb8(static_cast<std::uint8_t>(i)) == doctest::Approx(linear).epsilon(1e-6));
    CHECK(encode_srgb8(decode_srgb8(static_cast<std::uint8_t>(i))) == i);
  }
  const Image8 im{2, 1, {0, 128, 255, 10, 20, 30}};
  const Image linear = from_srgb8(im);
  REQUIRE(linear.pixels.size() == 2u);
  CHECK(linear.at(0, 0).y == decode_srgb8(128));
  CHECK(linear.at(0, 0).z == 1.0f);
  CHECK(linear.at(1, 0).x == decode_srgb8(10));
  CHECK(linear.at(1, 0).z == decode_srgb8(30));
}

TEST_CASE("Image: the sRGB tables give encode_srgb8's value for every float from 0 to 1") {
  // Every float from 2^-9 to 1.0f (the pow branch starts at 0.0031308, and the tables' exactness
  // rests on encode_srgb8 never decreasing there); every 7th below, down to where both give 0.
  long mismatches = 0;
  for (std::uint32_t bits = 0x3b000000u; bits <= 0x3f800000u; ++bits) {
    const float x = std::bit_cast<float>(bits);
    mismatches += encode_srgb8_table(x) != encode_srgb8(x);
  }
  for (std::uint32_t bits = 0x38f00000u; bits < 0x3b000000u; bits += 7) {
    const float x = std::bit_cast<float>(bits);
    mismatches += encode_srgb8_table(x) != encode_srgb8(x);
  }
  CHECK(mismatches == 0);
  for (float x : {0.0f, 1e-30f, 1e-5f, 1.2e-4f, 1.0f, 1.5f, -0.5f, std::nanf(""), std::numeric_limits<float>::infinity()})
    CHECK(encode_srgb8_table(x) == encode_srgb8(x));
}

TEST_CASE("Image: PNG and EXR round trips, failures name the path and leave no file") {
  std::string dir = PBGI_BINARY_DIR "/image-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Image img(3, 2);
  img.at(0, 0) = vec3(1.0f, 0.5f, 0.25f);
  img.at(2, 1) = vec3(0.001f, 10.0f, 0.0f);
  write_image(dir + "/a.exr", img);
  Image back = read_float_image(dir + "/a.exr");
  CHECK(back.pixels == img.pixels);
  write_image(dir + "/a.png", img);
  CHECK(read_png8(dir + "/a.png").rgb == to_srgb8(img).rgb);
  CHECK_THROWS_WITH_AS(write_image(dir + "/a.bmp", img), doctest::Contains("a.bmp"), InputError);
  CHECK_THROWS_WITH_AS(write_image(dir + "/missing/a.png", img), doctest::Contains("missing/a.png"), InputError);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 2);
}
