#include "gi/subsurface.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/detmath.h"
#include "core/detmath_lanes.h"
#include "core/vector_targets.h"
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace pbgi::gi {
namespace {

// The profile's evaluations (12 exponentials per pair of samples, two thirds of the gather's
// time when scalar) on four or eight lanes where the CPU has AVX2 or AVX-512: each lane the
// bits of dipole_disk_integral and dipole_profile_derivatives (gi/subsurface_lanes.inc), so the
// gather's result does not depend on the CPU.
#pragma GCC diagnostic ignored "-Wpsabi"  // (vectors cross no call: the lanes' helpers are inlined)
#if defined(__x86_64__) || defined(__i386__)
PBGI_TARGET_AVX2_BEGIN
#define PBGI_DETMATH_LANES DetmathLanes256
#define PBGI_SUBSURFACE_LANES SubsurfaceLanes256
#define PBGI_SUBSURFACE_ISA 1
#include "core/detmath_lanes.inc"
#include "gi/subsurface_lanes.inc"
#undef PBGI_DETMATH_LANES
#undef PBGI_SUBSURFACE_LANES
#undef PBGI_SUBSURFACE_ISA
PBGI_TARGET_END
PBGI_TARGET_AVX512_BEGIN
#define PBGI_DETMATH_LANES DetmathLanes512
#define PBGI_SUBSURFACE_LANES SubsurfaceLanes512
#define PBGI_SUBSURFACE_ISA 2
#include "core/detmath_lanes.inc"
#include "gi/subsurface_lanes.inc"
#undef PBGI_DETMATH_LANES
#undef PBGI_SUBSURFACE_LANES
#undef PBGI_SUBSURFACE_ISA
PBGI_TARGET_END
#endif

// The scalar evaluations, where neither is there (and the lanes' reference)
void disk_integrals_scalar(const DipoleRgb& medium, std::size_t n, const double* h, const double* rho, double* w) {
  for (int c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < n; ++k) w[c * n + k] = dipole_disk_integral(medium.channel[c], h[k], rho[k]);
}
void profile_derivatives_scalar(const DipoleRgb& medium, std::size_t n, const double* r, double* value,
                                double* first, double* second) {
  for (int c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < n; ++k)
      dipole_profile_derivatives(medium.channel[c], r[k], value[c * n + k], first[c * n + k], second[c * n + k]);
}

// For n (a multiple of `lanes`) distances h or r: disk_integrals(medium, n, h, rho, w) sets
// w[c * n + k] = dipole_disk_integral(channel c, h[k], rho[k]); profile_derivatives(medium, n,
// r, value, first, second) the channels' dipole_profile_derivatives at r[k], in the same layout
struct ProfileKernels {
  void (*disk_integrals)(const DipoleRgb&, std::size_t, const double*, const double*, double*);
  void (*profile_derivatives)(const DipoleRgb&, std::size_t, const double*, double*, double*, double*);
  std::size_t lanes;
  std::size_t padded(std::size_t n) const { return (n + lanes - 1) / lanes * lanes; }
};
ProfileKernels profile_kernels(SubsurfaceBuild build) {
#if defined(__x86_64__) || defined(__i386__)
  if (cpu_has_avx512() && (build == SubsurfaceBuild::best || build == SubsurfaceBuild::avx512))
    return {SubsurfaceLanes512<8>::disk_integrals, SubsurfaceLanes512<8>::profile_derivatives, 8};
  if (cpu_has_avx2() && build != SubsurfaceBuild::scalar)
    return {SubsurfaceLanes256<4>::disk_integrals, SubsurfaceLanes256<4>::profile_derivatives, 4};
#else
  (void)build;
#endif
  return {disk_integrals_scalar, profile_derivatives_scalar, 1};
}

constexpr std::size_t kReceiversPerTask = 32;
constexpr double kCutoffExponent = 20.0;
constexpr std::size_t kSourceLeafSize = 8;
// The blend where a cluster takes over from its children: from r_full to sqrt(1 + kBlend) r_full
constexpr double kBlend = 0.3;

// A source sample as the gather reads it.
struct Source {
  dvec3 position;
  double radius;  // of the disk of area A_j
  dvec3 irradiance;
  double area;
  dvec3 normal;
};

// A node of a set's source tree: its members' power sum_j E_j A_j per channel, placed at their
// power-weighted centre (the sum of the three channels weights), the power-weighted second
// moment of its members' disks about that centre (C, below), and a sphere about the centre that
// holds every member's disk.
struct SourceNode {
  dvec3 centre;
  double radius = 0;
  dvec3 power{0.0};
  double moment[6] = {};  // C: xx, xy, xz, yy, yz, zz
  std::uint32_t first = 0, count = 0;  // members: sources[first .. first + count)
  std::uint32_t second_child = 0;      // 0 for a leaf; the first child is the next node (pre-order)
};

double cutoff_distance(const DipoleRgb& medium) {
  double r = 0;
  for (const Dipole& d : medium.channel) {
    if (!(d.sigma_tr > 0)) return std::numeric_limits<double>::infinity();
    r = std::max(r, d.z_v + kCutoffExponent / d.sigma_tr);
  }
  return r;
}

// Sorts `sources` along a Morton curve of their positions (21 bits per axis in their bounding
// box; ties in set order) and builds the tree top-down as gi/cluster_tree.h does: a run of more
// than kSourceLeafSize splits at the highest Morton bit in which its ends differ (in the middle
// if none), nodes parents first. A pure function of the sources.
std::vector<SourceNode> build_source_tree(std::vector<Source>& sources) {
  std::vector<SourceNode> nodes;
  if (sources.empty()) return nodes;
  dvec3 lo = sources[0].position, hi = lo;
  for (const Source& s : sources) lo = glm::min(lo, s.position), hi = glm::max(hi, s.position);
  auto spread = [](std::uint64_t v) {  // the low 21 bits of v, two zero bits between each
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(sources.size());
  for (std::uint32_t i = 0; i < sources.size(); ++i) {
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      const double u = extent > 0 ? (sources[i].position[a] - lo[a]) / extent : 0.0;
      key |= spread(static_cast<std::uint64_t>(std::clamp(u, 0.0, 1.0) * 2097151.0)) << a;
    }
    keys[i] = {key, i};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Source> sorted(sources.size());
  for (std::size_t i = 0; i < keys.size(); ++i) sorted[i] = sources[keys[i].second];
  sources.swap(sorted);

  // A member's weight in its node's centre and moment: its power, the three channels summed
  auto power_of = [](const Source& s) {
    return (s.irradiance.x * s.area + s.irradiance.y * s.area) + s.irradiance.z * s.area;
  };
  // Top-down, then each node's power, centre, moment and radius from its members, in order (the
  // same sums at any depth)
  auto build = [&](auto&& self, std::uint32_t first, std::uint32_t last) -> std::uint32_t {
    const auto index = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back({});
    nodes[index].first = first, nodes[index].count = last - first;
    if (last - first > kSourceLeafSize) {
      const std::uint64_t differ = keys[first].first ^ keys[last - 1].first;
      std::uint32_t split = first + (last - first) / 2;
      if (differ != 0) {
        const std::uint64_t bit = std::uint64_t{1} << (63 - __builtin_clzll(differ));
        split = static_cast<std::uint32_t>(
            std::partition_point(keys.begin() + first, keys.begin() + last,
                                 [&](const auto& k) { return (k.first & bit) == 0; }) - keys.begin());
      }
      self(self, first, split);
      nodes[index].second_child = self(self, split, last);
    }
    SourceNode& node = nodes[index];
    double weight = 0;
    dvec3 weighted(0.0), plain(0.0);
    for (std::uint32_t j = first; j < last; ++j) {
      const Source& s = sources[j];
      node.power += s.irradiance * s.area;
      weight += power_of(s);
      weighted += power_of(s) * s.position;
      plain += s.position;
    }
    node.centre = weight > 0 ? weighted / weight : plain / double(last - first);
    // C = sum_j w_j (d_j d_j^T + rho_j^2 / 4 (I - n_j n_j^T)) / sum_j w_j, d_j = x_j - centre: the
    // members' spread and each disk's own (a uniform disk of radius rho has rho^2 / 4 along
    // each axis of its plane)
    for (std::uint32_t j = first; j < last; ++j) {
      const Source& s = sources[j];
      const dvec3 d = s.position - node.centre;
      node.radius = std::max(node.radius, glm::length(d) + s.radius);
      if (!(weight > 0)) continue;
      const double w = power_of(s) / weight;
      const double disk = 0.25 * s.radius * s.radius;
      const dvec3& n = s.normal;
      node.moment[0] += w * (d.x * d.x + disk * (1.0 - n.x * n.x));
      node.moment[1] += w * (d.x * d.y - disk * n.x * n.y);
      node.moment[2] += w * (d.x * d.z - disk * n.x * n.z);
      node.moment[3] += w * (d.y * d.y + disk * (1.0 - n.y * n.y));
      node.moment[4] += w * (d.y * d.z - disk * n.y * n.z);
      node.moment[5] += w * (d.z * d.z + disk * (1.0 - n.z * n.z));
    }
    return index;
  };
  build(build, 0, static_cast<std::uint32_t>(sources.size()));
  return nodes;
}

// A receiver's terms, listed in the order it adds them, then evaluated on the kernels' lanes
// all at once and added in that order: the bits of adding each as it is reached.
struct Terms {
  // Source pairs: the source, its distance, its disk's radius, its weight
  std::vector<std::uint32_t> pair_source;
  std::vector<double> pair_h, pair_rho, pair_weight;
  // Clusters: the node, its distance, u.Cu and tr C - u.Cu (sum's second-order term), its weight
  std::vector<std::uint32_t> cluster_node;
  std::vector<double> cluster_r, cluster_along, cluster_across, cluster_weight;
  // The order: a pair's index, or ~ a cluster's
  std::vector<std::int64_t> order;
  std::vector<double> w, value, first, second;  // the profile's evaluations

  void clear() {
    pair_source.clear(), pair_h.clear(), pair_rho.clear(), pair_weight.clear();
    cluster_node.clear(), cluster_r.clear(), cluster_along.clear(), cluster_across.clear(), cluster_weight.clear();
    order.clear();
  }
  // Sources [first, last) of a set within the cut-off, exactly: each its irradiance times the
  // profile over its disk, times `weight`
  void add_sources(std::span<const Source> sources, std::size_t first, std::size_t last, const dvec3& x,
                   double cutoff, double weight) {
    for (std::size_t j = first; j < last; ++j) {
      const double r = glm::length(x - sources[j].position);
      if (r > cutoff) continue;
      order.push_back(static_cast<std::int64_t>(pair_h.size()));
      pair_source.push_back(static_cast<std::uint32_t>(j));
      pair_h.push_back(r), pair_rho.push_back(sources[j].radius), pair_weight.push_back(weight);
    }
  }
  // Node `node` standing for its members with `weight`, at distance r, with u.Cu = along
  void add_cluster(std::uint32_t node, const double* moment, double r, double along, double weight) {
    order.push_back(~static_cast<std::int64_t>(cluster_r.size()));
    cluster_node.push_back(node);
    cluster_r.push_back(r), cluster_along.push_back(along);
    cluster_across.push_back((moment[0] + moment[3] + moment[5]) - along), cluster_weight.push_back(weight);
  }
  // The listed terms' sum
  dvec3 sum(const ProfileKernels& kernels, const DipoleRgb& medium, std::span<const Source> sources,
            std::span<const SourceNode> tree) {
    const std::size_t pairs = kernels.padded(pair_h.size());
    pair_h.resize(pairs, 1.0), pair_rho.resize(pairs, 0.0);  // (the padding: any finite h > 0)
    w.resize(3 * pairs);
    kernels.disk_integrals(medium, pairs, pair_h.data(), pair_rho.data(), w.data());
    const std::size_t clusters = kernels.padded(cluster_r.size());
    cluster_r.resize(clusters, 1.0);
    value.resize(3 * clusters), first.resize(3 * clusters), second.resize(3 * clusters);
    kernels.profile_derivatives(medium, clusters, cluster_r.data(), value.data(), first.data(), second.data());
    dvec3 out(0.0);
    for (const std::int64_t e : order) {
      if (e >= 0) {
        const Source& src = sources[pair_source[e]];
        for (int c = 0; c < 3; ++c)
          out[c] += pair_weight[e] * (src.irradiance[c] * w[c * pairs + static_cast<std::size_t>(e)]);
      } else {
        // The members' sum to second order about the centre: P_c (R_d(r) + 1/2 tr(H C)), H the
        // Hessian of R_d(|x - y|) in y: R_d'' along u = (x - c) / r, R_d' / r across it, so
        // 1/2 (R_d'' u.Cu + R_d' / r (tr C - u.Cu)). (The first order vanishes about the
        // power-weighted centre.)
        const auto k = static_cast<std::size_t>(~e);
        const SourceNode& node = tree[cluster_node[k]];
        for (int c = 0; c < 3; ++c) {
          const std::size_t at = c * clusters + k;
          const double profile =
              value[at] + 0.5 * (second[at] * cluster_along[k] + first[at] / cluster_r[k] * cluster_across[k]);
          out[c] += cluster_weight[k] * (node.power[c] * profile);
        }
      }
    }
    return out;
  }
};

}  // namespace

std::vector<TranslucentSet> translucent_sets(const scenes::Scene& scene, const SampledScene& sampled) {
  std::vector<TranslucentSet> sets;
  std::vector<std::size_t> set_of_material(scene.materials.size(), SIZE_MAX);
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    const std::uint32_t material = sampled.primitives[p].material;
    if (!scene.materials[material].subsurface) continue;
    if (set_of_material[material] == SIZE_MAX) {
      set_of_material[material] = sets.size();
      sets.push_back({make_dipole(*scene.materials[material].subsurface), {}, material});
    }
    std::vector<std::uint32_t>& members = sets[set_of_material[material]].samples;
    const auto vertices = static_cast<std::uint32_t>(sampled.primitives[p].positions.size());
    for (std::uint32_t v = 0; v < vertices; ++v) members.push_back(sampled.first_sample[p] + v);
    if (sampled.back_first_sample[p] != kNoBackSamples)
      for (std::uint32_t v = 0; v < vertices; ++v) members.push_back(sampled.back_first_sample[p] + v);
  }
  return sets;
}

std::vector<vec3> subsurface_exitance(std::span<const Sample> samples, std::span<const SampleIrradiance> irradiance,
                                      std::span<const TranslucentSet> sets, ThreadPool& pool, double error,
                                      SubsurfaceBuild build) {
  std::vector<vec3> exitance(samples.size(), vec3(0.0f));
  const ProfileKernels kernels = profile_kernels(build);
  // Each set's lit sources, in set order, and (hierarchical) their tree, sorted along it
  std::vector<std::vector<Source>> sources(sets.size());
  std::vector<std::vector<SourceNode>> trees(sets.size());
  struct Task {
    std::size_t set, begin, end;
  };
  std::vector<Task> tasks;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    for (std::uint32_t j : sets[s].samples) {
      const vec3 e = glm::max(received_along_normal(irradiance[j]), vec3(0.0f));
      if (e == vec3(0.0f)) continue;  // adds exactly 0
      const double area = samples[j].area;
      sources[s].push_back(
          {dvec3(samples[j].position), std::sqrt(area / detmath::kPi), dvec3(e), area, dvec3(samples[j].normal)});
    }
    if (error > 0) trees[s] = build_source_tree(sources[s]);
    for (std::size_t b = 0; b < sets[s].samples.size(); b += kReceiversPerTask)
      tasks.push_back({s, b, std::min(b + kReceiversPerTask, sets[s].samples.size())});
  }
  // Each receiver sums the dipole-weighted irradiance of its set's sources (Terms).
  pool.parallel_for(tasks.size(), [&](std::size_t t, unsigned) {
    const Task& task = tasks[t];
    const TranslucentSet& set = sets[task.set];
    const double cutoff = cutoff_distance(set.medium);
    const std::vector<Source>& set_sources = sources[task.set];
    const std::vector<SourceNode>& tree = trees[task.set];
    struct Pending {
      std::uint32_t node;
      double weight;
    };
    std::vector<Pending> stack;
    thread_local Terms terms;  // (one per thread, its vectors kept from receiver to receiver)
    for (std::size_t k = task.begin; k < task.end; ++k) {
      const std::uint32_t i = set.samples[k];
      const dvec3 x = dvec3(samples[i].position);
      terms.clear();
      if (tree.empty()) {
        terms.add_sources(set_sources, 0, set_sources.size(), x, cutoff, 1.0);
      } else {
        // Depth first, first child first. A node stands for its members with weight t, a
        // smoothstep of r^2 from r_full^2 to (1 + kBlend) r_full^2 (r_full = radius / error, so the
        // receiver is outside its sphere), and its children take the rest, 1 - t: the result is a
        // continuous function of the positions. A node wholly beyond the cut-off is skipped, as
        // brute force skips each of its members.
        stack.assign(1, {0, 1.0});
        while (!stack.empty()) {
          const Pending p = stack.back();
          stack.pop_back();
          const SourceNode& node = tree[p.node];
          const double r2 = glm::dot(x - node.centre, x - node.centre);
          const double reach = cutoff + node.radius;
          if (r2 > reach * reach) continue;
          // (A node of zero radius, all its members on one point, is used at any r > 0: the
          // ramp is then infinite, not NaN)
          const double r_full2 = (node.radius / error) * (node.radius / error);
          const double ramp = r2 > r_full2 ? std::min(1.0, (r2 - r_full2) / (kBlend * r_full2)) : 0.0;
          const double use = ramp * ramp * (3.0 - 2.0 * ramp);
          if (use > 0) {
            // (Terms::sum's second-order term needs u.Cu)
            const double r = std::sqrt(r2);
            const dvec3 u = (x - node.centre) / r;
            const double* m = node.moment;
            const double along = (u.x * (m[0] * u.x + m[1] * u.y + m[2] * u.z) +
                                  u.y * (m[1] * u.x + m[3] * u.y + m[4] * u.z)) +
                                 u.z * (m[2] * u.x + m[4] * u.y + m[5] * u.z);  // u.Cu
            terms.add_cluster(p.node, m, r, along, p.weight * use);
          }
          if (use >= 1) continue;
          const double rest = p.weight * (1.0 - use);
          if (node.second_child == 0) {
            terms.add_sources(set_sources, node.first, node.first + node.count, x, cutoff, rest);
          } else {
            stack.push_back({node.second_child, rest});
            stack.push_back({p.node + 1, rest});
          }
        }
      }
      exitance[i] = vec3(terms.sum(kernels, set.medium, set_sources, tree));
    }
  });
  return exitance;
}

