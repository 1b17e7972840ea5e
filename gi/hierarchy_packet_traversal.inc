// The packet traversal's code, included twice by gi/hierarchy_packet.cpp: as PacketTraversal
// (8 lanes, for the generic and the AVX2 build) and, with every function compiled for AVX-512
// (`#pragma GCC target`, Clang's `#pragma clang attribute`), as PacketTraversal512 (16 lanes),
// which may then call AVX-512 intrinsics. Neither compiler inlines a target-specific intrinsic
// into code compiled for another target, and under Clang a helper compiled without AVX that
// takes a vector argument from AVX code gets it through a different ABI (wrong values, once).
// Expects PBGI_PACKET_TRAVERSAL (the struct's name) and PBGI_PACKET_AVX512 (0 or 1).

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
#if PBGI_PACKET_AVX512
  // The AVX-512 build's 16 lanes: one mask test, one vsqrtps
  static_assert(N == 16);
  [[gnu::always_inline]] static bool any(M m) { return _mm512_test_epi32_mask((__m512i)m, (__m512i)m) != 0; }
  // (maskz with every lane: _mm512_sqrt_ps reads _mm512_undefined_ps, which GCC 12 warns about)
  [[gnu::always_inline]] static V vsqrt(V x) { return (V)_mm512_maskz_sqrt_ps(0xffff, (__m512)x); }
#else
  static_assert(N == 8);
  [[gnu::always_inline]] static bool any(M m) { return any8(m); }
  [[gnu::always_inline]] static V vsqrt(V x) { return vsqrt8(x); }
