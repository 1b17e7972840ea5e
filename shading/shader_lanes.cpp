#include "shading/shader_lanes.h"

#include <cmath>

#include "core/detmath.h"
#include "core/error.h"
#include "core/vector_targets.h"
#include "shading/shader.h"

namespace pbgi::shading {
namespace {

// The lanes: shade()'s lines in shade()'s order (shading/shader_lanes.h), inlined into each
// build below and vectorised for its target
[[gnu::always_inline]] inline void shade_body(const ShadeLanes& in, int count, float (&out)[3][kShadeLanes]) {
  constexpr int L = kShadeLanes;
  // diffuse = material.diffuse * (ir[0] * ic.x + ir[1] * ic.y + ir[2] * ic.z)
  float diffuse[3][L];
  for (int c = 0; c < 3; ++c)
    for (int l = 0; l < L; ++l)
      diffuse[c][l] =
          in.diffuse[c][l] * ((in.ir[0][c][l] * in.ic[0][l] + in.ir[1][c][l] * in.ic[1][l]) + in.ir[2][c][l] * in.ic[2][l]);
  // The view vector in tangent space (glm::dot: (x + y) + z)
  float vt[L], vb[L], vn[L];
  for (int l = 0; l < L; ++l) {
    vt[l] = (in.vx[l] * in.tx[l] + in.vy[l] * in.ty[l]) + in.vz[l] * in.tz[l];
    vb[l] = (in.vx[l] * in.bx[l] + in.vy[l] * in.by[l]) + in.vz[l] * in.bz[l];
    vn[l] = (in.vx[l] * in.nx[l] + in.vy[l] * in.ny[l]) + in.vz[l] * in.nz[l];
  }
  // detmath::powf's whole-exponent path for every lane that takes it: squaring in double, as
  // many rounds as the widest exponent has bits (a lane whose exponent ran out keeps its result)
  bool whole[L];
  unsigned exponent[L];
  unsigned bits = 0;
  for (int l = 0; l < L; ++l) {
    const float y = in.smoothness[l];
    whole[l] = y >= 1.0f && y <= 1024.0f && y == std::floor(y);
    exponent[l] = whole[l] ? static_cast<unsigned>(y) : 0u;
    bits |= exponent[l];
  }
  float specular[3][L] = {};
  for (int k = 0; k < 3; ++k) {
    float cosine[L];
    for (int l = 0; l < L; ++l)
      cosine[l] = (vt[l] * kReflection[k][0] + vb[l] * kReflection[k][1]) + vn[l] * kReflection[k][2];
    double base[L], result[L];
    unsigned n[L];
    for (int l = 0; l < L; ++l) base[l] = cosine[l], result[l] = 1.0, n[l] = exponent[l];
    for (unsigned rounds = bits; rounds != 0; rounds >>= 1)
      for (int l = 0; l < L; ++l) {
        result[l] = (n[l] & 1u) ? result[l] * base[l] : result[l];
        base[l] = base[l] * base[l];
        n[l] >>= 1;
      }
    float power[L];
    for (int l = 0; l < L; ++l) power[l] = static_cast<float>(result[l]);
    // (The other exponents, one lane at a time; a cosine that is not positive takes no power.
    // cosine > 0 is also powf's x == x.)
    for (int l = 0; l < count; ++l)
      if (!whole[l] && cosine[l] > 0.0f) power[l] = detmath::powf(cosine[l], in.smoothness[l]);
    // if (cosine > 0) specular += ir[k] * detmath::powf(cosine, smoothness)
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < L; ++l)
        specular[c][l] = cosine[l] > 0.0f ? specular[c][l] + in.ir[k][c][l] * power[l] : specular[c][l];
  }
  // diffuse + material.specular * specular
  for (int c = 0; c < 3; ++c)
    for (int l = 0; l < L; ++l) out[c][l] = diffuse[c][l] + in.specular[c][l] * specular[c][l];
}

void shade_baseline(const ShadeLanes& in, int count, float (&out)[3][kShadeLanes]) { shade_body(in, count, out); }
#if defined(__x86_64__) || defined(__i386__)
PBGI_TARGET_AVX2_BEGIN
void shade_avx2(const ShadeLanes& in, int count, float (&out)[3][kShadeLanes]) { shade_body(in, count, out); }
PBGI_TARGET_END
PBGI_TARGET_AVX512_BEGIN
void shade_avx512(const ShadeLanes& in, int count, float (&out)[3][kShadeLanes]) { shade_body(in, count, out); }
PBGI_TARGET_END
#endif

}  // namespace

ShadeBuild pick_shade_build(ShadeBuild build) {
  if (build == ShadeBuild::best) build = ShadeBuild::avx512;
  if (build == ShadeBuild::avx512 && !cpu_has_avx512()) build = ShadeBuild::avx2;
  if (build == ShadeBuild::avx2 && !cpu_has_avx2()) build = ShadeBuild::baseline;
  return build;
}

void shade_lanes(const ShadeLanes& in, int count, float (&out)[3][kShadeLanes], ShadeBuild build) {
  PBGI_ASSERT(count >= 0 && count <= kShadeLanes);
  switch (pick_shade_build(build)) {
#if defined(__x86_64__) || defined(__i386__)
    case ShadeBuild::avx512: return shade_avx512(in, count, out);
    case ShadeBuild::avx2: return shade_avx2(in, count, out);
#endif
    default: return shade_baseline(in, count, out);
  }
}

}  // namespace pbgi::shading
