#include "scenes/texture.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>

#include "core/detmath.h"
#include "core/error.h"
#include "core/memory_budget.h"
#include "scenes/image_header.h"

// stb_image, compiled privately into this file. STB_IMAGE_STATIC makes every stbi_* function
// static: Debian's libtinygltf.so resolves its own stbi_* references against libstb.so, and a
// second exported copy here would interpose on them. Only PNG and JPEG (glTF's image types);
// no HDR or float paths (they call libm pow). stb's SSE2 IDCT and colour conversion are
// bit-identical to its scalar code (stb_image.h says so), so SIMD is left on.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_HDR
#define STBI_NO_LINEAR
#define STBI_NO_STDIO
#define STBI_MAX_DIMENSIONS 16384
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace pbgi::scenes {
namespace {

static_assert(STBI_MAX_DIMENSIONS == kMaxTextureSize);

// The 256 decoded values of an 8-bit channel, for each colour space.
struct DecodeTables {
  std::array<float, 256> linear{};
  std::array<float, 256> srgb{};
};

const DecodeTables& decode_tables() {
  static const DecodeTables tables = [] {
    DecodeTables t;
    for (int i = 0; i < 256; ++i) {
      // IEC 61966-2-1 inverse transfer function, in double, rounded once.
      double c = i / 255.0;
      double l = c <= 0.04045 ? c / 12.92 : detmath::pow((c + 0.055) / 1.055, 2.4);
      t.srgb[i] = static_cast<float>(l);
      t.linear[i] = static_cast<float>(c);
    }
    return t;
  }();
  return tables;
}

int wrap_index(long long i, int n, Wrap wrap) {
  switch (wrap) {
    case Wrap::Repeat: return static_cast<int>(((i % n) + n) % n);
    case Wrap::MirroredRepeat: {
      long long period = 2LL * n;
      long long m = ((i % period) + period) % period;
      return static_cast<int>(m < n ? m : period - 1 - m);
    }
    case Wrap::ClampToEdge: break;
  }
  return static_cast<int>(std::clamp<long long>(i, 0, n - 1));
}

// A coordinate moved into one period of the wrap mode (in double, exact for float input away
// from tiny negatives), so that scaling by the size cannot overflow and every wrapped texel
// index stays what it would be without the reduction. Non-finite -> 0.
double reduce(float c, Wrap wrap) {
  double x = std::isfinite(c) ? static_cast<double>(c) : 0.0;
  switch (wrap) {
    case Wrap::Repeat: return x - std::floor(x);                       // [0, 1]
    case Wrap::MirroredRepeat: return x - 2.0 * std::floor(x * 0.5);   // [0, 2]
    case Wrap::ClampToEdge: break;
  }
  return std::clamp(x, -1.0, 2.0);  // beyond this every index clamps to an edge anyway
}

// The two texel indices a linear filter blends along one axis, and the weight of the second.
struct LinearTaps {
  int i0, i1;
  double f;
};

LinearTaps linear_taps(float c, int n, Wrap wrap) {
  double t = reduce(c, wrap) * n - 0.5;
  double k = std::floor(t);
  long long ki = static_cast<long long>(k);
  return {wrap_index(ki, n, wrap), wrap_index(ki + 1, n, wrap), t - k};
}

int nearest_tap(float c, int n, Wrap wrap) {
  return wrap_index(static_cast<long long>(std::floor(reduce(c, wrap) * n)), n, wrap);
}

vec4 decode(const std::uint8_t* p, ColourSpace space) {
  const DecodeTables& t = decode_tables();
  const std::array<float, 256>& rgb = space == ColourSpace::Srgb ? t.srgb : t.linear;
  return vec4(rgb[p[0]], rgb[p[1]], rgb[p[2]], t.linear[p[3]]);
}

const std::uint8_t* texel_ptr(const TextureImage& image, int x, int y) {
  return image.rgba.data() + (static_cast<std::size_t>(y) * image.width + x) * 4;
}

void check_image(const TextureImage& image) {
  PBGI_ASSERT(image.width > 0 && image.height > 0);
  PBGI_ASSERT(image.rgba.size() == static_cast<std::size_t>(image.width) * image.height * 4);
}

// Box-filter weights along one axis: how often each texel index is hit by the integer indices k
// whose centres (k + 0.5) / n lie in [lo, hi], after wrapping. When no centre lies inside, the
// linear filter's two weights at the interval's midpoint.
std::vector<double> axis_weights(double lo, double hi, int n, Wrap wrap) {
  std::vector<double> w(n, 0.0);
  double k_lo = std::ceil(lo * n - 0.5), k_hi = std::floor(hi * n - 0.5);
  if (k_lo > k_hi) {
    LinearTaps taps = linear_taps(static_cast<float>(0.5 * (lo + hi)), n, wrap);
    w[taps.i0] += 1.0 - taps.f;
    w[taps.i1] += taps.f;
    return w;
  }
  double count = k_hi - k_lo + 1.0;
  if (wrap == Wrap::ClampToEdge) {
    // Indices below 0 and above n - 1 land on the edge texels.
    double first = std::max(k_lo, 0.0), last = std::min(k_hi, n - 1.0);
    w[0] += std::max(0.0, std::min(k_hi, -1.0) - k_lo + 1.0);
    w[n - 1] += std::max(0.0, k_hi - std::max(k_lo, static_cast<double>(n)) + 1.0);
    for (double k = first; k <= last; k += 1.0) w[static_cast<int>(k)] += 1.0;
    return w;
  }
  // Repeat and MirroredRepeat: whole periods hit every texel equally, then the remainder.
  double period = wrap == Wrap::Repeat ? n : 2.0 * n;
  double full = std::floor(count / period);
  double rest = std::clamp(count - full * period, 0.0, period - 1.0);
  double start = std::clamp(k_lo - period * std::floor(k_lo / period), 0.0, period - 1.0);
  double per_texel = wrap == Wrap::Repeat ? full : 2.0 * full;
  for (double& x : w) x = per_texel;
  for (long long r = 0; r < static_cast<long long>(rest); ++r)
    w[wrap_index(static_cast<long long>(start) + r, n, wrap)] += 1.0;
  return w;
}

// True when a JPEG has a Huffman table (DHT segment) of more than 256 codes, which the stb_image
// of Debian 12 (2.27) writes past its tables while building (fixed in stb_image 2.28). Every
// "FF C4" byte pair is read as the DHT segment stb would read there, so no DHT that stb could
// reach is missed; where the segment runs out, the bytes read as 0, as stb reads them.
bool jpeg_has_oversized_huffman_table(const unsigned char* bytes, std::size_t size) {
  // stb takes the data for a JPEG when it starts with SOI, FF D8, after any number of FF fill
  // bytes (JPEG's marker padding).
  std::size_t soi = 0;
  while (soi < size && bytes[soi] == 0xFF) ++soi;
  if (soi == 0 || soi == size || bytes[soi] != 0xD8) return false;
  auto at = [&](std::size_t i) { return i < size ? bytes[i] : 0; };
  for (std::size_t m = soi + 1; m + 1 < size; ++m) {
    if (bytes[m] != 0xFF || bytes[m + 1] != 0xC4) continue;
    std::size_t p = m + 2;
    long left = (at(p) << 8 | at(p + 1)) - 2;
    p += 2;
    while (left > 0 && p < size) {
      const int q = at(p);
      if (q >> 4 > 1 || (q & 15) > 3) break;  // stb refuses this table before building it
      int codes = 0;
      for (int i = 0; i < 16; ++i) codes += at(p + 1 + i);
      if (codes > 256) return true;
      p += 17 + codes;
      left -= 17 + codes;
    }
  }
  return false;
}

// stb's failure reason as one printable line: for an unknown PNG chunk stb copies the chunk's
// four type bytes into it, which may be anything, line breaks too.
std::string printable(const char* reason) {
  std::string s = reason != nullptr ? reason : "unknown error";
  for (char& c : s)
    if (c < 0x20 || c > 0x7E) c = '?';
  return s;
}

}  // namespace

TextureImage decode_texture(const unsigned char* bytes, std::size_t size, const std::string& what,
                            std::uint64_t other_bytes) {
  auto fail = [&](const std::string& reason) { return InputError(what + ": cannot decode image: " + reason); };
  if (bytes == nullptr || size == 0) throw fail("no data");
  if (size > static_cast<std::size_t>(INT_MAX)) throw fail("more than 2 GiB of data");
  int len = static_cast<int>(size);
  // Check the size from the header before allocating anything: the claimed size against the
  // memory budget, then stb's reading of it.
  if (const std::optional<ImageHeader> header = read_image_header(bytes, size))
    memory::require(other_bytes + memory::texture_decode_bytes(header->width, header->height, header->sixteen_bit),
                    what + ": " + std::to_string(header->width) + "x" + std::to_string(header->height) + " texels");
  if (jpeg_has_oversized_huffman_table(bytes, size)) throw fail("corrupt JPEG: a Huffman table has more than 256 codes");
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, len, &w, &h, &channels)) throw fail(printable(stbi_failure_reason()));
  if (w <= 0 || h <= 0 || w > kMaxTextureSize || h > kMaxTextureSize)
    throw fail(std::to_string(w) + "x" + std::to_string(h) + " texels, more than " +
               std::to_string(kMaxTextureSize) + " per side");
  // Decode, forced to RGBA.
  stbi_uc* pixels = stbi_load_from_memory(bytes, len, &w, &h, &channels, 4);
  if (pixels == nullptr) throw fail(printable(stbi_failure_reason()));
  TextureImage image;
  image.width = w;
  image.height = h;
  image.rgba.assign(pixels, pixels + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(pixels);
  return image;
}

