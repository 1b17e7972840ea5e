// Texture decoding and sampling (scenes/texture.h) and KHR_texture_transform
// (scenes/texture_transform.h): real PNG and JPEG files, broken bytes, texel-exact sampling with
// every wrap mode, the sRGB table against its formula, and the extension's own example.
#include "scenes/texture.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "core/error.h"
#include "core/memory_budget.h"
#include "scenes/image_header.h"
#include "scenes/texture_transform.h"

// stb_image_write, private to this test, to craft images whose texels are known. Debian's
// libstb-dev installs it as <stb/stb_image_write.h>.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

using namespace pbgi;
using namespace pbgi::scenes;

namespace {

const std::string kAssets = PBGI_ASSETS_DIR;

std::vector<unsigned char> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE_MESSAGE(in.good(), "cannot open " << path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void append(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  auto* bytes = static_cast<unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

std::vector<unsigned char> encode_png(int w, int h, int channels, const std::vector<unsigned char>& pixels) {
  std::vector<unsigned char> out;
  REQUIRE(stbi_write_png_to_func(append, &out, w, h, channels, pixels.data(), w * channels) != 0);
  return out;
}

std::string decode_error(const unsigned char* bytes, std::size_t size) {
  try {
    decode_texture(bytes, size, "images[3]");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TextureImage image_of(int w, int h, const std::vector<std::uint8_t>& rgba) {
  TextureImage image;
  image.width = w;
  image.height = h;
  image.rgba = rgba;
  return image;
}

// A w x 1 image whose texel i has red = values[i] (green 0, blue 255 - red, alpha 255).
TextureImage row_image(const std::vector<std::uint8_t>& values) {
  std::vector<std::uint8_t> rgba;
  for (std::uint8_t v : values) rgba.insert(rgba.end(), {v, 0, static_cast<std::uint8_t>(255 - v), 255});
  return image_of(static_cast<int>(values.size()), 1, rgba);
}

bool same(const vec4& a, const vec4& b) { return a == b; }

bool finite(const vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// The JPEG frame header's size, read independently of stb: walk the marker segments from SOI
// to the first SOF0..SOF2 (skipping APPn segments, which may hold a thumbnail).
bool jpeg_size(const std::vector<unsigned char>& b, int& w, int& h) {
  std::size_t i = 2;
  while (i + 9 < b.size() && b[i] == 0xFF) {
    unsigned char marker = b[i + 1];
    if (marker == 0xC0 || marker == 0xC1 || marker == 0xC2) {
      h = b[i + 5] << 8 | b[i + 6];
      w = b[i + 7] << 8 | b[i + 8];
      return true;
    }
    i += 2 + (b[i + 2] << 8 | b[i + 3]);
  }
  return false;
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

}  // namespace

TEST_CASE("Texture decoding: a real PNG decodes at the size its header states, as RGBA") {
  std::vector<unsigned char> bytes = read_file(kAssets + "/khronos/BoxTextured/glTF/CesiumLogoFlat.png");
  REQUIRE(bytes.size() > 24);
  // IHDR: width and height, big-endian, at bytes 16 and 20.
  int w = bytes[16] << 24 | bytes[17] << 16 | bytes[18] << 8 | bytes[19];
  int h = bytes[20] << 24 | bytes[21] << 16 | bytes[22] << 8 | bytes[23];
  TextureImage image = decode_texture(bytes.data(), bytes.size(), "CesiumLogoFlat.png");
  CHECK(image.width == w);
  CHECK(image.height == h);
  CHECK(image.rgba.size() == static_cast<std::size_t>(w) * h * 4);
  // The logo is not one flat colour.
  vec4 mean = average_texture(image, ColourSpace::Srgb);
  bool differs = false;
  for (int i = 0; i < w * h && !differs; i += 97) differs = fetch_texel(image, i % w, i / w, ColourSpace::Srgb) != mean;
  CHECK(differs);
}

TEST_CASE("Texture decoding: the JPEG embedded in CesiumMan's GLB decodes at its frame size") {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, kAssets + "/khronos/CesiumMan/glTF-Binary/CesiumMan.glb"));
  REQUIRE(!model.images.empty());
  const tinygltf::Image& gltf_image = model.images[0];
  CHECK(gltf_image.mimeType == "image/jpeg");
  REQUIRE(gltf_image.bufferView >= 0);
  const tinygltf::BufferView& view = model.bufferViews[gltf_image.bufferView];
  const std::vector<unsigned char>& buffer = model.buffers[view.buffer].data;
  std::vector<unsigned char> jpeg(buffer.begin() + view.byteOffset, buffer.begin() + view.byteOffset + view.byteLength);
  REQUIRE(jpeg.size() > 4);
  CHECK(jpeg[0] == 0xFF);
  CHECK(jpeg[1] == 0xD8);
  int w = 0, h = 0;
  REQUIRE(jpeg_size(jpeg, w, h));
  TextureImage image = decode_texture(jpeg.data(), jpeg.size(), "images[0]");
  CHECK(image.width == w);
  CHECK(image.height == h);
  bool opaque = true;  // JPEG has no alpha
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) opaque = opaque && image.rgba[i] == 255;
  CHECK(opaque);
}

TEST_CASE("Texture decoding: a crafted PNG round-trips exactly, grey and RGB become RGBA") {
  std::vector<unsigned char> rgba = {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0,
                                     10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
  std::vector<unsigned char> png = encode_png(3, 2, 4, rgba);
  TextureImage image = decode_texture(png.data(), png.size(), "crafted.png");
  CHECK(image.width == 3);
  CHECK(image.height == 2);
  CHECK(image.rgba == std::vector<std::uint8_t>(rgba.begin(), rgba.end()));

  std::vector<unsigned char> grey = encode_png(2, 1, 1, {7, 200});
  TextureImage g = decode_texture(grey.data(), grey.size(), "grey.png");
  CHECK(g.rgba == std::vector<std::uint8_t>{7, 7, 7, 255, 200, 200, 200, 255});
  std::vector<unsigned char> rgb = encode_png(1, 1, 3, {1, 2, 3});
  CHECK(decode_texture(rgb.data(), rgb.size(), "rgb.png").rgba == std::vector<std::uint8_t>{1, 2, 3, 255});
}

TEST_CASE("Texture decoding: broken input gives one InputError naming the image and stb's reason") {
  std::vector<unsigned char> png = read_file(kAssets + "/khronos/BoxTextured/glTF/CesiumLogoFlat.png");
  const std::string prefix = "images[3]: cannot decode image: ";

  SUBCASE("zero-length input") {
    CHECK(decode_error(png.data(), 0) == prefix + "no data");
    CHECK(decode_error(nullptr, 0) == prefix + "no data");
  }
  SUBCASE("bytes that are no image") {
    std::vector<unsigned char> junk(200);
    for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<unsigned char>(i * 37 + 11);
    std::string message = decode_error(junk.data(), junk.size());
    CAPTURE(message);
    REQUIRE(message.rfind(prefix, 0) == 0);
    CHECK(message.size() > prefix.size());  // stb's reason follows
  }
  SUBCASE("a truncated PNG") {
    std::string message = decode_error(png.data(), png.size() / 2);
    CAPTURE(message);
    REQUIRE(message.rfind(prefix, 0) == 0);
    CHECK(message.size() > prefix.size());
  }
  SUBCASE("a PNG whose pixel data is corrupted") {
    std::vector<unsigned char> broken = encode_png(8, 8, 4, std::vector<unsigned char>(256, 77));
    // Overwrite the IDAT payload (zlib stream) after the 8-byte signature and 25-byte IHDR.
    for (std::size_t i = 33 + 8; i < broken.size() - 12; ++i) broken[i] = 0xFF;
    std::string message = decode_error(broken.data(), broken.size());
    CAPTURE(message);
    REQUIRE(message.rfind(prefix, 0) == 0);
    CHECK(message.size() > prefix.size());
  }
  SUBCASE("a header claiming more than 16384 texels per side") {
    std::vector<unsigned char> big = encode_png(1, 1, 4, {1, 2, 3, 4});
    big[16] = 0; big[17] = 0; big[18] = 0x4E; big[19] = 0x20;  // width 20000 (stb skips CRCs)
    std::string message = decode_error(big.data(), big.size());
    CAPTURE(message);
    CHECK(message.rfind(prefix, 0) == 0);
  }
}

TEST_CASE("Texture decoding: the size a header claims is judged by the memory budget before decoding") {
  // A 1 x 1 PNG whose IHDR claims 60000 x 60000 (stb skips CRCs): 27 GB to decode.
  std::vector<unsigned char> huge = encode_png(1, 1, 4, {1, 2, 3, 4});
  for (int i : {16, 20}) huge[i] = 0, huge[i + 1] = 0, huge[i + 2] = 0xEA, huge[i + 3] = 0x60;
  memory::set_budget(8ull << 30);
  try {
    decode_texture(huge.data(), huge.size(), "images[2]");
    FAIL("decoded");
  } catch (const memory::OverBudget& e) {
    CHECK(std::string(e.what()) == "images[2]: 60000x60000 texels needs about 26.8 GB, over the memory budget of 8 GB (--max-memory)");
  }
  // The textures already kept count: a 64 x 64 image fits alone, not on top of 8 GB of others.
  std::vector<unsigned char> small = encode_png(64, 64, 4, std::vector<unsigned char>(64 * 64 * 4, 9));
  CHECK(decode_texture(small.data(), small.size(), "images[0]").width == 64);
  CHECK_THROWS_AS(decode_texture(small.data(), small.size(), "images[1]", 8ull << 30), memory::OverBudget);
  memory::set_budget(0);
}

TEST_CASE("Image header: PNG and JPEG sizes from the header alone, nothing for other bytes") {
  std::vector<unsigned char> png = encode_png(3, 2, 4, std::vector<unsigned char>(24, 0));
  std::optional<ImageHeader> header = read_image_header(png.data(), png.size());
  REQUIRE(header);
  CHECK(header->width == 3);
  CHECK(header->height == 2);
  CHECK_FALSE(header->sixteen_bit);
  png[24] = 16;  // the bit depth
  CHECK(read_image_header(png.data(), png.size())->sixteen_bit);
  std::vector<unsigned char> jpeg;
  REQUIRE(stbi_write_jpg_to_func(append, &jpeg, 5, 7, 3, std::vector<unsigned char>(5 * 7 * 3, 100).data(), 90) != 0);
  header = read_image_header(jpeg.data(), jpeg.size());
  REQUIRE(header);
  CHECK(header->width == 5);
  CHECK(header->height == 7);
  CHECK_FALSE(read_image_header(jpeg.data(), 40));  // cut before the frame header
  CHECK_FALSE(read_image_header(png.data(), 20));
  const unsigned char junk[32] = {1, 2, 3};
  CHECK_FALSE(read_image_header(junk, sizeof junk));
  CHECK_FALSE(read_image_header(nullptr, 0));
}

TEST_CASE("Texture sampler: glTF's enums map to wrap modes and base filters, unknown values are errors") {
  Sampler d = sampler_from_gltf(-1, -1, -1, -1);
  CHECK(d.wrap_s == Wrap::Repeat);
  CHECK(d.wrap_t == Wrap::Repeat);
  CHECK(d.mag == Filter::Linear);
  CHECK(d.min == Filter::Linear);
  Sampler s = sampler_from_gltf(9728, 9986, 33071, 33648);
  CHECK(s.mag == Filter::Nearest);
  CHECK(s.min == Filter::Nearest);
  CHECK(s.wrap_s == Wrap::ClampToEdge);
  CHECK(s.wrap_t == Wrap::MirroredRepeat);
  CHECK(sampler_from_gltf(9729, 9987, 10497, 10497).min == Filter::Linear);
  CHECK(sampler_from_gltf(9729, 9985, 10497, 10497).min == Filter::Linear);
  CHECK(sampler_from_gltf(9729, 9984, 10497, 10497).min == Filter::Nearest);
  CHECK_THROWS_AS(sampler_from_gltf(9987, -1, -1, -1, "samplers[0]"), InputError);  // mipmap mag filter
  CHECK_THROWS_WITH(sampler_from_gltf(-1, -1, 1234, -1, "samplers[0]"), "samplers[0]: invalid wrapS 1234");
}

TEST_CASE("Texture sampling: texel centres return exact texels and half-way points their mean") {
  std::vector<std::uint8_t> rgba;
  for (int i = 0; i < 8; ++i)
    rgba.insert(rgba.end(), {static_cast<std::uint8_t>(30 * i), static_cast<std::uint8_t>(255 - 20 * i),
                             static_cast<std::uint8_t>(i * i), static_cast<std::uint8_t>(100 + i)});
  TextureImage image = image_of(4, 2, rgba);
  Sampler linear;
  for (ColourSpace space : {ColourSpace::Linear, ColourSpace::Srgb})
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 4; ++x) {
        vec2 centre((x + 0.5f) / 4.0f, (y + 0.5f) / 2.0f);
        CAPTURE(x);
        CAPTURE(y);
        CHECK(same(sample_texture(image, linear, centre, space), fetch_texel(image, x, y, space)));
      }
  // Between texels (1, 0) and (2, 0): u = 0.5 is their shared edge.
  vec4 a = fetch_texel(image, 1, 0, ColourSpace::Linear), b = fetch_texel(image, 2, 0, ColourSpace::Linear);
  CHECK(same(sample_texture(image, linear, vec2(0.5f, 0.25f), ColourSpace::Linear), a * 0.5f + b * 0.5f));
  // Four texels' mean at a shared corner.
  vec4 c = fetch_texel(image, 1, 1, ColourSpace::Linear), d = fetch_texel(image, 2, 1, ColourSpace::Linear);
  vec4 corner = sample_texture(image, linear, vec2(0.5f, 0.5f), ColourSpace::Linear);
  vec4 expected = (a * 0.5f + b * 0.5f) * 0.5f + (c * 0.5f + d * 0.5f) * 0.5f;
  CHECK(same(corner, expected));
}

TEST_CASE("Texture sampling: each wrap mode at u = -0.25, 1.25 and 2.75") {
  // Two texels: the centres of the wrapped coordinates, so both filters give whole texels.
  TextureImage image = row_image({10, 240});
  vec4 t0 = fetch_texel(image, 0, 0, ColourSpace::Linear), t1 = fetch_texel(image, 1, 0, ColourSpace::Linear);
  struct Case {
    Wrap wrap;
    vec4 at_minus_quarter, at_one_and_quarter, at_two_and_three_quarters;
  };
  for (const Case& c : {Case{Wrap::Repeat, t1, t0, t1}, Case{Wrap::ClampToEdge, t0, t1, t1},
                        Case{Wrap::MirroredRepeat, t0, t1, t1}})
    for (Filter filter : {Filter::Nearest, Filter::Linear}) {
      Sampler s;
      s.wrap_s = c.wrap;
      CAPTURE(static_cast<int>(c.wrap));
      CAPTURE(static_cast<int>(filter));
      CHECK(same(sample_texture(image, s, vec2(-0.25f, 0.5f), ColourSpace::Linear, filter), c.at_minus_quarter));
      CHECK(same(sample_texture(image, s, vec2(1.25f, 0.5f), ColourSpace::Linear, filter), c.at_one_and_quarter));
      CHECK(same(sample_texture(image, s, vec2(2.75f, 0.5f), ColourSpace::Linear, filter),
                 c.at_two_and_three_quarters));
    }
  // Four texels, linear: u = -0.25 lies half-way between the centres of texel indices -2 and -1.
  TextureImage four = row_image({0, 80, 160, 240});
  auto texel = [&](int i) { return fetch_texel(four, i, 0, ColourSpace::Linear); };
  Sampler s;
  s.wrap_s = Wrap::Repeat;  // indices 2, 3
  CHECK(same(sample_texture(four, s, vec2(-0.25f, 0.5f), ColourSpace::Linear), texel(2) * 0.5f + texel(3) * 0.5f));
  s.wrap_s = Wrap::MirroredRepeat;  // -2 -> 1, -1 -> 0
  CHECK(same(sample_texture(four, s, vec2(-0.25f, 0.5f), ColourSpace::Linear), texel(1) * 0.5f + texel(0) * 0.5f));
  s.wrap_s = Wrap::ClampToEdge;  // both 0
  CHECK(same(sample_texture(four, s, vec2(-0.25f, 0.5f), ColourSpace::Linear), texel(0)));
  // The far side of mirrored repeat: u = 1.25 -> indices 4, 5 -> 3, 2.
  s.wrap_s = Wrap::MirroredRepeat;
  CHECK(same(sample_texture(four, s, vec2(1.25f, 0.5f), ColourSpace::Linear), texel(3) * 0.5f + texel(2) * 0.5f));
}

TEST_CASE("Texture sampling: nearest picks the containing texel, linear blends by distance") {
  TextureImage image = row_image({0, 200});
  Sampler s;
  s.wrap_s = Wrap::ClampToEdge;
  vec4 t0 = fetch_texel(image, 0, 0, ColourSpace::Linear), t1 = fetch_texel(image, 1, 0, ColourSpace::Linear);
  s.mag = Filter::Nearest;
  CHECK(same(sample_texture(image, s, vec2(0.3f, 0.5f), ColourSpace::Linear), t0));
  CHECK(same(sample_texture(image, s, vec2(0.7f, 0.5f), ColourSpace::Linear), t1));
  s.mag = Filter::Linear;
  vec4 blended = sample_texture(image, s, vec2(0.375f, 0.5f), ColourSpace::Linear);  // 1/4 of the way
  CHECK(same(blended, t0 * 0.75f + t1 * 0.25f));
  CHECK(blended.r == doctest::Approx(200.0 / 255.0 * 0.25));
}

TEST_CASE("Texture colour: the sRGB table is the IEC 61966-2-1 formula, decoded before filtering") {
  auto formula = [](int i) {
    double c = i / 255.0;
    return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  };
  CHECK(srgb_to_linear(0) == 0.0f);
  CHECK(srgb_to_linear(255) == 1.0f);
  CHECK(srgb_to_linear(128) == formula(128));
  CHECK(srgb_to_linear(10) == formula(10));  // linear segment
  for (int i = 0; i < 256; ++i) {
    CAPTURE(i);
    float expected = formula(i);
    float got = srgb_to_linear(static_cast<std::uint8_t>(i));
    // Within one float ulp of the correctly rounded value (detmath::pow is within a few double ulps).
    CHECK(std::fabs(got - expected) <= std::fabs(std::nextafter(expected, 2.0f) - expected));
    if (i > 0) CHECK(got > srgb_to_linear(static_cast<std::uint8_t>(i - 1)));
  }
  // Alpha is linear; rgb of an sRGB texture decoded.
  TextureImage grey = image_of(1, 1, {128, 128, 128, 128});
  vec4 v = sample_texture(grey, Sampler{}, vec2(0.5f), ColourSpace::Srgb);
  CHECK(v == vec4(formula(128), formula(128), formula(128), 128.0f / 255.0f));
  CHECK(sample_texture(grey, Sampler{}, vec2(0.5f), ColourSpace::Linear).r == 128.0f / 255.0f);
  // Black and white averaged after decoding: 0.5, not the 0.216 of decoding code 128.
  TextureImage bw = image_of(2, 1, {0, 0, 0, 255, 255, 255, 255, 255});
  Sampler clamp;
  clamp.wrap_s = Wrap::ClampToEdge;
  CHECK(sample_texture(bw, clamp, vec2(0.5f, 0.5f), ColourSpace::Srgb).r == 0.5f);
}

TEST_CASE("Texture sampling: non-finite and huge uvs give defined, finite texels") {
  TextureImage image = row_image({0, 80, 160, 240});
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (Wrap wrap : {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat})
    for (Filter filter : {Filter::Nearest, Filter::Linear}) {
      Sampler s;
      s.wrap_s = s.wrap_t = wrap;
      vec4 at_zero = sample_texture(image, s, vec2(0.0f), ColourSpace::Srgb, filter);
      CHECK(same(sample_texture(image, s, vec2(nan, 0.0f), ColourSpace::Srgb, filter), at_zero));
      CHECK(same(sample_texture(image, s, vec2(0.0f, nan), ColourSpace::Srgb, filter), at_zero));
      CHECK(same(sample_texture(image, s, vec2(inf, -inf), ColourSpace::Srgb, filter), at_zero));
      for (float u : {1e30f, -1e30f, 3.0e38f, 16777217.0f, -1e-30f})
        CHECK(finite(sample_texture(image, s, vec2(u, u), ColourSpace::Srgb, filter)));
    }
  // Large integers keep repeating exactly: u = 2^20 + 0.125 is u = 0.125, texel 0's centre.
  Sampler repeat;
  CHECK(same(sample_texture(image, repeat, vec2(1048576.125f, 0.5f), ColourSpace::Linear),
             fetch_texel(image, 0, 0, ColourSpace::Linear)));
  CHECK(finite(box_filter_texture(image, repeat, vec2(nan), vec2(1.0f), ColourSpace::Linear)));
  CHECK(finite(box_filter_texture(image, repeat, vec2(-1e30f), vec2(1e30f), ColourSpace::Linear)));
}

TEST_CASE("Texture orientation: uv (0, 0) is the top-left texel of the image as stored in the file") {
  // A 2x2 PNG: top row red, green; bottom row blue, white (rows in file order, top first).
  std::vector<unsigned char> pixels = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  std::vector<unsigned char> png = encode_png(2, 2, 4, pixels);
  TextureImage image = decode_texture(png.data(), png.size(), "corners.png");
  Sampler s;
  s.mag = Filter::Nearest;
  CHECK(sample_texture(image, s, vec2(0.01f, 0.01f), ColourSpace::Linear) == vec4(1, 0, 0, 1));  // top-left
  CHECK(sample_texture(image, s, vec2(0.99f, 0.01f), ColourSpace::Linear) == vec4(0, 1, 0, 1));  // top-right
  CHECK(sample_texture(image, s, vec2(0.01f, 0.99f), ColourSpace::Linear) == vec4(0, 0, 1, 1));  // bottom-left
  CHECK(sample_texture(image, s, vec2(0.99f, 0.99f), ColourSpace::Linear) == vec4(1, 1, 1, 1));
}

TEST_CASE("Texture averaging: the mean of all texels, and box filters over uv footprints") {
  TextureImage image = image_of(2, 2, {0, 0, 0, 255, 255, 0, 0, 255, 0, 255, 0, 0, 0, 0, 255, 255});
  vec4 mean = average_texture(image, ColourSpace::Linear);
  CHECK(mean == vec4(0.25f, 0.25f, 0.25f, 0.75f));
  // sRGB: decoded first (0 and 1 decode exactly, so the mean is the same here).
  CHECK(average_texture(image, ColourSpace::Srgb) == mean);
  TextureImage grey = image_of(2, 1, {0, 0, 0, 255, 128, 128, 128, 255});
  CHECK(average_texture(grey, ColourSpace::Srgb).r == static_cast<float>(srgb_to_linear(128) / 2.0));

  Sampler repeat;
  CHECK(box_filter_texture(image, repeat, vec2(0.0f), vec2(1.0f), ColourSpace::Linear) == mean);
  CHECK(box_filter_texture(image, repeat, vec2(-3.0f), vec2(5.0f), ColourSpace::Linear) == mean);  // 8 periods
  CHECK(box_filter_texture(image, repeat, vec2(1.0f), vec2(0.0f), ColourSpace::Linear) == mean);   // swapped
  // The left column: texels (0, 0) and (0, 1).
  vec4 left = box_filter_texture(image, repeat, vec2(0.0f, 0.0f), vec2(0.5f, 1.0f), ColourSpace::Linear);
  CHECK(left == vec4(0.0f, 0.5f, 0.0f, 0.5f));
  // Clamp: [-1, 1] along u hits texel indices -2, -1, 0, 1 -> texel 0 three times, texel 1 once.
  TextureImage row = row_image({0, 255});
  Sampler clamp;
  clamp.wrap_s = Wrap::ClampToEdge;
  CHECK(box_filter_texture(row, clamp, vec2(-1.0f, 0.0f), vec2(1.0f, 1.0f), ColourSpace::Linear).r == 0.25f);
  // Smaller than a texel: the bilinear value at the footprint's centre.
  vec4 tiny = box_filter_texture(row, clamp, vec2(0.49f, 0.4f), vec2(0.51f, 0.6f), ColourSpace::Linear);
  CHECK(tiny.r == doctest::Approx(0.5));
}

TEST_CASE("Texture transform: identity, offset, scale, and the extension's rotation example") {
  TextureTransform identity;
  CHECK(identity.is_identity());
  CHECK(identity.apply(vec2(0.3f, -2.5f)) == vec2(0.3f, -2.5f));
  CHECK(identity.uv_set(1) == 1);

  TextureTransform offset;
  offset.offset = vec2(0.5f, -0.25f);
  CHECK(offset.apply(vec2(0.25f, 0.5f)) == vec2(0.75f, 0.25f));

  TextureTransform scale;
  scale.scale = vec2(2.0f, -1.0f);
  scale.offset = vec2(0.0f, 1.0f);  // the extension's "bottom-left origin" example, with u doubled
  CHECK(scale.apply(vec2(0.25f, 0.25f)) == vec2(0.5f, 0.75f));

  // The extension's example: offset [0, 1], rotation pi/2, scale 0.5 selects the lower-left
  // quadrant of the image, rotated: uv (0, 0) -> (0, 1), (1, 0) -> (0, 0.5), (0, 1) -> (0.5, 1).
  TextureTransform example;
  example.offset = vec2(0.0f, 1.0f);
  example.rotation = 1.57079632679f;
  example.scale = vec2(0.5f);
  example.tex_coord = 1;
  CHECK(example.uv_set(0) == 1);
  auto near = [](vec2 a, vec2 b) { return std::fabs(a.x - b.x) < 1e-6f && std::fabs(a.y - b.y) < 1e-6f; };
  CHECK(near(example.apply(vec2(0.0f, 0.0f)), vec2(0.0f, 1.0f)));
  CHECK(near(example.apply(vec2(1.0f, 0.0f)), vec2(0.0f, 0.5f)));
  CHECK(near(example.apply(vec2(0.0f, 1.0f)), vec2(0.5f, 1.0f)));
  CHECK(near(example.apply(vec2(1.0f, 1.0f)), vec2(0.5f, 0.5f)));
  // The 3x3 matrix, column-major: rotation part [[cos, sin], [-sin, cos]] as rows.
  TextureTransform quarter;
  quarter.rotation = 1.57079632679f;
  mat3 m = quarter.matrix();
  CHECK(std::fabs(m[0][0]) < 1e-6f);
  CHECK(m[1][0] == 1.0f);   // u' = +v
  CHECK(m[0][1] == -1.0f);  // v' = -u
  CHECK(std::fabs(m[1][1]) < 1e-6f);
  CHECK(m[2] == vec3(0.0f, 0.0f, 1.0f));
  // apply() is the matrix product, bit for bit.
  TextureTransform all;
  all.offset = vec2(0.1f, 0.7f);
  all.rotation = 0.392699f;
  all.scale = vec2(1.5f, 0.75f);
  for (vec2 uv : {vec2(0.0f), vec2(0.3f, 0.9f), vec2(-4.2f, 17.0f)}) {
    vec3 r = all.matrix() * vec3(uv, 1.0f);
    CHECK(all.apply(uv) == vec2(r.x, r.y));
  }
}
