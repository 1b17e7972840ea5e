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

class GatherScaling {
 public:
  // bound_row_sums: SolveOptions::bound_row_sums (false: the net form-factor scaling only).
  GatherScaling(std::size_t receivers, bool bound_row_sums)
      : bound_row_sums_(bound_row_sums), scale_(receivers, 1.0f), bounce_(receivers, 1.0f), slot_(receivers, kUnbounded) {}

  // Receiver i's row sums from its gather of row_sum_radiance(); one writer per i.
  void measure(std::size_t i, const SampleIrradiance& row_sums) {
    const vec3 sums = received_along_normal(row_sums);
    // NaN-safe: only a sum known to exceed its bound rescales
    if (sums.x > 1.0f) scale_[i] = 1.0f / sums.x;
    const bool bounded = bound_row_sums_ && scale_[i] * sums.y > kRowSumBound;
    bounce_[i] = bounded ? kRowSumBound / sums.y : scale_[i];
  }

  // After every measure(): lists the receivers whose bounce the bound scales, in increasing
  // order. Each needs set_direct() before apply().
  const std::vector<std::size_t>& collect_bounded() {
    bounded_.clear();
    for (std::size_t i = 0; i < scale_.size(); ++i)
      if (bounce_[i] != scale_[i]) {
        slot_[i] = static_cast<std::uint32_t>(bounded_.size());
        bounded_.push_back(i);
      }
    direct_offset_.assign(bounded_.size(), SampleIrradiance{});
    return bounded_;
  }

  std::size_t bounded_count() const { return bounded_.size(); }
  // Receiver i's k in collect_bounded(), or kUnbounded
  std::uint32_t bounded_slot(std::size_t i) const { return slot_[i]; }

  // The direct light of receiver collect_bounded()[k]: its gather with B+ = E, B- = 0. One writer per k.
  void set_direct(std::size_t k, const SampleIrradiance& direct) {
    const std::size_t i = bounded_[k];
    const float keep = scale_[i] - bounce_[i];
    for (int d = 0; d < 3; ++d) direct_offset_[k].ir[d] = keep * direct.ir[d];
  }

  // Receiver i's gather G as it enters the iteration: scale_i G where the bound does not apply
  // (the bits of the solve before the bound existed), else with D its direct light
  //     scale_i D + bounce_i (G - D) = bounce_i G + (scale_i - bounce_i) D.
  void apply(std::size_t i, SampleIrradiance& gathered) const {
    if (slot_[i] == kUnbounded) {
      if (scale_[i] != 1.0f)
        for (int d = 0; d < 3; ++d) gathered.ir[d] *= scale_[i];
      return;
    }
    const SampleIrradiance& offset = direct_offset_[slot_[i]];
    for (int d = 0; d < 3; ++d) gathered.ir[d] = bounce_[i] * gathered.ir[d] + offset.ir[d];
  }

 static constexpr std::uint32_t kUnbounded = ~std::uint32_t{0};

 private:
  bool bound_row_sums_;
  std::vector<float> scale_;   // 1 / max(1, N_i): the whole gather
  std::vector<float> bounce_;  // what multiplies the bounce: scale_i, or kRowSumBound / A_i
  std::vector<std::uint32_t> slot_;  // index into bounded_, or kUnbounded
  std::vector<std::size_t> bounded_;
  std::vector<SampleIrradiance> direct_offset_;  // (scale_i - bounce_i) D_i per bounded receiver
};

}  // namespace pbgi::gi
