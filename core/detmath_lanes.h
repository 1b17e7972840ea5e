// detmath::exp on four or eight doubles at once, the same bits as detmath::exp in every lane:
// the types here, the functions in core/detmath_lanes.inc.
//
// The subsurface gather (gi/subsurface.h) takes a dozen exponentials per pair of samples, and
// scalar calls were two thirds of its time. The lanes run detmath.cpp's exp step for step: the
// same range reduction, the same 14-term Horner series, the same exact scaling by 2^k (each
// multiplication and addition separate, as the project builds with -ffp-contract=off), and the
// same answers for NaN, overflow and underflow; only the branches became selects. So a lane's
// result depends neither on the other lanes nor on the vector width:
// tests/core/detmath_lanes_test.cpp checks it lane by lane against the scalar function,
// specials, subnormal results and both ends of the range included, for AVX2 (4 lanes) and
// AVX-512 (8 lanes). On this machine a lane exp costs 3.0 ns with AVX-512, 4.9 with AVX2,
// against 12.8 ns for the scalar call (bench/README.md, "Subsurface gather").
//
// Why an .inc: the functions are plain GCC vector extensions (Clang has them too), no
// intrinsics, but Clang refuses to inline a function that takes a 32- or 64-byte vector into one
// compiled for another target (the argument's ABI differs), so each target gets its own copy:
// the file that uses them includes core/detmath_lanes.inc once per target, inside that target's
// pragma, with PBGI_DETMATH_LANES naming the copy's struct (gi/subsurface.cpp does).
#pragma once

#include <cstdint>

namespace pbgi::detmath {

// W doubles (W = 4 for AVX2, 8 for AVX-512: a width the target has registers for, since GCC
// splits wider vectors' compares into scalar code), their compares' masks (-1 true, 0 false per
// lane) and W 32-bit integers
template <int W>
struct LaneTypes;
template <>
struct LaneTypes<4> {
  typedef double D __attribute__((vector_size(32)));
  typedef std::int64_t L __attribute__((vector_size(32)));
  typedef std::int32_t I __attribute__((vector_size(16)));
};
template <>
struct LaneTypes<8> {
  typedef double D __attribute__((vector_size(64)));
  typedef std::int64_t L __attribute__((vector_size(64)));
  typedef std::int32_t I __attribute__((vector_size(32)));
};

}  // namespace pbgi::detmath
