#include "gi/hierarchical_solver.h"

#include <algorithm>

#include "gi/hierarchy.h"
#include "gi/jacobi.h"

namespace pbgi::gi {
namespace {

std::size_t group_count(std::span<const Sample> samples, const GroupDependencies& dependencies) {
  std::size_t groups = std::max<std::size_t>(1, dependencies.groups);
  for (const Sample& s : samples) groups = std::max<std::size_t>(groups, std::size_t{s.group} + 1);
  return groups;
}

// Receiver packets: `packets` lists runs [first, first + count) of receiver positions k, at most
// kPacketSize long; receiver k is samples[index(k)].
struct PacketRange {
  std::uint32_t first, count;
};

std::vector<PacketRange> fixed_packets(std::size_t n) {
  std::vector<PacketRange> packets;
  for (std::size_t k = 0; k < n; k += kPacketSize)
    packets.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(std::min(kPacketSize, n - k))});
  return packets;
}

// The tree's leaves: compact runs of at most kLeafSize = kPacketSize samples in tree order, so a
// packet's receivers are neighbours and share most of their cut.
std::vector<PacketRange> leaf_packets(const ClusterTree& tree) {
  static_assert(kLeafSize <= kPacketSize);
  std::vector<PacketRange> packets;
  for (const ClusterNode& node : tree.nodes())
    if (node.leaf()) packets.push_back({node.first, node.count});
  return packets;
}

// Gathers (unscaled) for one packet: sums[l] for receiver samples[index(packet.first + l)],
// whose index lands in receiver_index[l].
template <class Index>
void gather_packet_at(const PacketRange& packet, std::span<const Sample> samples, Index index,
                      const HierarchicalEmitters& emitters, SampleIrradiance (&sums)[kPacketSize],
                      std::size_t (&receiver_index)[kPacketSize]) {
  Sample receivers[kPacketSize];
  for (std::uint32_t l = 0; l < packet.count; ++l) {
    receiver_index[l] = index(packet.first + l);
    receivers[l] = samples[receiver_index[l]];
  }
  emitters.gather_packet(std::span<const Sample>(receivers, packet.count), sums);
}

// 1 / max(1, net form-factor sum) per receiver (gi/solver.h "Net form-factor sums"), through the tree.
template <class Index>
std::vector<float> net_sum_scales(std::span<const Sample> receivers, const std::vector<PacketRange>& packets,
                                  Index index, HierarchicalEmitters& emitters, ThreadPool& pool) {
  const std::size_t n = receivers.size();
  std::vector<float> scale(n, 1.0f);
  emitters.set_unit_radiance();
  pool.parallel_for(packets.size(), [&](std::size_t p, unsigned) {
    SampleIrradiance sums[kPacketSize];
    std::size_t packet_index[kPacketSize];
    gather_packet_at(packets[p], receivers, index, emitters, sums, packet_index);
    for (std::size_t l = 0; l < packets[p].count; ++l) {
      const float form_factor_sum = received_along_normal(sums[l]).x;
      if (form_factor_sum > 1.0f) scale[packet_index[l]] = 1.0f / form_factor_sum;
    }
  });
  return scale;
}

}  // namespace

void HierarchicalSolver::prepare_tree(std::span<const Sample> samples, std::size_t groups) {
  if (built_ && tree_.sample_count() == samples.size() && groups_ == groups) {
    tree_.refit(samples);
    ++refits_;
    return;
  }
  tree_.build(samples, groups);
  groups_ = groups;
  built_ = true;
  ++builds_;
}

SolveResult HierarchicalSolver::solve(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool,
                                      const IterationCallback& on_iteration,
                                      std::span<const SampleIrradiance> initial) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = samples.size();
  prepare_tree(samples, group_count(samples, options.dependencies));
  HierarchicalEmitters emitters(tree_, samples, options.hierarchy, options.dependencies, options.vector_width);
  const std::vector<std::uint32_t>& order = tree_.order();
  auto tree_index = [&](std::size_t k) { return static_cast<std::size_t>(order[k]); };
  const std::vector<PacketRange> packets = leaf_packets(tree_);
  const std::vector<float> scale = net_sum_scales(samples, packets, tree_index, emitters, pool);

  SolveResult result = jacobi_solve(
      n, packets.size(), options, pool, on_iteration, initial,
      [&](std::span<const SampleIrradiance> current) { emitters.set_radiance(current); },
      [&](std::size_t p, auto&& store) {
        SampleIrradiance gathered[kPacketSize];
        std::size_t packet_index[kPacketSize];
        gather_packet_at(packets[p], samples, tree_index, emitters, gathered, packet_index);
        for (std::size_t l = 0; l < packets[p].count; ++l) {
          const std::size_t i = packet_index[l];
          if (scale[i] != 1.0f)
            for (int k = 0; k < 3; ++k) gathered[l].ir[k] *= scale[i];
          store(i, gathered[l]);
        }
      });
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<SampleIrradiance> HierarchicalSolver::gather_at(std::span<const Sample> receivers,
                                                            std::span<const Sample> samples,
                                                            std::span<const SampleIrradiance> solved,
                                                            const SolveOptions& options, ThreadPool& pool) const {
  PBGI_ASSERT(built_ && tree_.sample_count() == samples.size() && solved.size() == samples.size());
  const std::size_t n = receivers.size();
  std::vector<SampleIrradiance> out(n);
  if (samples.empty()) return out;
  HierarchicalEmitters emitters(tree_, samples, options.hierarchy, options.dependencies, options.vector_width);
  auto identity = [](std::size_t k) { return k; };
  const std::vector<PacketRange> packets = fixed_packets(n);
  const std::vector<float> scale = net_sum_scales(receivers, packets, identity, emitters, pool);
  emitters.set_radiance(solved);
  pool.parallel_for(packets.size(), [&](std::size_t p, unsigned) {
    SampleIrradiance gathered[kPacketSize];
    std::size_t packet_index[kPacketSize];
    gather_packet_at(packets[p], receivers, identity, emitters, gathered, packet_index);
    for (std::size_t l = 0; l < packets[p].count; ++l) {
      const std::size_t i = packet_index[l];
      out[i] = gathered[l];
      if (scale[i] != 1.0f)
        for (int k = 0; k < 3; ++k) out[i].ir[k] *= scale[i];
    }
  });
  return out;
}

}  // namespace pbgi::gi
