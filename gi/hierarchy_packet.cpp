// The packet traversal of gi/hierarchy.h: a packet's cut (find_cut), then its sums (gather_cut).
//
// Vectorisation: one receiver per lane of an N-float GCC vector: N = 16 compiled for AVX-512
// when the CPU has it, else N = 8 compiled for AVX2 when it has that, else 8 as SSE halves.
// Only element-wise IEEE + - * / sqrt and compares, so every lane's arithmetic is the same on
// every ISA; and a lane's weights depend on its own receiver only, the other lanes of its packet
// adding exact zeros to its sums, so its result is the same in a packet of 8 or of 16. Members
// and clusters are broadcast to all lanes.
#include <algorithm>
#include <cmath>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "core/error.h"
#include "gi/hierarchy.h"
#include "gi/irradiance_basis.h"
#include "gi/solver.h"

namespace pbgi::gi {
namespace {

// The helpers below are always inlined, so no vector crosses a call (whose ABI would differ
// between the builds); GCC warns about their signatures regardless.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef float V8 __attribute__((vector_size(32)));
typedef int M8 __attribute__((vector_size(32)));

constexpr std::size_t kMaxStack = 256;

// any8() and vsqrt8() use SSE on x86 (part of x86-64, so every build has it, encoded with VEX or
// EVEX): one movemask instead of eight lane extractions, and sqrtps, which rounds exactly as
// sqrtss (IEEE), instead of eight scalar roots each with an errno check.
[[gnu::always_inline]] inline bool any8(M8 m) {
#if defined(__x86_64__) || defined(__i386__)
  const __m128i both = _mm_or_si128((__m128i)__builtin_shufflevector(m, m, 0, 1, 2, 3),
                                    (__m128i)__builtin_shufflevector(m, m, 4, 5, 6, 7));
  return _mm_movemask_ps(_mm_castsi128_ps(both)) != 0;
#else
  for (int l = 0; l < 8; ++l)
    if (m[l]) return true;
  return false;
#endif
}
[[gnu::always_inline]] inline V8 vsqrt8(V8 x) {
#if defined(__x86_64__) || defined(__i386__)
  const __m128 lo = _mm_sqrt_ps((__m128)__builtin_shufflevector(x, x, 0, 1, 2, 3));
  const __m128 hi = _mm_sqrt_ps((__m128)__builtin_shufflevector(x, x, 4, 5, 6, 7));
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#else
  V8 out;
  for (int l = 0; l < 8; ++l) out[l] = std::sqrt(x[l]);
  return out;
#endif
}

}  // namespace

// The tables the traversal reads (gi/hierarchy.h's private per-node and per-member records).
template <class Visit, class Shape, class Member, class Radiance>
struct TraversalTables {
  const Visit* visit;
  const Shape* shape;
  const Member* members;
  const Radiance* radiance;
};

// N-lane vectors (GCC does not take a vector size that depends on a template parameter)
template <int N>
struct VectorTypes;
template <>
struct VectorTypes<8> {
  typedef float V __attribute__((vector_size(32)));
  typedef int M __attribute__((vector_size(32)));
  typedef std::uint16_t Q __attribute__((vector_size(16)));
};
template <>
struct VectorTypes<16> {
  typedef float V __attribute__((vector_size(64)));
  typedef int M __attribute__((vector_size(64)));
  typedef std::uint16_t Q __attribute__((vector_size(32)));
};

// The traversal for packets of N lanes (8 or 16).
template <int N>
struct PacketTraversal {
  using V = typename VectorTypes<N>::V;
  using M = typename VectorTypes<N>::M;
  using Q = typename VectorTypes<N>::Q;  // stored weights (PacketCut)

