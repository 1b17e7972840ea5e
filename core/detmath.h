// Deterministic elementary functions.
//
// System libm implementations of pow, exp, sin, ... differ between libm versions, compilers and
// architectures in their last bits. Anything that reaches a pixel uses these instead: they are
// built only from + - * / and sqrt (which IEEE 754 rounds identically everywhere) plus exact
// exponent manipulation (frexp, scale_by_power_of_two), evaluated in double and rounded once to the
// result type.
// Accuracy (measured by tests/core/detmath_test.cpp against the system functions, which are
// correctly rounded or nearly so): within 1 ulp in float over the tested ranges, a few ulps in
// double.
//
// Domains: log/log2 of x <= 0 returns -inf (x == 0) or NaN (x < 0); pow(x, y) for x < 0 returns
// NaN unless y is an integer (then the sign follows the parity of y) -- the shader only calls it
// with x >= 0. Trigonometric functions take radians and reduce the argument by 2*pi in double,
// accurate for |x| < 1e5.
#pragma once

#include <cmath>

namespace pbgi::detmath {

// m * 2^n for m in [0.5, 2): the same bits as std::ldexp (exact, or correctly rounded where the
// result is subnormal or overflows), in inline arithmetic instead of a call into libm, which
// exp, exp2 and pow scale their results with.
double scale_by_power_of_two(double m, long n);

double exp(double x);
double exp2(double x);
double log(double x);
double log2(double x);
double pow(double x, double y);
double sin(double x);
double cos(double x);
double tan(double x);
double atan(double x);
double atan2(double y, double x);
double acos(double x);
double asin(double x);

// x^y in float. Whole exponents 1..1024 (the shader's usual smoothness) take exponentiation by
// squaring in double -- at most 20 roundings of 2^-53, far below float precision, and about 10x
// faster than the general path; other exponents take pow(double, double). Both are pure IEEE
// arithmetic, so the choice changes speed, not reproducibility.
// (Inline, so that a caller's loop over pixels keeps the test of a fixed exponent out of the loop
// and pays no call.)
inline float powf(float x, float y) {
  if (y >= 1.0f && y <= 1024.0f && y == std::floor(y) && x == x) {
    unsigned n = static_cast<unsigned>(y);
    double base = x, result = 1.0;
    while (n) {
      if (n & 1u) result *= base;
      base *= base;
      n >>= 1;
    }
    return static_cast<float>(result);
  }
  return static_cast<float>(pow(x, y));
}
inline float expf(float x) { return static_cast<float>(exp(x)); }
inline float sinf(float x) { return static_cast<float>(sin(x)); }
inline float cosf(float x) { return static_cast<float>(cos(x)); }
inline float tanf(float x) { return static_cast<float>(tan(x)); }

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace pbgi::detmath
