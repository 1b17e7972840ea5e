// Accuracy of the deterministic elementary functions against the system libm (which is correctly
// rounded or within an ulp for these functions on glibc). Each case states its bound in float ulps
// of the system result; the worst error seen is printed so docs/determinism.md's figures can be checked.
#include "core/detmath.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <vector>

namespace {

// Distance in units in the last place between two floats of the same sign.
std::int64_t float_ulps(float a, float b) {
  std::int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  if (ia < 0) ia = INT32_MIN - ia;
  if (ib < 0) ib = INT32_MIN - ib;
  return std::llabs(static_cast<std::int64_t>(ia) - ib);
}

// Samples [lo, hi] at n evenly spaced points and returns the worst float ulp error.
std::int64_t worst_ulps(const char* name, double lo, double hi, int n, const std::function<double(double)>& ours,
                        const std::function<double(double)>& reference) {
  std::int64_t worst = 0;
  double worst_x = lo;
  for (int i = 0; i <= n; ++i) {
    double x = lo + (hi - lo) * i / n;
    std::int64_t e = float_ulps(static_cast<float>(ours(x)), static_cast<float>(reference(x)));
    if (e > worst) worst = e, worst_x = x;
  }
  std::printf("detmath %-6s on [%g, %g]: max error %lld float ulp (at x = %.17g)\n", name, lo, hi,
              static_cast<long long>(worst), worst_x);
  return worst;
}

}  // namespace

using namespace pbgi;

TEST_CASE("detmath: elementary functions are within 1 float ulp of the system libm") {
  const int n = 200000;
  CHECK(worst_ulps("exp", -80, 80, n, detmath::exp, [](double x) { return std::exp(x); }) <= 1);
  CHECK(worst_ulps("exp2", -120, 120, n, detmath::exp2, [](double x) { return std::exp2(x); }) <= 1);
  CHECK(worst_ulps("log", 1e-30, 1e30, n, detmath::log, [](double x) { return std::log(x); }) <= 1);
  CHECK(worst_ulps("log", 0.5, 2, n, detmath::log, [](double x) { return std::log(x); }) <= 1);
  CHECK(worst_ulps("log2", 1e-6, 1e6, n, detmath::log2, [](double x) { return std::log2(x); }) <= 1);
  CHECK(worst_ulps("sin", -100, 100, n, detmath::sin, [](double x) { return std::sin(x); }) <= 1);
  CHECK(worst_ulps("cos", -100, 100, n, detmath::cos, [](double x) { return std::cos(x); }) <= 1);
  CHECK(worst_ulps("tan", -1.5, 1.5, n, detmath::tan, [](double x) { return std::tan(x); }) <= 1);
  CHECK(worst_ulps("atan", -50, 50, n, detmath::atan, [](double x) { return std::atan(x); }) <= 1);
  CHECK(worst_ulps("acos", -1, 1, n, detmath::acos, [](double x) { return std::acos(x); }) <= 1);
  CHECK(worst_ulps("asin", -1, 1, n, detmath::asin, [](double x) { return std::asin(x); }) <= 1);
}

TEST_CASE("detmath: pow over the shader's and the sRGB encoder's ranges") {
  for (double y : {1.0 / 2.4, 0.5, 2.0, 7.5, 16.0, 64.0, 1000.0}) {
    auto ours = [y](double x) { return detmath::pow(x, y); };
    auto ref = [y](double x) { return std::pow(x, y); };
    CHECK(worst_ulps("pow", 1e-4, 1, 50000, ours, ref) <= 1);
  }
  CHECK(detmath::pow(0.0, 2.0) == 0.0);
  CHECK(detmath::pow(2.0, 10.0) == 1024.0);
  CHECK(detmath::pow(-2.0, 3.0) == -8.0);
  CHECK(std::isnan(detmath::pow(-2.0, 0.5)));
  CHECK(detmath::pow(5.0, 0.0) == 1.0);
}

