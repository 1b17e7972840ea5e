#include "gi/hierarchical_solver.h"

#include <algorithm>
#include <cstring>

#include "gi/gather_scaling.h"
#include "gi/hierarchy.h"
#include "gi/jacobi.h"

namespace pbgi::gi {
namespace {

// One past the highest Sample::group
std::size_t sample_groups(std::span<const Sample> samples) {
  std::size_t groups = 0;
  for (const Sample& s : samples) groups = std::max<std::size_t>(groups, std::size_t{s.group} + 1);
  return groups;
}
std::size_t group_count(std::size_t sample_groups, const GroupDependencies& dependencies) {
  return std::max<std::size_t>({1, dependencies.groups, sample_groups});
}

// Receiver packets (PacketRange): receiver k is samples[index(k)].
std::vector<PacketRange> fixed_packets(std::size_t n, std::size_t size) {
  std::vector<PacketRange> packets;
  for (std::size_t k = 0; k < n; k += size)
    packets.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(std::min(size, n - k))});
  return packets;
}

// Runs of `size` consecutive sorted positions within each part of the tree (the last of a part
// shorter), so a packet's receivers are neighbours in the tree's order and share most of their
// cut, and nearly every lane holds a receiver: packets of whole leaves (then at most 8 samples,
// merged while they fit) left a tenth of the lanes empty, and every lane costs the same
// (a receiver's result does not depend on its packet). A function of the topology only.
std::vector<PacketRange> part_packets(const ClusterTree& tree, std::size_t size) {
  PBGI_ASSERT(size <= kPacketSize);
  std::vector<PacketRange> packets;
  for (const ClusterTree::Part& part : tree.parts())
    for (std::uint32_t k = part.first; k < part.first + part.count; k += static_cast<std::uint32_t>(size))
      packets.push_back({k, static_cast<std::uint32_t>(std::min<std::size_t>(size, part.first + part.count - k))});
  return packets;
}

// Which sums a packet's gather takes (HierarchicalEmitters): gather_cut's, gather_cut_row_sums'
// (the row-sum pass, gi/gather_scaling.h), gather_cut_emitting's (the direct light), or
// gather_cut_with_row_sums' (the row sums, and gather_cut's)
enum class PacketSumsOf { radiance, row_sums, emitters, row_sums_and_radiance };

// How a packet's gather gets its cut: summed as it is (`kept`); found, summed and kept in
// `update` (with `changed_parts`, only those parts found again in place, the others kept from
// what `update` held; a whole cut found with `drop_found` is not kept: `update` is left empty,
// HierarchicalSolver::solve); or, with neither, found, summed and not kept.
struct PacketCutUse {
  const PacketCut* kept = nullptr;
  PacketCut* update = nullptr;
  std::span<const std::uint8_t> changed_parts;
  bool drop_found = false;
  // The row sums' part sums (HierarchicalEmitters::gather_cut_row_sums), if kept
  std::span<PartSums> part_sums;
  std::span<const std::uint8_t> keep_part_sums;

  static PacketCutUse keep(const PacketCut* cut) { return {cut, nullptr, {}, false, {}, {}}; }
  static PacketCutUse find_into(PacketCut* cut, std::span<const std::uint8_t> changed_parts = {}) {
    return {nullptr, cut, changed_parts, false, {}, {}};
  }
};

// `to` = `from`, each array at its exact size when first kept; an array that grows later gets an
// eighth more room, so that a cut whose size changes a little from frame to frame (a moving
// part found again) is not allocated afresh every frame.
void keep_cut(const PacketCut& from, PacketCut& to) {
  auto keep = [](const auto& a, auto& b) {
    if (b.capacity() != 0 && b.capacity() < a.size()) b.reserve(a.size() + a.size() / 8);
    // (Resized, then copied over: one memmove, where assign() would copy a PacketCut::Array
    // element by element through its allocator)
    b.resize(a.size());
    std::copy(a.begin(), a.end(), b.begin());
  };
  to.lanes = from.lanes;
  keep(from.clusters, to.clusters);
  keep(from.cluster_weights, to.cluster_weights);
  keep(from.leaves, to.leaves);
  keep(from.leaf_weights, to.leaf_weights);
  keep(from.part_ends, to.part_ends);
}

