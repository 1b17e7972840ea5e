// Public API (docs/library.md): InputError, what every call throws for bad input.
//
// Errors in three channels (see docs/command-line.md, "Errors"):
//  - bad input (a broken scene file, an absurd resolution, an unwritable path) throws InputError,
//    whose message names the file or option and the problem; the program prints it as one line
//    and exits non-zero, having written nothing;
//  - broken internal contracts fail PBGI_ASSERT, which is always on and prints both the
//    expression and where it failed, then aborts;
//  - third-party errors (tinygltf, OpenImageIO) are translated into InputError at the boundary.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pbgi {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void assert_failed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "pbgi: internal error: PBGI_ASSERT(%s) failed at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace pbgi

#define PBGI_ASSERT(expr) ((expr) ? (void)0 : ::pbgi::assert_failed(#expr, __FILE__, __LINE__))