  // A plain broadcast, no arithmetic (-0 stays -0: see gi/hierarchy.cpp's plus_zero)
  [[gnu::always_inline]] static V splat(float x) {
    const V first = {x};
    if constexpr (N == 8) return __builtin_shufflevector(first, first, 0, 0, 0, 0, 0, 0, 0, 0);
    else return __builtin_shufflevector(first, first, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
  }
  [[gnu::always_inline]] static bool any(M m) {
    if constexpr (N == 8) return any8(m);
    else return any8(__builtin_shufflevector(m, m, 0, 1, 2, 3, 4, 5, 6, 7) |
                     __builtin_shufflevector(m, m, 8, 9, 10, 11, 12, 13, 14, 15));
  }
  [[gnu::always_inline]] static V vsqrt(V x) {
    if constexpr (N == 8) {
      return vsqrt8(x);
    } else {
      const V8 lo = vsqrt8(__builtin_shufflevector(x, x, 0, 1, 2, 3, 4, 5, 6, 7));
      const V8 hi = vsqrt8(__builtin_shufflevector(x, x, 8, 9, 10, 11, 12, 13, 14, 15));
      return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    }
  }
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
  [[gnu::always_inline]] static void add_entry(std::uint32_t node, V w, V unit, std::vector<std::uint32_t>& entries,
                                               std::vector<std::uint16_t>& weights) {
    if (!any((M)(w != unit))) {
      entries.push_back(node);
      return;
    }
    entries.push_back(node | PacketCut::kWeighted);
    const V q = w * splat(PacketCut::kWeightOne) + splat(0.5f);  // w in [0, 1]: q in [0.5, 32768.5]
    const Q stored = __builtin_convertvector(__builtin_convertvector(q, M), Q);  // truncation, then exact
    const std::size_t at = weights.size();
    weights.resize(at + N);
    __builtin_memcpy(weights.data() + at, &stored, sizeof(Q));
  }
  // The weights as the evaluation uses them: the stored ones, or the unit weights
  [[gnu::always_inline]] static V entry_weights(const std::uint16_t* q) {
    Q stored;
    __builtin_memcpy(&stored, q, sizeof(Q));
    return __builtin_convertvector(__builtin_convertvector(stored, M), V) * splat(1.0f / PacketCut::kWeightOne);
  }

  // Phase 1, the cut: which clusters are used and which leaves opened, with what lane weights.
  template <class Visit, class Shape, class Member, class Radiance>
  [[gnu::always_inline]] static void find_cut_packet(const TraversalTables<Visit, Shape, Member, Radiance>& tables,
                                                     bool use_clusters, std::span<const std::uint32_t> roots,
                                                     const float* root_weights, std::span<const Sample> receivers,
                                                     PacketCut& cut, std::size_t* counters) {
    const Lanes lanes = load_lanes(receivers);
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
        add_entry(index, w_cluster, unit, cut.clusters, cut.cluster_weights);
      }
      if (!any(w_open > zero)) continue;
      if (node.second_child != kNoChild) {
        PBGI_ASSERT(top + 2 <= kMaxStack);
        stack_node[top] = node.second_child, stack_weight[top++] = w_open;
        stack_node[top] = index + 1, stack_weight[top++] = w_open;
        continue;
      }
      if (counters) counters[1] += node.count;
      add_entry(index, w_open, unit, cut.leaves, cut.leaf_weights);
    }
  }

  // Phase 2: the cut's sums, in its order. Every term of S0, St, Sb is x (n_i . v), x (t_i . v),
  // x (b_i . v) for one x and v, so each lane sums the vector G = sum x v per channel, and takes
  // the three dot products once at the end. The clusters' and the open leaves' members' terms go
  // to two such sums, added at the end.
  template <class Visit, class Shape, class Member, class Radiance>
  [[gnu::always_inline]] static void evaluate_cut_packet(const TraversalTables<Visit, Shape, Member, Radiance>& tables,
                                                         std::span<const Sample> receivers, const PacketCut& cut,
                                                         PacketSums& out) {
    const Lanes lanes = load_lanes(receivers);
    const V px = lanes.px, py = lanes.py, pz = lanes.pz, nx = lanes.nx, ny = lanes.ny, nz = lanes.nz;
    const V zero = {};
    V unit = zero;
    for (std::size_t l = 0; l < receivers.size(); ++l) unit[l] = 1.0f;
    V gx[3] = {zero, zero, zero}, gy[3] = {zero, zero, zero}, gz[3] = {zero, zero, zero};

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
    for (const std::uint32_t entry : cut.clusters) {
      const V w = next_weights(entry, weights);
      const std::uint32_t index = entry & ~PacketCut::kWeighted;
      const Visit& node = tables.visit[index];
      const Shape& shape = tables.shape[index];
      const Radiance& rad = tables.radiance[index];
      const V vx = splat(node.cx) - px, vy = splat(node.cy) - py, vz = splat(node.cz) - pz;
      const V r2 = (vx * vx + vy * vy) + vz * vz;
      const V ci = (nx * vx + ny * vy) + nz * vz;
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
        gx[c] += x * vx;
        gy[c] += x * vy;
        gz[c] += x * vz;
      }
    }

