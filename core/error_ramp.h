// The false-colour ramp of `pbgi compare --error-image` (docs/compare.md): a per-pixel error in
// [0, scale] as an 8-bit sRGB colour, linear between five stops in 8-bit sRGB values:
//
//   error / scale   0        0.25        0.5         0.75          1
//   colour          black    blue        green       yellow        red
//                   (0,0,0)  (0,0,255)   (0,255,0)   (255,255,0)   (255,0,0)
//
// Above the scale: white (255,255,255). Pixels left out of the comparison (error < 0): mid grey
// (128,128,128), which the ramp never produces. The ramp is monotone in brightness from black
// to yellow, so "darker is better" holds up to three quarters of the scale.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/image.h"

namespace pbgi {

// The colour of one error value (NaN counts as above the scale).
std::array<std::uint8_t, 3> error_ramp_colour(float error, float scale);

// `error` has width * height values, row 0 at the top (core/image_compare.h's
// relative_error_per_pixel); scale > 0.
Image8 error_ramp_image(const std::vector<float>& error, int width, int height, float scale);

}  // namespace pbgi
