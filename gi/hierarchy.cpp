// The packet traversal of gi/hierarchy.h.
//
// Vectorisation: one receiver per lane of an 8-float GCC vector (compiled for AVX2 when the CPU
// has it, else as two SSE halves); only element-wise IEEE + - * / sqrt and compares, so every
// lane's arithmetic is the same on every ISA. Members and clusters are broadcast to all lanes.
#include "gi/hierarchy.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "gi/form_factor.h"
#include "gi/gather_scaling.h"
#include "gi/irradiance_basis.h"
#include "gi/solver.h"

namespace pbgi::gi {
namespace {

// The helpers below are always inlined, so no vector crosses a call (whose ABI would differ
// between the AVX2 and the generic build); GCC warns about their signatures regardless.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef float V __attribute__((vector_size(32)));
typedef int M __attribute__((vector_size(32)));

constexpr std::size_t kMaxStack = 256;

struct PacketSums {
  float s0[3][kPacketSize], st[3][kPacketSize], sb[3][kPacketSize];
};

}  // namespace

HierarchicalEmitters::HierarchicalEmitters(const ClusterTree& tree, std::span<const Sample> samples,
                                           const HierarchyOptions& options, const GroupDependencies& dependencies,
                                           int vector_width)
    : tree_(tree),
      samples_(samples),
      error_(options.error),
      emitter_error_scale_(options.emitter_error_scale),
      vector_width_(vector_width),
      dependencies_(dependencies) {
  PBGI_ASSERT(tree.sample_count() == samples.size());
  PBGI_ASSERT(options.error >= 0.0f && options.emitter_error_scale > 0.0f);
  members_.resize(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[tree.order()[k]];
    Member& m = members_[k];
    m.px = s.position.x;
    m.py = s.position.y;
    m.pz = s.position.z;
    m.nx = s.normal.x;
    m.ny = s.normal.y;
    m.nz = s.normal.z;
    m.a = s.area / kPiF;
  }
  node_radiance_.resize(tree.nodes().size());
}

void HierarchicalEmitters::set_unit_radiance() {
  for (std::size_t k = 0; k < members_.size(); ++k) {
    Member& m = members_[k];
    const RowSumRadiance unit = row_sum_radiance(samples_[tree_.order()[k]]);
    for (int c = 0; c < 3; ++c) {
      m.front[c] = unit.front[c] * m.a;
      m.back[c] = unit.back[c] * m.a;
    }
  }
  refit_radiance();
}

void HierarchicalEmitters::set_radiance(std::span<const SampleIrradiance> current) {
  PBGI_ASSERT(current.size() == members_.size());
  for (std::size_t k = 0; k < members_.size(); ++k) {
    Member& m = members_[k];
    const Sample& s = samples_[tree_.order()[k]];
    const vec3 r = received_along_normal(current[tree_.order()[k]]);
    const vec3 bp = s.emission + s.reflectance * r;
    const vec3 bm = -s.shadow * r;
    for (int c = 0; c < 3; ++c) {
      m.front[c] = m.a * bp[c];
      m.back[c] = m.a * bm[c];
    }
  }
  refit_radiance();
}

// F_c and K_c bottom-up: leaves sum their members in order, inner nodes add their two children.
void HierarchicalEmitters::refit_radiance() {
  const std::vector<ClusterNode>& nodes = tree_.nodes();
  for (std::size_t i = nodes.size(); i-- > 0;) {
    const ClusterNode& node = nodes[i];
    NodeRadiance& r = node_radiance_[i];
    if (node.leaf()) {
      for (int c = 0; c < 3; ++c) r.front[c] = r.back[c] = vec3(0.0f);
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const Member& m = members_[k];
        const vec3 n(m.nx, m.ny, m.nz);
        for (int c = 0; c < 3; ++c) {
          r.front[c] += m.front[c] * n;
          r.back[c] += m.back[c] * n;
        }
      }
    } else {
      const NodeRadiance& r0 = node_radiance_[node.child[0]];
      const NodeRadiance& r1 = node_radiance_[node.child[1]];
      for (int c = 0; c < 3; ++c) {
        r.front[c] = r0.front[c] + r1.front[c];
        r.back[c] = r0.back[c] + r1.back[c];
      }
    }
  }
}

