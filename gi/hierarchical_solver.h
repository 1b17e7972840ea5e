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
//    rebuild() forces a fresh build. Warm starts pass last frame's result as `initial`.
//  - Receivers are solved in tree order, kPacketSize at a time (neighbouring samples share a
//    packet and so most of their cut); each packet writes only its own receivers.
//  - Results are bit-identical for any thread count and on every ISA.
#pragma once

#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "gi/cluster_tree.h"
#include "gi/solver.h"

namespace pbgi::gi {

class HierarchicalSolver {
 public:
  SolveResult solve(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool,
                    const IterationCallback& on_iteration = {}, std::span<const SampleIrradiance> initial = {});

  // gi::gather_at through the tree of the last solve (whose samples `samples` must be).
  std::vector<SampleIrradiance> gather_at(std::span<const Sample> receivers, std::span<const Sample> samples,
                                          std::span<const SampleIrradiance> solved, const SolveOptions& options,
                                          ThreadPool& pool) const;

  void rebuild() { built_ = false; }
  const ClusterTree& tree() const { return tree_; }
  // Tree builds and refits so far (for tests and statistics).
  int builds() const { return builds_; }
  int refits() const { return refits_; }

 private:
  void prepare_tree(std::span<const Sample> samples, std::size_t groups);

  ClusterTree tree_;
  bool built_ = false;
  std::size_t groups_ = 0;
  int builds_ = 0, refits_ = 0;
};

}  // namespace pbgi::gi
