#include "core/fp_environment.h"

#include <cfenv>
#include <limits>

namespace pbgi {

std::string floating_point_environment_problem() {
  if (std::fegetround() != FE_TONEAREST) return "the rounding mode is not round-to-nearest";
  // volatile: the arithmetic must happen at run time, under the current environment.
  volatile float smallest_normal = std::numeric_limits<float>::min();
  volatile float half = 0.5f;
  float subnormal = smallest_normal * half;
  if (!(subnormal > 0.0f)) return "subnormal numbers are flushed to zero (FTZ/DAZ is set)";
  volatile float a = 1.0f, b = 3.0f;
  if (a / b != 0.333333343f) return "float division does not round to nearest";
  return {};
}

}  // namespace pbgi
