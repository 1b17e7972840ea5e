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
    const D zh = Math::splat(z * z) + h * h;  // z^2 + h^2
    const D e = vsqrt(zh);
    const D f = vsqrt(zh + rho * rho);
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

  // value[c * n + k], first[c * n + k], second[c * n + k] = dipole_profile_derivatives(
  // medium.channel[c], r[k]) for k < n, a multiple of W (the padding any finite r > 0)
  static void profile_derivatives(const DipoleRgb& medium, std::size_t n, const double* r, double* value,
                                  double* first, double* second) {
    constexpr double kInv4Pi = 1.0 / (4.0 * detmath::kPi);
    const D three = Math::splat(3.0), twelve = Math::splat(12.0);
    for (std::size_t k = 0; k < n; k += W) {
      const D rv = load(r + k);
      for (int c = 0; c < 3; ++c) {
        const Dipole& dipole = medium.channel[c];
        D v[2], f[2], s2[2];
        for (int source = 0; source < 2; ++source) {
          // dipole.cpp's source_term_derivatives
          const double z = source == 0 ? dipole.z_r : dipole.z_v;
          const D zv = Math::splat(z), zz = Math::splat(z * z);
          const D d = vsqrt(rv * rv + zz);
          const D e = Math::exp(Math::splat(-dipole.sigma_tr) * d);
          const D s = Math::splat(dipole.sigma_tr) * d;
          const D d2 = d * d, d3 = d2 * d;
          const D g1 = -((s * s + three * s) + three) * e / (d3 * d);
          const D g2 = (((s * s * s + Math::splat(5.0) * s * s) + twelve * s) + twelve) * e / (d3 * d2);
          v[source] = zv * (Math::splat(1.0) + s) * e / (d * d * d);
          f[source] = zv * (g1 * rv / d);
          s2[source] = zv * (g2 * (rv * rv) / d2 + g1 * zz / d3);
        }
        const D scale = Math::splat(dipole.alpha_prime * kInv4Pi);
        store(value + c * n + k, scale * (v[0] + v[1]));
        store(first + c * n + k, scale * (f[0] + f[1]));
        store(second + c * n + k, scale * (s2[0] + s2[1]));
      }
    }
  }
};
