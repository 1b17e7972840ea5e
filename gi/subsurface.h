// Subsurface scattering from the PBGI samples: the talk's fourth colour per sample (slide 21),
// computed after the solve as in Jensen & Buhler 2002's point-based gather.
//
// Conventions:
//  - A TranslucentSet is the samples of one translucent material (one medium, gi/dipole.h):
//    light diffuses between samples of the same set only, never from another material.
//  - Irradiance entering at sample j: E_j = max(0, received_along_normal(ir_j)) per channel,
//    the solved irradiance along the normal clamped at 0 (negative light is a visibility
//    correction of the gather, not light that can enter a medium).
//  - Output: the dipole's radiant exitance at each sample (W/m^2, like gi/solver.h's R),
//        M_o(x_i) = sum_j E_j W_ij,   W_ij = the profile integrated over j's disk,
//    W_ij = dipole_disk_integral(|x_i - x_j|, sqrt(A_j / pi)): equal to Jensen & Buhler's
//    R_d(|x_i - x_j|) A_j for far samples, and bounded where a disk is large against its
//    distance (a sample's own disk, r = 0, gives the profile's exact integral over it instead of
//    R_d(0) A_j, which exceeds the whole plane's reflectance once samples are sparser than the
//    mean free path). Distances are straight lines, so light crosses a thin slab to its far
//    face, which is what makes a back-lit leaf glow. Samples in no set get 0.
//  - Cut-off: sources farther than z_v + 20 / sigma_tr (the widest channel) are skipped; there
//    the profile is below e^-20 of its peak. sigma_tr = 0 (no absorption): no cut-off.
//  - Hierarchy (Jensen & Buhler 2002, section 4): each set's lit sources form a binary tree
//    (Morton order in their bounding box, leaves of 8). A node holds its members' power
//    P_c = sum_j E_j,c A_j at their power-weighted centre, their power-weighted second moment C
//    about it (each disk's own spread included), and a sphere of radius R that holds every
//    member's disk. It stands for its members where R / r (the angle its sphere subtends) is
//    below `error`: fully from r = 1.14 R / error, blended with its children (a smoothstep of
//    r^2) from R / error, so the result is a continuous function of the positions and moving
//    receivers do not pop (tested). Its term is the members' sum to second order about the
//    centre, P_c (R_d(r) + 1/2 tr(H C)) with H the profile's Hessian (the first order vanishes
//    about the power-weighted centre): 5x more accurate than Jensen & Buhler's P_c R_d(r) at
//    the same cut, so twice the angle for the same error. Leaves' members are summed exactly.
//    Error 0 is brute force, the oracle: every pair, in set order.
//  - Cost: brute force is O(n^2) pairs per set, 12 exponentials per pair within the cut-off;
//    the hierarchy at the default error 0.4 is 17x faster at 4 096 samples and 50x at
//    16 384 (bench/subsurface_bench), with errors against brute force of 0.17 % and 0.18 % RMS
//    there (of the mean exitance; max 0.84 % at both).
//  - Lanes: each receiver lists its terms (clusters and exact pairs) in the order it adds them,
//    evaluates the profile for all of them at once, 8 lanes with AVX-512 or 4 with AVX2
//    (gi/subsurface_lanes.inc, core/detmath_lanes.inc), each lane the bits of the scalar
//    dipole functions, then adds them in that order: the same result on every CPU (tested),
//    2.9x faster than the scalar code at 4 096 samples with AVX-512, 2.2x with AVX2.
//  - Sources with E_j = 0 (unlit samples) are left out at no change in the result (brute force),
//    and so are not in the tree: which clusters stand for which sources depends on what is lit,
//    and the tree is built again on every call (no state): a source that moves or is lit anew can
//    regroup clusters, a change within the error.
//  - Determinism: each receiver sums its sources in a fixed order (set order, or the tree's
//    depth-first order), in double, and is written by one thread: bit-identical for any thread
//    count.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"
#include "core/thread_pool.h"
#include "gi/dipole.h"
#include "gi/sample.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"

namespace pbgi::gi {

struct TranslucentSet {
  DipoleRgb medium;
  std::vector<std::uint32_t> samples;  // indices into the sample array
  std::uint32_t material = 0;          // whose medium it is: an index into scenes::Scene::materials
};

// One set per translucent material of `scene`, holding its primitives' front and back samples
// in sample order; none when no material is translucent.
std::vector<TranslucentSet> translucent_sets(const scenes::Scene& scene, const SampledScene& sampled);

// The default error of the hierarchical gather (the angle below which a cluster of sources
// stands for them); 0 is brute force.
inline constexpr double kSubsurfaceError = 0.4;

// Which code evaluates the profile: the widest vectors the CPU has (AVX-512, else AVX2, else
// scalar), or one of them for tests and benchmarks (one the CPU lacks falls back to the next
// below). Every one gives the same bits.
enum class SubsurfaceBuild { best, avx512, avx2, scalar };

// M_o per sample of `samples` (irradiance: one entry per sample).
std::vector<vec3> subsurface_exitance(std::span<const Sample> samples, std::span<const SampleIrradiance> irradiance,
                                      std::span<const TranslucentSet> sets, ThreadPool& pool,
                                      double error = kSubsurfaceError, SubsurfaceBuild build = SubsurfaceBuild::best);

// The gather's two profile evaluations on `build`'s code, for tests: for the n = h.size() pairs,
// w[c * n + k] = dipole_disk_integral(medium.channel[c], h[k], rho[k]); for the n = r.size()
// distances, the three channels' dipole_profile_derivatives at r[k] into value, first and
// second [c * n + k]. Every build gives those functions' bits.
void subsurface_disk_integrals(SubsurfaceBuild build, const DipoleRgb& medium, std::span<const double> h,
                               std::span<const double> rho, std::span<double> w);
void subsurface_profile_derivatives(SubsurfaceBuild build, const DipoleRgb& medium, std::span<const double> r,
                                    std::span<double> value, std::span<double> first, std::span<double> second);

}  // namespace pbgi::gi