#endif
  [[gnu::always_inline]] static V select(M m, V a, V b) { return (V)((m & (M)a) | (~m & (M)b)); }
  [[gnu::always_inline]] static V clamp01(V x) {
    return select(x < splat(0.0f), splat(0.0f), select(x > splat(1.0f), splat(1.0f), x));
  }
  // 0 at x <= lo, 1 at x >= 2 lo, smoothstep between; 1 everywhere when lo == 0.
  [[gnu::always_inline]] static V smooth_ramp(V x, V lo) {
    const V t = clamp01((x - lo) / lo);
    const V s = t * t * (splat(3.0f) - splat(2.0f) * t);
    return select(lo > splat(0.0f), s, splat(1.0f));
  }
  // smoothstep of x clamped to [0, 1]
  [[gnu::always_inline]] static V smooth_unit(V x) {
    const V t = clamp01(x);
    return t * t * (splat(3.0f) - splat(2.0f) * t);
  }

  // The receivers' frames, one lane each (empty lanes hold zeros)
  struct Lanes {
    V px{}, py{}, pz{}, nx{}, ny{}, nz{}, tx{}, ty{}, tz{}, bx{}, by{}, bz{};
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
    return r;
  }

  // A cut entry's weights: none stored when they are the unit weights (1 in every receiver's
  // lane, 0 in empty lanes), the common case; else 16-bit fixed point, w = q / 2^15 (PacketCut).
  // Returns the weights as gather_cut reads them back (unit: 1 and 0 exactly, as 2^15 / 2^15 and 0).
  [[gnu::always_inline]] static V add_entry(std::uint32_t node, V w, V unit, std::vector<std::uint32_t>& entries,
                                            std::vector<std::uint16_t>& weights) {
    if (!any((M)(w != unit))) {
      entries.push_back(node);
      return unit;
    }
    entries.push_back(node | PacketCut::kWeighted);
    const V q = w * splat(PacketCut::kWeightOne) + splat(0.5f);  // w in [0, 1]: q in [0.5, 32768.5]
    const Q stored = __builtin_convertvector(__builtin_convertvector(q, M), Q);  // truncation, then exact
    const std::size_t at = weights.size();
    weights.resize(at + N);
    __builtin_memcpy(weights.data() + at, &stored, sizeof(Q));
    return __builtin_convertvector(__builtin_convertvector(stored, M), V) * splat(1.0f / PacketCut::kWeightOne);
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
  // A cluster's far field with lane weights w
  template <class Tables>
  [[gnu::always_inline]] static void add_cluster_terms(const Tables& tables, const Lanes& lanes, std::uint32_t index,
                                                       V w, Sums& sums) {
    const V zero = {};
    const auto& node = tables.visit[index];
    const auto& shape = tables.shape[index];
    const auto& rad = tables.radiance[index];
    const V vx = splat(node.cx) - lanes.px, vy = splat(node.cy) - lanes.py, vz = splat(node.cz) - lanes.pz;
    const V r2 = (vx * vx + vy * vy) + vz * vz;
    const V ci = (lanes.nx * vx + lanes.ny * vy) + lanes.nz * vz;
    const V cj = (splat(shape.nx) * vx + splat(shape.ny) * vy) + splat(shape.nz) * vz;
    const M in_front = cj < zero;
    const V f = w / (r2 * (r2 + splat(shape.a)));
    const V fm = (V)((ci > zero) & (M)f);
    for (int c = 0; c < 3; ++c) {
      // In front of the cluster it sends -F . v, behind it K . v
      const vec3& fr = rad.neg_front[c];
      const vec3& bk = rad.back[c];
      const V ax = select(in_front, splat(fr.x), splat(bk.x));
      const V ay = select(in_front, splat(fr.y), splat(bk.y));
      const V az = select(in_front, splat(fr.z), splat(bk.z));
      const V x = ((ax * vx + ay * vy) + az * vz) * fm;
      sums.gx[c] += x * vx;
      sums.gy[c] += x * vy;
      sums.gz[c] += x * vz;
    }
  }
  // An open leaf: its members exactly, as the brute-force kernel does, times the open weight
  template <class Tables>
  [[gnu::always_inline]] static void add_leaf_terms(const Tables& tables, const Lanes& lanes, std::uint32_t index,
                                                    V w_open, Sums& sums) {
    const V zero = {};
    const auto& node = tables.visit[index];
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      const auto& m = tables.members[k];
      const V mx = splat(m.px) - lanes.px, my = splat(m.py) - lanes.py, mz = splat(m.pz) - lanes.pz;
      const V mr2 = (mx * mx + my * my) + mz * mz;
      const V mci = (lanes.nx * mx + lanes.ny * my) + lanes.nz * mz;
      const V mcj = (splat(m.nx) * mx + splat(m.ny) * my) + splat(m.nz) * mz;
      const M faces_receiver = mcj < zero;
      const V cos_j = (V)((M)mcj & 0x7fffffff);
      const V f_all = cos_j / (mr2 * (mr2 + splat(m.a)));
      const V f = (V)((mci > zero) & (M)(f_all * w_open));
      for (int c = 0; c < 3; ++c) {
        const V x = select(faces_receiver, splat(m.front[c]), splat(m.back[c])) * f;
        sums.hx[c] += x * mx;
        sums.hy[c] += x * my;
        sums.hz[c] += x * mz;
      }
    }
  }
  // The packet's S0, St, Sb: the two vector sums added, then the dot products with the frames
  [[gnu::always_inline]] static void finish(const Lanes& lanes, const Sums& sums, PacketSums& out) {
    for (int c = 0; c < 3; ++c) {
      const V sx = sums.gx[c] + sums.hx[c], sy = sums.gy[c] + sums.hy[c], sz = sums.gz[c] + sums.hz[c];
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

  // Phase 1, the cut: which clusters are used and which leaves opened, with what lane weights.
  // With `out`, the cut's sums too, as each entry is found (the same terms, weights and order as
  // evaluate_cut_packet: the same bits, one pass).
  template <class Visit, class Shape, class Member, class Radiance>
  [[gnu::always_inline]] static void find_cut_packet(const TraversalTables<Visit, Shape, Member, Radiance>& tables,
                                                     bool use_clusters, std::span<const std::uint32_t> roots,
                                                     const float* root_weights, std::span<const Sample> receivers,
                                                     PacketCut& cut, std::size_t* counters, PacketSums* out) {
    const Lanes lanes = load_lanes(receivers);
    Sums sums;
    const V px = lanes.px, py = lanes.py, pz = lanes.pz, nx = lanes.nx, ny = lanes.ny, nz = lanes.nz;
    const V zero = {};
    V unit = zero;
    for (std::size_t l = 0; l < receivers.size(); ++l) unit[l] = 1.0f;
    cut.clusters.clear();
    cut.leaves.clear();
    cut.cluster_weights.clear();
    cut.leaf_weights.clear();

    // The stack keeps node indices and lane weights apart, so a weight moves as one vector
    std::uint32_t stack_node[kMaxStack];
    V stack_weight[kMaxStack];
    std::size_t top = 0;
    for (std::size_t g = roots.size(); g-- > 0;) {
      V w;
      for (int l = 0; l < N; ++l) w[l] = root_weights[g * kPacketSize + l];
      if (roots[g] != kNoChild && any(w > zero)) stack_node[top] = roots[g], stack_weight[top++] = w;
    }

    while (top > 0) {
      --top;
      const std::uint32_t index = stack_node[top];
      const V w = stack_weight[top];
      const Visit& node = tables.visit[index];
      if (counters) ++counters[2];
      const V vx = splat(node.cx) - px, vy = splat(node.cy) - py, vz = splat(node.cz) - pz;
      const V r2 = (vx * vx + vy * vy) + vz * vz;

      // The cluster's weight t (gi/hierarchy.h): distance, receiver horizon, emitter horizon.
      // t_distance ramps over r2 - r_full^2 / 4 in [lo, 2 lo], lo = 3 r_full^2 / 4. Most visited
      // nodes are too close for every lane (r2 - r_full^2 / 4 - lo <= 0, so t_distance = 0 in
      // every lane): they skip the ramp's division and the horizon tests.
      V t = zero;
      const V full2 = splat(node.full2);
      const V ramp_x = r2 - splat(0.25f) * full2, ramp_lo = splat(0.75f) * full2;
      if (use_clusters && (node.full2 == 0.0f || any(ramp_x - ramp_lo > zero))) {
        const Shape& shape = tables.shape[index];
        // Receiver side. The members' heights over the receiver's tangent plane lie in hc -+ he
        // (their box). Members on the minority side (behind the receiver while the centre is in
        // front, or the reverse) are misjudged by the cluster; the error they cause, relative to
        // the cluster's share, is at most (minority height) / r, so the cluster stays in full use
        // while that angle is below error / 4 and not at all from `error` on.
        const V r = vsqrt(r2);
        const V radius = splat(shape.radius);
        const V hc = (nx * (splat(shape.bx) - px) + ny * (splat(shape.by) - py)) + nz * (splat(shape.bz) - pz);
        const V abs_nx = (V)((M)nx & 0x7fffffff), abs_ny = (V)((M)ny & 0x7fffffff), abs_nz = (V)((M)nz & 0x7fffffff);
        const V he = (abs_nx * splat(shape.hx) + abs_ny * splat(shape.hy)) + abs_nz * splat(shape.hz);
        const V minority = select(hc >= zero, zero - (hc - he), hc + he);
        // Emitter side. Each member's n_j . v_j differs from the centre's n_C . v by at most
        // sigma = sin theta (r + radius) + thickness; members may face the receiver with the
        // other side only while |n_C . v| < sigma, and then by at most sigma - |n_C . v|: the
        // same angle test as above
        const V cj = (splat(shape.nx) * vx + splat(shape.ny) * vy) + splat(shape.nz) * vz;
        const V cj_abs = (V)((M)cj & 0x7fffffff);
        const V sigma = splat(shape.cone_sin) * (r + radius) + splat(shape.thickness);
        // In full use in every lane that has weight (about half the clusters that pass the
        // distance test): each factor below is exactly 1 there, so t = 1 without the divisions.
        // (x - lo >= lo gives (x - lo) / lo >= 1; minority <= 0 and sigma <= |n_C . v| give
        // smooth_unit(<= -1/3) = 0.)
        const M full_distance = (node.full2 == 0.0f) ? (M)(r2 == r2) : (M)(ramp_x - ramp_lo >= ramp_lo);
        const M full = ((full_distance & (minority <= zero)) & (sigma - cj_abs <= zero)) & (r2 > zero);
        if (!any((w > zero) & ~full)) {
          t = splat(1.0f);
        } else {
          const V t_distance = smooth_ramp(ramp_x, ramp_lo);
          const V inv_error_r = splat(4.0f / 3.0f) / (splat(shape.error) * r);
          const V t_receiver = splat(1.0f) - smooth_unit(minority * inv_error_r - splat(1.0f / 3.0f));
          const V t_emitter = splat(1.0f) - smooth_unit((sigma - cj_abs) * inv_error_r - splat(1.0f / 3.0f));
          t = (t_distance * t_receiver) * t_emitter;
          t = select(r2 > zero, t, zero);
        }
      }
      const V w_cluster = w * t;
      const V w_open = w - w_cluster;

      if (any(w_cluster > zero)) {
        if (counters) ++counters[0];
        const V used = add_entry(index, w_cluster, unit, cut.clusters, cut.cluster_weights);
        if (out) add_cluster_terms(tables, lanes, index, used, sums);
      }
      if (!any(w_open > zero)) continue;
      if (node.second_child != kNoChild) {
        PBGI_ASSERT(top + 2 <= kMaxStack);
        stack_node[top] = node.second_child, stack_weight[top++] = w_open;
        stack_node[top] = index + 1, stack_weight[top++] = w_open;
        continue;
      }
      if (counters) counters[1] += node.count;
      const V open = add_entry(index, w_open, unit, cut.leaves, cut.leaf_weights);
      if (out) add_leaf_terms(tables, lanes, index, open, sums);
    }
    if (out) finish(lanes, sums, *out);
  }

  // Phase 2: the cut's sums, in its order.
  template <class Visit, class Shape, class Member, class Radiance>
  [[gnu::always_inline]] static void evaluate_cut_packet(const TraversalTables<Visit, Shape, Member, Radiance>& tables,
                                                         std::span<const Sample> receivers, const PacketCut& cut,
                                                         PacketSums& out) {
    const Lanes lanes = load_lanes(receivers);
    V unit = {};
    for (std::size_t l = 0; l < receivers.size(); ++l) unit[l] = 1.0f;
    Sums sums;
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
    const std::uint16_t* weights = cut.cluster_weights.data();
    for (const std::uint32_t entry : cut.clusters)
      add_cluster_terms(tables, lanes, entry & ~PacketCut::kWeighted, next_weights(entry, weights), sums);
    weights = cut.leaf_weights.data();
    for (const std::uint32_t entry : cut.leaves)
      add_leaf_terms(tables, lanes, entry & ~PacketCut::kWeighted, next_weights(entry, weights), sums);
    finish(lanes, sums, out);
  }

};

