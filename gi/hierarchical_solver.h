// The game-engine solver: Jacobi iteration (gi/jacobi.h) over the hierarchical gather
// (gi/hierarchy.h), with the state that frame-to-frame coherence needs (slide 22).
//
// Conventions:
//  - Same equations, units, residual and result order as the brute-force solver (gi/solver.h);
//    the only difference is the far-field approximation, bounded by HierarchyOptions::error
//    (tests/gi/hierarchy_test.cpp measures it against brute force).
//  - State across frames. The cluster tree is built on the first solve and refit on later ones
//    while the sample count and group count stay the same (an animated scene keeps its samples,
//    so this is every frame after the first): clusters follow the samples instead of regrouping.
//    rebuild() forces a fresh build. Warm starts pass last frame's result as `initial`. The
//    emitter tables (HierarchicalEmitters) are kept across solves too, and a refit recomputes
//    only the tree's parts (ClusterTree::parts) whose samples changed, bit for bit, since the
//    last solve, in the tree and in the tables (the same bits as recomputing all).
//  - Receivers are solved in tree order, a packet (gi/hierarchy.h) at a time (neighbouring samples share a
//    packet and so most of their cut); each packet writes only its own receivers.
//  - Cuts. Which clusters a packet uses (PacketCut) depends on the geometry only, so a solve
//    finds every packet's cut once and its iterations only evaluate them. A cut is the cuts of
//    the tree's parts (ClusterTree::parts: each group's static and moving samples) one after
//    another, and the next solve keeps what did not change (slide 22, "skip samples in static
//    parts"): with the same topology and options, a packet whose receivers kept their frames,
//    areas, groups and emitting flags keeps its cut into every part whose samples kept theirs
//    and whose group its receivers depend on as before, and finds the other parts again
//    (HierarchicalEmitters::refind_cut); any other packet finds its whole cut. Up to
//    kCachedCutSamples samples (their memory grows like n log n); above, each gather finds its
//    cut again. A one-iteration solve (the coherence mode's frame) keeps no whole cut that it
//    found because the packet's receivers moved: the next solve finds it anyway if they move
//    again, and finds and keeps it if they do not. A kept cut and a fresh one are the same
//    bits, so keeping changes no result.
//  - Row scaling. Measured by one gather of the row sums per solve (gi/gather_scaling.h), kept
//    whole while nothing changed at all, and otherwise summed again only for the parts whose cut
//    or samples (any field) changed: each packet keeps its row sums per part (PartSums). With
//    cached cuts, each packet measures it in the first iteration, just before its gather: the
//    cut brought up to date, the row sums, the direct light and the gather in one pass over the
//    packets (one wait for the threads instead of three, and the cut still in the cache).
//  - Results are bit-identical for any thread count and on every ISA.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "gi/cluster_tree.h"
#include "gi/gather_scaling.h"
#include "gi/hierarchy.h"
#include "gi/solver.h"

namespace pbgi::gi {

inline constexpr std::size_t kCachedCutSamples = 131072;

// A packet of receivers: positions [first, first + count) of the receivers' order, at most
// kPacketSize long.
struct PacketRange {
  std::uint32_t first, count;
};

class HierarchicalSolver {
 public:
  HierarchicalSolver() = default;
  // (Its emitter tables refer to its tree)
  HierarchicalSolver(const HierarchicalSolver&) = delete;
  HierarchicalSolver& operator=(const HierarchicalSolver&) = delete;

  SolveResult solve(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool,
                    const IterationCallback& on_iteration = {}, std::span<const SampleIrradiance> initial = {});

  // Builds (or refits) the tree on `samples` without solving: for gather_at over samples this
  // solver did not solve (per-pixel GI's sources).
  void fit(std::span<const Sample> samples, const SolveOptions& options);
  // gi::gather_at through the tree of the last solve or fit (whose samples `samples` must be).
  // It applies the row-sum bound when options.row_sum_bound is Always (pass the solve's choice,
  // SolveStats::row_sums_bounded).
  std::vector<SampleIrradiance> gather_at(std::span<const Sample> receivers, std::span<const Sample> samples,
                                          std::span<const SampleIrradiance> solved, const SolveOptions& options,
                                          ThreadPool& pool) const;

  void rebuild() { built_ = false; }
  // The next solve finds every packet's cut afresh, refits the whole tree and makes every
  // emitter table again (for tests and benchmarks: the same bits).
  void forget_cuts() {
    cuts_.clear();
    fitted_ = false;
    emitters_.reset();
  }

