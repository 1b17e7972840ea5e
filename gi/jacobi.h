// The Jacobi iteration shared by the solvers (conventions in gi/solver.h: residual, damping,
// fixed iteration counts, the callback after each iteration).
//
// A solver supplies two steps: set_radiance(current), which turns the current irradiance into
// what every emitter sends, and gather_block(block, store), which gathers the new irradiance of
// the receivers that block `block` owns and hands each one to store(i, value). Blocks run in
// parallel; each receiver belongs to exactly one block, so each value has one writer, and the
// residual is reduced over blocks in block order: the result is the same for any thread count.
//
// stop_if_diverging: watch for divergence as gi/solver.h "Divergence" says, and stop when it is
// seen, with stats.discarded_iterations = the iterations run (the caller starts again with the
// row-sum bound). Otherwise discarded_iterations stays 0.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/thread_pool.h"
#include "gi/solver.h"

namespace pbgi::gi {

template <class SetRadiance, class GatherBlock>
SolveResult jacobi_solve(std::size_t n, std::size_t blocks, const SolveOptions& options, ThreadPool& pool,
                         const IterationCallback& on_iteration, std::span<const SampleIrradiance> initial,
                         bool stop_if_diverging, SetRadiance&& set_radiance, GatherBlock&& gather_block) {
  const auto start = std::chrono::steady_clock::now();
  PBGI_ASSERT(options.damping > 0.0f && options.damping <= 1.0f);
  PBGI_ASSERT(initial.empty() || initial.size() == n);
  SolveResult result;
  if (initial.empty()) result.irradiance.assign(n, SampleIrradiance{});
  else result.irradiance.assign(initial.begin(), initial.end());
  if (n == 0) return result;

  struct BlockStats {
    float max_change = 0;
    float max_value = 0;
  };
  std::vector<SampleIrradiance> gathered(n);
  std::vector<BlockStats> block_stats(blocks);
  const int iterations = options.fixed_iterations > 0 ? options.fixed_iterations : std::max(1, options.max_iterations);
  const float w = options.damping;
  std::vector<float> changes;  // the largest change of each iteration, for stop_if_diverging

  for (int iteration = 1; iteration <= iterations; ++iteration) {
    std::vector<SampleIrradiance>& current = result.irradiance;
    set_radiance(std::span<const SampleIrradiance>(current));
    pool.parallel_for(blocks, [&](std::size_t block, unsigned) {
      BlockStats st;
      gather_block(block, [&](std::size_t i, const SampleIrradiance& value) {
        gathered[i] = value;
        for (int k = 0; k < 3; ++k)
          for (int c = 0; c < 3; ++c) {
            st.max_change = std::max(st.max_change, std::fabs(value.ir[k][c] - current[i].ir[k][c]));
            st.max_value = std::max(st.max_value, std::fabs(value.ir[k][c]));
          }
      });
      block_stats[block] = st;
    });
    BlockStats total;
    for (const BlockStats& st : block_stats) {
      total.max_change = std::max(total.max_change, st.max_change);
      total.max_value = std::max(total.max_value, st.max_value);
    }
    result.stats.iterations = iteration;
    result.stats.residual = total.max_change / std::max(total.max_value, 1e-30f);
    result.stats.magnitude = total.max_value;
    if (w == 1.0f) {
      current.swap(gathered);
    } else {
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) current[i].ir[k] = w * gathered[i].ir[k] + (1.0f - w) * current[i].ir[k];
    }
    if (on_iteration) on_iteration(iteration, current);
    const bool converged = options.fixed_iterations <= 0 && result.stats.residual < options.tolerance;
    if (converged) break;
    if (stop_if_diverging) {
      changes.push_back(total.max_change);
      if (diverging(changes, result.stats.residual, options, iterations - iteration)) {
        result.stats.discarded_iterations = iteration;
        break;
      }
    }
  }
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pbgi::gi