namespace {

[[gnu::always_inline]] inline V splat(float x) { return V{} + x; }
[[gnu::always_inline]] inline bool any(M m) {
  for (std::size_t l = 0; l < kPacketSize; ++l)
    if (m[l]) return true;
  return false;
}
[[gnu::always_inline]] inline V select(M m, V a, V b) { return (V)((m & (M)a) | (~m & (M)b)); }
[[gnu::always_inline]] inline V clamp01(V x) { return select(x < splat(0.0f), splat(0.0f), select(x > splat(1.0f), splat(1.0f), x)); }
// 0 at x <= lo, 1 at x >= 2 lo, smoothstep between; 1 everywhere when lo == 0.
[[gnu::always_inline]] inline V smooth_ramp(V x, V lo) {
  const V t = clamp01((x - lo) / lo);
  const V s = t * t * (splat(3.0f) - splat(2.0f) * t);
  return select(lo > splat(0.0f), s, splat(1.0f));
}
// smoothstep of x clamped to [0, 1]
[[gnu::always_inline]] inline V smooth_unit(V x) {
  const V t = clamp01(x);
  return t * t * (splat(3.0f) - splat(2.0f) * t);
}
[[gnu::always_inline]] inline V vsqrt(V x) {
  V out;
  for (std::size_t l = 0; l < kPacketSize; ++l) out[l] = std::sqrt(x[l]);
  return out;
}

}  // namespace

