// OpenSubdiv's cos, sin, cosf, sincos and sincosf, made deterministic by symbol interposition.
//
// Debian's libosdCPU.so imports glibc's cos, cosf, sin, sincos and sincosf (check with
// `nm -D --undefined-only /usr/lib/x86_64-linux-gnu/libosdCPU.so.3.5.0`) for the weights of
// extraordinary vertices: Loop masks, Catmull-Clark and Loop limit masks, Gregory patches.
// glibc picks an FMA or a plain variant of them by CPU, and those differ in the last bits, so
// the tessellation would not be bit-identical between machines. osd_trigonometry.cpp defines
// these five functions with C linkage in every executable that links pbgi_subdivision
// (scenes/subdivision/CMakeLists.txt adds the file to each such target, not to the library, so
// the linker cannot leave it out). An executable that defines a symbol a shared library on its
// link line references exports it, and the dynamic linker binds that library's calls to the
// executable's definition before libm's: OpenSubdiv then computes with core/detmath.h.
//
// The whole process gets them (OpenImageIO, libstdc++ and our own code too), so they are
// general-purpose: |x| <= pi/4 takes detmath's series as they are; any larger finite argument
// is reduced exactly against 1280 bits of 2/pi (Payne & Hanek 1983), in integer arithmetic, and
// evaluated with the same series: within 4 ulps of glibc's from 1e-3 to the largest double
// (measured: at most 2). NaN and +-inf give NaN (errno is not set, unlike glibc's EDOM).
// tests/scenes/subdivision/osd_trigonometry_test.cpp checks that OpenSubdiv really calls them
// and compares them with glibc's.
#pragma once

#include <cstdint>

namespace pbgi::scenes::subdivision {

// How many times the interposed functions ran in this process (a relaxed atomic counter): the
// test's proof that calls inside libosdCPU.so reach them.
std::uint64_t interposed_trigonometry_calls();

}  // namespace pbgi::scenes::subdivision
