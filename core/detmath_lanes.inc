// core/detmath_lanes.h's functions on W lanes, for one target: included by a file once per
// target (inside its pragma), with PBGI_DETMATH_LANES the name of this copy's struct. No include
// guard. Expects core/detmath_lanes.h, <cstddef> and <limits> included before.

template <int W>
struct PBGI_DETMATH_LANES {
  using D = typename pbgi::detmath::LaneTypes<W>::D;
  using L = typename pbgi::detmath::LaneTypes<W>::L;
  using I = typename pbgi::detmath::LaneTypes<W>::I;

  [[gnu::always_inline]] static D splat(double x) {
    D out;
    for (int l = 0; l < W; ++l) out[l] = x;
    return out;
  }
  [[gnu::always_inline]] static I splat_int(std::int32_t x) {
    I out;
    for (int l = 0; l < W; ++l) out[l] = x;
    return out;
  }
  // m ? a : b per lane (m from a compare: every bit of a lane set or clear)
  [[gnu::always_inline]] static D select(L m, D a, D b) { return (D)((m & (L)a) | (~m & (L)b)); }
  [[gnu::always_inline]] static I select_int(I m, I a, I b) { return (m & a) | (~m & b); }

  // 2^n per lane for n in [-1022, 1023], from its bits (detmath.cpp's power_of_two)
  [[gnu::always_inline]] static D power_of_two(I n) {
    L bias;
    for (int l = 0; l < W; ++l) bias[l] = 1023;
    return (D)((__builtin_convertvector(n, L) + bias) << 52);
  }

  // detmath::exp per lane, the same bits
  [[gnu::always_inline]] static D exp(D x) {
    constexpr double kLn2Hi = 6.93147180369123816490e-01;  // (detmath.cpp's constants)
    constexpr double kLn2Lo = 1.90821492927058770002e-10;
    constexpr double kInvLn2 = 1.44269504088896338700e+00;
    const D zero = splat(0.0);
    const L is_nan = x != x;
    const L overflows = x > splat(709.782712893384);
    const L underflows = x < splat(-745.2);
    // Lanes with those answers compute on 0 instead, so that every conversion below is in range
    const D xs = select(is_nan | overflows | underflows, zero, x);
    // k = round_nearest(x / ln 2), ties away from zero: -floor(-y + 0.5) below 0, floor(y + 0.5)
    // from 0 (-0 included) on. Both floors are of a number in [0.5, 1075.5], where truncation to
    // an integer is the floor, and exact.
    const D y = xs * splat(kInvLn2);
    const L negative = y < zero;
    const I whole = __builtin_convertvector(select(negative, -y, y) + splat(0.5), I);
    const D floored = __builtin_convertvector(whole, D);
    const D k = select(negative, -floored, floored);
    const I n = __builtin_convertvector(k, I);  // (exact: k is a whole number)
    const D r = (xs - k * splat(kLn2Hi)) - k * splat(kLn2Lo);
    // exp_reduced: the Taylor series to degree 14 by Horner's rule
    constexpr double inv_factorial[] = {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0,
                                        1.0 / 362880.0,     1.0 / 40320.0,     1.0 / 5040.0,      1.0 / 720.0,
                                        1.0 / 120.0,        1.0 / 24.0,        1.0 / 6.0,         1.0 / 2.0,
                                        1.0,                1.0};
    D p = splat(1.0 / 87178291200.0);  // 1/14!
    for (double c : inv_factorial) p = p * r + splat(c);
    // scale_by_power_of_two(p, n): one multiplication by 2^n where that is a normal double, else
    // two, the first exact (n is in [-1075, 1024] here)
    const I low = n < splat_int(-1022), high = n > splat_int(1023);
    const I n_normal = select_int(low, splat_int(-1022), select_int(high, splat_int(1023), n));
    const D normal = p * power_of_two(n_normal);
    const D above = (p * splat(0x1p1023)) * power_of_two(select_int(high, n - splat_int(1023), splat_int(0)));
    const D below = (p * power_of_two(select_int(low, n + splat_int(600), splat_int(0)))) * splat(0x1p-600);
    const D scaled = select(__builtin_convertvector(high, L), above,
                              select(__builtin_convertvector(low, L), below, normal));
    const D inf = splat(std::numeric_limits<double>::infinity());
    return select(is_nan, x, select(overflows, inf, select(underflows, zero, scaled)));
  }

  // out[k] = exp(in[k]) for k < n, a multiple of W
  static void exp_array(const double* in, double* out, std::size_t n) {
    for (std::size_t k = 0; k < n; k += W) {
      D x;
      __builtin_memcpy(&x, in + k, sizeof x);
      const D y = exp(x);
      __builtin_memcpy(out + k, &y, sizeof y);
    }
  }
};