// Gathers (unscaled) for one packet: sums[l] (the row sums: row_sums[l]) for receiver
// samples[index(packet.first + l)], whose index lands in receiver_index[l]. Returns the cut it
// summed (a thread's scratch if not kept: valid until this thread's next gather that finds one).
template <class Index>
const PacketCut* gather_packet_at(const PacketRange& packet, std::span<const Sample> samples, Index index,
                                  const HierarchicalEmitters& emitters, SampleIrradiance* sums,
                                  std::size_t (&receiver_index)[kPacketSize], PacketCutUse use = {},
                                  PacketSumsOf of = PacketSumsOf::radiance, RowSums* row_sums = nullptr) {
  PBGI_ASSERT(!(use.kept && use.update));
  Sample receivers[kPacketSize];
  for (std::uint32_t l = 0; l < packet.count; ++l) {
    receiver_index[l] = index(packet.first + l);
    receivers[l] = samples[receiver_index[l]];
  }
  const std::span<const Sample> lanes(receivers, packet.count);
  thread_local PacketCut scratch;
  const PacketCut* cut = use.kept;
  const bool in_place = use.update && !use.changed_parts.empty();
  if (in_place) {
    emitters.refind_cut(lanes, use.changed_parts, *use.update);
    cut = use.update;
  } else if (!cut) {
    // A whole cut is found in a reused buffer, then kept (keep_cut)
    emitters.find_cut(lanes, scratch);
    cut = &scratch;
  }
  switch (of) {
    case PacketSumsOf::radiance: emitters.gather_cut(lanes, *cut, sums); break;
    case PacketSumsOf::row_sums:
      emitters.gather_cut_row_sums(lanes, *cut, row_sums, use.part_sums, use.keep_part_sums);
      break;
    case PacketSumsOf::emitters: emitters.gather_cut_emitting(lanes, *cut, sums); break;
    case PacketSumsOf::row_sums_and_radiance:
      emitters.gather_cut_with_row_sums(lanes, *cut, row_sums, sums, use.part_sums, use.keep_part_sums);
      break;
  }
  if (use.update && !in_place) {
    if (!use.drop_found) {
      keep_cut(scratch, *use.update);
      return use.update;
    }
    // (Emptied, its memory kept: no part_ends, so the next solve finds it whole)
    use.update->part_ends.clear();
  }
  return cut;
}

// What a packet's cut depends on in a sample: its frame, area and group, and whether it emits
// (emitting clusters use a finer error), not what it reflects or how bright it is.
// Compared bit for bit (-0 is not +0 here).
bool same_cut_geometry(const Sample& a, const Sample& b) {
  auto emits = [](const Sample& s) { return s.emission.x > 0.0f || s.emission.y > 0.0f || s.emission.z > 0.0f; };
  return std::memcmp(&a.position, &b.position, sizeof(vec3)) == 0 &&
         std::memcmp(&a.normal, &b.normal, sizeof(vec3)) == 0 &&
         std::memcmp(&a.tangent, &b.tangent, sizeof(vec3)) == 0 &&
         std::memcmp(&a.bitangent, &b.bitangent, sizeof(vec3)) == 0 &&
         std::memcmp(&a.area, &b.area, sizeof(float)) == 0 && a.group == b.group && emits(a) == emits(b);
}

// fn(i) for every i in [0, n), in runs of 1 024 on the pool's threads (each run its own i's)
template <class Fn>
void for_each_in_chunks(ThreadPool& pool, std::size_t n, Fn&& fn) {
  constexpr std::size_t kChunk = 1024;
  pool.parallel_for((n + kChunk - 1) / kChunk, [&](std::size_t chunk, unsigned) {
    for (std::size_t i = chunk * kChunk; i < std::min(n, (chunk + 1) * kChunk); ++i) fn(i);
  });
}