    // Open leaves: their members exactly, as the brute-force kernel does, times the open weight
    V hx[3] = {zero, zero, zero}, hy[3] = {zero, zero, zero}, hz[3] = {zero, zero, zero};
    weights = cut.leaf_weights.data();
    for (const std::uint32_t entry : cut.leaves) {
      const V w_open = next_weights(entry, weights);
      const Visit& node = tables.visit[entry & ~PacketCut::kWeighted];
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const Member& m = tables.members[k];
        const V mx = splat(m.px) - px, my = splat(m.py) - py, mz = splat(m.pz) - pz;
        const V mr2 = (mx * mx + my * my) + mz * mz;
        const V mci = (nx * mx + ny * my) + nz * mz;
        const V mcj = (splat(m.nx) * mx + splat(m.ny) * my) + splat(m.nz) * mz;
        const M faces_receiver = mcj < zero;
        const V cos_j = (V)((M)mcj & 0x7fffffff);
        const V f_all = cos_j / (mr2 * (mr2 + splat(m.a)));
        const V f = (V)((mci > zero) & (M)(f_all * w_open));
        for (int c = 0; c < 3; ++c) {
          const V x = select(faces_receiver, splat(m.front[c]), splat(m.back[c])) * f;
          hx[c] += x * mx;
          hy[c] += x * my;
          hz[c] += x * mz;
        }
      }
    }
    const V tx = lanes.tx, ty = lanes.ty, tz = lanes.tz, bx = lanes.bx, by = lanes.by, bz = lanes.bz;
    for (int c = 0; c < 3; ++c) {
      const V sx = gx[c] + hx[c], sy = gy[c] + hy[c], sz = gz[c] + hz[c];
      const V e0 = (nx * sx + ny * sy) + nz * sz;
      const V et = (tx * sx + ty * sy) + tz * sz;
      const V eb = (bx * sx + by * sy) + bz * sz;
      for (int l = 0; l < N; ++l) {
        out.s0[c][l] = e0[l];
        out.st[c][l] = et[l];
        out.sb[c][l] = eb[l];
      }
    }
  }

};

namespace {

// One function per build and phase, each compiled for its ISA
template <int N, class Tables>
void find_cut_generic(const Tables& tables, bool use_clusters, std::span<const std::uint32_t> roots,
                      const float* root_weights, std::span<const Sample> receivers, PacketCut& cut,
                      std::size_t* counters) {
  PacketTraversal<N>::find_cut_packet(tables, use_clusters, roots, root_weights, receivers, cut, counters);
}
template <int N, class Tables>
void evaluate_cut_generic(const Tables& tables, std::span<const Sample> receivers, const PacketCut& cut,
                          PacketSums& out) {
  PacketTraversal<N>::evaluate_cut_packet(tables, receivers, cut, out);
}

#if defined(__x86_64__) || defined(__i386__)
template <class Tables>
[[gnu::target("avx2")]] void find_cut_avx2(const Tables& tables, bool use_clusters,
                                           std::span<const std::uint32_t> roots, const float* root_weights,
                                           std::span<const Sample> receivers, PacketCut& cut, std::size_t* counters) {
  PacketTraversal<8>::find_cut_packet(tables, use_clusters, roots, root_weights, receivers, cut, counters);
}
template <class Tables>
[[gnu::target("avx2")]] void evaluate_cut_avx2(const Tables& tables, std::span<const Sample> receivers,
                                               const PacketCut& cut, PacketSums& out) {
  PacketTraversal<8>::evaluate_cut_packet(tables, receivers, cut, out);
}
template <class Tables>
[[gnu::target("avx512f,avx512vl")]] void find_cut_avx512(const Tables& tables, bool use_clusters,
                                                         std::span<const std::uint32_t> roots,
                                                         const float* root_weights, std::span<const Sample> receivers,
                                                         PacketCut& cut, std::size_t* counters) {
  PacketTraversal<16>::find_cut_packet(tables, use_clusters, roots, root_weights, receivers, cut, counters);
}
template <class Tables>
[[gnu::target("avx512f,avx512vl")]] void evaluate_cut_avx512(const Tables& tables, std::span<const Sample> receivers,
                                                             const PacketCut& cut, PacketSums& out) {
  PacketTraversal<16>::evaluate_cut_packet(tables, receivers, cut, out);
}
#endif

}  // namespace