TEST_CASE("detmath: powf's whole-exponent path is within 1 float ulp of the system pow") {
  std::int64_t worst = 0;
  for (int n : {1, 2, 3, 7, 16, 33, 64, 100, 256, 1000}) {
    for (int i = 0; i <= 20000; ++i) {
      float x = static_cast<float>(i) / 20000.0f;
      float ours = detmath::powf(x, static_cast<float>(n));
      float ref = static_cast<float>(std::pow(static_cast<double>(x), static_cast<double>(n)));
      if (ref == 0.0f || ours == 0.0f) {
        CHECK(float_ulps(ours, ref) <= 1);  // both underflow together (subnormals count as ulps)
        continue;
      }
      worst = std::max(worst, float_ulps(ours, ref));
    }
  }
  std::printf("detmath powf (whole exponents 1..1000) on [0, 1]: max error %lld float ulp\n", static_cast<long long>(worst));
  CHECK(worst <= 1);
  CHECK(detmath::powf(0.5f, 2.5f) == static_cast<float>(detmath::pow(0.5, 2.5)));
  CHECK(detmath::powf(3.0f, 0.0f) == 1.0f);
}

TEST_CASE("detmath: atan2 covers all four quadrants and the axes") {
  for (double a = -3.1; a <= 3.1; a += 0.01) {
    double y = std::sin(a) * 3.0, x = std::cos(a) * 3.0;
    CHECK(std::fabs(detmath::atan2(y, x) - std::atan2(y, x)) < 1e-14);
  }
  CHECK(detmath::atan2(0.0, -1.0) == doctest::Approx(detmath::kPi));
  CHECK(detmath::atan2(1.0, 0.0) == doctest::Approx(detmath::kPi / 2));
  CHECK(detmath::atan2(-1.0, 0.0) == doctest::Approx(-detmath::kPi / 2));
}

// Near multiples of pi/2 sin or cos is tiny and all its digits come from the argument reduction,
// so a wrong split of pi/2 shows there first: the three parts once summed to pi/2 + 2e-21,
// which cost about 1e-4 relative error at x ~ 1e5. Compared in float ulps of the system result,
// as above, for every multiple of pi/2 up to the documented bound |x| < 1e5.
TEST_CASE("detmath: sin and cos near multiples of pi/2 keep their precision up to 1e5") {
  std::int64_t worst = 0;
  double worst_x = 0;
  for (int k = 1; k < 63000; ++k) {
    const double x = k * (detmath::kPi / 2);
    const std::int64_t e = std::max(float_ulps(static_cast<float>(detmath::sin(x)), static_cast<float>(std::sin(x))),
                                    float_ulps(static_cast<float>(detmath::cos(x)), static_cast<float>(std::cos(x))));
    if (e > worst) worst = e, worst_x = x;
  }
  std::printf("detmath sin/cos at k pi/2, k < 63000: max error %lld float ulp (at x = %.17g)\n",
              static_cast<long long>(worst), worst_x);
  CHECK(worst <= 1);
}

TEST_CASE("detmath: scale_by_power_of_two is std::ldexp, bit for bit, subnormal and overflowing results included") {
  std::size_t compared = 0, differing = 0;
  // m over [0.5, 2): the ends, 1, and values whose low bits round (to even) in subnormal results
  std::vector<double> ms = {0.5, 1.0, std::nextafter(2.0, 0.0), std::nextafter(0.5, 1.0), 0.75, 1.5};
  for (int i = 0; i < 400; ++i) ms.push_back(0.5 + 1.5 * std::fmod(i * 0.6180339887498949, 1.0));
  for (std::uint64_t low = 1; low < 64; ++low) {
    std::uint64_t bits;
    double one = 1.0;
    std::memcpy(&bits, &one, sizeof bits);
    bits |= low;  // 1 + low ulps: ties and near-ties when shifted into the subnormal range
    double m;
    std::memcpy(&m, &bits, sizeof m);
    ms.push_back(m);
  }
  for (double m : ms)
    for (long n = -1140; n <= 1100; ++n) {
      const double ours = detmath::scale_by_power_of_two(m, n);
      const double libm = std::ldexp(m, static_cast<int>(n));
      ++compared;
      differing += std::memcmp(&ours, &libm, sizeof ours) != 0;
    }
  CAPTURE(compared);
  CHECK(differing == 0);
}