Sampler sampler_from_gltf(int mag_filter, int min_filter, int wrap_s, int wrap_t, const std::string& what) {
  auto invalid = [&](const char* field, int value) {
    return InputError(what + ": invalid " + field + " " + std::to_string(value));
  };
  auto filter = [&](const char* field, int value) {
    switch (value) {
      case -1: return Filter::Linear;
      case 9728: return Filter::Nearest;                  // NEAREST
      case 9729: return Filter::Linear;                   // LINEAR
      case 9984: case 9986: return Filter::Nearest;       // NEAREST_MIPMAP_NEAREST / _LINEAR
      case 9985: case 9987: return Filter::Linear;        // LINEAR_MIPMAP_NEAREST / _LINEAR
      default: throw invalid(field, value);
    }
  };
  auto wrap = [&](const char* field, int value) {
    switch (value) {
      case -1: case 10497: return Wrap::Repeat;
      case 33071: return Wrap::ClampToEdge;
      case 33648: return Wrap::MirroredRepeat;
      default: throw invalid(field, value);
    }
  };
  if (mag_filter == 9984 || mag_filter == 9985 || mag_filter == 9986 || mag_filter == 9987)
    throw invalid("magFilter", mag_filter);
  Sampler s;
  s.mag = filter("magFilter", mag_filter);
  s.min = filter("minFilter", min_filter);
  s.wrap_s = wrap("wrapS", wrap_s);
  s.wrap_t = wrap("wrapT", wrap_t);
  return s;
}