// Net form-factor sums and absolute row sums per receiver, and the direct light of the receivers
// whose bounce the bound scales (gi/gather_scaling.h), through the tree, each packet finding its
// cut for each of the two gathers: for gathers without kept cuts (a solve with kept cuts measures
// its scaling in its first iteration instead, HierarchicalSolver::solve). The bounded receivers'
// direct light is gathered in packets of their own. Leaves the emitters' row-sum and direct
// radiance set.
template <class Index>
GatherScaling measure_gather_scaling(std::span<const Sample> receivers, const std::vector<PacketRange>& packets,
                                     Index index, HierarchicalEmitters& emitters, bool bound_row_sums,
                                     ThreadPool& pool) {
  GatherScaling scaling(receivers.size(), bound_row_sums);
  emitters.set_unit_radiance(&pool);
  pool.parallel_for(packets.size(), [&](std::size_t p, unsigned) {
    RowSums sums[kPacketSize];
    std::size_t packet_index[kPacketSize];
    gather_packet_at(packets[p], receivers, index, emitters, nullptr, packet_index, {}, PacketSumsOf::row_sums, sums);
    for (std::size_t l = 0; l < packets[p].count; ++l) scaling.measure(packet_index[l], sums[l]);
  });
  // Direct light: the gather of B+ = E, B- = 0, which R = 0 gives. A lane's result does not
  // depend on the other lanes of its packet.
  const std::vector<std::size_t>& bounded = scaling.collect_bounded();
  if (bounded.empty()) return scaling;
  emitters.set_direct_radiance(&pool);
  const std::vector<PacketRange> direct_packets = fixed_packets(bounded.size(), emitters.packet_size());
  auto bounded_index = [&](std::size_t k) { return bounded[k]; };
  pool.parallel_for(direct_packets.size(), [&](std::size_t p, unsigned) {
    SampleIrradiance direct[kPacketSize];
    std::size_t packet_index[kPacketSize];
    gather_packet_at(direct_packets[p], receivers, bounded_index, emitters, direct, packet_index, {},
                     PacketSumsOf::emitters);
    for (std::size_t l = 0; l < direct_packets[p].count; ++l) scaling.set_direct(packet_index[l], direct[l]);
  });
  return scaling;
}

}  // namespace

