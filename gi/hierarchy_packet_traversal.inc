// The packet traversal's code, included three times by gi/hierarchy_packet.cpp: as
// PacketTraversal (8 lanes, the generic build), and with every function compiled for its target
// (`#pragma GCC target`, Clang's `#pragma clang attribute`) as PacketTraversal256 (8 lanes,
// AVX2 and FMA) and PacketTraversal512 (16 lanes, AVX-512), which may then call their
// intrinsics. Neither compiler inlines a target-specific intrinsic into code compiled for
// another target, and under Clang a helper compiled without AVX that takes a vector argument
// from AVX code gets it through a different ABI (wrong values, once).
// Expects PBGI_PACKET_TRAVERSAL (the struct's name) and PBGI_PACKET_ISA (0 generic, 1 AVX2 and
// FMA, 2 AVX-512).
//
// Fused multiply-adds. fmadd(a, b, c) is a * b + c rounded once, as IEEE 754 defines it, in
// every build: the FMA instructions of AVX2 and AVX-512, fmaf in the generic build (which C
// requires to round once too: an instruction on AArch64, glibc's exact software on an x86
// without FMA, slow but the same bits). The dot products and the sums' accumulations use it: a
// fifth fewer operations than separate products and sums. Nothing else is fused (the project
// builds with -ffp-contract=off), so every lane rounds the same on every ISA.

// The traversal for packets of N lanes (8 or 16).
template <int N>
struct PBGI_PACKET_TRAVERSAL {
  using V = typename VectorTypes<N>::V;
  using M = typename VectorTypes<N>::M;
  using Q = typename VectorTypes<N>::Q;  // stored weights (PacketCut)

