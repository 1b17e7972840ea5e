// The PBGI disk-to-disk transfer with exact visibility instead of negative light
// (`pbgi --transfer visibility`, issue 25 item 3): on the same samples, the same disks and the
// same iteration as gi/solver.h's brute force, each pair's light either arrives whole or not at
// all, by a ray cast between the two samples through reference/ray_scene.h. So an image's error
// against the path-traced reference splits into discretisation (samples, disks, interpolation)
// and the negative-light approximation (this against the PBGI image).
//
// Conventions (gi/solver.h's, except where said):
//  - Receiver i gathers from emitter j exactly when c_i = n_i . v > 0 (j in i's front
//    hemisphere), n_j . v < 0 (j shows i its front) and the segment between them is free; then
//    B+_j = E_j + rho_j R_j with the disk-to-disk factor g_ij = A_j cos_j / (pi r^2 + A_j)
//    (gi/form_factor.h) and the three values ir_k as gi/solver.h forms them. No sample sends
//    negative light (a back facing the receiver sends nothing), so Sample::shadow is unused.
//  - The segment runs from p_i to p_j, each end moved off its surface along its normal by
//    reference::RayScene::offset; the ray stops at every surface but masked texels (secondary
//    rules: a single-sided back blocks). Visibility is symmetric: one ray per pair.
//  - The net form-factor scaling and the row-sum bound of gi/gather_scaling.h apply as in the
//    PBGI solve, measured with the same visibility, so where nothing occludes and no back is
//    seen the result is the PBGI gather's (up to the order of the float sums: this one sums the
//    emitters in index order in double).
//  - Groups weight what a receiver gathers, as in the PBGI solve.
//  - Determinism: one writer per receiver and per visibility row; rays through RayScene (the
//    same bits for any thread count on one machine, reference/ray_scene.h).
//  - Cost: the solve casts one ray per pair of samples that face each other, up to n (n - 1) / 2
//    (the default Cornell box's 4 054 samples: docs/reference.md), and keeps an n x n bit matrix
//    (n^2 / 8 bytes, checked against the memory budget); each iteration then costs what a
//    brute-force PBGI iteration does, without its vector kernel. gather_at casts one ray per
//    (receiver, sample) pair that face each other.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "gi/transfer.h"
#include "reference/ray_scene.h"
#include "scenes/scene.h"

namespace pbgi::reference {

class VisibilityTransfer final : public gi::Transfer {
 public:
  // The scene the samples were placed on (it must outlive this object).
  explicit VisibilityTransfer(const scenes::Scene& scene);

  gi::SolveResult solve(std::span<const gi::Sample> samples, const gi::SolveOptions& options, ThreadPool& pool,
                        const gi::IterationCallback& on_iteration,
                        std::span<const gi::SampleIrradiance> initial) const override;
  std::vector<gi::SampleIrradiance> gather_at(std::span<const gi::Sample> receivers, std::span<const gi::Sample> samples,
                                              std::span<const gi::SampleIrradiance> solved, const gi::SolveOptions& options,
                                              ThreadPool& pool) const override;

  // Visibility rays cast so far (solves and gathers).
  std::uint64_t rays() const { return rays_->load(); }

 private:
  std::unique_ptr<RayScene> scene_;
  std::unique_ptr<std::atomic<std::uint64_t>> rays_;
};

}  // namespace pbgi::reference
