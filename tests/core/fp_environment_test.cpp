#include "core/fp_environment.h"

#include <doctest/doctest.h>

#include <cfenv>
#include <xmmintrin.h>

TEST_CASE("Floating-point environment: the default environment passes the start-up check") {
  CHECK(pbgi::floating_point_environment_problem().empty());
}

TEST_CASE("Floating-point environment: a changed rounding mode is caught") {
  std::fesetround(FE_UPWARD);
  std::string problem = pbgi::floating_point_environment_problem();
  std::fesetround(FE_TONEAREST);
  CHECK(problem.find("rounding mode") != std::string::npos);
}

#if defined(__SSE__)
TEST_CASE("Floating-point environment: flush-to-zero is caught") {
  unsigned int saved = _mm_getcsr();
  _mm_setcsr(saved | 0x8040);  // FTZ and DAZ
  std::string problem = pbgi::floating_point_environment_problem();
  _mm_setcsr(saved);
  CHECK(problem.find("subnormal") != std::string::npos);
}
#endif