  // Packet cuts (PacketCut, gi/hierarchy.h) are found once per solve and kept for the next solve
  // while the geometry stays: solves so far that found them, and that reused them.
  // A solve reuses them if every packet keeps its cut; else it finds them (some or all).
  int cut_finds() const { return cut_finds_; }
  int cut_reuses() const { return cut_reuses_; }
  // The last solve's packets by what they did with their cuts (all 0 without cached cuts).
  struct CutCounts {
    std::size_t kept = 0, partly_found = 0, found = 0;
  };
  const CutCounts& last_cut_counts() const { return last_cut_counts_; }
  // The row scaling (gi/gather_scaling.h) of a solve, one gather, is kept too while the cuts are
  // and no field of any sample changed (a static scene): solves that reused it.
  int scaling_reuses() const { return scaling_reuses_; }
  std::size_t cut_memory_bytes() const;
  const ClusterTree& tree() const { return tree_; }
  // Tree builds and refits so far (for tests and statistics).
  int builds() const { return builds_; }
  int refits() const { return refits_; }
  // Refits that refit only the parts whose samples changed (and the tables with them)
  int part_refits() const { return part_refits_; }

 private:
  // One solve with the row-sum bound or without (solve() makes one or two, gi/solver.h
  // "Divergence"), stopping at divergence with stop_if_diverging.
  SolveResult solve_attempt(std::span<const Sample> samples, const SolveOptions& options, bool bound,
                            bool stop_if_diverging, ThreadPool& pool, const IterationCallback& on_iteration,
                            std::span<const SampleIrradiance> initial);
  // Builds the tree, or refits it (only the parts p with changed_parts[p] = 1 if not empty; on
  // the pool's threads if given)
  void prepare_tree(std::span<const Sample> samples, std::size_t groups,
                    std::span<const std::uint8_t> changed_parts = {}, ThreadPool* pool = nullptr);
  // The cuts of the solve's packets (cuts_, one per packet), brought up to date by the solve's
  // first gather: a packet whose receivers and whose parts (ClusterTree::parts) did not change
  // keeps its cut; one whose receivers did not change finds again only the parts that did
  // (their samples, or whether the receivers depend on their group at all); any other finds
  // its whole cut. `cuts` is null above kCachedCutSamples samples (each gather then finds its own).
  enum class Refresh : std::uint8_t { keep, find_changed_parts, find_all };
  struct CutUse {
    std::vector<PacketCut>* cuts = nullptr;
    std::span<const Refresh> refresh;         // per packet
    std::span<const std::uint8_t> changed;    // per packet and part: changed[packet * parts + part]
    std::span<const std::uint8_t> receivers_moved;  // per packet: find_all because a receiver moved
    std::size_t parts = 0;
    bool all_kept = false;
    bool same_dependencies = false;  // bit for bit: the row scaling depends on the weights
  };
  CutUse prepare_cuts(std::span<const Sample> samples, const SolveOptions& options, std::size_t packets,
                      std::size_t lanes, std::span<const PacketRange> packet_ranges);

  ClusterTree tree_;
  bool built_ = false;
  std::size_t groups_ = 0;
  std::size_t sample_groups_ = 0;  // one past the highest Sample::group of the last solve's samples
  int builds_ = 0, refits_ = 0, part_refits_ = 0;
  // The emitter tables, kept across solves on the same tree and updated for the parts that
  // changed (HierarchicalEmitters::update)
  std::optional<HierarchicalEmitters> emitters_;
  int emitters_builds_ = -1;  // builds_ when they were made
  bool fitted_ = false;       // the tree and emitters_ were last fit to cut_samples_ (fit() refits the tree)
  std::vector<PacketCut> cuts_;
  std::vector<Sample> cut_samples_;  // the last solve's samples (with cuts), and the cuts' options
                                     // and dependencies
  HierarchyOptions cut_options_;
  GroupDependencies cut_dependencies_;
  int cut_builds_ = -1;  // builds_ when the cuts were found
  std::vector<Refresh> refresh_;
  std::vector<std::uint8_t> receivers_moved_;
  std::vector<std::uint8_t> changed_parts_;
  std::vector<std::uint8_t> part_samples_changed_;  // per part: a sample's field changed (bitwise) since
                                                    // the last solve (empty: not known)
  // Per sample, set by a solve in which any sample's bits changed since the last one: kept,
  // changed (a field no cut depends on), or moved (same_cut_geometry false); read by
  // prepare_cuts for the parts whose samples changed
  static constexpr std::uint8_t kSampleKept = 0, kSampleChanged = 1, kSampleMoved = 2;
  std::vector<std::uint8_t> sample_changed_;
  // The row sums' part sums (PartSums) of the last measured row scaling, per packet and part,
  // and which of them this solve keeps
  std::vector<PartSums> part_sums_;
  std::vector<std::uint8_t> keep_part_sums_;
  bool part_sums_valid_ = false;
  CutCounts last_cut_counts_;
  int cut_finds_ = 0, cut_reuses_ = 0;
  std::optional<GatherScaling> scaling_;  // for cut_samples_
  bool scaling_bound_ = true;
  int scaling_reuses_ = 0;
};

}  // namespace pbgi::gi
