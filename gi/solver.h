// Public API (docs/library.md): SolveOptions, the solver's settings in shading::RenderSettings.
//
// The brute-force PBGI solver: every sample gathers from every other sample, O(n^2) per iteration.
//
// Conventions (Bunnell 2010, slide 10; GPU Gems 2 ch. 14 for the transfer):
//  - Units. B, the light leaving a sample, is radiant exitance; R, the light a sample receives,
//    is irradiance; E (Sample::emission) is radiant exitance. All W/m^2 (or power per scene
//    unit^2). The solver is scale-free: multiplying every length by k leaves B and R unchanged.
//  - Per sample j, with R_j its irradiance along its normal:
//        B+_j = E_j + rho_j R_j      emitted forward, from the side n_j points to;
//        B-_j = -s_j R_j             negative light emitted backward: the shadow it casts.
//  - Transfer from j to receiver i (visibility ignored). v = p_j - p_i, r2 = v.v, v_hat = v/|v|.
//    Pairs with j == i or r2 == 0 are skipped. The receiver gathers only from its front
//    hemisphere: c_i = n_i . v_hat, skipped if c_i <= 0. With c_j = n_j . v_hat: if c_j < 0, j's
//    front faces i and B = B+_j, cos_j = -c_j; otherwise B = B-_j, cos_j = c_j. Then
//        g_ij = A_j cos_j / (pi r2 + A_j)                       (gi/form_factor.h)
//        E_n,i += B g_ij c_i                                     (irradiance along n_i)
//        ir_k,i += B g_ij sqrt(2) (d_k . v_hat) = B g_ij (c_i + u_k . v_hat)
//    for the three tangent-space directions d_k of gi/irradiance_basis.h (45 degrees from the
//    normal, azimuths 0/120/240 degrees). The receiver cosine in ir_k is NOT clamped, so:
//        (ir_1 + ir_2 + ir_3) / 3 = E_n exactly (up to rounding), and what a sample re-emits is
//        R_j = received_along_normal(ir_j) = that average.
//    ir_k may be negative (negative light, or an unclamped cosine at a grazing emitter).
//  - Net form-factor sums. With every emitter at B+ = 1 and B- = -s (surroundings of radiosity
//    1 and their shadows), a receiver gathers N_i = sum_j g_ij c_i (+1 for fronts, -s_j for
//    backs): an occluder's back cancels what its front hides, so N_i is at most 1 for real
//    geometry (the gross sum is not: the floor of the Cornell box sees 1.7 counting the blocks'
//    fronts and backs). The disk approximation overshoots where disks are larger than their
//    distance to the receiver (two surfaces in contact, a small gap between large samples):
//    two facing grids of unit disks 0.05 apart reach N > 3 and light grows at every bounce
//    (tests/gi/solver_test.cpp "Form-factor sums"). So each
//    receiver's gather is scaled by 1 / max(1, N_i), measured once per solve. This changes
//    nothing where N_i <= 1 (the furnace, most of the Cornell box).
//  - Absolute row sums. Per colour channel the iteration is R_i <- D_i + sum_j M_ij R_j, with
//    D_i the direct light (the E_j gathered) and M_ij = g_ij c_i rho_j where j shows i its front,
//    -g_ij c_i s_j where it shows its back. Jacobi converges when M's spectral radius is below 1;
//    Gershgorin bounds that radius by the largest absolute row sum A_i = sum_j |M_ij|, which the
//    net scaling does not bound: fronts and backs can both overshoot and cancel in N_i. Khronos
//    BoxAnimated at 0 s has its inner box 0.014 from the outer box's inner walls, whose disks
//    have radius 0.23: a wall sample gathers 1.84 from fronts and 2.06 from backs, N_i = 0.76
//    but A_i = 3.9, 290 of 872 samples have A_i > 1, and the irradiance grew without bound
//    (brute force and hierarchy alike; docs/solver.md, "Iterations"). So A_i is measured in
//    the same gather as N_i (gi/gather_scaling.h; with max_c rho_j,c, an upper bound of every
//    channel's sum), and where scale_i A_i > kRowSumBound = 1 - 1/64, scale_i = 1 / max(1, N_i),
//    the receiver keeps its direct light scale_i D_i and multiplies the rest of its gather, the
//    bounce and the negative light, by kRowSumBound / A_i (D_i: one more gather per solve, of
//    the bounded receivers only; the hierarchy measures A_i through its cut, gi/hierarchy.h).
//    Every row sum is then at most 63/64, so the iteration converges: an error shrinks by at
//    least 63/64 per iteration (BoxAnimated at 0 s: 18 iterations, 448 of 872 samples bounded).
//    63/64 is close to 1 so that a bounded receiver loses little, exact in float, and bounds
//    any result by 64 times the direct light. The cost: a bounded receiver's reflected light
//    and its shadows are both scaled by kRowSumBound / (scale_i A_i) (light is not conserved
//    there; it is darker where it gathers more light than shadow), and the bound applies
//    wherever A_i is large, not only where Jacobi would diverge: a receiver that sees an
//    occluder's front and back over a fraction F of its view adds (rho + s) F, so rooms with
//    objects in them have many bounded samples (golden two_rooms_0s: 515 of 1408, 7/255 darker
//    on average; docs/solver.md). Without negative light,
//    scale_i A_i <= max rho min(N_i, 1), so the bound touches such a receiver only if
//    rho > 63/64: the furnace (rho = 0.5, tests/gi/furnace_test.cpp) stays exact. Where the
//    bound does not apply nothing is multiplied: those receivers keep the bits of
//    RowSumBound::Never.
//  - Divergence (SolveOptions::row_sum_bound = WhereDiverging, the default). The bound costs
//    light wherever row sums are large, also where Jacobi converges without it: on the default
//    Cornell box (789 of 4 054 samples bounded) it takes a fifth of the converged brightness,
//    against a path-traced reference, and the unbounded solve converges there. So the solve runs
//    without the bound first and watches the largest change of an iteration, c_n: a converging
//    iteration shrinks it (by the spectral radius per iteration, asymptotically); a diverging one
//    does not. From iteration 8 on, if c_n >= c_(n-4) (no shrinking over four iterations), or if
//    the shrinking over those four predicts more iterations to the tolerance than max_iterations
//    leaves (a spectral radius so close to 1 that the unbounded solve cannot finish), and the
//    residual is above float rounding (16 ulps: a change that stalls there has converged as far
//    as float allows, tolerance or not), the solve
//    starts again from its initial values with the bound (RowSumBound::Always). Both tests are
//    on values the iteration computes in a fixed order, so the choice is the same on every
//    machine and thread count. Fixed iteration counts (--iterations) watch the same way.
//  - Groups (slides 33-34, gi/group_dependencies.h): a receiver of group g gathers emitter j's
//    a_j B+_j and a_j B-_j times weight(g, group_j), in the iterations and in the row sums
//    (net and absolute) alike (a group that sees nothing of another is not scaled down for it either). An empty
//    table, or a row of ones, gives exactly the bits of the solve without groups; emitter blocks
//    of 8 whose weights are all 0 are skipped (a sum that is exactly zero may then be +0 not -0).
//  - Iteration: Jacobi. R starts at 0, or at a caller-supplied previous result (frame-to-frame
//    coherence, slide 22). Iteration n computes every receiver's new values from B computed
//    from iteration n-1's values, so iteration 1 from R = 0 is direct light from emitters only,
//    iteration 2 adds the first bounce and the first shadows, and so on (slides 11-16).
//    Damping w: stored = w * new + (1 - w) * old (w = 1: plain Jacobi). Negative light makes
//    plain Jacobi oscillate in closed scenes (shadows overshoot, then the negative light of
//    under-lit surfaces overshoots back; tests/gi/solver_test.cpp "Damping"); it still converges
//    there, and w = 0.6 removes the oscillation at the cost of more iterations.
//  - Residual of an iteration: max over samples, k and colour channels of |new - old| (new =
//    undamped, so the residual measures the fixed-point equation and is comparable across
//    damping factors), divided by max(max |new| over everything, 1e-30).
//  - Sample order: results are indexed like the input samples.
//  - Determinism: bit-identical results for any thread count (one writer per sample, emitters
//    summed in index order into 8 fixed lanes reduced in a fixed order). The lane count is part
//    of the result: changing kLanes in solver.cpp changes the last bits.
//  - Range: r2 * (r2 + A/pi) is formed in float, so distances between samples should stay within
//    about 1e-9 .. 1e9 scene units.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "core/math.h"
#include "core/thread_pool.h"
#include "gi/group_dependencies.h"
#include "gi/hierarchy.h"
#include "gi/irradiance_basis.h"
#include "gi/sample.h"

