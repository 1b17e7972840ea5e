// How each receiver's gather enters the Jacobi iteration: the net form-factor scaling and the
// bound on the absolute row sum (gi/solver.h, "Net form-factor sums" and "Absolute row sums").
// Both solvers measure them with one gather of row_sum_radiance() per solve and apply them to
// every gather of that solve, through this one class.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gi/sample.h"
#include "gi/solver.h"

namespace pbgi::gi {

// The largest absolute row sum a receiver keeps (gi/solver.h "Absolute row sums"): by
// Gershgorin the iteration then shrinks any error by at least this factor per iteration.
inline constexpr float kRowSumBound = 1.0f - 1.0f / 64.0f;

// What emitter j sends, per colour channel and before its a_j, in the row-sum gather:
//   channel 0: B+ = 1, B- = -s_j               the net form-factor sum N_i
//   channel 1: B+ = max_c rho_j,c, B- = +s_j   the absolute row sum A_i of the iteration
//   channel 2: nothing.
struct RowSumRadiance {
  vec3 front, back;
};
inline RowSumRadiance row_sum_radiance(const Sample& s) {
  const float rho = std::max(std::max(s.reflectance.x, s.reflectance.y), s.reflectance.z);
  return {vec3(1.0f, rho, 0.0f), vec3(-s.shadow, s.shadow, 0.0f)};
}

// A receiver's row sums, its gather of row_sum_radiance() along its normal: channel 0's, N_i,
// and channel 1's, A_i (the hierarchy sums them as numbers, gi/hierarchy.h)
struct RowSums {
  float net = 0.0f, absolute = 0.0f;
};

class GatherScaling {
 public:
  // bound_row_sums: whether the solve bounds the absolute row sums (SolveOptions::row_sum_bound;
  // false: the net form-factor scaling only).
  GatherScaling(std::size_t receivers, bool bound_row_sums)
      : bound_row_sums_(bound_row_sums),
        scale_(receivers, 1.0f),
        bounce_(receivers, 1.0f),
        direct_offset_(bound_row_sums ? receivers : 0) {}

  // Receiver i's row sums; one writer per i.
  void measure(std::size_t i, RowSums sums) {
    // NaN-safe: only a sum known to exceed its bound rescales
    if (sums.net > 1.0f) scale_[i] = 1.0f / sums.net;
    const bool bounded = bound_row_sums_ && scale_[i] * sums.absolute > kRowSumBound;
    bounce_[i] = bounded ? kRowSumBound / sums.absolute : scale_[i];
  }
  // Receiver i's row sums from its whole gather of row_sum_radiance() (the brute-force solver's)
  void measure(std::size_t i, const SampleIrradiance& row_sum_gather) {
    const vec3 sums = received_along_normal(row_sum_gather);
    measure(i, RowSums{sums.x, sums.y});
  }

  // After measure(i): whether the bound scales receiver i's bounce. Each such receiver needs
  // set_direct() before apply().
  bool bounded(std::size_t i) const { return bounce_[i] != scale_[i]; }
  // After every measure(): the bounded receivers in increasing order.
  const std::vector<std::size_t>& collect_bounded() {
    bounded_.clear();
    for (std::size_t i = 0; i < scale_.size(); ++i)
      if (bounded(i)) bounded_.push_back(i);
    return bounded_;
  }
  std::size_t bounded_count() const {
    std::size_t count = 0;
    for (std::size_t i = 0; i < scale_.size(); ++i) count += bounded(i);
    return count;
  }

  // The direct light of bounded receiver i: its gather with B+ = E, B- = 0. One writer per i.
  void set_direct(std::size_t i, const SampleIrradiance& direct) {
    const float keep = scale_[i] - bounce_[i];
    for (int d = 0; d < 3; ++d) direct_offset_[i].ir[d] = keep * direct.ir[d];
  }

  // Receiver i's gather G as it enters the iteration: scale_i G where the bound does not apply
  // (the bits of the solve before the bound existed), else with D its direct light
  //     scale_i D + bounce_i (G - D) = bounce_i G + (scale_i - bounce_i) D.
  void apply(std::size_t i, SampleIrradiance& gathered) const {
    if (!bounded(i)) {
      if (scale_[i] != 1.0f)
        for (int d = 0; d < 3; ++d) gathered.ir[d] *= scale_[i];
      return;
    }
    const SampleIrradiance& offset = direct_offset_[i];
    for (int d = 0; d < 3; ++d) gathered.ir[d] = bounce_[i] * gathered.ir[d] + offset.ir[d];
  }

 private:
  bool bound_row_sums_;
  std::vector<float> scale_;   // 1 / max(1, N_i): the whole gather
  std::vector<float> bounce_;  // what multiplies the bounce: scale_i, or kRowSumBound / A_i
  std::vector<SampleIrradiance> direct_offset_;  // (scale_i - bounce_i) D_i, set for bounded receivers
  std::vector<std::size_t> bounded_;
};

}  // namespace pbgi::gi