float srgb_to_linear(std::uint8_t code) { return decode_tables().srgb[code]; }

vec4 fetch_texel(const TextureImage& image, int x, int y, ColourSpace space) {
  check_image(image);
  PBGI_ASSERT(x >= 0 && x < image.width && y >= 0 && y < image.height);
  return decode(texel_ptr(image, x, y), space);
}

vec4 sample_texture(const TextureImage& image, const Sampler& sampler, vec2 uv, ColourSpace space) {
  return sample_texture(image, sampler, uv, space, sampler.mag);
}

vec4 sample_texture(const TextureImage& image, const Sampler& sampler, vec2 uv, ColourSpace space, Filter filter) {
  check_image(image);
  if (filter == Filter::Nearest) {
    int x = nearest_tap(uv.x, image.width, sampler.wrap_s);
    int y = nearest_tap(uv.y, image.height, sampler.wrap_t);
    return decode(texel_ptr(image, x, y), space);
  }
  // Bilinear: decode the four texels, blend along u, then along v.
  LinearTaps s = linear_taps(uv.x, image.width, sampler.wrap_s);
  LinearTaps t = linear_taps(uv.y, image.height, sampler.wrap_t);
  vec4 t00 = decode(texel_ptr(image, s.i0, t.i0), space);
  vec4 t10 = decode(texel_ptr(image, s.i1, t.i0), space);
  vec4 t01 = decode(texel_ptr(image, s.i0, t.i1), space);
  vec4 t11 = decode(texel_ptr(image, s.i1, t.i1), space);
  float fx = static_cast<float>(s.f), fy = static_cast<float>(t.f);
  vec4 top = t00 * (1.0f - fx) + t10 * fx;
  vec4 bottom = t01 * (1.0f - fx) + t11 * fx;
  return top * (1.0f - fy) + bottom * fy;
}

vec4 average_texture(const TextureImage& image, ColourSpace space) {
  check_image(image);
  dvec3 rgb(0.0);
  double a = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      vec4 c = decode(texel_ptr(image, x, y), space);
      rgb += dvec3(c.r, c.g, c.b);
      a += c.a;
    }
  double n = static_cast<double>(image.width) * image.height;
  return vec4(static_cast<float>(rgb.r / n), static_cast<float>(rgb.g / n), static_cast<float>(rgb.b / n),
              static_cast<float>(a / n));
}

vec4 box_filter_texture(const TextureImage& image, const Sampler& sampler, vec2 uv_lo, vec2 uv_hi,
                        ColourSpace space) {
  check_image(image);
  if (!std::isfinite(uv_lo.x) || !std::isfinite(uv_lo.y) || !std::isfinite(uv_hi.x) || !std::isfinite(uv_hi.y))
    return sample_texture(image, sampler, vec2(0.0f), space, Filter::Linear);
  // Separable weights per axis, then the weighted mean in row-major order.
  std::vector<double> wx = axis_weights(std::min(uv_lo.x, uv_hi.x), std::max(uv_lo.x, uv_hi.x), image.width,
                                        sampler.wrap_s);
  std::vector<double> wy = axis_weights(std::min(uv_lo.y, uv_hi.y), std::max(uv_lo.y, uv_hi.y), image.height,
                                        sampler.wrap_t);
  dvec3 rgb(0.0);
  double a = 0.0, total = 0.0;
  for (int y = 0; y < image.height; ++y) {
    if (wy[y] == 0.0) continue;
    for (int x = 0; x < image.width; ++x) {
      if (wx[x] == 0.0) continue;
      double w = wx[x] * wy[y];
      vec4 c = decode(texel_ptr(image, x, y), space);
      rgb += dvec3(c.r, c.g, c.b) * w;
      a += c.a * w;
      total += w;
    }
  }
  return vec4(static_cast<float>(rgb.r / total), static_cast<float>(rgb.g / total),
              static_cast<float>(rgb.b / total), static_cast<float>(a / total));
}

}  // namespace pbgi::scenes
