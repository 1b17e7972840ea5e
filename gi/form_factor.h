// Disk-to-point transfer: the fraction of an emitting disk's exitance that arrives as irradiance.
//
// Bunnell 2005, GPU Gems 2 ch. 14 ("Dynamic Ambient Occlusion and Indirect Lighting"): a disk of
// area A whose axis makes angle theta_j with the direction to the receiver, at distance r,
// delivers to a receiver facing it head-on
//     g = A cos_j / (pi r^2 + A),          cos_j = cos theta_j,
// which is exact for a point on the axis of a disk of radius R (A = pi R^2): R^2 / (r^2 + R^2),
// and tends to the differential form factor A cos_j / (pi r^2) when A << pi r^2.
// The receiver's own cosine is applied by the caller (gi/solver.h).
//
// The solver evaluates the same expression in a rearranged form (see gi/solver.cpp); this is the
// literal one, kept for tests and documentation.
#pragma once

#include "core/detmath.h"

namespace pbgi::gi {

inline constexpr float kPiF = static_cast<float>(detmath::kPi);

// area: emitter disk area; cos_emitter: |n_j . v_hat| (>= 0); r2: squared distance.
inline float disk_to_point(float area, float cos_emitter, float r2) {
  return area * cos_emitter / (kPiF * r2 + area);
}

}  // namespace pbgi::gi
