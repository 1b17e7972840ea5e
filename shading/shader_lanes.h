// The talk's shader (shading/shader.h's shade) on up to kShadeLanes pixels at once, each lane
// the bits of shade() for its pixel.
//
// Conventions:
//  - Inputs and outputs are structure-of-arrays, one float per lane: the caller gathers each
//    pixel's frame, view, irradiance values, coefficients and material into a ShadeLanes, then
//    one call shades them all.
//  - Bits: every lane runs shade()'s operations in shade()'s order (glm's dot is (x + y) + z,
//    products and sums each rounded: the project builds with -ffp-contract=off), and the
//    specular exponent takes detmath::powf's whole-exponent squaring in double, or its general
//    path (a lane at a time) for other exponents. So a lane's result depends neither on the
//    other lanes nor on the CPU: tests/shading/shader_lanes_test.cpp checks it against shade()
//    bit for bit.
//  - Speed: the loops over lanes are plain C++ that compilers vectorise. On x86 they are compiled
//    three times (core/vector_targets.h): for AVX-512, for AVX2 and for the baseline, and a call
//    takes the widest the CPU runs (or the build it names, for tests); each is the same IEEE
//    arithmetic.
#pragma once

namespace pbgi::shading {

inline constexpr int kShadeLanes = 16;

struct ShadeLanes {
  // The surface frame (unit tangent, bitangent, normal) and the unit view vector, world space
  float tx[kShadeLanes], ty[kShadeLanes], tz[kShadeLanes];
  float bx[kShadeLanes], by[kShadeLanes], bz[kShadeLanes];
  float nx[kShadeLanes], ny[kShadeLanes], nz[kShadeLanes];
  float vx[kShadeLanes], vy[kShadeLanes], vz[kShadeLanes];
  // ir[k][c]: irradiance value k, colour channel c (shade()'s ir[k])
  float ir[3][3][kShadeLanes];
  // The irradiance coefficients (shade()'s ic)
  float ic[3][kShadeLanes];
  // The material: diffuse and specular colours per channel, the specular exponent
  float diffuse[3][kShadeLanes], specular[3][kShadeLanes], smoothness[kShadeLanes];
};

// Which compilation runs: the widest the CPU has, or one of them (one the CPU lacks falls back to
// the next below). Every one gives the same bits.
enum class ShadeBuild { best, avx512, avx2, baseline };
ShadeBuild pick_shade_build(ShadeBuild build);

// out[c][l] = shade(...)[c] for lanes l < count (count <= kShadeLanes; the other lanes' inputs
// are read, so they must hold values, but their outputs are unspecified).
void shade_lanes(const ShadeLanes& in, int count, float (&out)[3][kShadeLanes], ShadeBuild build = ShadeBuild::best);

}  // namespace pbgi::shading
