// Deterministic cos, sin, sincos and their float forms for the whole process, OpenSubdiv first
// (scenes/subdivision/osd_trigonometry.h says why and how they get there).
#include "scenes/subdivision/osd_trigonometry.h"

#include <atomic>
#include <cmath>

#include "core/detmath.h"

namespace pbgi::scenes::subdivision {
namespace {

std::atomic<std::uint64_t> calls{0};

// Up to pi/4 detmath's functions reduce nothing (their quadrant is 0) and are used as they are.
// Beyond, the reduction here is exact for every finite double; detmath's Cody-Waite one is
// documented for |x| < 1e5 only, and these functions serve any caller in the process.
constexpr double kPiOver4 = 0.78539816339744830962;

// 2/pi in binary: word k is bits 64k + 1 .. 64k + 64 after the binary point (enough for the
// largest double's exponent plus the 192-bit window below).
constexpr std::uint64_t kTwoOverPi[] = {
    0xa2f9836e4e441529, 0xfc2757d1f534ddc0, 0xdb6295993c439041, 0xfe5163abdebbc561, 0xb7246e3a424dd2e0,
    0x06492eea09d1921c, 0xfe1deb1cb129a73e, 0xe88235f52ebb4484, 0xe99c7026b45f7e41, 0x3991d639835339f4,
    0x9c845f8bbdf9283b, 0x1ff897ffde05980f, 0xef2f118b5a0a6d1f, 0x6d367ecf27cb09b7, 0x4f463f669e5fea2d,
    0x7527bac7ebe5f17b, 0x3d0739f78a5292ea, 0x6bfb5fb11f8d5d08, 0x56033046fc7b6bab, 0xf0cfbc209af4361d};
constexpr int kTableBits = 64 * static_cast<int>(sizeof kTwoOverPi / sizeof kTwoOverPi[0]);

// Bits p .. p + 63 of 2/pi (bit 1 is the first after the binary point; bits < 1 are 0).
std::uint64_t two_over_pi_bits(int p) {
  if (p < 1) return p <= -63 ? 0 : two_over_pi_bits(1) >> (1 - p);
  auto word = [](int k) { return k < kTableBits / 64 ? kTwoOverPi[k] : 0; };
  const int k = (p - 1) / 64, offset = (p - 1) % 64;
  return offset == 0 ? word(k) : (word(k) << offset) | (word(k + 1) >> (64 - offset));
}

using u128 = unsigned __int128;

// Payne-Hanek: |x| = q pi/2 + r, |r| <= pi/4, for finite |x| > pi/4, exactly in integer
// arithmetic. |x| = M 2^s with M a 53-bit integer; (|x| 2/pi) mod 4 needs only the bits of 2/pi
// from s - 1 on (the earlier ones add multiples of 4), a 192-bit window: 2 integer bits, 190
// fraction bits, of which the product keeps 126 (error below 2^-125, far below r's own ulp:
// doubles come no closer to a multiple of pi/2 than about 2^-61).
double reduce(double x, int& quadrant) {
  int e = 0;
  const double m = std::frexp(std::fabs(x), &e);
  const auto M = static_cast<std::uint64_t>(std::ldexp(m, 53));
  const int s = e - 53;
  const std::uint64_t w0 = two_over_pi_bits(s - 1), w1 = two_over_pi_bits(s + 63), w2 = two_over_pi_bits(s + 127);
  // M * (w0:w1:w2) = hi 2^128 + mid 2^64 + (low word, dropped); the binary point is at bit 190.
  const u128 p2 = u128(M) * w2, p1 = u128(M) * w1, p0 = u128(M) * w0;
  const u128 mid = u128(static_cast<std::uint64_t>(p1)) + (p2 >> 64);
  const u128 hi = p0 + (p1 >> 64) + (mid >> 64);
  quadrant = static_cast<int>((hi >> 62) & 3);
  // The fraction, 126 bits; above one half, round to the next quadrant and go negative.
  u128 fraction = ((hi & ((u128(1) << 62) - 1)) << 64) | static_cast<std::uint64_t>(mid);
  bool negative = false;
  if (fraction >> 125) {
    quadrant = (quadrant + 1) & 3;
    fraction = (u128(1) << 126) - fraction;
    negative = true;
  }
  if (fraction == 0) return 0.0;
  // Its top 64 significant bits, rounded once to double, times pi/2.
  int shift = 0;
  while (!(fraction >> 127)) {
    fraction <<= 1;
    ++shift;
  }
  const double f = std::ldexp(static_cast<double>(static_cast<std::uint64_t>(fraction >> 64)), -62 - shift);
  const double r = f * 1.57079632679489661923;
  return negative ? -r : r;
}

bool is_finite(double x) { return x == x && std::fabs(x) != HUGE_VAL; }

// sin and cos of finite |x| > pi/4: reduced, then detmath's series on [-pi/4, pi/4] (where its
// own reduction does nothing), rotated by the quadrant.
void sincos_reduced(double x, double& s, double& c) {
  int q = 0;
  const double r = reduce(x, q);
  const double sr = detmath::sin(r), cr = detmath::cos(r);
  const double sin_abs[] = {sr, cr, -sr, -cr}, cos_abs[] = {cr, -sr, -cr, sr};
  s = x < 0 ? -sin_abs[q] : sin_abs[q];
  c = cos_abs[q];
}

double deterministic_sin(double x) {
  calls.fetch_add(1, std::memory_order_relaxed);
  if (!is_finite(x) || std::fabs(x) <= kPiOver4) return detmath::sin(x);  // NaN for NaN and +-inf
  double s, c;
  sincos_reduced(x, s, c);
  return s;
}

double deterministic_cos(double x) {
  calls.fetch_add(1, std::memory_order_relaxed);
  if (!is_finite(x) || std::fabs(x) <= kPiOver4) return detmath::cos(x);
  double s, c;
  sincos_reduced(x, s, c);
  return c;
}

}  // namespace

std::uint64_t interposed_trigonometry_calls() { return calls.load(std::memory_order_relaxed); }

}  // namespace pbgi::scenes::subdivision

// The interposed definitions: C linkage, the names and signatures of glibc's.
using pbgi::scenes::subdivision::deterministic_cos;
using pbgi::scenes::subdivision::deterministic_sin;

extern "C" {
double cos(double x) noexcept { return deterministic_cos(x); }
double sin(double x) noexcept { return deterministic_sin(x); }
float cosf(float x) noexcept { return static_cast<float>(deterministic_cos(x)); }
void sincos(double x, double* s, double* c) noexcept {
  *s = deterministic_sin(x);
  *c = deterministic_cos(x);
}
void sincosf(float x, float* s, float* c) noexcept {
  *s = static_cast<float>(deterministic_sin(x));
  *c = static_cast<float>(deterministic_cos(x));
}
}