namespace pbgi::gi {

struct SampleIrradiance {
  vec3 ir[3];  // W/m^2 along d_1, d_2, d_3 (times sqrt(2), see above)
};

// When the solve bounds the absolute row sums (above):
//  - Never: the net form-factor scaling only; diverges where thin gaps separate large disks.
//  - Always: every receiver whose scaled row sum exceeds kRowSumBound is bounded.
//  - WhereDiverging: solve without the bound; only if that iteration diverges (or converges too
//    slowly to finish within max_iterations) start again with it (above, "Divergence").
enum class RowSumBound { Never, WhereDiverging, Always };

struct SolveOptions {
  int fixed_iterations = 0;  // > 0: run exactly this many iterations (teaching, slides 11-16)
  int max_iterations = 200;  // otherwise iterate until residual < tolerance or this count
  float tolerance = 1e-4f;
  float damping = 1.0f;  // w in (0, 1]
  // Inner-loop kernel: 0 picks the fastest the CPU supports; 1 is the scalar reference; 4 forces
  // the SSE2/generic kernel, 8 the AVX2 one (x86 CPUs with AVX2 only), 16 the hierarchy's AVX-512
  // build (16-lane packets, gi/hierarchy.h; AVX2 where the CPU lacks it, and for brute force).
  // The results are bit-identical for every value; 8 is ~2.2x faster than 4 for brute force
  // (0.87 vs 1.9 ns per sample pair per thread, bench/solve_bench.cpp).
  int vector_width = 0;
  // Who gathers from whom (gi/group_dependencies.h); empty: everyone from everyone.
  GroupDependencies dependencies;
  // When to bound the absolute row sums (above, "Absolute row sums" and "Divergence").
  RowSumBound row_sum_bound = RowSumBound::WhereDiverging;
  // Accuracy of the far-field approximation of gi::HierarchicalSolver (gi/hierarchy.h); the
  // brute-force solve() ignores it.
  HierarchyOptions hierarchy;
};

struct SolveStats {
  int iterations = 0;
  float residual = 0;  // of the last iteration
  std::size_t bounded_rows = 0;  // receivers whose bounce the absolute row-sum bound scales
  // Whether the solve applied the row-sum bound (RowSumBound::WhereDiverging: it diverged
  // without), and the iterations of the unbounded attempt it then discarded. Gathers from the
  // solved samples (gather_at) apply the bound exactly when the solve did.
  bool row_sums_bounded = false;
  int discarded_iterations = 0;
  float magnitude = 0;  // the largest |value| the last iteration computed (before damping)
  double seconds = 0;  // wall time of the whole solve
};

struct SolveResult {
  std::vector<SampleIrradiance> irradiance;
  SolveStats stats;
};

using IterationCallback = std::function<void(int iteration, std::span<const SampleIrradiance>)>;

// Solves for every sample's three irradiance values. on_iteration(n, current) is called after
// each iteration n = 1, 2, ... if set. initial, if not empty, must have one entry per sample.
SolveResult solve(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool,
                  const IterationCallback& on_iteration = {},
                  std::span<const SampleIrradiance> initial = {});

// gi/solver.h "Divergence": whether an iteration whose largest changes so far are `changes`
// (one per iteration, the last one's residual `residual`, `remaining` iterations left) diverges.
// NaN counts as diverging. Both solvers watch their iterations with it (gi/jacobi.h).
bool diverging(std::span<const float> changes, float residual, const SolveOptions& options, int remaining);

// The irradiance a solved sample cloud sends to other receivers (points that did not take part in
// the solve, e.g. render vertices when a scene has more vertices than samples): one gather of
// the converged B+ and B- of `samples` (`solved` their irradiance), with the same transfer and
// net form-factor scaling and row-sum bound as the solve, and the receivers' groups weighting what
// they gather. Deterministic like the solve.
std::vector<SampleIrradiance> gather_at(std::span<const Sample> receivers, std::span<const Sample> samples,
                                        std::span<const SampleIrradiance> solved, ThreadPool& pool,
                                        const GroupDependencies& dependencies = {}, int vector_width = 0,
                                        bool bound_row_sums = false);

// Irradiance along the sample's normal: the average of the three values (slide 23).
inline vec3 received_along_normal(const SampleIrradiance& s) {
  return (s.ir[0] + s.ir[1] + s.ir[2]) / 3.0f;
}

}  // namespace pbgi::gi
