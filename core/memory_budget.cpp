#include "core/memory_budget.h"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>


namespace pbgi::memory {
namespace {

constexpr std::uint64_t kKilo = 1024, kMega = kKilo * 1024, kGiga = kMega * 1024, kTera = kGiga * 1024;

std::atomic<std::uint64_t> g_budget{0};  // 0: not set, default_budget()
std::atomic<std::uint64_t> g_held{0};
std::atomic<bool> g_frame_state{false};

}  // namespace

std::uint64_t physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 4 * kGiga;  // unknown: a small machine's
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::uint64_t default_budget() { return physical_memory() / 2; }

std::uint64_t budget() {
  const std::uint64_t b = g_budget.load();
  return b ? b : default_budget();
}

void set_budget(std::uint64_t bytes) { g_budget.store(bytes); }
std::uint64_t held() { return g_held.load(); }
void set_held(std::uint64_t bytes) { g_held.store(bytes); }

std::uint64_t parse_size(const std::string& option, const std::string& text) {
  auto bad = [&] {
    return InputError(option + " " + (text.empty() ? "''" : text) +
                      ": must be a size like 512M, 4G or 1.5G (K, M, G, T: 2^10 steps) or a number of bytes, at least 1M");
  };
  double number = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, number, std::chars_format::fixed);
  if (ec != std::errc() || text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) throw bad();
  std::uint64_t unit = 1;
  if (ptr != end) {
    switch (std::toupper(static_cast<unsigned char>(*ptr))) {
      case 'K': unit = kKilo; break;
      case 'M': unit = kMega; break;
      case 'G': unit = kGiga; break;
      case 'T': unit = kTera; break;
      default: throw bad();
    }
    if (++ptr != end) throw bad();
  }
  const double bytes = number * static_cast<double>(unit);
  if (!(bytes >= static_cast<double>(kMega) && bytes < 1e19)) throw bad();
  return static_cast<std::uint64_t>(bytes);
}

std::string gigabytes(std::uint64_t bytes) {
  char text[32];
  const double g = static_cast<double>(bytes) / static_cast<double>(kGiga);
  std::snprintf(text, sizeof text, g < 1000 ? "%.3g GB" : "%.0f GB", g);
  return text;
}

void require(std::uint64_t bytes, const std::string& what) {
  const std::uint64_t total = held() + bytes, limit = budget();
  if (total > limit)
    throw OverBudget(what + " needs about " + gigabytes(total) + ", over the memory budget of " + gigabytes(limit) +
                     " (--max-memory)");
}

// Measured peaks (maximum resident set, /usr/bin/time -v, --threads 2): the built-in Cornell box
// at 64x64, 138 MB (the base); MetalRoughSpheresNoTextures.glb (528 291 vertices, 1 040 409
// triangles, double-sided) at 64x64, 534 MB, and at 1920x1080, 674 MB (70 bytes per pixel); four
// instances of a 300 000-vertex flat-shaded primitive (1.2 M vertices, 400 000 triangles), 678
// MB; whence about 400 bytes per vertex and 190 per triangle. The per-pixel GI floor
// (scenes/per_pixel_floor) at 1920x1080, 674 MB over 139 (265 bytes per pixel); the Cornell box
// at --samples 200000, 248 MB (570 bytes per sample); catmark_torus.obj at --subdiv-rate 64
// (135 200 vertices, 262 144 triangles), 280 MB (about 240 bytes per vertex over scene_bytes);
// the four instances as a two-frame sequence, 720 MB, and with --coherence warm, 936 MB (180
// bytes per vertex kept from frame to frame).
constexpr std::uint64_t kBase = 160 * kMega;
constexpr std::uint64_t kPerPixel = 80, kPerPixelGi = 300;
constexpr std::uint64_t kPerVertex = 450, kPerTriangle = 200;
constexpr std::uint64_t kPerSample = 640;
constexpr std::uint64_t kPerTessellatedVertex = 400;
constexpr std::uint64_t kPerKeptVertex = 200;

std::uint64_t frame_bytes(std::uint64_t width, std::uint64_t height, bool per_pixel_gi) {
  return kBase + width * height * (per_pixel_gi ? kPerPixelGi : kPerPixel);
}

std::uint64_t scene_bytes(std::uint64_t vertices, std::uint64_t triangles) {
  return vertices * (kPerVertex + (g_frame_state.load() ? kPerKeptVertex : 0)) + triangles * kPerTriangle;
}

void keep_frame_state(bool keep) { g_frame_state.store(keep); }

std::uint64_t sample_bytes(std::uint64_t samples) { return samples * kPerSample; }

std::uint64_t tessellation_bytes(std::uint64_t vertices, std::uint64_t triangles) {
  return scene_bytes(vertices, triangles) + vertices * kPerTessellatedVertex;
}

std::uint64_t texture_kept_bytes(std::uint64_t width, std::uint64_t height) { return width * height * 4; }

std::uint64_t texture_decode_bytes(std::uint64_t width, std::uint64_t height, bool sixteen_bit) {
  // 8-bit: the filtered rows (up to 4 bytes a texel, and one filter byte a row) and the RGBA
  // result, then the result and its copy; 16-bit: rows and result at 8 bytes a texel each.
  return width * height * (sixteen_bit ? 16 : 8) + height;
}

}  // namespace pbgi::memory
