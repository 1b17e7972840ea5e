// tests scenes/subdivision/osd_trigonometry.h: libosdCPU.so's cos/sin calls reach the interposed,
// deterministic functions, which are core/detmath.h's series and stay close to glibc's everywhere.
#include <doctest/doctest.h>

#include <dlfcn.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/detmath.h"
#include "scenes/subdivision/limit_tessellation.h"
#include "scenes/subdivision/osd_trigonometry.h"
#include "subdivision_test_util.h"

using namespace pbgi;
using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;

namespace {

using DoubleFn = double (*)(double);
using FloatFn = float (*)(float);

// glibc's own, found past this executable's definitions.
template <class Fn>
Fn next_definition(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  REQUIRE(f != nullptr);
  return reinterpret_cast<Fn>(f);
}

// Distance in units in the last place between two finite doubles of the same sign.
std::int64_t ulps(double a, double b) {
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, 8);
  std::memcpy(&ib, &b, 8);
  return ia > ib ? ia - ib : ib - ia;
}

std::uint64_t calls_while(const auto& work) {
  const std::uint64_t before = interposed_trigonometry_calls();
  work();
  return interposed_trigonometry_calls() - before;
}

}  // namespace

TEST_CASE("OpenSubdiv trigonometry: the process resolves cos, sin, cosf, sincos, sincosf to this executable's") {
  // The global lookup scope that binds libosdCPU.so's references starts with the executable.
  CHECK(dlsym(RTLD_DEFAULT, "cos") == reinterpret_cast<void*>(static_cast<DoubleFn>(&::cos)));
  CHECK(dlsym(RTLD_DEFAULT, "sin") == reinterpret_cast<void*>(static_cast<DoubleFn>(&::sin)));
  CHECK(dlsym(RTLD_DEFAULT, "cosf") == reinterpret_cast<void*>(static_cast<FloatFn>(&::cosf)));
  CHECK(dlsym(RTLD_DEFAULT, "sincos") == reinterpret_cast<void*>(&::sincos));
  CHECK(dlsym(RTLD_DEFAULT, "sincosf") == reinterpret_cast<void*>(&::sincosf));
  // And glibc's are other functions.
  CHECK(reinterpret_cast<void*>(next_definition<DoubleFn>("cos")) != reinterpret_cast<void*>(static_cast<DoubleFn>(&::cos)));
}

TEST_CASE("OpenSubdiv trigonometry: tessellating extraordinary vertices inside libosdCPU.so calls the interposed functions") {
  // The cube's corners have valence 3: Gregory patches (sincos) under Catmull-Clark, Loop's limit
  // masks (cos) under Loop. This test's own code calls none of them.
  for (const std::string shape : {"catmark_cube", "loop_cube", "catmark_pawn"}) {
    CAPTURE(shape);
    const std::uint64_t n = calls_while([&] {
      const SubdivisionSurface surface(shape_cage(shape));
      CHECK(tessellate_limit(surface, uniform_edge_rates(surface, 2)).positions.size() > 0);
    });
    CHECK(n > 0);
  }
  // The torus cage is regular (every vertex of valence 4) and needs no trigonometry: the counter
  // counts calls, not time.
  CHECK(calls_while([&] {
          const SubdivisionSurface surface(shape_cage("catmark_torus"));
          tessellate_limit(surface, uniform_edge_rates(surface, 2));
        }) == 0);
}

TEST_CASE("OpenSubdiv trigonometry: up to pi/4 the values are detmath's, bit for bit, the float forms round the double ones") {
  for (double x = -0.785; x <= 0.785; x += 0.0173) {
    CAPTURE(x);
    CHECK(::cos(x) == detmath::cos(x));
    CHECK(::sin(x) == detmath::sin(x));
  }
  for (int valence = 3; valence <= 64; ++valence) {
    const double a = 2.0 * detmath::kPi / valence;
    const float af = static_cast<float>(a);
    CHECK(::cosf(af) == static_cast<float>(::cos(af)));
    double s, c;
    ::sincos(a, &s, &c);
    CHECK((s == ::sin(a) && c == ::cos(a)));
    float sf, cf;
    ::sincosf(af, &sf, &cf);
    CHECK((sf == static_cast<float>(::sin(af)) && cf == static_cast<float>(::cos(af))));
    // Float results within 1 ulp of glibc's.
    CHECK(std::fabs(cf - next_definition<FloatFn>("cosf")(af)) <= std::ldexp(std::fabs(cf), -23));
  }
}

TEST_CASE("OpenSubdiv trigonometry: within a few ulps of glibc's for small, large and huge arguments, NaN for NaN and inf") {
  const auto glibc_cos = next_definition<DoubleFn>("cos");
  const auto glibc_sin = next_definition<DoubleFn>("sin");
  std::int64_t worst = 0;
  double worst_at = 0;
  // Logarithmically spaced from 1e-3 to the largest double, both signs, plus a near multiple of
  // pi/2 (6381956970095103 2^797, the double closest to one: Muller's example).
  std::vector<double> xs = {std::ldexp(6381956970095103.0, 797), 1e22, 0.7853981633974483, 0.7853981633974484,
                             1.5707963267948966, 9391.8, 17627.5, 1e5, 3.0e9};
  for (double x = 1e-3; x < 1.7e308; x *= 1.37) xs.push_back(x);
  xs.push_back(std::numeric_limits<double>::max());
  for (double x : xs)
    for (double sx : {x, -x}) {
      CAPTURE(sx);
      for (auto [mine, theirs] : {std::pair{::cos(sx), glibc_cos(sx)}, std::pair{::sin(sx), glibc_sin(sx)}}) {
        // Near zero values count absolute error in ulps of 1 (the rotation's scale).
        const double error = std::fabs(theirs) < 1e-3 ? std::fabs(mine - theirs) / std::ldexp(1.0, -52)
                                                      : static_cast<double>(ulps(mine, theirs));
        CHECK(error <= 4.0);
        if (error > worst) {
          worst = static_cast<std::int64_t>(error);
          worst_at = sx;
        }
      }
    }
  MESSAGE("worst distance from glibc: " << worst << " ulp at x = " << worst_at);
  // sin(1e22) to 20 digits, from a multi-precision reference (Ng 1992).
  CHECK(std::fabs(::sin(1e22) - (-0.85220084976718880177)) < 1e-15);
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {inf, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    CHECK(std::isnan(::cos(bad)));
    CHECK(std::isnan(::sin(bad)));
    CHECK(std::isnan(::cosf(static_cast<float>(bad))));
  }
  CHECK(std::signbit(::sin(-0.0)));
  CHECK(::cos(-0.0) == 1.0);
}