HierarchicalSolver::CutUse HierarchicalSolver::prepare_cuts(std::span<const Sample> samples,
                                                            const SolveOptions& options, std::size_t packets,
                                                            std::size_t lanes, std::span<const PacketRange> ranges) {
  last_cut_counts_ = {};
  // (Error 0 opens every leaf for every packet: cuts as large as n^2 / 8 entries.)
  if (samples.size() > kCachedCutSamples || options.hierarchy.error <= 0.0f) {
    cuts_.clear();
    cuts_.shrink_to_fit();
    cut_samples_.clear();
    cut_samples_.shrink_to_fit();
    return {};
  }
  const HierarchyOptions& h = options.hierarchy;
  const std::vector<std::uint32_t>& order = tree_.order();
  const std::vector<ClusterTree::Part>& parts = tree_.parts();
  // Cuts found on this topology, with these options and packets
  const bool comparable = cuts_.size() == packets && (packets == 0 || cuts_[0].lanes == lanes) &&
                          cut_builds_ == builds_ && cut_samples_.size() == samples.size() &&
                          cut_options_.error == h.error && cut_options_.emitter_error_scale == h.emitter_error_scale &&
                          cut_dependencies_.groups == options.dependencies.groups;
  refresh_.assign(packets, Refresh::find_all);
  receivers_moved_.assign(packets, 0);
  changed_parts_.assign(packets * parts.size(), 1);
  PBGI_ASSERT(!comparable || part_samples_changed_.size() == parts.size());
  if (!comparable) part_samples_changed_.assign(parts.size(), 1);  // (else as solve() found)
  if (comparable) {
    // What changed: samples (by sorted position), parts, and dependencies (receiver group,
    // emitter group), each bit for bit
    std::vector<std::uint8_t> moved(samples.size(), 0);
    for (std::size_t q = 0; q < parts.size(); ++q)
      if (part_samples_changed_[q])  // (else none of its samples changed at all, and solve() compared none)
        for (std::size_t k = parts[q].first; k < parts[q].first + parts[q].count; ++k)
          moved[k] = sample_changed_[order[k]] == kSampleMoved;
    std::vector<std::uint8_t> part_moved(parts.size());
    for (std::size_t q = 0; q < parts.size(); ++q)
      part_moved[q] = std::any_of(moved.begin() + parts[q].first, moved.begin() + parts[q].first + parts[q].count,
                                  [](std::uint8_t m) { return m != 0; });
    const std::size_t groups = groups_;
    auto weight = [](const GroupDependencies& d, std::uint32_t r, std::uint32_t e) {
      return d.all_ones() || r >= d.groups || e >= d.groups ? 1.0f : d(r, e);
    };
    // A cut depends on whether a receiver's group sees an emitter's group at all (weight > 0),
    // not on the weight, which scales the part's sums (HierarchicalEmitters::evaluate_cut)
    std::vector<std::uint8_t> dependency_changed(groups * groups);
    for (std::uint32_t r = 0; r < groups; ++r)
      for (std::uint32_t e = 0; e < groups; ++e)
        dependency_changed[r * groups + e] =
            (weight(cut_dependencies_, r, e) > 0.0f) != (weight(options.dependencies, r, e) > 0.0f);
    for (std::size_t p = 0; p < packets; ++p) {
      const PacketRange& range = ranges[p];
      if (cuts_[p].part_ends.empty()) continue;  // not kept (solve's drop_found): find all
      if (std::any_of(moved.begin() + range.first, moved.begin() + range.first + range.count,
                      [](std::uint8_t m) { return m != 0; })) {
        receivers_moved_[p] = 1;
        continue;  // the receivers moved: find all
      }
      std::size_t changed = 0;
      for (std::size_t q = 0; q < parts.size(); ++q) {
        bool part_changed = part_moved[q];
        for (std::uint32_t l = 0; l < range.count && !part_changed; ++l)
          part_changed = dependency_changed[samples[order[range.first + l]].group * groups + parts[q].group];
        changed_parts_[p * parts.size() + q] = part_changed;
        changed += part_changed;
      }
      refresh_[p] = changed == 0 ? Refresh::keep : changed < parts.size() ? Refresh::find_changed_parts : Refresh::find_all;
    }
  } else {
    cuts_.assign(packets, PacketCut{});
  }
  for (const Refresh r : refresh_)
    ++(r == Refresh::keep ? last_cut_counts_.kept : r == Refresh::find_all ? last_cut_counts_.found
                                                                            : last_cut_counts_.partly_found);
  const bool all_kept = last_cut_counts_.kept == packets;
  ++(all_kept ? cut_reuses_ : cut_finds_);
  const bool same_dependencies =
      comparable && cut_dependencies_.weight.size() == options.dependencies.weight.size() &&
      (options.dependencies.weight.empty() ||  // memcmp's pointers must not be null, even for 0 bytes
       std::memcmp(cut_dependencies_.weight.data(), options.dependencies.weight.data(),
                   options.dependencies.weight.size() * sizeof(float)) == 0);
  cut_options_ = h;
  cut_dependencies_ = options.dependencies;
  cut_builds_ = builds_;
  return {&cuts_, refresh_, changed_parts_, receivers_moved_, parts.size(), all_kept, same_dependencies};
}

std::size_t HierarchicalSolver::cut_memory_bytes() const {
  std::size_t bytes = cut_samples_.capacity() * sizeof(Sample);
  for (const PacketCut& cut : cuts_) bytes += sizeof(PacketCut) + cut.memory_bytes();
  return bytes;
}

void HierarchicalSolver::fit(std::span<const Sample> samples, const SolveOptions& options) {
  prepare_tree(samples, group_count(sample_groups(samples), options.dependencies));
  fitted_ = false;
}