  // A plain broadcast, no arithmetic (-0 stays -0: see gi/hierarchy.cpp's plus_zero)
  [[gnu::always_inline]] static V splat(float x) {
    const V first = {x};
    if constexpr (N == 8) return __builtin_shufflevector(first, first, 0, 0, 0, 0, 0, 0, 0, 0);
    else return __builtin_shufflevector(first, first, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
  }
#if PBGI_PACKET_ISA == 2
  // The AVX-512 build's 16 lanes: one mask test, one vsqrtps
  static_assert(N == 16);
  [[gnu::always_inline]] static bool any(M m) { return _mm512_test_epi32_mask((__m512i)m, (__m512i)m) != 0; }
  // (maskz with every lane: _mm512_sqrt_ps reads _mm512_undefined_ps, which GCC 12 warns about)
  [[gnu::always_inline]] static V vsqrt(V x) { return (V)_mm512_maskz_sqrt_ps(0xffff, (__m512)x); }
#elif PBGI_PACKET_ISA == 1
  // The AVX2 build's 8 lanes: one vmovmskps, one vsqrtps (helpers compiled without AVX must not
  // take its vectors: Clang rejects the ABI change)
  static_assert(N == 8);
  [[gnu::always_inline]] static bool any(M m) { return _mm256_movemask_ps((__m256)m) != 0; }
  [[gnu::always_inline]] static V vsqrt(V x) { return (V)_mm256_sqrt_ps((__m256)x); }
#else
  static_assert(N == 8);
  [[gnu::always_inline]] static bool any(M m) { return any8(m); }
  [[gnu::always_inline]] static V vsqrt(V x) { return vsqrt8(x); }
#endif
  // a * b + c, rounded once (see the top of the file)
  [[gnu::always_inline]] static V fmadd(V a, V b, V c) {
#if PBGI_PACKET_ISA == 2
    return (V)_mm512_fmadd_ps((__m512)a, (__m512)b, (__m512)c);
#elif PBGI_PACKET_ISA == 1
    return (V)_mm256_fmadd_ps((__m256)a, (__m256)b, (__m256)c);
#else
    V out;
    for (int l = 0; l < N; ++l) out[l] = std::fma(a[l], b[l], c[l]);
    return out;
#endif
  }
  // (a . b), the x product first, then y and z fused onto it
  [[gnu::always_inline]] static V dot(V ax, V ay, V az, V bx, V by, V bz) {
    return fmadd(az, bz, fmadd(ay, by, ax * bx));
  }
  // m ? a : b per lane, exactly
  [[gnu::always_inline]] static V select(M m, V a, V b) { return (V)((m & (M)a) | (~m & (M)b)); }
  // The comparisons whose results are only tested (any) or selected with. On AVX-512 they are
  // the compare's mask register itself (K), where a vector mask (M) took the compare, a vmovdqa32
  // to make the vector and a vpmovd2m or vptestmd to get the register back; elsewhere K is M.
  // (Ordered < and >, unordered !=, as the vector operators are. On AVX-512 a select is one
  // vblendmps, where the bit operations took two instructions, and GCC fuses a product and a
  // select into a multiply and a masked multiply.)
#if PBGI_PACKET_ISA == 2
  using K = __mmask16;
  [[gnu::always_inline]] static K less(V a, V b) { return _mm512_cmp_ps_mask((__m512)a, (__m512)b, _CMP_LT_OQ); }
  [[gnu::always_inline]] static K greater(V a, V b) { return _mm512_cmp_ps_mask((__m512)a, (__m512)b, _CMP_GT_OQ); }
  [[gnu::always_inline]] static K differs(V a, V b) { return _mm512_cmp_ps_mask((__m512)a, (__m512)b, _CMP_NEQ_UQ); }
  [[gnu::always_inline]] static bool any(K k) { return k != 0; }
  [[gnu::always_inline]] static V select(K k, V a, V b) { return (V)_mm512_mask_blend_ps(k, (__m512)b, (__m512)a); }
#else
  using K = M;
  [[gnu::always_inline]] static K less(V a, V b) { return a < b; }
  [[gnu::always_inline]] static K greater(V a, V b) { return a > b; }
  [[gnu::always_inline]] static K differs(V a, V b) { return a != b; }
#endif
  // x clamped to [0, 1] in the order of x86's max and min: max(x, 0) = x > 0 ? x : 0, then
  // min(m, 1) = m < 1 ? m : 1 (so -0 becomes +0, which smooth_unit maps to +0 either way, and a
  // NaN becomes 0, which cluster_weight relies on at r2 = 0). Two instructions where the selects
  // took four, in the find's longest chain.
  [[gnu::always_inline]] static V clamp01(V x) {
#if PBGI_PACKET_ISA == 2
    // (maskz with every lane, as vsqrt above)
    return (V)_mm512_maskz_min_ps(0xffff, _mm512_maskz_max_ps(0xffff, (__m512)x, (__m512)splat(0.0f)),
                                  (__m512)splat(1.0f));
#elif PBGI_PACKET_ISA == 1
    return (V)_mm256_min_ps(_mm256_max_ps((__m256)x, (__m256)splat(0.0f)), (__m256)splat(1.0f));
#else
    const V low = select(x > splat(0.0f), x, splat(0.0f));
    return select(low < splat(1.0f), low, splat(1.0f));
#endif
  }
  // smoothstep of x clamped to [0, 1]
  [[gnu::always_inline]] static V smooth_unit(V x) {
    const V t = clamp01(x);
    // (3 - 2t in one fused multiply-add: 2t is exact, so it rounds as the subtraction did)
    return t * t * fmadd(splat(-2.0f), t, splat(3.0f));
  }

  // The receivers' frames, one lane each (empty lanes hold zeros)
  struct Lanes {
    V px{}, py{}, pz{}, nx{}, ny{}, nz{}, tx{}, ty{}, tz{}, bx{}, by{}, bz{};
    V abs_nx{}, abs_ny{}, abs_nz{};  // |normal| per axis (cluster_weight's box extent along it)
  };
  [[gnu::always_inline]] static Lanes load_lanes(std::span<const Sample> receivers) {
    Lanes r;
    for (std::size_t l = 0; l < receivers.size(); ++l) {
      const Sample& s = receivers[l];
      r.px[l] = s.position.x, r.py[l] = s.position.y, r.pz[l] = s.position.z;
      r.nx[l] = s.normal.x, r.ny[l] = s.normal.y, r.nz[l] = s.normal.z;
      r.tx[l] = s.tangent.x, r.ty[l] = s.tangent.y, r.tz[l] = s.tangent.z;
      r.bx[l] = s.bitangent.x, r.by[l] = s.bitangent.y, r.bz[l] = s.bitangent.z;
    }
    r.abs_nx = (V)((M)r.nx & 0x7fffffff), r.abs_ny = (V)((M)r.ny & 0x7fffffff), r.abs_nz = (V)((M)r.nz & 0x7fffffff);
    return r;
  }

  // The weights as the evaluation uses them: the stored ones, or the unit weights
  [[gnu::always_inline]] static V entry_weights(const std::uint16_t* q) {
    Q stored;
    __builtin_memcpy(&stored, q, sizeof(Q));
    return __builtin_convertvector(__builtin_convertvector(stored, M), V) * splat(1.0f / PacketCut::kWeightOne);
  }

  // A packet's running sums: every term of S0, St, Sb is x (n_i . v), x (t_i . v), x (b_i . v)
  // for one x and v, so each lane sums the vector G = sum x v per channel (g: the clusters' terms,
  // h: the open leaves' members'), and takes the three dot products once at the end.
  struct Sums {
    V gx[3] = {}, gy[3] = {}, gz[3] = {}, hx[3] = {}, hy[3] = {}, hz[3] = {};
  };
  // A packet's running row sums (gi/gather_scaling.h), which the scaling reads along the normal
  // only: S0 of channels 0 and 1, so each lane sums x (n_i . v) itself, one product where the
  // vector G took three (g: the clusters' terms, h: the open leaves' members')
  struct RowSums {
    V g[2] = {}, h[2] = {};
  };
  // A cluster's far field with lane weights w, in the first kChannels colour channels of
  // `tables`' radiance (to second order with kSecondOrder; none: the row sums alone), and with
  // `rows` (the row-sum radiance's tables) the row sums of the first two of theirs too, into
  // `row_sums`, always the plain term: the geometry once, each set's terms the bits they have
  // alone
  template <int kChannels, bool kRows = false, bool kSecondOrder = false, class Tables>
  [[gnu::always_inline]] static void add_cluster_terms(const Tables& tables, const Lanes& lanes, std::uint32_t index,
                                                       V w, Sums& sums, const Tables* rows = nullptr,
                                                       RowSums* row_sums = nullptr) {
    const V zero = {};
    const auto& node = tables.visit[index];
    const auto& shape = tables.shape[index];
    const V vx = splat(node.cx) - lanes.px, vy = splat(node.cy) - lanes.py, vz = splat(node.cz) - lanes.pz;
    const V r2 = dot(vx, vy, vz, vx, vy, vz);
    const V ci = dot(lanes.nx, lanes.ny, lanes.nz, vx, vy, vz);
    const V cj = dot(splat(shape.nx), splat(shape.ny), splat(shape.nz), vx, vy, vz);
    const K in_front = less(cj, zero);
    // f = w phi, phi = 1 / (q (q + a_m)), q = r2
    const V q_a = r2 + splat(shape.a);
    const V phi = splat(1.0f) / (r2 * q_a);
    const V f = w * phi;
    const M facing = ci > zero;
    const V fm = (V)(facing & (M)f);
    const auto& radiance = tables.radiance[index];
    // What channel c of `rad` sends along v: in front of the cluster -F . v, behind it K . v.
    // (Both sides' products, then the select: each operand a broadcast from memory, fewer
    // instructions than selecting the vectors first, and per lane the same operations: the sums
    // 7-10 % faster, the same bits)
    auto sent = [&](const auto& rad, int c) {
      const vec3& fr = rad.neg_front[c];
      const vec3& bk = rad.back[c];
      const V x_front = dot(splat(fr.x), splat(fr.y), splat(fr.z), vx, vy, vz);
      const V x_back = dot(splat(bk.x), splat(bk.y), splat(bk.z), vx, vy, vz);
      return select(in_front, x_front, x_back);
    };
    // G_c += x e
    auto accumulate = [](Sums& to, int c, V x, V ex, V ey, V ez) {
      to.gx[c] = fmadd(x, ex, to.gx[c]);
      to.gy[c] = fmadd(x, ey, to.gy[c]);
      to.gz[c] = fmadd(x, ez, to.gz[c]);
    };
    if constexpr (kSecondOrder) {
      static_assert(kChannels == 3);
      // The second-order term (gi/hierarchy.h): each channel's x = S . v times the vector
      // fm (c1 v + c2 n_C + mu) instead of fm v, where with iq = 1 / q and c = n_C . v
      //   c1 = 1 + iq (4 sigma - 4 mu . v) - 12 sigma (c iq)^2,   c2 = 4 sigma c iq
      // (the members' disk size a_m neglected in the term, beside q >= r_full^2; iq is 0 where fm
      // is, so that lanes which do not use the cluster, however close, add exact zeros)
      const M live = (M)fm != 0;
      const V iq = (V)(live & (M)(phi * q_a));
      const V mux = splat(radiance.mu.x), muy = splat(radiance.mu.y), muz = splat(radiance.mu.z);
      const V mu_v = dot(mux, muy, muz, vx, vy, vz);
      const V c1_linear = fmadd(iq, fmadd(splat(-4.0f), mu_v, splat(radiance.sigma4)), splat(1.0f));
      const V c_iq = cj * iq;
      const V c2 = splat(radiance.sigma4) * c_iq;
      const V c1 = fmadd(-(splat(radiance.sigma12) * c_iq), c_iq, c1_linear);
      const V ex = fm * fmadd(c1, vx, fmadd(c2, splat(shape.nx), mux));
      const V ey = fm * fmadd(c1, vy, fmadd(c2, splat(shape.ny), muy));
      const V ez = fm * fmadd(c1, vz, fmadd(c2, splat(shape.nz), muz));
      for (int c = 0; c < 3; ++c) accumulate(sums, c, sent(radiance, c), ex, ey, ez);
    }
    // The plain far field
    if constexpr (!kSecondOrder)
      for (int c = 0; c < kChannels; ++c) accumulate(sums, c, sent(radiance, c) * fm, vx, vy, vz);
    // The row sums' along the normal: x (n_i . v) = S . v fm ci. Their backs send -s and +s
    // (gi/gather_scaling.h), so K_1 = -K_0 bit for bit (sums of exactly negated terms) and
    // K_1 . v is -(K_0 . v): one dot product fewer, the same bits (a zero's sign aside, which
    // adds nothing)
    if constexpr (kRows) {
      const auto& row = rows->radiance[index];
      const V along_normal = fm * ci;
      const vec3 &f0 = row.neg_front[0], &f1 = row.neg_front[1], &k0 = row.back[0];
      const V front0 = dot(splat(f0.x), splat(f0.y), splat(f0.z), vx, vy, vz);
      const V front1 = dot(splat(f1.x), splat(f1.y), splat(f1.z), vx, vy, vz);
      const V back0 = dot(splat(k0.x), splat(k0.y), splat(k0.z), vx, vy, vz);
      row_sums->g[0] = fmadd(select(in_front, front0, back0), along_normal, row_sums->g[0]);
      row_sums->g[1] = fmadd(select(in_front, front1, -back0), along_normal, row_sums->g[1]);
    }
  }
  // An open leaf: its members exactly, as the brute-force kernel does, times the open weight
  // (`rows` as above)
  template <int kChannels, bool kRows = false, class Tables>
  [[gnu::always_inline]] static void add_leaf_terms(const Tables& tables, const Lanes& lanes, std::uint32_t index,
                                                    V w_open, Sums& sums, const Tables* rows = nullptr,
                                                    RowSums* row_sums = nullptr) {
    const V zero = {};
    const auto& node = tables.visit[index];
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      const auto& m = tables.members[k];
      const V mx = splat(m.px) - lanes.px, my = splat(m.py) - lanes.py, mz = splat(m.pz) - lanes.pz;
      const V mr2 = dot(mx, my, mz, mx, my, mz);
      const V mci = dot(lanes.nx, lanes.ny, lanes.nz, mx, my, mz);
      const V mcj = dot(splat(m.nx), splat(m.ny), splat(m.nz), mx, my, mz);
      const K faces_receiver = less(mcj, zero);
      const V cos_j = (V)((M)mcj & 0x7fffffff);
      const V f_all = cos_j / (mr2 * (mr2 + splat(m.a)));
      const V f = (V)((mci > zero) & (M)(f_all * w_open));
      for (int c = 0; c < kChannels; ++c) {
        const V x = select(faces_receiver, splat(m.front[c]) * f, splat(m.back[c]) * f);  // (as above)
        sums.hx[c] = fmadd(x, mx, sums.hx[c]);
        sums.hy[c] = fmadd(x, my, sums.hy[c]);
        sums.hz[c] = fmadd(x, mz, sums.hz[c]);
      }
      // The row sums' along the normal (as in add_cluster_terms): what the member sends times
      // f (n_i . v), f being 0 where n_i . v is not positive
      if constexpr (kRows) {
        const auto& row = rows->members[k];
        const V along_normal = f * mci;
        for (int c = 0; c < 2; ++c)
          row_sums->h[c] =
              fmadd(select(faces_receiver, splat(row.front[c]), splat(row.back[c])), along_normal, row_sums->h[c]);
      }
    }
  }
  // The packet's S0, St, Sb from its vector sums G: the dot products with the frames (0 in the
  // channels from kChannels on)
  template <int kChannels>
  [[gnu::always_inline]] static void finish(const Lanes& lanes, const V (&gx)[3], const V (&gy)[3], const V (&gz)[3],
                                            PacketSums& out) {
    for (int c = kChannels; c < 3; ++c)
      for (int l = 0; l < N; ++l) out.s0[c][l] = out.st[c][l] = out.sb[c][l] = 0.0f;
    for (int c = 0; c < kChannels; ++c) {
      const V sx = gx[c], sy = gy[c], sz = gz[c];
      const V e0 = (lanes.nx * sx + lanes.ny * sy) + lanes.nz * sz;
      const V et = (lanes.tx * sx + lanes.ty * sy) + lanes.tz * sz;
      const V eb = (lanes.bx * sx + lanes.by * sy) + lanes.bz * sz;
      for (int l = 0; l < N; ++l) {
        out.s0[c][l] = e0[l];
        out.st[c][l] = et[l];
        out.sb[c][l] = eb[l];
      }
    }
  }

