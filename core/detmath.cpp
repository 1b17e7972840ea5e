// Deterministic elementary functions: range reduction by exact or Cody-Waite steps, then a
// truncated series evaluated by Horner's rule. Only + - * /, sqrt, floor, frexp and
// multiplications by exact powers of two (scale_by_power_of_two, std::ldexp's bits) are used;
// all of them are exact or correctly rounded by IEEE 754 on every platform.
#include "core/detmath.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace pbgi::detmath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// ln 2 split so that k * kLn2Hi is exact for |k| < 2^11 (Cody & Waite 1980).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;
// pi/2 in three parts (fdlibm's pio2_1, pio2_2, pio2_2t): the first two have 33 significant bits,
// so k * part is exact for |k| < 2^20, and the three sum to pi/2 within 1e-31. (The middle part
// is not pio2_1t, the tail of the first part alone: with it the sum would be pi/2 + 2e-21.)
constexpr double kPio2Hi = 1.57079632673412561417e+00;
constexpr double kPio2Mid = 6.07710050630396597660e-11;
constexpr double kPio2Lo = 2.02226624879595063154e-21;
constexpr double kPio2 = 1.57079632679489661923;
constexpr double kPio4 = 0.78539816339744830962;

bool is_nan(double x) { return x != x; }

// 2^n for n in [-1022, 1023], from its bits
double power_of_two(long n) {
  const std::uint64_t bits = static_cast<std::uint64_t>(n + 1023) << 52;
  double out;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}

// Nearest integer, ties away from zero; exact for |x| < 2^52.
double round_nearest(double x) { return x < 0 ? -std::floor(-x + 0.5) : std::floor(x + 0.5); }

// exp(r) for |r| <= ln2/2: Taylor series to degree 14 (remainder below 2^-60).
double exp_reduced(double r) {
  double p = 1.0 / 87178291200.0;  // 1/14!
  constexpr double inv_factorial[] = {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0,
                                      1.0 / 3628800.0,    1.0 / 362880.0,    1.0 / 40320.0,
                                      1.0 / 5040.0,       1.0 / 720.0,       1.0 / 120.0,
                                      1.0 / 24.0,         1.0 / 6.0,         1.0 / 2.0,
                                      1.0,                1.0};
  for (double c : inv_factorial) p = p * r + c;
  return p;
}

// log(m) for m in [sqrt(1/2), sqrt(2)): 2 atanh(z), z = (m-1)/(m+1), |z| <= 0.1716.
double log_reduced(double m) {
  double z = (m - 1.0) / (m + 1.0);
  double z2 = z * z;
  double p = 1.0 / 25.0;
  for (int n = 23; n >= 1; n -= 2) p = p * z2 + 1.0 / n;
  return 2.0 * z * p;
}

// sin(r), cos(r) for |r| <= pi/4: Taylor series to degree 19 / 18.
double sin_reduced(double r) {
  double r2 = r * r;
  double p = -1.0 / 121645100408832000.0;  // -1/19!
  constexpr double c[] = {1.0 / 355687428096000.0, -1.0 / 1307674368000.0, 1.0 / 6227020800.0,
                          -1.0 / 39916800.0,       1.0 / 362880.0,         -1.0 / 5040.0,
                          1.0 / 120.0,             -1.0 / 6.0,             1.0};
  for (double k : c) p = p * r2 + k;
  return r * p;
}
double cos_reduced(double r) {
  double r2 = r * r;
  double p = -1.0 / 6402373705728000.0;  // -1/18!
  constexpr double c[] = {1.0 / 20922789888000.0, -1.0 / 87178291200.0, 1.0 / 479001600.0,
                          -1.0 / 3628800.0,       1.0 / 40320.0,        -1.0 / 720.0,
                          1.0 / 24.0,             -1.0 / 2.0,           1.0};
  for (double k : c) p = p * r2 + k;
  return p;
}

// Reduces x to r in [-pi/4, pi/4] and the quadrant k mod 4.
double reduce_quadrant(double x, int& quadrant) {
  double k = round_nearest(x * (2.0 / 3.14159265358979323846));
  double r = ((x - k * kPio2Hi) - k * kPio2Mid) - k * kPio2Lo;
  long long ki = static_cast<long long>(k);
  quadrant = static_cast<int>(((ki % 4) + 4) % 4);
  return r;
}

// atan(t) for |t| <= tan(pi/16) ~ 0.199: odd series to degree 29.
double atan_series(double t) {
  double t2 = t * t;
  double p = -1.0 / 31.0;
  for (int n = 29; n >= 1; n -= 2) p = p * t2 + ((n / 2) % 2 == 0 ? 1.0 : -1.0) / n;
  return t * p;
}

}  // namespace

// One multiplication by an exact power of two, or two where 2^n itself is not a normal double
// (the first of them exact), so that every case rounds once, as std::ldexp does. (In place of the
// call to std::ldexp: the subsurface gather, 12 exponentials a pair, 14-16 % faster.)
double scale_by_power_of_two(double m, long n) {
  if (n > 1023) return (m * power_of_two(1023)) * power_of_two(n - 1023);
  if (n < -1022) return (m * power_of_two(n + 600)) * power_of_two(-600);
  return m * power_of_two(n);
}

double exp(double x) {
  if (is_nan(x)) return x;
  if (x > 709.782712893384) return kInf;
  if (x < -745.2) return 0.0;
  double k = round_nearest(x * kInvLn2);
  double r = (x - k * kLn2Hi) - k * kLn2Lo;
  return scale_by_power_of_two(exp_reduced(r), static_cast<long>(k));
}