// The traversal itself, written once and compiled for two ISAs; see gather_packet below.
template <class Member, class NodeRadiance>
[[gnu::always_inline]] inline void traverse_packet(const std::vector<ClusterNode>& nodes,
                                                   const std::vector<Member>& members,
                                                   const std::vector<NodeRadiance>& radiance, float error,
                                                   float emitter_error_scale, std::span<const std::uint32_t> roots, const float* root_weights,
                                                   std::span<const Sample> receivers, PacketSums& out,
                                                   std::size_t* counters) {
  V px{}, py{}, pz{}, nx{}, ny{}, nz{}, tx{}, ty{}, tz{}, bx{}, by{}, bz{};
  for (std::size_t l = 0; l < receivers.size(); ++l) {
    const Sample& r = receivers[l];
    px[l] = r.position.x, py[l] = r.position.y, pz[l] = r.position.z;
    nx[l] = r.normal.x, ny[l] = r.normal.y, nz[l] = r.normal.z;
    tx[l] = r.tangent.x, ty[l] = r.tangent.y, tz[l] = r.tangent.z;
    bx[l] = r.bitangent.x, by[l] = r.bitangent.y, bz[l] = r.bitangent.z;
  }
  const V zero = {};
  V s0[3] = {zero, zero, zero}, st[3] = {zero, zero, zero}, sb[3] = {zero, zero, zero};
  // r_full = radius / error: t_distance ramps over r2 in [r_full^2 / 4, r_full^2]
  const float emitter_error = error * emitter_error_scale;
  const float inv_error2 = error > 0.0f ? 1.0f / (error * error) : 0.0f;
  const float inv_emitter_error2 = error > 0.0f ? 1.0f / (emitter_error * emitter_error) : 0.0f;

  struct Entry {
    std::uint32_t node;
    V weight;
  };
  Entry stack[kMaxStack];
  std::size_t top = 0;
  for (std::size_t g = roots.size(); g-- > 0;) {
    V w;
    for (std::size_t l = 0; l < kPacketSize; ++l) w[l] = root_weights[g * kPacketSize + l];
    if (roots[g] != kNoChild && any(w > zero)) stack[top++] = {roots[g], w};
  }

  while (top > 0) {
    const Entry entry = stack[--top];
    const ClusterNode& node = nodes[entry.node];
    const V w = entry.weight;
    if (counters) ++counters[2];
    const V vx = splat(node.centre.x) - px, vy = splat(node.centre.y) - py, vz = splat(node.centre.z) - pz;
    const V r2 = (vx * vx + vy * vy) + vz * vz;
    const V ci = (nx * vx + ny * vy) + nz * vz;

    // The cluster's weight t (gi/hierarchy.h): distance, receiver horizon, emitter horizon.
    // Most visited nodes are too close for any lane; they skip the horizon tests.
    V t = zero;
    const V radius = splat(node.radius);
    const V full2 = radius * radius * splat(node.emissive ? inv_emitter_error2 : inv_error2);
    const V t_distance = smooth_ramp(r2 - splat(0.25f) * full2, splat(0.75f) * full2);
    if (error > 0.0f && any(t_distance > zero)) {
      const float node_error = node.emissive ? emitter_error : error;
      // Receiver side. The members' heights over the receiver's tangent plane lie in hc -+ he
      // (their box). Members on the minority side (behind the receiver while the centre is in
      // front, or the reverse) are misjudged by the cluster; the error they cause, relative to
      // the cluster's share, is at most (minority height) / r, so the cluster stays in full use
      // while that angle is below error / 4 and not at all from `error` on.
      const V r = vsqrt(r2);
      const V inv_error_r = splat(4.0f / 3.0f) / (splat(node_error) * r);
      const V hc = (nx * (splat(node.box_centre.x) - px) + ny * (splat(node.box_centre.y) - py)) +
                   nz * (splat(node.box_centre.z) - pz);
      const V abs_nx = (V)((M)nx & 0x7fffffff), abs_ny = (V)((M)ny & 0x7fffffff), abs_nz = (V)((M)nz & 0x7fffffff);
      const V he = (abs_nx * splat(node.box_half.x) + abs_ny * splat(node.box_half.y)) + abs_nz * splat(node.box_half.z);
      const V minority = select(hc >= zero, zero - (hc - he), hc + he);
      const V t_receiver = splat(1.0f) - smooth_unit(minority * inv_error_r - splat(1.0f / 3.0f));
      // Emitter side. Each member's n_j . v_j differs from the centre's n_C . v by at most
      // sigma = sin theta (r + radius) + thickness; members may face the receiver with the
      // other side only while |n_C . v| < sigma, and then by at most sigma - |n_C . v|: the
      // same angle test as above
      const V cj = (splat(node.normal.x) * vx + splat(node.normal.y) * vy) + splat(node.normal.z) * vz;
      const V cj_abs = (V)((M)cj & 0x7fffffff);
      const V sigma = splat(node.cone_sin) * (r + radius) + splat(node.thickness);
      const V t_emitter = splat(1.0f) - smooth_unit((sigma - cj_abs) * inv_error_r - splat(1.0f / 3.0f));
      t = (t_distance * t_receiver) * t_emitter;
      t = select(r2 > zero, t, zero);
    }
    const V w_cluster = w * t;
    const V w_open = w - w_cluster;

    if (any(w_cluster > zero)) {
      if (counters) ++counters[0];
      const NodeRadiance& rad = radiance[entry.node];
      const V cj = (splat(node.normal.x) * vx + splat(node.normal.y) * vy) + splat(node.normal.z) * vz;
      const M in_front = cj < zero;
      const V f = w_cluster / (r2 * (r2 + splat(node.a)));
      const V fm = (V)((ci > zero) & (M)f);
      const V ti = (tx * vx + ty * vy) + tz * vz;
      const V bi = (bx * vx + by * vy) + bz * vz;
      for (int c = 0; c < 3; ++c) {
        const vec3& fr = rad.front[c];
        const vec3& bk = rad.back[c];
        const V lf = zero - ((splat(fr.x) * vx + splat(fr.y) * vy) + splat(fr.z) * vz);
        const V lb = (splat(bk.x) * vx + splat(bk.y) * vy) + splat(bk.z) * vz;
        const V x = select(in_front, lf, lb) * fm;
        s0[c] += x * ci;
        st[c] += x * ti;
        sb[c] += x * bi;
      }
    }
    if (!any(w_open > zero)) continue;
    if (!node.leaf()) {
      PBGI_ASSERT(top + 2 <= kMaxStack);
      stack[top++] = {node.child[1], w_open};
      stack[top++] = {node.child[0], w_open};
      continue;
    }
    // Open leaf: its members exactly, as the brute-force kernel does, times w_open
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      if (counters) ++counters[1];
      const Member& m = members[k];
      const V mx = splat(m.px) - px, my = splat(m.py) - py, mz = splat(m.pz) - pz;
      const V mr2 = (mx * mx + my * my) + mz * mz;
      const V mci = (nx * mx + ny * my) + nz * mz;
      const V mti = (tx * mx + ty * my) + tz * mz;
      const V mbi = (bx * mx + by * my) + bz * mz;
      const V mcj = (splat(m.nx) * mx + splat(m.ny) * my) + splat(m.nz) * mz;
      const M faces_receiver = mcj < zero;
      const V cos_j = (V)((M)mcj & 0x7fffffff);
      const V f_all = cos_j / (mr2 * (mr2 + splat(m.a)));
      const V f = (V)((mci > zero) & (M)(f_all * w_open));
      for (int c = 0; c < 3; ++c) {
        const V x = select(faces_receiver, splat(m.front[c]), splat(m.back[c])) * f;
        s0[c] += x * mci;
        st[c] += x * mti;
        sb[c] += x * mbi;
      }
    }
  }
  for (int c = 0; c < 3; ++c)
    for (std::size_t l = 0; l < kPacketSize; ++l) {
      out.s0[c][l] = s0[c][l];
      out.st[c][l] = st[c][l];
      out.sb[c][l] = sb[c][l];
    }
}

