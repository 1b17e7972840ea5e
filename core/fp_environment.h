// Public API (docs/library.md): the check a program makes before rendering.
//
// The floating-point environment every image assumes: IEEE 754 round-to-nearest-even, and
// subnormal numbers kept (not flushed to zero). A library that changes either (some audio and
// game middleware sets flush-to-zero) would silently change pixels, so the program checks at
// start-up instead of assuming.
#pragma once

#include <string>

namespace pbgi {

// Empty when the environment is as required, otherwise what is wrong.
std::string floating_point_environment_problem();

}  // namespace pbgi