double exp2(double x) {
  if (is_nan(x)) return x;
  if (x >= 1024.0) return kInf;
  if (x < -1075.0) return 0.0;
  // 2^x = 2^k * e^(f ln2) with k integer and |f| <= 1/2; f is exact (x - k is exact here).
  double k = round_nearest(x);
  double f = x - k;
  return scale_by_power_of_two(exp_reduced(f * kLn2Hi + f * kLn2Lo), static_cast<long>(k));
}

double log(double x) {
  if (is_nan(x) || x < 0) return kNaN;
  if (x == 0) return -kInf;
  if (x == kInf) return kInf;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m * 2^e, m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  return e * kLn2Hi + (e * kLn2Lo + log_reduced(m));
}

double log2(double x) {
  if (is_nan(x) || x < 0) return kNaN;
  if (x == 0) return -kInf;
  if (x == kInf) return kInf;
  int e = 0;
  double m = std::frexp(x, &e);
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  return e + log_reduced(m) * kInvLn2;
}

double pow(double x, double y) {
  if (y == 0 || x == 1) return 1.0;
  if (is_nan(x) || is_nan(y)) return kNaN;
  bool y_integer = std::floor(y) == y;
  bool y_odd = y_integer && std::fabs(y) < 9007199254740992.0 && std::fmod(y, 2.0) != 0;
  if (x == 0) return y > 0 ? (y_odd ? x : 0.0) : (y_odd ? 1.0 / x : kInf);
  if (x < 0) {
    if (!y_integer) return kNaN;
    double magnitude = pow(-x, y);
    return y_odd ? -magnitude : magnitude;
  }
  if (x == kInf) return y > 0 ? kInf : 0.0;
  // x^y = 2^(y log2 x), with log2 x split as e + log2(m) so the large part stays exact.
  int e = 0;
  double m = std::frexp(x, &e);
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  double log2_m = log_reduced(m) * kInvLn2;
  double whole = y * e;  // exact when |y * e| < 2^53 and y has few significant bits
  double k = round_nearest(whole);
  double frac = (whole - k) + y * log2_m;
  if (k + frac > 1100) return kInf;
  if (k + frac < -1100) return 0.0;
  double k2 = round_nearest(frac);
  frac -= k2;
  return scale_by_power_of_two(exp_reduced(frac * kLn2Hi + frac * kLn2Lo), static_cast<long>(k + k2));
}

double sin(double x) {
  if (is_nan(x) || std::fabs(x) == kInf) return kNaN;
  int q = 0;
  double r = reduce_quadrant(x, q);
  switch (q) {
    case 0: return sin_reduced(r);
    case 1: return cos_reduced(r);
    case 2: return -sin_reduced(r);
    default: return -cos_reduced(r);
  }
}

double cos(double x) {
  if (is_nan(x) || std::fabs(x) == kInf) return kNaN;
  int q = 0;
  double r = reduce_quadrant(x, q);
  switch (q) {
    case 0: return cos_reduced(r);
    case 1: return -sin_reduced(r);
    case 2: return -cos_reduced(r);
    default: return sin_reduced(r);
  }
}

double tan(double x) {
  if (is_nan(x) || std::fabs(x) == kInf) return kNaN;
  int q = 0;
  double r = reduce_quadrant(x, q);
  double s = sin_reduced(r), c = cos_reduced(r);
  return (q % 2 == 0) ? s / c : -c / s;
}

double atan(double x) {
  if (is_nan(x)) return x;
  double sign = x < 0 ? -1.0 : 1.0;
  double a = std::fabs(x);
  double offset = 0.0;
  // atan(a) = pi/2 - atan(1/a) brings a into [0, 1].
  bool inverted = a > 1.0;
  if (inverted) a = 1.0 / a;
  // atan(a) = pi/4 + atan((a-1)/(a+1)) brings a into [-tan(pi/8), tan(pi/8)].
  if (a > 0.41421356237309504880) {
    a = (a - 1.0) / (a + 1.0);
    offset = kPio4;
  }
  // atan(a) = 2 atan(a / (1 + sqrt(1 + a^2))) halves the angle once more.
  double half = a / (1.0 + std::sqrt(1.0 + a * a));
  double result = offset + 2.0 * atan_series(half);
  if (inverted) result = kPio2 - result;
  return sign * result;
}

double atan2(double y, double x) {
  if (is_nan(x) || is_nan(y)) return kNaN;
  if (x == 0 && y == 0) return std::signbit(x) ? (std::signbit(y) ? -2 * kPio2 : 2 * kPio2) : y;
  if (std::fabs(x) >= std::fabs(y)) {
    double a = atan(y / x);
    if (x > 0) return a;
    return std::signbit(y) ? a - 2 * kPio2 : a + 2 * kPio2;
  }
  double a = -atan(x / y);
  return y > 0 ? a + kPio2 : a - kPio2;
}

double acos(double x) {
  if (is_nan(x) || x < -1 || x > 1) return kNaN;
  return atan2(std::sqrt((1.0 - x) * (1.0 + x)), x);
}

double asin(double x) {
  if (is_nan(x) || x < -1 || x > 1) return kNaN;
  return atan2(x, std::sqrt((1.0 - x) * (1.0 + x)));
}

}  // namespace pbgi::detmath