HierarchicalEmitters::Build HierarchicalEmitters::pick_build(int vector_width) {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  static const bool has_avx512 = has_avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  if (has_avx512 && (vector_width == 0 || vector_width == 16)) return Build::avx512;
  if (has_avx2 && (vector_width == 0 || vector_width == 8 || vector_width == 16)) return Build::avx2;
#else
  (void)vector_width;
#endif
  return Build::generic;
}

void HierarchicalEmitters::find_cut(std::span<const Sample> receivers, PacketCut& cut) const {
  PBGI_ASSERT(receivers.size() <= packet_size());
  // Per group: the subtree and each lane's dependency on it (0 for empty lanes)
  const std::vector<std::uint32_t>& roots = tree_.group_root();
  constexpr std::size_t kInlineGroups = 8;
  float inline_weights[kInlineGroups * kPacketSize];
  std::vector<float> heap_weights;
  float* root_weights = inline_weights;
  if (roots.size() > kInlineGroups) {
    heap_weights.resize(roots.size() * kPacketSize);
    root_weights = heap_weights.data();
  }
  for (std::size_t g = 0; g < roots.size(); ++g)
    for (std::size_t l = 0; l < kPacketSize; ++l)
      root_weights[g * kPacketSize + l] =
          l < receivers.size() ? dependencies_(receivers[l].group, static_cast<std::uint32_t>(g)) : 0.0f;

  std::size_t counts[3] = {0, 0, 0};
  std::size_t* counters = counting_ ? counts : nullptr;
  const TraversalTables<NodeVisit, NodeShape, Member, NodeRadiance> tables{visit_.data(), shape_.data(),
                                                                           members_.data(), node_radiance_.data()};
  const bool use_clusters = error_ > 0.0f;
  cut.lanes = static_cast<std::uint32_t>(packet_size());
#if defined(__x86_64__) || defined(__i386__)
  if (build_ == Build::avx512)
    find_cut_avx512(tables, use_clusters, roots, root_weights, receivers, cut, counters);
  else if (build_ == Build::avx2)
    find_cut_avx2(tables, use_clusters, roots, root_weights, receivers, cut, counters);
  else
#endif
    find_cut_generic<8>(tables, use_clusters, roots, root_weights, receivers, cut, counters);
  if (counting_) {
    counters_.cluster_evaluations += counts[0];
    counters_.member_evaluations += counts[1];
    counters_.node_visits += counts[2];
  }
}

void HierarchicalEmitters::gather_cut(std::span<const Sample> receivers, const PacketCut& cut,
                                      SampleIrradiance* out) const {
  PBGI_ASSERT(receivers.size() <= packet_size() && cut.lanes == packet_size());
  PacketSums sums;
  const TraversalTables<NodeVisit, NodeShape, Member, NodeRadiance> tables{visit_.data(), shape_.data(),
                                                                           members_.data(), node_radiance_.data()};
#if defined(__x86_64__) || defined(__i386__)
  if (build_ == Build::avx512)
    evaluate_cut_avx512(tables, receivers, cut, sums);
  else if (build_ == Build::avx2)
    evaluate_cut_avx2(tables, receivers, cut, sums);
  else
#endif
    evaluate_cut_generic<8>(tables, receivers, cut, sums);
  for (std::size_t l = 0; l < receivers.size(); ++l)
    for (int c = 0; c < 3; ++c) {
      const float e0 = sums.s0[c][l], et = sums.st[c][l], eb = sums.sb[c][l];
      for (int k = 0; k < 3; ++k) out[l].ir[k][c] = e0 + (kBasisCos[k] * et + kBasisSin[k] * eb);
    }
}

void HierarchicalEmitters::gather_packet(std::span<const Sample> receivers, SampleIrradiance* out) const {
  thread_local PacketCut scratch;
  find_cut(receivers, scratch);
  gather_cut(receivers, scratch, out);
}

}  // namespace pbgi::gi