  // The cluster's weight t per lane (gi/hierarchy.h): distance, receiver horizon, emitter
  // horizon. 0 in every lane that is too close (t_distance = 0), 1 in every lane in full use.
  // (u: from the cluster's centre to the receiver, -v, and r2 = |u|^2; only |n_C . u| is read.)
  template <class Visit, class Shape>
  [[gnu::always_inline]] static V cluster_weight(const Visit& node, const Shape& shape, const Lanes& lanes, V r2,
                                                 V ux, V uy, V uz) {
    const V px = lanes.px, py = lanes.py, pz = lanes.pz, nx = lanes.nx, ny = lanes.ny, nz = lanes.nz;
    // (r2 ramp_scale - 1 / kDistanceRamp runs from 0 at r_full to 1 at 1.14 r_full, NodeVisit)
    const V t_distance = smooth_unit(fmadd(r2, splat(node.ramp_scale), splat(-1.0f / kDistanceRamp)));
    // Receiver side. The members' heights over the receiver's tangent plane lie in hc -+ he
    // (their box). Members on the minority side (behind the receiver while the centre is in
    // front, or the reverse) are misjudged by the cluster; the error they cause, relative to
    // the cluster's share, is at most (minority height) / r, so the cluster stays in full use
    // while that angle is below error / 4 and not at all from `error` on.
    const V r = vsqrt(r2);
    // (hc from the box's centre to the receiver, the negated height: only |hc| is read below)
    const V hc = dot(nx, ny, nz, px - splat(shape.bx), py - splat(shape.by), pz - splat(shape.bz));
    const V he = dot(lanes.abs_nx, lanes.abs_ny, lanes.abs_nz, splat(shape.hx), splat(shape.hy), splat(shape.hz));
    // (he - |hc|: the same bits as he - hc for hc >= 0 and hc + he below, rounding being
    // symmetric, in two instructions instead of five)
    const V minority = he - (V)((M)hc & 0x7fffffff);
    // Emitter side. Each member's n_j . v_j differs from the centre's n_C . v by at most
    // sigma = sin theta (r + radius) + thickness; members may face the receiver with the
    // other side only while |n_C . v| < sigma, and then by at most sigma - |n_C . v|: the
    // same angle test as above
    const V cj = dot(splat(shape.nx), splat(shape.ny), splat(shape.nz), ux, uy, uz);
    const V cj_abs = (V)((M)cj & 0x7fffffff);
    const V sigma = splat(shape.cone_sin) * (r + splat(shape.radius)) + splat(shape.thickness);
    const V inv_error_r = splat(4.0f / 3.0f) / (splat(shape.error) * r);
    const V t_receiver = splat(1.0f) - smooth_unit(minority * inv_error_r - splat(1.0f / 3.0f));
    const V t_emitter = splat(1.0f) - smooth_unit((sigma - cj_abs) * inv_error_r - splat(1.0f / 3.0f));
    // (r2 = 0, the receiver at the centre, where inv_error_r is infinite: the horizon ramps may
    // take a NaN, which clamp01 turns into 0, and t_distance is +0 (r2 ramp_scale - 1 /
    // kDistanceRamp is negative, or a NaN where ramp_scale is infinite), so t is +0: the children)
    return (t_distance * t_receiver) * t_emitter;
  }
  // Appends an entry at entries[count] and its weights at weights[stored]: no weights (and no
  // kWeighted flag) when they are the unit weights (1 in every receiver's lane, 0 in empty lanes),
  // else 16-bit fixed point, w = q / 2^15 (PacketCut). Both are written in any case; count and
  // stored advance only if `take` (no branch: whether a node is used, opened or weighted is
  // about as likely as not).
  [[gnu::always_inline]] static void append_entry(bool take, std::uint32_t node, V w, V unit, std::uint32_t* entries,
                                                  std::size_t& count, std::uint16_t* weights, std::size_t& stored) {
    const bool weighted = any(differs(w, unit));
    entries[count] = node | (weighted ? PacketCut::kWeighted : 0u);
    const V q = w * splat(PacketCut::kWeightOne) + splat(0.5f);  // w in [0, 1]: q in [0.5, 32768.5]
    const Q quantised = __builtin_convertvector(__builtin_convertvector(q, M), Q);  // truncation, then exact
    __builtin_memcpy(weights + stored, &quantised, sizeof(Q));
    count += take;
    stored += (take && weighted) ? N : 0;
  }

