// Compiling a stretch of code for AVX2 or AVX-512 inside a file built for the baseline x86-64,
// so that it can be picked at run time by what the CPU has (__builtin_cpu_supports):
//
//   PBGI_TARGET_AVX2_BEGIN     (or PBGI_TARGET_AVX512_BEGIN)
//   ... every function defined here is compiled for that target ...
//   PBGI_TARGET_END
//
// GCC takes `#pragma GCC target`, Clang ignores it and has its own attribute pragma: these
// macros give each compiler its own. x86 only. AVX2 comes with FMA (only where code asks for
// it: the project builds with -ffp-contract=off), AVX-512 with the VL, DQ and BW extensions;
// cpu_has_avx2() and cpu_has_avx512() say whether the CPU runs them (false elsewhere).
#pragma once

#if defined(__x86_64__) || defined(__i386__)
#if defined(__clang__)
#define PBGI_TARGET_AVX2_BEGIN _Pragma("clang attribute push(__attribute__((target(\"avx2,fma\"))), apply_to = function)")
#define PBGI_TARGET_AVX512_BEGIN \
  _Pragma("clang attribute push(__attribute__((target(\"avx512f,avx512vl,avx512dq,avx512bw\"))), apply_to = function)")
#define PBGI_TARGET_END _Pragma("clang attribute pop")
#else
#define PBGI_TARGET_AVX2_BEGIN _Pragma("GCC push_options") _Pragma("GCC target(\"avx2,fma\")")
#define PBGI_TARGET_AVX512_BEGIN _Pragma("GCC push_options") _Pragma("GCC target(\"avx512f,avx512vl,avx512dq,avx512bw\")")
#define PBGI_TARGET_END _Pragma("GCC pop_options")
#endif
#endif

namespace pbgi {

inline bool cpu_has_avx2() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}
inline bool cpu_has_avx512() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = cpu_has_avx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                          __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
  return has;
#else
  return false;
#endif
}

}  // namespace pbgi
