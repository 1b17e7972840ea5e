// core/detmath_lanes.inc's exp against detmath::exp, bit for bit in every lane, in the AVX2
// (4 lanes) and AVX-512 (8 lanes) copies the subsurface gather uses (gi/subsurface.cpp), each
// where the CPU has it.
#include "core/detmath.h"
#include "core/detmath_lanes.h"
#include "core/vector_targets.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#pragma GCC diagnostic ignored "-Wpsabi"  // (the vectors cross no call)

namespace {

#if defined(__x86_64__) || defined(__i386__)
PBGI_TARGET_AVX2_BEGIN
#define PBGI_DETMATH_LANES Lanes256
#include "core/detmath_lanes.inc"
#undef PBGI_DETMATH_LANES
PBGI_TARGET_END
PBGI_TARGET_AVX512_BEGIN
#define PBGI_DETMATH_LANES Lanes512
#include "core/detmath_lanes.inc"
#undef PBGI_DETMATH_LANES
PBGI_TARGET_END
#endif

// The inputs: every special case and boundary of detmath::exp in every lane position (among
// ordinary neighbours), then random arguments over the whole range, and small ones
std::vector<double> arguments() {
  const double inf = std::numeric_limits<double>::infinity();
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(), inf, -inf, 0.0, -0.0, 1e-300, -1e-300,
                             709.782712893384, std::nextafter(709.782712893384, 1000.0), 709.0, 709.7,
                             -745.2, std::nextafter(-745.2, 0.0), std::nextafter(-745.2, -1000.0), -745.0,
                             -740.0, -720.0, -708.4, -708.39, -707.0,  // subnormal and tiny results
                             0.5 * 0.6931471805599453, -0.5 * 0.6931471805599453, 0.6931471805599453, -20.0};
  std::vector<double> x;
  for (double s : specials)
    for (int lane = 0; lane < 8; ++lane)
      for (int l = 0; l < 8; ++l) x.push_back(l == lane ? s : 0.25 * l - 1.0);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> whole(-760.0, 720.0), unit(-1.0, 1.0);
  for (int i = 0; i < 400000; ++i) x.push_back(i % 2 ? whole(random) : std::ldexp(unit(random), -int(random() % 64)));
  return x;
}

// Lanes whose bits differ from detmath::exp's
std::size_t differences(const char* build, const std::vector<double>& x, const std::vector<double>& lanes) {
  std::size_t differ = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double scalar = pbgi::detmath::exp(x[i]);
    if (std::memcmp(&scalar, &lanes[i], sizeof scalar) != 0) {
      if (differ < 5) std::printf("%s: exp(%.17g) = %.17g, lanes %.17g\n", build, x[i], scalar, lanes[i]);
      ++differ;
    }
  }
  return differ;
}

}  // namespace

TEST_CASE("detmath lanes: exp is detmath::exp bit for bit in every lane, specials and subnormal results included") {
#if defined(__x86_64__) || defined(__i386__)
  const std::vector<double> x = arguments();
  std::vector<double> out(x.size());
  int builds = 0;
  if (pbgi::cpu_has_avx2()) {
    Lanes256<4>::exp_array(x.data(), out.data(), x.size());
    CHECK(differences("avx2", x, out) == 0);
    ++builds;
  }
  if (pbgi::cpu_has_avx512()) {
    Lanes512<8>::exp_array(x.data(), out.data(), x.size());
    CHECK(differences("avx512", x, out) == 0);
    ++builds;
  }
  std::printf("detmath lanes: %zu arguments, %d builds checked\n", x.size(), builds);
#else
  std::printf("detmath lanes: no vector build on this architecture (the gather calls detmath::exp)\n");
#endif
}