namespace {

template <class Member, class NodeRadiance>
void traverse_generic(const std::vector<ClusterNode>& nodes, const std::vector<Member>& members,
                      const std::vector<NodeRadiance>& radiance, float error, float emitter_error_scale,
                      std::span<const std::uint32_t> roots, const float* root_weights, std::span<const Sample> receivers, PacketSums& out,
                      std::size_t* counters) {
  traverse_packet(nodes, members, radiance, error, emitter_error_scale, roots, root_weights, receivers, out, counters);
}

#if defined(__x86_64__) || defined(__i386__)
template <class Member, class NodeRadiance>
[[gnu::target("avx2")]] void traverse_avx2(const std::vector<ClusterNode>& nodes, const std::vector<Member>& members,
                                           const std::vector<NodeRadiance>& radiance, float error,
                                           float emitter_error_scale, std::span<const std::uint32_t> roots,
                                           const float* root_weights,
                                           std::span<const Sample> receivers, PacketSums& out, std::size_t* counters) {
  traverse_packet(nodes, members, radiance, error, emitter_error_scale, roots, root_weights, receivers, out, counters);
}
#endif

}  // namespace

void HierarchicalEmitters::gather_packet(std::span<const Sample> receivers, SampleIrradiance* out) const {
  PBGI_ASSERT(receivers.size() <= kPacketSize);
  // Per group: the subtree and each lane's dependency on it (0 for empty lanes)
  const std::vector<std::uint32_t>& roots = tree_.group_root();
  std::vector<float> root_weights(roots.size() * kPacketSize, 0.0f);
  for (std::size_t g = 0; g < roots.size(); ++g)
    for (std::size_t l = 0; l < receivers.size(); ++l)
      root_weights[g * kPacketSize + l] = dependencies_(receivers[l].group, static_cast<std::uint32_t>(g));

  PacketSums sums;
  std::size_t counts[3] = {0, 0, 0};
  std::size_t* counters = counting_ ? counts : nullptr;
#if defined(__x86_64__) || defined(__i386__)
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  if (has_avx2 && (vector_width_ == 0 || vector_width_ == 8))
    traverse_avx2(tree_.nodes(), members_, node_radiance_, error_, emitter_error_scale_, roots, root_weights.data(), receivers, sums,
                  counters);
  else
#endif
    traverse_generic(tree_.nodes(), members_, node_radiance_, error_, emitter_error_scale_, roots, root_weights.data(), receivers, sums,
                     counters);
  if (counting_) {
    counters_.cluster_evaluations += counts[0];
    counters_.member_evaluations += counts[1];
    counters_.node_visits += counts[2];
  }
  for (std::size_t l = 0; l < receivers.size(); ++l)
    for (int c = 0; c < 3; ++c) {
      const float e0 = sums.s0[c][l], et = sums.st[c][l], eb = sums.sb[c][l];
      for (int k = 0; k < 3; ++k) out[l].ir[k][c] = e0 + (kBasisCos[k] * et + kBasisSin[k] * eb);
    }
}

std::size_t HierarchicalEmitters::memory_bytes() const {
  return members_.capacity() * sizeof(Member) + node_radiance_.capacity() * sizeof(NodeRadiance);
}

}  // namespace pbgi::gi