  // Phase 1, the cut: which clusters of the subtree at `root` are used and which leaves opened,
  // with what lane weights (the root entered with root_weight[l] in lane l), appended to `cut`.
  // Level by level (the frontier: nodes and the weights they are entered with), each level in
  // the order of its parents; a node's decisions are written without branches, and the nodes of
  // a level do not depend on one another, so they overlap.
  template <class Visit, class Shape, class Member, class Radiance>
  [[gnu::always_inline]] static void find_cut_packet(const TraversalTables<Visit, Shape, Member, Radiance>& tables,
                                                     bool use_clusters, std::uint32_t root, const float* root_weight,
                                                     std::span<const Sample> receivers, PacketCut& cut,
                                                     std::size_t* counters) {
    const Lanes lanes = load_lanes(receivers);
    const V zero = {};
    V unit = zero;
    for (std::size_t l = 0; l < receivers.size(); ++l) unit[l] = 1.0f;

    // (A vector type's alignment depends on the target the code around it is compiled for: 16
    // outside the AVX-512 functions, so the allocator is told.)
    struct alignas(sizeof(V)) Weight {
      V v;
    };
    // A level: its nodes, and the weight each pair of siblings is entered with (its parent's open
    // weight, stored once: node k's is weight[k / 2]; the root's level holds the root alone)
    struct Frontier {
      PacketCut::Array<std::uint32_t> node;
      PacketCut::Array<Weight> weight;
    };
    thread_local Frontier frontier[2];
    thread_local PacketCut::Array<Weight> weighed;  // a level's weights: node k's cluster 2k, open 2k + 1
    thread_local PacketCut::Array<std::uint32_t> opened_leaf_list;  // a level's leaves opened (their k)
    Frontier* level = &frontier[0];
    Frontier* next = &frontier[1];
    level->node.clear();
    level->weight.clear();
    V w_root;
    for (int l = 0; l < N; ++l) w_root[l] = root_weight[l];
    if (any(w_root > zero)) level->node.push_back(root), level->weight.push_back({w_root});

    std::size_t clusters = cut.clusters.size(), cluster_weights = cut.cluster_weights.size();
    std::size_t leaves = cut.leaves.size(), leaf_weights = cut.leaf_weights.size();
    while (!level->node.empty()) {
      const std::size_t width = level->node.size();
      // Room for every node of the level to be used, opened and weighted
      next->node.resize(2 * width);
      next->weight.resize(width);
      cut.clusters.resize(clusters + width);
      cut.cluster_weights.resize(cluster_weights + width * N);
      cut.leaves.resize(leaves + width);
      cut.leaf_weights.resize(leaf_weights + width * N);
      std::size_t children = 0;
      // (Every array through a local pointer the compiler may keep in a register: through
      // `cut`, `level`, `next` and `tables` it reloaded each pointer after every store, which
      // might have changed it, and spilled them: about a tenth of a visit's instructions.)
      const std::uint32_t* __restrict level_node = level->node.data();
      const Weight* __restrict level_weight = level->weight.data();
      std::uint32_t* __restrict next_node = next->node.data();
      Weight* __restrict next_weight = next->weight.data();
      std::uint32_t* __restrict cluster_entries = cut.clusters.data();
      std::uint16_t* __restrict cluster_weight_data = cut.cluster_weights.data();
      std::uint32_t* __restrict leaf_entries = cut.leaves.data();
      std::uint16_t* __restrict leaf_weight_data = cut.leaf_weights.data();
      opened_leaf_list.resize(width);
      std::uint32_t* __restrict opened_leaf = opened_leaf_list.data();
      std::size_t opened_leaves = 0;
      const Visit* __restrict visit = tables.visit;
      const Shape* __restrict shape = tables.shape;
      // Node k's weights: the cluster's (w t) and its children's (w - w t)
      auto weigh = [&](std::size_t k, V& w_cluster, V& w_open) {
        const std::uint32_t index = level_node[k];
        const V w = level_weight[k >> 1].v;  // (a pair of siblings shares its parent's weight)
        const Visit& node = visit[index];
        // (From the centre to the receiver, u = -v: each component one subtraction with the
        // centre's coordinate broadcast from memory, where v took a broadcast and a subtraction.
        // The weight reads it only through r2 and |n_C . u| = |n_C . v|, the same bits, as
        // rounding is symmetric.)
        const V ux = lanes.px - splat(node.cx), uy = lanes.py - splat(node.cy), uz = lanes.pz - splat(node.cz);
        const V r2 = dot(ux, uy, uz, ux, uy, uz);
        // (Computed even where every lane is too close, t = 0 there: a branch on that was
        // mispredicted often enough to cost 5 % of the find, with the overlap of the next nodes.)
        const V t = use_clusters ? cluster_weight(node, shape[index], lanes, r2, ux, uy, uz) : zero;
        w_cluster = w * t;
        w_open = w - w_cluster;
      };
      // Node k's entries and children, appended in node order
      auto record = [&](std::size_t k, V w_cluster, V w_open) {
        const std::uint32_t index = level_node[k];
        const Visit& node = visit[index];
        const bool used = any(greater(w_cluster, zero));
        append_entry(used, index, w_cluster, unit, cluster_entries, clusters, cluster_weight_data, cluster_weights);
        const bool open = any(greater(w_open, zero));
        const bool inner = node.second_child != kNoChild;
        next_node[children] = index + 1, next_node[children + 1] = node.second_child;
        next_weight[children >> 1].v = w_open;
        children += (open && inner) ? 2 : 0;
        // (A leaf opened: its entry is appended after the level's records, from this list, in
        // the same order. About one visit in twenty opens a leaf; a leaf entry written at every
        // visit and taken at those made the find and sum 6 % slower, bench/README.)
        opened_leaf[opened_leaves] = static_cast<std::uint32_t>(k);
        opened_leaves += open && !inner;
        if (counters) {
          ++counters[2];
          counters[0] += used;
          counters[1] += (open && !inner) ? node.count : 0;
        }
      };
      // Two passes over the level: every node's weights, then every node's records. A node's
      // weight is a chain of about 25 dependent operations and its record's stores wait for it;
      // weighed and recorded node after node, the core overlapped little more than two nodes'
      // chains. The first pass's nodes do not depend on one another at all. (On a core whose
      // sibling thread is busy the find is 12 % faster for it; on a quiet core the same,
      // bench/README.)
      weighed.resize(2 * width);
      for (std::size_t k = 0; k < width; ++k) weigh(k, weighed[2 * k].v, weighed[2 * k + 1].v);
      for (std::size_t k = 0; k < width; ++k) record(k, weighed[2 * k].v, weighed[2 * k + 1].v);
      for (std::size_t j = 0; j < opened_leaves; ++j) {
        const std::uint32_t k = opened_leaf[j];
        append_entry(true, level_node[k], weighed[2 * k + 1].v, unit, leaf_entries, leaves, leaf_weight_data,
                     leaf_weights);
      }
      next->node.resize(children);
      next->weight.resize(children >> 1);
      std::swap(level, next);
    }
    cut.clusters.resize(clusters);
    cut.cluster_weights.resize(cluster_weights);
    cut.leaves.resize(leaves);
    cut.leaf_weights.resize(leaf_weights);
  }

