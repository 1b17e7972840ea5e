// How samples exchange light, as a replaceable stage: the renderer solves with the PBGI
// transfer (negative light instead of visibility: gi/solver.h by brute force,
// gi/hierarchical_solver.h through the cluster tree) unless shading::RenderSettings::transfer
// names another one, such as reference/visibility_transfer.h's disk-to-disk transfer with
// ray-cast visibility (`pbgi --transfer visibility`), which lives outside gi/ so that gi/ needs
// no ray tracer.
//
// A Transfer keeps the solve's conventions (gi/solver.h): units, the three irradiance values per
// sample, Jacobi iteration, damping, residual, SolveOptions' iteration counts, groups, and a
// result the same for any thread count.
#pragma once

#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "gi/sample.h"
#include "gi/solver.h"

namespace pbgi::gi {

class Transfer {
 public:
  virtual ~Transfer() = default;
  // As gi::solve.
  virtual SolveResult solve(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool,
                            const IterationCallback& on_iteration, std::span<const SampleIrradiance> initial) const = 0;
  // As gi::gather_at: what the solved `samples` send to other receivers.
  virtual std::vector<SampleIrradiance> gather_at(std::span<const Sample> receivers, std::span<const Sample> samples,
                                                  std::span<const SampleIrradiance> solved, const SolveOptions& options,
                                                  ThreadPool& pool) const = 0;
};

}  // namespace pbgi::gi
