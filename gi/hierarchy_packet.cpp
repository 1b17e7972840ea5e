// The packet traversal of gi/hierarchy.h: a packet's cut (find_cut), then its sums (gather_cut).
//
// Vectorisation: one receiver per lane of an N-float GCC vector: N = 16 compiled for AVX-512
// when the CPU has it, else N = 8 compiled for AVX2 and FMA when it has those, else 8 as SSE
// halves. Only element-wise IEEE + - * / sqrt, fused multiply-add (in every build:
// gi/hierarchy_packet_traversal.inc) and compares, so every lane's arithmetic is the same on
// every ISA; and a lane's weights depend on its own receiver only, the other lanes of its packet
// adding exact zeros to its sums, so its result is the same in a packet of 8 or of 16. Members
// and clusters are broadcast to all lanes.
#include <algorithm>
#include <cmath>
#include <type_traits>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "core/error.h"
#include "core/vector_targets.h"
#include "gi/gather_scaling.h"
#include "gi/hierarchy.h"
#include "gi/irradiance_basis.h"
#include "gi/solver.h"

namespace pbgi::gi {
namespace {

// The helpers below, for the generic build's 8 lanes (the AVX2 and AVX-512 copies have their
// own, gi/hierarchy_packet_traversal.inc), are always inlined, so no vector crosses a call;
// GCC warns about their signatures regardless.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef float V8 __attribute__((vector_size(32)));
typedef int M8 __attribute__((vector_size(32)));

// any8() and vsqrt8() use SSE on x86 (part of x86-64, so the generic build has it): one
// movemask instead of eight lane extractions, and sqrtps, which rounds exactly as sqrtss (IEEE),
// instead of eight scalar roots each with an errno check.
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
  const Member* members;    // with the radiance set summed (any for a find)
  const Radiance* radiance;  // of that set (null for a find)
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

#define PBGI_PACKET_TRAVERSAL PacketTraversal
#define PBGI_PACKET_ISA 0
#include "gi/hierarchy_packet_traversal.inc"
#undef PBGI_PACKET_TRAVERSAL
#undef PBGI_PACKET_ISA
#if defined(__x86_64__) || defined(__i386__)
// Every function of the second copy compiled for AVX2 and FMA, of the third for AVX-512
PBGI_TARGET_AVX2_BEGIN
#define PBGI_PACKET_TRAVERSAL PacketTraversal256
#define PBGI_PACKET_ISA 1
#include "gi/hierarchy_packet_traversal.inc"
#undef PBGI_PACKET_TRAVERSAL
#undef PBGI_PACKET_ISA
PBGI_TARGET_END
PBGI_TARGET_AVX512_BEGIN
#define PBGI_PACKET_TRAVERSAL PacketTraversal512
#define PBGI_PACKET_ISA 2
#include "gi/hierarchy_packet_traversal.inc"
#undef PBGI_PACKET_TRAVERSAL
#undef PBGI_PACKET_ISA
PBGI_TARGET_END
#endif

namespace {

// One function per build and phase, each compiled for its ISA
template <class Tables>
void find_cut_generic(const Tables& tables, bool use_clusters, std::uint32_t root, const float* root_weight,
                      std::span<const Sample> receivers, PacketCut& cut, std::size_t* counters) {
  PacketTraversal<8>::find_cut_packet(tables, use_clusters, root, root_weight, receivers, cut, counters);
}
template <bool kEmittingOnly, int kChannels, bool kRows, bool kSecondOrder, class Tables>
void evaluate_cut_generic(const Tables& tables, std::span<const Sample> receivers, const PacketCut& cut,
                          const float* part_weight, PartSums* part_sums, const std::uint8_t* keep, PacketSums& out,
                          const Tables* rows, PacketRowSums* row_out) {
  PacketTraversal<8>::evaluate_cut_packet<kEmittingOnly, kChannels, kRows, kSecondOrder>(
      tables, receivers, cut, part_weight, part_sums, keep, out, rows, row_out);
}

#if defined(__x86_64__) || defined(__i386__)
template <class Tables>
[[gnu::target("avx2,fma")]] void find_cut_avx2(const Tables& tables, bool use_clusters, std::uint32_t root,
                                               const float* root_weight, std::span<const Sample> receivers,
                                               PacketCut& cut, std::size_t* counters) {
  PacketTraversal256<8>::find_cut_packet(tables, use_clusters, root, root_weight, receivers, cut, counters);
}
template <bool kEmittingOnly, int kChannels, bool kRows, bool kSecondOrder, class Tables>
[[gnu::target("avx2,fma")]] void evaluate_cut_avx2(const Tables& tables, std::span<const Sample> receivers,
                                                   const PacketCut& cut, const float* part_weight,
                                                   PartSums* part_sums, const std::uint8_t* keep, PacketSums& out,
                                                   const Tables* rows, PacketRowSums* row_out) {
  PacketTraversal256<8>::evaluate_cut_packet<kEmittingOnly, kChannels, kRows, kSecondOrder>(
      tables, receivers, cut, part_weight, part_sums, keep, out, rows, row_out);
}
template <class Tables>
[[gnu::target("avx512f,avx512vl,avx512dq,avx512bw")]] void find_cut_avx512(const Tables& tables, bool use_clusters,
                                                         std::uint32_t root, const float* root_weight,
                                                         std::span<const Sample> receivers, PacketCut& cut,
                                                         std::size_t* counters) {
  PacketTraversal512<16>::find_cut_packet(tables, use_clusters, root, root_weight, receivers, cut, counters);
}
template <bool kEmittingOnly, int kChannels, bool kRows, bool kSecondOrder, class Tables>
[[gnu::target("avx512f,avx512vl,avx512dq,avx512bw")]] void evaluate_cut_avx512(const Tables& tables, std::span<const Sample> receivers,
                                                             const PacketCut& cut, const float* part_weight,
                                                             PartSums* part_sums, const std::uint8_t* keep,
                                                             PacketSums& out, const Tables* rows, PacketRowSums* row_out) {
  PacketTraversal512<16>::evaluate_cut_packet<kEmittingOnly, kChannels, kRows, kSecondOrder>(
      tables, receivers, cut, part_weight, part_sums, keep, out, rows, row_out);
}
#endif

}  // namespace

HierarchicalEmitters::Build HierarchicalEmitters::pick_build(int vector_width) {
#if defined(__x86_64__) || defined(__i386__)
  if (cpu_has_avx512() && (vector_width == 0 || vector_width == 16)) return Build::avx512;
  if (cpu_has_avx2() && (vector_width == 0 || vector_width == 8 || vector_width == 16)) return Build::avx2;
#else
  (void)vector_width;
#endif
  return Build::generic;
}

void HierarchicalEmitters::find_part_cut(std::span<const Sample> receivers, std::size_t p, PacketCut& cut,
                                         std::size_t* counters) const {
  // Each lane enters the part with weight 1 if it depends on the part's group at all, else 0
  // (and empty lanes 0): the cut depends on which groups a receiver sees, not on how much;
  // the sums scale each part by its weight (evaluate_cut)
  const ClusterTree::Part& part = tree_.parts()[p];
  float root_weight[kPacketSize];
  for (std::size_t l = 0; l < kPacketSize; ++l)
    root_weight[l] = l < receivers.size() && (*dependencies_)(receivers[l].group, part.group) > 0.0f ? 1.0f : 0.0f;
  const TraversalTables<NodeVisit, NodeShape, Member, NodeRadiance> tables{visit_.data(), shape_.data(),
                                                                           geometry().data(), nullptr};
  const bool use_clusters = options_.error > 0.0f;
#if defined(__x86_64__) || defined(__i386__)
  if (build_ == Build::avx512)
    find_cut_avx512(tables, use_clusters, part.root, root_weight, receivers, cut, counters);
  else if (build_ == Build::avx2)
    find_cut_avx2(tables, use_clusters, part.root, root_weight, receivers, cut, counters);
  else
#endif
    find_cut_generic(tables, use_clusters, part.root, root_weight, receivers, cut, counters);
}

void HierarchicalEmitters::find_cut(std::span<const Sample> receivers, PacketCut& cut) const {
  refind_cut(receivers, {}, cut);
}

void HierarchicalEmitters::refind_cut(std::span<const Sample> receivers, std::span<const std::uint8_t> changed,
                                      PacketCut& cut) const {
  PBGI_ASSERT(receivers.size() <= packet_size());
  const std::size_t parts = tree_.parts().size();
  const bool all = changed.empty();
  PBGI_ASSERT(all || (changed.size() == parts && cut.part_ends.size() == parts && cut.lanes == packet_size()));
  std::size_t counts[3] = {0, 0, 0};
  std::size_t* counters = counting_ ? counts : nullptr;
  // In place: the parts before the first changed one stay where they are; the kept parts after
  // it are set aside (the only copy, and none when the changed parts are the last ones, as a
  // group's moving part follows its static part), then every part from it on is found again or
  // put back, in order.
  const std::size_t first = all ? 0 : static_cast<std::size_t>(std::find(changed.begin(), changed.end(), 1) - changed.begin());
  cut.lanes = static_cast<std::uint32_t>(packet_size());
  if (first == parts && !all) return;  // (with no parts at all, the empty cut below)
  const PacketCut::Ends start = first == 0 ? PacketCut::Ends{0, 0, 0, 0} : cut.part_ends[first - 1];
  thread_local PacketCut aside;
  thread_local std::vector<PacketCut::Ends> old_ends;
  // (Arrays copied by resize and std::copy, one memmove each: insert() and assign() would copy a
  // PacketCut::Array element by element through its allocator)
  auto append = [](auto from_begin, auto from_end, auto& to) {
    const std::size_t at = to.size();
    to.resize(at + static_cast<std::size_t>(from_end - from_begin));
    std::copy(from_begin, from_end, to.begin() + static_cast<std::ptrdiff_t>(at));
  };
  if (!all && std::find(changed.begin() + first, changed.end(), 0) != changed.end()) {
    auto set_aside = [&](const auto& from, std::uint32_t begin, auto& to) {
      to.clear();
      append(from.begin() + begin, from.end(), to);
    };
    set_aside(cut.clusters, start.clusters, aside.clusters);
    set_aside(cut.cluster_weights, start.cluster_weights, aside.cluster_weights);
    set_aside(cut.leaves, start.leaves, aside.leaves);
    set_aside(cut.leaf_weights, start.leaf_weights, aside.leaf_weights);
    old_ends = cut.part_ends;
  }
  cut.lanes = static_cast<std::uint32_t>(packet_size());
  cut.clusters.resize(start.clusters);
  cut.cluster_weights.resize(start.cluster_weights);
  cut.leaves.resize(start.leaves);
  cut.leaf_weights.resize(start.leaf_weights);
  cut.part_ends.resize(parts);
  for (std::size_t p = first; p < parts; ++p) {
    if (all || changed[p]) {
      find_part_cut(receivers, p, cut, counters);
    } else {
      // Part p's entries in `aside`: from the end of part p - 1 to its own end, less `start`
      auto put_back = [&](const auto& from, std::uint32_t offset, std::uint32_t begin, std::uint32_t end, auto& to) {
        append(from.begin() + (begin - offset), from.begin() + (end - offset), to);
      };
      const PacketCut::Ends& b = old_ends[p - 1];
      const PacketCut::Ends& e = old_ends[p];
      put_back(aside.clusters, start.clusters, b.clusters, e.clusters, cut.clusters);
      put_back(aside.cluster_weights, start.cluster_weights, b.cluster_weights, e.cluster_weights, cut.cluster_weights);
      put_back(aside.leaves, start.leaves, b.leaves, e.leaves, cut.leaves);
      put_back(aside.leaf_weights, start.leaf_weights, b.leaf_weights, e.leaf_weights, cut.leaf_weights);
    }
    cut.part_ends[p] = {static_cast<std::uint32_t>(cut.clusters.size()),
                        static_cast<std::uint32_t>(cut.cluster_weights.size()),
                        static_cast<std::uint32_t>(cut.leaves.size()),
                        static_cast<std::uint32_t>(cut.leaf_weights.size())};
  }
  if (counting_) {
    counters_.cluster_evaluations += counts[0];
    counters_.member_evaluations += counts[1];
    counters_.node_visits += counts[2];
  }
}

template <bool kEmittingOnly, int kChannels>
void HierarchicalEmitters::evaluate_cut(Radiance set, std::span<const Sample> receivers, const PacketCut& cut,
                                        SampleIrradiance* out, PartSums* part_sums, const std::uint8_t* keep,
                                        RowSums* row_sums) const {
  PBGI_ASSERT(receivers.size() <= packet_size() && cut.lanes == packet_size());
  PBGI_ASSERT(!part_sums || row_sums);  // (PartSums holds the row sums')
  PBGI_ASSERT(kChannels > 0 || (row_sums && set == Radiance::row_sums));
  PBGI_ASSERT(cut.part_ends.size() == tree_.parts().size());
  // Each part's lane weights: the receivers' dependencies on its group (0 in empty lanes)
  thread_local std::vector<float> part_weight;
  part_weight.assign(tree_.parts().size() * kPacketSize, 0.0f);
  for (std::size_t p = 0; p < tree_.parts().size(); ++p)
    for (std::size_t l = 0; l < receivers.size(); ++l)
      part_weight[p * kPacketSize + l] = (*dependencies_)(receivers[l].group, tree_.parts()[p].group);
  using Tables = TraversalTables<NodeVisit, NodeShape, Member, NodeRadiance>;
  auto tables_of = [&](Radiance radiance) {
    const std::vector<Member>& members = members_[static_cast<int>(radiance)];
    const std::vector<NodeRadiance>& node_radiance = node_radiance_[static_cast<int>(radiance)];
    PBGI_ASSERT(members.size() == samples_.size() && node_radiance.size() == visit_.size());  // (set before)
    return Tables{visit_.data(), shape_.data(), members.data(), node_radiance.data()};
  };
  const Tables tables = tables_of(set);
  PacketSums sums;
  PacketRowSums rows;
  // The build's traversal, with or without the row sums' tables
  auto evaluate_with = [&](auto with_rows, auto second_order, const Tables* row_tables) {
    constexpr bool kRows = decltype(with_rows)::value;
    constexpr bool kSecondOrder = decltype(second_order)::value;
#if defined(__x86_64__) || defined(__i386__)
    if (build_ == Build::avx512)
      return evaluate_cut_avx512<kEmittingOnly, kChannels, kRows, kSecondOrder>(
          tables, receivers, cut, part_weight.data(), part_sums, keep, sums, row_tables, &rows);
    if (build_ == Build::avx2)
      return evaluate_cut_avx2<kEmittingOnly, kChannels, kRows, kSecondOrder>(
          tables, receivers, cut, part_weight.data(), part_sums, keep, sums, row_tables, &rows);
#endif
    evaluate_cut_generic<kEmittingOnly, kChannels, kRows, kSecondOrder>(tables, receivers, cut, part_weight.data(),
                                                                        part_sums, keep, sums, row_tables, &rows);
  };
  // (The far field's second-order term for every set but the row sums', gi/hierarchy.h)
  auto evaluate = [&](auto with_rows, const Tables* row_tables) {
    if constexpr (kChannels == 3) {
      if (set != Radiance::row_sums) return evaluate_with(with_rows, std::true_type{}, row_tables);
    }
    evaluate_with(with_rows, std::false_type{}, row_tables);
  };
  if (row_sums) {
    const Tables row_tables = tables_of(Radiance::row_sums);
    evaluate(std::true_type{}, &row_tables);
    for (std::size_t l = 0; l < receivers.size(); ++l) row_sums[l] = {rows.s0[0][l], rows.s0[1][l]};
  } else if constexpr (kChannels > 0) {
    evaluate(std::false_type{}, nullptr);
  }
  if constexpr (kChannels > 0) to_basis(sums, receivers.size(), out);
}

void HierarchicalEmitters::gather_cut(std::span<const Sample> receivers, const PacketCut& cut,
                                      SampleIrradiance* out, Radiance radiance) const {
  evaluate_cut<false, 3>(radiance, receivers, cut, out);
}

void HierarchicalEmitters::gather_cut_emitting(std::span<const Sample> receivers, const PacketCut& cut,
                                               SampleIrradiance* out, Radiance radiance) const {
  evaluate_cut<true, 3>(radiance, receivers, cut, out);
}

void HierarchicalEmitters::gather_cut_row_sums(std::span<const Sample> receivers, const PacketCut& cut, RowSums* out,
                                               std::span<PartSums> parts, std::span<const std::uint8_t> keep) const {
  PBGI_ASSERT(parts.empty() || parts.size() == cut.part_ends.size());
  PBGI_ASSERT(keep.empty() || keep.size() == parts.size());
  evaluate_cut<false, 0>(Radiance::row_sums, receivers, cut, nullptr, parts.empty() ? nullptr : parts.data(),
                         keep.empty() ? nullptr : keep.data(), out);
}

void HierarchicalEmitters::gather_cut_with_row_sums(std::span<const Sample> receivers, const PacketCut& cut,
                                                    RowSums* row_sums, SampleIrradiance* out,
                                                    std::span<PartSums> parts,
                                                    std::span<const std::uint8_t> keep) const {
  PBGI_ASSERT(parts.empty() || parts.size() == cut.part_ends.size());
  PBGI_ASSERT(keep.empty() || keep.size() == parts.size());
  evaluate_cut<false, 3>(Radiance::solve, receivers, cut, out, parts.empty() ? nullptr : parts.data(),
                         keep.empty() ? nullptr : keep.data(), row_sums);
}

void HierarchicalEmitters::to_basis(const PacketSums& sums, std::size_t lanes, SampleIrradiance* out) {
  for (std::size_t l = 0; l < lanes; ++l)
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
