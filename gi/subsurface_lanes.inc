// The subsurface gather's profile evaluations on W lanes at once, for one target: included by
// gi/subsurface.cpp once per target (inside its pragma) with PBGI_SUBSURFACE_LANES naming this
// copy's struct, PBGI_DETMATH_LANES the core/detmath_lanes.inc copy it uses and
// PBGI_SUBSURFACE_ISA 1 (AVX2, W = 4) or 2 (AVX-512, W = 8). No include guard.
//
// Every lane runs gi/dipole.cpp's scalar expressions operation for operation (the same
// association, the exponentials of core/detmath_lanes.inc, IEEE division and square root), so
// each result has the bits of dipole_disk_integral and dipole_profile_derivatives: the gather's
// images do not depend on the CPU (tests/gi/subsurface_test.cpp compares them).

template <int W>
struct PBGI_SUBSURFACE_LANES {
  using Math = PBGI_DETMATH_LANES<W>;
  using D = typename Math::D;

  [[gnu::always_inline]] static D vsqrt(D x) {
#if PBGI_SUBSURFACE_ISA == 2
    static_assert(W == 8);
    return (D)_mm512_maskz_sqrt_pd(0xff, (__m512d)x);  // (maskz: see gi/hierarchy_packet_traversal.inc)
#else
    static_assert(W == 4);
    return (D)_mm256_sqrt_pd((__m256d)x);
#endif
  }
  [[gnu::always_inline]] static D load(const double* p) {
    D x;
    __builtin_memcpy(&x, p, sizeof x);
    return x;
  }
  [[gnu::always_inline]] static void store(double* p, D x) { __builtin_memcpy(p, &x, sizeof x); }

  // dipole.cpp's source_disk_term: z [e^{-sigma e}/e - e^{-sigma f}/f], e = sqrt(z^2 + h^2),
  // f = sqrt(z^2 + h^2 + rho^2)
  [[gnu::always_inline]] static D source_disk_term(double sigma_tr, double z, D h, D rho) {
    const D zz = Math::splat(z * z);
    const D e = vsqrt(zz + h * h);
    const D f = vsqrt((zz + h * h) + rho * rho);
    const D minus_sigma = Math::splat(-sigma_tr);
    return Math::splat(z) * (Math::exp(minus_sigma * e) / e - Math::exp(minus_sigma * f) / f);
  }

  // w[c * n + k] = dipole_disk_integral(medium.channel[c], h[k], rho[k]) for k < n; h and rho
  // hold a multiple of W values (the padding any finite h > 0), w room for 3 such rows.
  static void disk_integrals(const DipoleRgb& medium, std::size_t n, const double* h, const double* rho, double* w) {
    for (std::size_t k = 0; k < n; k += W) {
      const D hk = load(h + k), rk = load(rho + k);
      for (int c = 0; c < 3; ++c) {
        const Dipole& d = medium.channel[c];
        const D sum = source_disk_term(d.sigma_tr, d.z_r, hk, rk) + source_disk_term(d.sigma_tr, d.z_v, hk, rk);
        store(w + c * n + k, Math::splat(0.5 * d.alpha_prime) * sum);
      }
    }
  }

  // dipole_profile_derivatives(medium.channel[c], r, value[c], first[c], second[c]) for the
  // three channels: their six sources (real, virtual) in six lanes
  static void profile_derivatives(const DipoleRgb& medium, double r, double* value, double* first, double* second) {
    constexpr int kPadded = (6 + W - 1) / W * W;
    alignas(64) double sigma[kPadded], z[kPadded], v[kPadded], f[kPadded], s2[kPadded];
    for (int l = 0; l < kPadded; ++l) {
      const Dipole& d = medium.channel[l < 6 ? l / 2 : 0];
      sigma[l] = d.sigma_tr, z[l] = l % 2 == 0 ? d.z_r : d.z_v;
    }
    const D rv = Math::splat(r);
    for (int l = 0; l < kPadded; l += W) {
      // dipole.cpp's source_term_derivatives
      const D sg = load(sigma + l), zv = load(z + l);
      const D d = vsqrt(rv * rv + zv * zv);
      const D e = Math::exp(-sg * d);
      const D s = sg * d;
      const D d2 = d * d, d3 = d2 * d;
      const D three = Math::splat(3.0), twelve = Math::splat(12.0);
      const D g1 = -((s * s + three * s) + three) * e / (d3 * d);
      const D g2 = (((s * s * s + Math::splat(5.0) * s * s) + twelve * s) + twelve) * e / (d3 * d2);
      store(v + l, zv * (Math::splat(1.0) + s) * e / (d * d * d));
      store(f + l, zv * (g1 * rv / d));
      store(s2 + l, zv * (g2 * (rv * rv) / d2 + g1 * (zv * zv) / d3));
    }
    constexpr double kInv4Pi = 1.0 / (4.0 * detmath::kPi);
    for (int c = 0; c < 3; ++c) {
      const double scale = medium.channel[c].alpha_prime * kInv4Pi;
      value[c] = scale * (v[2 * c] + v[2 * c + 1]);
      first[c] = scale * (f[2 * c] + f[2 * c + 1]);
      second[c] = scale * (s2[2 * c] + s2[2 * c + 1]);
    }
  }
};