  // Phase 2: the cut's sums, part by part (each part's clusters, then its leaves' members, in
  // the cut's order, the two added), each part's sums times its lane weights
  // part_weight[p * kPacketSize + l] (the receivers' dependencies on its group), the parts
  // added in part order; in the first kChannels colour channels; with kEmittingOnly, of the
  // entries whose members include an emitter only (the others add exact zeros to the direct
  // light).
  // With kRows, also the row sums of `rows` (the row-sum radiance's tables, two channels, along
  // the normal) into `row_out`, in the same pass (each entry's geometry once; with kChannels 0
  // the row sums alone, with the same bits). With `part_sums` (PartSums, one per part), a part p
  // with keep[p] = 1 then takes its stored row sums instead of summing its entries' again, and
  // every other part stores what it summed (before the weights); `tables`' sums are summed for
  // every part.
  // With kSecondOrder (three channels), `tables`' clusters take the far field's second-order term
  // (gi/hierarchy.h); the row sums' never do.
  template <bool kEmittingOnly, int kChannels, bool kRows = false, bool kSecondOrder = false, class Visit,
            class Shape, class Member, class Radiance>
  [[gnu::always_inline]] static void evaluate_cut_packet(const TraversalTables<Visit, Shape, Member, Radiance>& tables,
                                                         std::span<const Sample> receivers, const PacketCut& cut,
                                                         const float* part_weight, PartSums* part_sums,
                                                         const std::uint8_t* keep, PacketSums& out,
                                                         const TraversalTables<Visit, Shape, Member, Radiance>* rows = nullptr,
                                                         PacketRowSums* row_out = nullptr) {
    static_assert(kRows || kChannels > 0);
    const Lanes lanes = load_lanes(receivers);
    V unit = {};
    for (std::size_t l = 0; l < receivers.size(); ++l) unit[l] = 1.0f;
    // Weights are read without a branch on kWeighted (which no predictor can guess): from the
    // stored weights or from `unit_weights`, advancing only past stored ones.
    std::uint16_t unit_weights[N];
    for (int l = 0; l < N; ++l) unit_weights[l] = unit[l] > 0.0f ? static_cast<std::uint16_t>(PacketCut::kWeightOne) : 0;
    auto next_weights = [&](std::uint32_t entry, const std::uint16_t*& weights) {
      const bool stored = entry & PacketCut::kWeighted;
      const V w = entry_weights(stored ? weights : unit_weights);
      weights += stored ? N : 0;
      return w;
    };
    auto skipped = [&](std::uint32_t node) { return kEmittingOnly && !tables.visit[node].emits; };
    // One part's entries into `sums` (and with kWithRows, the row sums into `row_sums`)
    auto sum_part = [&](auto with_rows, const PacketCut::Ends& begin, const PacketCut::Ends& end, Sums& sums,
                        RowSums* row_sums) {
      constexpr bool kWithRows = decltype(with_rows)::value;
      const std::uint16_t* weights = cut.cluster_weights.data() + begin.cluster_weights;
      for (std::uint32_t k = begin.clusters; k < end.clusters; ++k) {
        const std::uint32_t entry = cut.clusters[k];
        const V w = next_weights(entry, weights);
        const std::uint32_t node = entry & ~PacketCut::kWeighted;
        if (!skipped(node))
          add_cluster_terms<kChannels, kWithRows, kSecondOrder>(tables, lanes, node, w, sums, rows, row_sums);
      }
      weights = cut.leaf_weights.data() + begin.leaf_weights;
      for (std::uint32_t k = begin.leaves; k < end.leaves; ++k) {
        const std::uint32_t entry = cut.leaves[k];
        const V w = next_weights(entry, weights);
        const std::uint32_t node = entry & ~PacketCut::kWeighted;
        if (!skipped(node)) add_leaf_terms<kChannels, kWithRows>(tables, lanes, node, w, sums, rows, row_sums);
      }
    };
    // The parts' sums times their weights, added in part order
    auto part_weights = [&](std::size_t p) {
      V weight;
      for (int l = 0; l < N; ++l) weight[l] = part_weight[p * kPacketSize + l];
      return weight;
    };
    auto add_part = [&](std::size_t p, const V (&px)[3], const V (&py)[3], const V (&pz)[3], V (&gx)[3], V (&gy)[3],
                        V (&gz)[3]) {
      const V weight = part_weights(p);
      for (int c = 0; c < kChannels; ++c) {
        gx[c] = p == 0 ? px[c] * weight : gx[c] + px[c] * weight;
        gy[c] = p == 0 ? py[c] * weight : gy[c] + py[c] * weight;
        gz[c] = p == 0 ? pz[c] * weight : gz[c] + pz[c] * weight;
      }
    };
    V gx[3] = {}, gy[3] = {}, gz[3] = {}, rows_sum[2] = {};
    PacketCut::Ends begin{0, 0, 0, 0};
    for (std::size_t p = 0; p < cut.part_ends.size(); ++p) {
      const PacketCut::Ends& end = cut.part_ends[p];
      Sums sums;
      if constexpr (kRows) {
        // The part's row sums, summed (and stored, before the weights) or taken from its PartSums
        const bool kept = part_sums && keep && keep[p];
        PartSums* store = part_sums ? &part_sums[p] : nullptr;
        V part_rows[2];
        if (kept) {
          if constexpr (kChannels > 0) sum_part(std::false_type{}, begin, end, sums, nullptr);
          for (int c = 0; c < 2; ++c)
            for (int l = 0; l < N; ++l) part_rows[c][l] = store->v[c][l];
        } else {
          RowSums row_sums;
          sum_part(std::true_type{}, begin, end, sums, &row_sums);
          for (int c = 0; c < 2; ++c) {
            part_rows[c] = row_sums.g[c] + row_sums.h[c];
            if (store)
              for (int l = 0; l < N; ++l) store->v[c][l] = part_rows[c][l];
          }
        }
        const V weight = part_weights(p);
        for (int c = 0; c < 2; ++c) rows_sum[c] = p == 0 ? part_rows[c] * weight : rows_sum[c] + part_rows[c] * weight;
      } else {
        sum_part(std::false_type{}, begin, end, sums, nullptr);
      }
      if constexpr (kChannels > 0) {
        V px[3] = {}, py[3] = {}, pz[3] = {};
        for (int c = 0; c < kChannels; ++c)
          px[c] = sums.gx[c] + sums.hx[c], py[c] = sums.gy[c] + sums.hy[c], pz[c] = sums.gz[c] + sums.hz[c];
        add_part(p, px, py, pz, gx, gy, gz);
      }
      begin = end;
    }
    finish<kChannels>(lanes, gx, gy, gz, out);
    if constexpr (kRows)
      for (int c = 0; c < 2; ++c)
        for (int l = 0; l < N; ++l) row_out->s0[c][l] = rows_sum[c][l];
  }
};