void HierarchicalSolver::prepare_tree(std::span<const Sample> samples, std::size_t groups,
                                      std::span<const std::uint8_t> changed_parts, ThreadPool* pool) {
  if (built_ && tree_.sample_count() == samples.size() && groups_ == groups) {
    tree_.refit(samples, changed_parts, pool);
    ++refits_;
    part_refits_ += !changed_parts.empty();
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
  SolveResult result = solve_attempt(samples, options, options.row_sum_bound == RowSumBound::Always,
                                     options.row_sum_bound == RowSumBound::WhereDiverging, pool, on_iteration, initial);
  if (const int discarded = result.stats.discarded_iterations; discarded > 0) {
    result = solve_attempt(samples, options, true, false, pool, on_iteration, initial);
    result.stats.discarded_iterations = discarded;
  }
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

SolveResult HierarchicalSolver::solve_attempt(std::span<const Sample> samples, const SolveOptions& options, bool bound,
                                              bool stop_if_diverging, ThreadPool& pool,
                                              const IterationCallback& on_iteration,
                                              std::span<const SampleIrradiance> initial) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = samples.size();
  // The parts whose samples changed since the last solve, any field, bit for bit (where the
  // tree holds as many samples as it kept); the tree and the emitter tables are fit again for
  // those only while both were fit to the last solve's samples (slide 22: "no need to compute
  // all sample attributes each frame")
  const bool compared = built_ && tree_.sample_count() == n && cut_samples_.size() == n;
  bool samples_changed = false;  // (any sample's bits: then sample_changed_ holds which)
  if (compared) {
    // (In the samples' order, where the memory is read in sequence: all at once, and only if
    // something changed sample by sample, then each part's through the tree's order)
    const std::vector<ClusterTree::Part>& parts = tree_.parts();
    part_samples_changed_.assign(parts.size(), 0);
    samples_changed = std::memcmp(samples.data(), cut_samples_.data(), n * sizeof(Sample)) != 0;
    if (samples_changed) {
      // Per sample: kSampleKept, kSampleChanged, or kSampleMoved (what a cut depends on changed:
      // same_cut_geometry), in chunks on the pool's threads (each chunk its own samples)
      sample_changed_.resize(n);
      for_each_in_chunks(pool, n, [&](std::size_t i) {
        sample_changed_[i] = std::memcmp(&samples[i], &cut_samples_[i], sizeof(Sample)) == 0 ? kSampleKept
                             : same_cut_geometry(samples[i], cut_samples_[i])              ? kSampleChanged
                                                                                           : kSampleMoved;
      });
      for (std::size_t q = 0; q < parts.size(); ++q)
        part_samples_changed_[q] =
            std::any_of(tree_.order().begin() + parts[q].first, tree_.order().begin() + parts[q].first + parts[q].count,
                        [&](std::uint32_t i) { return sample_changed_[i] != 0; });
    }
  } else {
    part_samples_changed_.clear();
  }
  const bool unchanged = compared && std::none_of(part_samples_changed_.begin(), part_samples_changed_.end(),
                                                  [](std::uint8_t c) { return c != 0; });
  if (!unchanged) sample_groups_ = sample_groups(samples);
  const std::size_t groups = group_count(sample_groups_, options.dependencies);
  const int builds_before = builds_;
  const std::span<const std::uint8_t> changed =
      fitted_ ? std::span<const std::uint8_t>(part_samples_changed_) : std::span<const std::uint8_t>{};
  prepare_tree(samples, groups, changed, &pool);
  if (!emitters_ || emitters_builds_ != builds_ || !emitters_->fits(options.hierarchy, options.vector_width)) {
    emitters_.emplace(tree_, samples, options.hierarchy, options.dependencies, options.vector_width);
    emitters_builds_ = builds_;
  } else {
    emitters_->update(samples, options.dependencies, changed, &pool);
  }
  HierarchicalEmitters& emitters = *emitters_;
  const std::vector<std::uint32_t>& order = tree_.order();
  auto tree_index = [&](std::size_t k) { return static_cast<std::size_t>(order[k]); };
  const std::vector<PacketRange> packets = part_packets(tree_, emitters.packet_size());
  // The cuts: kept from the last solve, or brought up to date by the first iteration's pass
  const CutUse cut_use = prepare_cuts(samples, options, packets.size(), emitters.packet_size(), packets);
  std::vector<PacketCut>* cuts = cut_use.cuts;
  // The row scaling depends on the samples (all of their fields) and the cuts: kept with them.
  // Otherwise, with kept cuts, each packet measures its receivers' in the first iteration, just
  // before it gathers: it brings its cut up to date, sums its row sums (keeping those of the
  // parts that did not change: PartSums), its direct light if a receiver is bounded, then the
  // iteration's gather, all on the cut while it is in the cache, in one pass over the packets
  // (the same bits as three). Without kept cuts, a pass of its own measures it.
  static_assert(sizeof(Sample) == 22 * sizeof(float), "Sample has no padding: memcmp compares its fields");
  const bool keep_scaling = cut_use.all_kept && cut_use.same_dependencies && scaling_ &&
                            scaling_bound_ == bound && unchanged;
  const bool measure_in_first_iteration = !keep_scaling && cuts;
  const std::size_t parts = cut_use.parts;
  if (keep_scaling) {
    ++scaling_reuses_;
  } else if (!cuts) {
    scaling_ = measure_gather_scaling(samples, packets, tree_index, emitters, bound, pool);
  } else {
    // Each packet's row sums of a part are kept while its cut of the part and the part's
    // samples (every field) stay
    const bool sums_comparable = part_sums_.size() == packets.size() * parts && part_sums_valid_;
    part_sums_.resize(packets.size() * parts);
    keep_part_sums_.assign(part_sums_.size(), 0);
    if (sums_comparable)
      for (std::size_t p = 0; p < packets.size(); ++p)
        for (std::size_t q = 0; q < parts; ++q)
          keep_part_sums_[p * parts + q] = cut_use.refresh[p] != Refresh::find_all && !cut_use.changed[p * parts + q] &&
                                           !part_samples_changed_[q];
    scaling_.emplace(n, bound);
    emitters.set_unit_radiance(&pool);
    emitters.set_direct_radiance(&pool);
  }
  part_sums_valid_ = measure_in_first_iteration || (keep_scaling && part_sums_valid_);
  scaling_bound_ = bound;
  // The samples kept for the next solve's comparison: only the changed ones copied, where the
  // others are the same bits already (in the samples' order, in chunks on the pool's threads)
  if (cuts && compared && builds_ == builds_before) {
    if (samples_changed)
      for_each_in_chunks(pool, n, [&](std::size_t i) {
        if (sample_changed_[i] != kSampleKept) cut_samples_[i] = samples[i];
      });
  } else if (cuts) {
    cut_samples_.assign(samples.begin(), samples.end());
  }
  fitted_ = cuts != nullptr;  // (the tree and the tables fit to cut_samples_)
  GatherScaling& scaling = *scaling_;
  // A one-iteration solve (the coherence mode's frame) does not keep the whole cuts that it found
  // because the packet's receivers moved: they are likely to move again in the next frame,
  // which then finds them anyway, and keeping them was a copy of every such cut (a frame in
  // which every sample moved: 3 % of its time, bench/README). A later solve in which they did
  // not move finds them again, and keeps them.
  const bool drop_moved_cuts = options.fixed_iterations == 1;
  // How packet p's first gather gets its cut (PacketCutUse) and its row sums' part sums
  auto refresh_use = [&](std::size_t p) -> PacketCutUse {
    PacketCutUse u;
    switch (cut_use.refresh[p]) {
      case Refresh::keep: u = PacketCutUse::keep(&(*cuts)[p]); break;
      case Refresh::find_changed_parts:
        u = PacketCutUse::find_into(&(*cuts)[p], cut_use.changed.subspan(p * parts, parts));
        break;
      case Refresh::find_all:
        u = PacketCutUse::find_into(&(*cuts)[p]);
        u.drop_found = drop_moved_cuts && cut_use.receivers_moved[p];
        break;
    }
    u.part_sums = std::span<PartSums>(part_sums_).subspan(p * parts, parts);
    u.keep_part_sums = std::span<const std::uint8_t>(keep_part_sums_).subspan(p * parts, parts);
    return u;
  };
  // Packet p's row scaling (gi/gather_scaling.h) and its first iteration's gather (unscaled,
  // into `gathered`), its cut brought up to date on the way
  auto measure_and_gather = [&](std::size_t p, SampleIrradiance (&gathered)[kPacketSize],
                                std::size_t (&packet_index)[kPacketSize]) {
    RowSums row_sums[kPacketSize];
    const PacketCut* cut = gather_packet_at(packets[p], samples, tree_index, emitters, gathered, packet_index,
                                            refresh_use(p), PacketSumsOf::row_sums_and_radiance, row_sums);
    bool any_bounded = false;
    for (std::size_t l = 0; l < packets[p].count; ++l) {
      scaling.measure(packet_index[l], row_sums[l]);
      any_bounded = any_bounded || scaling.bounded(packet_index[l]);
    }
    if (!any_bounded) return;
    // The direct light (B+ = E, B- = 0) of the cut's emitting entries: the same bits as all of them
    SampleIrradiance sums[kPacketSize];
    gather_packet_at(packets[p], samples, tree_index, emitters, sums, packet_index, PacketCutUse::keep(cut),
                     PacketSumsOf::emitters);
    for (std::size_t l = 0; l < packets[p].count; ++l)
      if (scaling.bounded(packet_index[l])) scaling.set_direct(packet_index[l], sums[l]);
  };

  int iteration = 0;
  SolveResult result = jacobi_solve(
      n, packets.size(), options, pool, on_iteration, initial, stop_if_diverging,
      [&](std::span<const SampleIrradiance> current) {
        ++iteration;
        emitters.set_radiance(current, &pool);
      },
      [&](std::size_t p, auto&& store) {
        SampleIrradiance gathered[kPacketSize];
        std::size_t packet_index[kPacketSize];
        if (iteration == 1 && measure_in_first_iteration)
          measure_and_gather(p, gathered, packet_index);
        else
          gather_packet_at(packets[p], samples, tree_index, emitters, gathered, packet_index,
                           PacketCutUse::keep(cuts ? &(*cuts)[p] : nullptr));
        for (std::size_t l = 0; l < packets[p].count; ++l) {
          scaling.apply(packet_index[l], gathered[l]);
          store(packet_index[l], gathered[l]);
        }
      });
  result.stats.bounded_rows = scaling.bounded_count();
  result.stats.row_sums_bounded = bound;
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
  const std::vector<PacketRange> packets = fixed_packets(n, emitters.packet_size());
  // Every radiance set first, then one pass per packet: its cut found once, its row sums and its
  // gather summed together, and for a packet with a bounded receiver its direct light over the
  // same cut (the bits of measure_gather_scaling's two passes and the gather, which find the
  // cut three times).
  const bool bound = options.row_sum_bound == RowSumBound::Always;
  GatherScaling scaling(n, bound);
  emitters.set_unit_radiance(&pool);
  if (bound) emitters.set_direct_radiance(&pool);
  emitters.set_radiance(solved, &pool);
  pool.parallel_for(packets.size(), [&](std::size_t p, unsigned) {
    SampleIrradiance gathered[kPacketSize];
    RowSums row_sums[kPacketSize];
    std::size_t packet_index[kPacketSize];
    const PacketCut* cut = gather_packet_at(packets[p], receivers, identity, emitters, gathered, packet_index, {},
                                            PacketSumsOf::row_sums_and_radiance, row_sums);
    bool any_bounded = false;
    for (std::size_t l = 0; l < packets[p].count; ++l) {
      scaling.measure(packet_index[l], row_sums[l]);
      any_bounded = any_bounded || scaling.bounded(packet_index[l]);
    }
    if (any_bounded) {
      SampleIrradiance direct[kPacketSize];
      gather_packet_at(packets[p], receivers, identity, emitters, direct, packet_index, PacketCutUse::keep(cut),
                       PacketSumsOf::emitters);
      for (std::size_t l = 0; l < packets[p].count; ++l)
        if (scaling.bounded(packet_index[l])) scaling.set_direct(packet_index[l], direct[l]);
    }
    for (std::size_t l = 0; l < packets[p].count; ++l) {
      const std::size_t i = packet_index[l];
      out[i] = gathered[l];
      scaling.apply(i, out[i]);
    }
  });
  return out;
}

}  // namespace pbgi::gi