void subsurface_disk_integrals(SubsurfaceBuild build, const DipoleRgb& medium, std::span<const double> h,
                               std::span<const double> rho, std::span<double> w) {
  const ProfileKernels kernels = profile_kernels(build);
  const std::size_t n = h.size(), padded = kernels.padded(n);
  std::vector<double> hp(padded, 1.0), rhop(padded, 0.0), wp(3 * padded);
  std::copy(h.begin(), h.end(), hp.begin());
  std::copy(rho.begin(), rho.end(), rhop.begin());
  kernels.disk_integrals(medium, padded, hp.data(), rhop.data(), wp.data());
  for (int c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < n; ++k) w[c * n + k] = wp[c * padded + k];
}

void subsurface_profile_derivatives(SubsurfaceBuild build, const DipoleRgb& medium, std::span<const double> r,
                                    std::span<double> value, std::span<double> first, std::span<double> second) {
  const ProfileKernels kernels = profile_kernels(build);
  const std::size_t n = r.size(), padded = kernels.padded(n);
  std::vector<double> rp(padded, 1.0), vp(3 * padded), fp(3 * padded), sp(3 * padded);
  std::copy(r.begin(), r.end(), rp.begin());
  kernels.profile_derivatives(medium, padded, rp.data(), vp.data(), fp.data(), sp.data());
  for (int c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < n; ++k)
      value[c * n + k] = vp[c * padded + k], first[c * n + k] = fp[c * padded + k], second[c * n + k] = sp[c * padded + k];
}

}  // namespace pbgi::gi
