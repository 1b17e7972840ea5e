// The three irradiance values per sample (Bunnell 2010, slide 20) and how a shader reads them.
//
// Tangent space: x = tangent, y = bitangent, z = normal. The three receiver directions are 45
// degrees from the normal at azimuths 0, 120 and 240 degrees:
//     d_k = sin45 (cos phi_k t + sin phi_k b) + cos45 n,      u_k = cos phi_k t + sin phi_k b.
// The slide's vectors r_k (azimuths -180, -60, +60) are the reflections of d_k about the normal,
// r_k = (-d_k.x, -d_k.y, d_k.z); the specular shader treats ir_k as a directional light along r_k.
//
// What ir_k holds (gi/solver.h): for each emitter in the receiver's front hemisphere,
//     ir_k += B g sqrt(2) (d_k . v_hat) = B g (cos_i + u_k . v_hat),
// an unclamped cosine scaled by sqrt(2). Hence, with E_n = sum B g cos_i (irradiance along the
// normal) and M = sum B g v_hat_tangential (the tangential first moment):
//     ir_k = E_n + u_k . M,   (ir_1 + ir_2 + ir_3) / 3 = E_n   (sum_k u_k = 0),
//     M = (2/3) sum_k ir_k u_k                                    (sum_k u_k u_k^T = (3/2) I),
// and the irradiance for another unit direction d (tangent space, d.z > 0) is, to first order,
//     E(d) ~= d.z E_n + d_xy . M = sum_k ir_k (d.z / 3 + (2/3) (d.x cos phi_k + d.y sin phi_k)).
// The linear model is exact for emitters with d . v_hat >= 0; it extrapolates (can undershoot
// into negative values) where the true clamped cosine would cut an emitter off. Note E(d_k) =
// ir_k / sqrt(2): the values are sqrt(2) times the irradiance along d_k.
#pragma once

#include "core/math.h"

namespace pbgi::gi {

inline constexpr float kSqrtHalf = 0.70710678118654752f;  // sin 45 = cos 45
inline constexpr float kSin120 = 0.86602540378443865f;

// cos phi_k, sin phi_k for phi = 0, 120, 240 degrees.
inline constexpr float kBasisCos[3] = {1.0f, -0.5f, -0.5f};
inline constexpr float kBasisSin[3] = {0.0f, kSin120, -kSin120};

// d_k in tangent space (tangent, bitangent, normal components).
inline const vec3 kBasisDirections[3] = {
    vec3(0.70710678118654752f, 0.0f, 0.70710678118654752f),
    vec3(-0.35355339059327376f, 0.61237243569579452f, 0.70710678118654752f),
    vec3(-0.35355339059327376f, -0.61237243569579452f, 0.70710678118654752f),
};

// The slide-25 reflection vectors r_k = d_k mirrored about the normal.
inline const vec3 kBasisReflections[3] = {
    vec3(-0.70710678118654752f, 0.0f, 0.70710678118654752f),
    vec3(0.35355339059327376f, -0.61237243569579452f, 0.70710678118654752f),
    vec3(0.35355339059327376f, 0.61237243569579452f, 0.70710678118654752f),
};

// Coefficients c_k such that E(d) ~= c_1 ir_1 + c_2 ir_2 + c_3 ir_3 for the unit tangent-space
// direction normal_ts (the talk's VtoICmap, computed instead of looked up). A flat normal (0,0,1)
// gives (1/3, 1/3, 1/3): the average. For unit normals with z >= 0, c_k lies in [-2/3, 0.745] (the top: the length of (2/3, 0, 1/3)),
// so a texture decoded as the slide does (tex * 2 - 1/3, range [-1/3, 5/3]) could not hold it
// below -1/3; the closed form needs no table. Error against a direct gather along tilted
// normals in a real scene: tests/gi/normal_map_test.cpp.
inline vec3 irradiance_coefficients(vec3 normal_ts) {
  const float third = 1.0f / 3.0f;
  const float two_thirds = 2.0f / 3.0f;
  vec3 c;
  for (int k = 0; k < 3; ++k)
    c[k] = normal_ts.z * third +
           two_thirds * (normal_ts.x * kBasisCos[k] + normal_ts.y * kBasisSin[k]);
  return c;
}

// Irradiance along a tangent-space direction from the three values.
inline vec3 irradiance_along(const vec3 (&ir)[3], vec3 normal_ts) {
  const vec3 c = irradiance_coefficients(normal_ts);
  return ir[0] * c[0] + ir[1] * c[1] + ir[2] * c[2];
}

}  // namespace pbgi::gi
