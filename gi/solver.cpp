// Brute-force Jacobi solve of Bunnell's negative-light PBGI equations (see gi/solver.h).
//
// Inner loop. For receiver i and emitter j, with v = p_j - p_i left unnormalised (|v| = r), the
// products of gi/solver.h need no square root:
//     g_ij c_i = A_j cos_j c_i / (pi r2 + A_j) = a_j (|n_j.v|)(n_i.v) / (r2 (r2 + a_j)),
//     g_ij (u_k . v_hat) = a_j (|n_j.v|)(u_k.v) / (r2 (r2 + a_j)),        a_j = A_j / pi,
// so per pair one division gives the common factor f = |n_j.v| / (r2 (r2 + a_j)), and the
// receiver accumulates, per colour channel, S0 = sum a_j B_j f (n_i.v), St = sum a_j B_j f (t_i.v)
// and Sb = sum a_j B_j f (b_i.v). Then ir_k = S0 + cos phi_k St + sin phi_k Sb.
// a_j B+_j and a_j B-_j are computed once per iteration.
//
// Vectorisation and determinism. Emitters are stored as structure-of-arrays blocks of kLanes = 8
// floats and processed with GCC/Clang vector extensions: element-wise IEEE + - * / and compares,
// which round identically on every ISA (no FMA: -ffp-contract=off). Lane l of each accumulator
// sums emitters j = l mod 8 in index order; the lanes are then reduced in a fixed tree. The
// order of every addition depends only on the sample indices, never on the thread count or the
// kernel's vector width (4-wide SSE2, or 8-wide AVX2 when the CPU has it: the 8 lanes need 18
// SSE registers for the accumulators alone, so the 4-wide kernel makes two passes).
#include "gi/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>

#include "core/detmath.h"
#include "core/error.h"
#include "gi/form_factor.h"
#include "gi/gather_scaling.h"
#include "gi/jacobi.h"

namespace pbgi::gi {
namespace {

// Emitters are stored in blocks of kLanes; lane l of every accumulator sums the emitters
// j = l (mod kLanes) in index order. kLanes is part of the result's definition; the kernel's
// vector width (4 or 8 floats, see gather_lanes) is not.
constexpr std::size_t kLanes = 8;

struct Block {
  alignas(32) float v[kLanes];
};

// Receivers per parallel_for index: each index owns (writes) exactly these samples.
constexpr std::size_t kReceiverBlock = 32;

// A run of emitter blocks [begin, end) that a kernel visits.
struct BlockRun {
  std::size_t begin, end;
};

// The light emitters send, per block: a B+ and a B- per colour channel, and the runs of blocks
// worth visiting (all of them, unless group weights of zero remove some, see GroupedRadiance).
struct Radiance {
  std::vector<Block> front[3], back[3];
  std::vector<BlockRun> runs;

  explicit Radiance(std::size_t blocks) : runs{{0, blocks}} {
    for (int c = 0; c < 3; ++c) {
      front[c].assign(blocks, Block{});
      back[c].assign(blocks, Block{});
    }
  }
};

// Emitter side, structure of arrays in blocks of kLanes, padded with inert emitters (zero area,
// normal and radiance, placed at the last sample's position so that r2 stays finite).
struct Emitters {
  std::size_t blocks = 0;
  std::vector<Block> px, py, pz, nx, ny, nz, a;  // a = A / pi; fixed during the solve
  Radiance light{0};                             // unweighted, per iteration

  explicit Emitters(std::span<const Sample> samples) {
    const std::size_t n = samples.size();
    blocks = (n + kLanes - 1) / kLanes;
    for (auto* v : {&px, &py, &pz, &nx, &ny, &nz, &a}) v->assign(blocks, Block{});
    light = Radiance(blocks);
    for (std::size_t j = 0; j < blocks * kLanes; ++j) {
      const std::size_t b = j / kLanes, l = j % kLanes;
      const Sample& s = samples[std::min(j, n - 1)];
      px[b].v[l] = s.position.x;
      py[b].v[l] = s.position.y;
      pz[b].v[l] = s.position.z;
      if (j >= n) continue;
      nx[b].v[l] = s.normal.x;
      ny[b].v[l] = s.normal.y;
      nz[b].v[l] = s.normal.z;
      a[b].v[l] = s.area / kPiF;
    }
  }

  // The row-sum radiance of gi/gather_scaling.h: a gather then yields each receiver's net
  // form-factor sum (channel 0, the light it would get from surroundings of radiosity 1) and
  // the absolute row sum of the iteration (channel 1).
  void set_row_sum_radiance(std::span<const Sample> samples) {
    for (std::size_t j = 0; j < samples.size(); ++j) {
      const std::size_t b = j / kLanes, l = j % kLanes;
      const RowSumRadiance unit = row_sum_radiance(samples[j]);
      for (int c = 0; c < 3; ++c) {
        light.front[c][b].v[l] = unit.front[c] * a[b].v[l];
        light.back[c][b].v[l] = unit.back[c] * a[b].v[l];
      }
    }
  }

  // B+_j = E_j + rho_j R_j, B-_j = -s_j R_j, each scaled by a_j.
  void set_radiance(std::span<const Sample> samples, std::span<const SampleIrradiance> current) {
    for (std::size_t j = 0; j < samples.size(); ++j) {
      const std::size_t b = j / kLanes, l = j % kLanes;
      const Sample& s = samples[j];
      const vec3 r = received_along_normal(current[j]);
      const vec3 bp = s.emission + s.reflectance * r;
      const vec3 bm = -s.shadow * r;
      const float aj = a[b].v[l];
      for (int c = 0; c < 3; ++c) {
        light.front[c][b].v[l] = aj * bp[c];
        light.back[c][b].v[l] = aj * bm[c];
      }
    }
  }
};

// What each receiver group gathers (gi/group_dependencies.h): for every group g that some
// receiver belongs to, the emitters' a B+ and a B- times weight(g, group_j), formed as
// weight * (a B) in float. A group whose weights are all 1 (and every group when the table is
// empty) uses the unweighted radiance itself, so a table of ones gives exactly the bits of no
// table. Blocks whose weights for g are all 0 are left out of g's runs (slide 34: a great way to
// improve performance); a skipped block adds nothing, where visiting it would add zeros, which
// can differ only in the sign of a sum that is exactly zero.
class GroupedRadiance {
 public:
  GroupedRadiance(std::span<const Sample> receivers, std::span<const Sample> emitters,
                  const GroupDependencies& dependencies, std::size_t blocks)
      : dependencies_(dependencies), weighted_(dependencies.all_ones() ? 0 : dependencies.groups) {
    if (dependencies.all_ones()) return;
    const std::size_t groups = dependencies.groups;
    std::vector<bool> receives(groups, false);
    for (const Sample& r : receivers) {
      PBGI_ASSERT(r.group < groups);
      receives[r.group] = true;
    }
    for (const Sample& e : emitters) PBGI_ASSERT(e.group < groups);
    for (std::uint32_t g = 0; g < groups; ++g) {
      bool all_ones = true;
      for (const Sample& e : emitters) all_ones = all_ones && dependencies(g, e.group) == 1.0f;
      if (!receives[g] || all_ones) continue;
      weighted_[g] = std::make_unique<Radiance>(blocks);
      weighted_[g]->runs = nonzero_runs(emitters, g, blocks);
    }
    emitter_groups_.reserve(emitters.size());
    for (const Sample& e : emitters) emitter_groups_.push_back(e.group);
  }

  // Recomputes every group's weighted radiance from the unweighted one.
  void update(const Radiance& light) {
    unweighted_ = &light;
    for (std::uint32_t g = 0; g < weighted_.size(); ++g) {
      if (!weighted_[g]) continue;
      Radiance& out = *weighted_[g];
      for (std::size_t j = 0; j < emitter_groups_.size(); ++j) {
        const std::size_t b = j / kLanes, l = j % kLanes;
        const float weight = dependencies_(g, emitter_groups_[j]);
        for (int c = 0; c < 3; ++c) {
          out.front[c][b].v[l] = weight * light.front[c][b].v[l];
          out.back[c][b].v[l] = weight * light.back[c][b].v[l];
        }
      }
    }
  }

  const Radiance& for_receiver(const Sample& receiver) const {
    if (receiver.group < weighted_.size() && weighted_[receiver.group]) return *weighted_[receiver.group];
    return *unweighted_;
  }

 private:
  // Maximal runs of blocks holding at least one emitter that group g gathers with weight > 0.
  std::vector<BlockRun> nonzero_runs(std::span<const Sample> emitters, std::uint32_t g, std::size_t blocks) const {
    std::vector<BlockRun> runs;
    for (std::size_t b = 0; b < blocks; ++b) {
      bool visible = false;
      for (std::size_t j = b * kLanes; j < std::min(emitters.size(), (b + 1) * kLanes); ++j)
        visible = visible || dependencies_(g, emitters[j].group) != 0.0f;
      if (!visible) continue;
      if (!runs.empty() && runs.back().end == b) ++runs.back().end;
      else runs.push_back({b, b + 1});
    }
    return runs;
  }

  const GroupDependencies& dependencies_;
  std::vector<std::unique_ptr<Radiance>> weighted_;  // per group; null: gathers the unweighted light
  std::vector<std::uint32_t> emitter_groups_;
  const Radiance* unweighted_ = nullptr;
};

// Per-lane partial sums of one receiver: S0, St, Sb for each colour channel.
struct LaneSums {
  float s0[3][kLanes], st[3][kLanes], sb[3][kLanes];
};

// Vector types for the two kernel widths. may_alias: the kernel loads them straight from the
// Block float arrays, as the SSE/AVX intrinsic types do.
struct Width4 {
  static constexpr int W = 4;
  typedef float V __attribute__((vector_size(16), may_alias));
  typedef int M __attribute__((vector_size(16), may_alias));  // lanes all 0 or all 1 bits
};
struct Width8 {
  static constexpr int W = 8;
  typedef float V __attribute__((vector_size(32), may_alias));
  typedef int M __attribute__((vector_size(32), may_alias));
};

// The inner loop over all emitters for one receiver, W floats per vector. With W < kLanes it
// makes kLanes / W passes, pass h covering lanes [h W, (h + 1) W) of every block, so each lane
// sums the same emitters in the same order as with W = kLanes. Written without helper
// functions so that no vector type crosses a function boundary (ABI differs between ISAs).
template <class Width>
[[gnu::always_inline]] inline void gather_lanes(const Sample& receiver, const Emitters& em,
                                                const Radiance& light, LaneSums& out) {
  constexpr int W = Width::W;
  using V = typename Width::V;
  using M = typename Width::M;
#define PBGI_LOAD(array) (*reinterpret_cast<const V*>((array)[b].v + h * W))
  const V zero = {};
  const V pix = zero + receiver.position.x, piy = zero + receiver.position.y,
          piz = zero + receiver.position.z;
  const V nix = zero + receiver.normal.x, niy = zero + receiver.normal.y,
          niz = zero + receiver.normal.z;
  const V tix = zero + receiver.tangent.x, tiy = zero + receiver.tangent.y,
          tiz = zero + receiver.tangent.z;
  const V bix = zero + receiver.bitangent.x, biy = zero + receiver.bitangent.y,
          biz = zero + receiver.bitangent.z;

  for (std::size_t h = 0; h < kLanes / W; ++h) {
    V s0[3] = {zero, zero, zero}, st[3] = {zero, zero, zero}, sb[3] = {zero, zero, zero};
    // The runs are in block order: each lane still sums its emitters in index order
    for (const BlockRun& run : light.runs)
    for (std::size_t b = run.begin; b < run.end; ++b) {
      // Unnormalised direction to the emitter and the cosines it makes, times r
      const V vx = PBGI_LOAD(em.px) - pix, vy = PBGI_LOAD(em.py) - piy,
              vz = PBGI_LOAD(em.pz) - piz;
      const V r2 = (vx * vx + vy * vy) + vz * vz;
      const V ci = (nix * vx + niy * vy) + niz * vz;
      const V ti = (tix * vx + tiy * vy) + tiz * vz;
      const V bi = (bix * vx + biy * vy) + biz * vz;
      const V cj = (PBGI_LOAD(em.nx) * vx + PBGI_LOAD(em.ny) * vy) + PBGI_LOAD(em.nz) * vz;
      // j's front faces i when n_j . v < 0: it sends B+, otherwise its back sends B-
      const M faces_receiver = cj < zero;
      const V cos_j = (V)((M)cj & 0x7fffffff);
      // Common factor; the receiver keeps only its front hemisphere (this also drops r2 == 0)
      const V f_all = cos_j / (r2 * (r2 + PBGI_LOAD(em.a)));
      const V f = (V)((ci > zero) & (M)f_all);
      for (int c = 0; c < 3; ++c) {
        const M radiance = (faces_receiver & (M)PBGI_LOAD(light.front[c])) |
                           (~faces_receiver & (M)PBGI_LOAD(light.back[c]));
        const V w = (V)radiance * f;
        s0[c] += w * ci;
        st[c] += w * ti;
        sb[c] += w * bi;
      }
    }
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < W; ++l) {
        out.s0[c][h * W + l] = s0[c][l];
        out.st[c][h * W + l] = st[c][l];
        out.sb[c][h * W + l] = sb[c][l];
      }
  }
#undef PBGI_LOAD
}

// The scalar reference kernel: the same lanes, the same expressions in the same order, one float
// at a time. The vector kernels must give exactly its bits (tests/gi/solver_test.cpp).
void gather_lanes_scalar(const Sample& receiver, const Emitters& em, const Radiance& light, LaneSums& out) {
  const vec3 pi = receiver.position, ni = receiver.normal, ti = receiver.tangent, bi = receiver.bitangent;
  for (int c = 0; c < 3; ++c)
    for (std::size_t l = 0; l < kLanes; ++l) out.s0[c][l] = out.st[c][l] = out.sb[c][l] = 0.0f;
  for (const BlockRun& run : light.runs)  // in block order, like the vector kernels
  for (std::size_t b = run.begin; b < run.end; ++b)
    for (std::size_t l = 0; l < kLanes; ++l) {
      const float vx = em.px[b].v[l] - pi.x, vy = em.py[b].v[l] - pi.y, vz = em.pz[b].v[l] - pi.z;
      const float r2 = (vx * vx + vy * vy) + vz * vz;
      const float ci = (ni.x * vx + ni.y * vy) + ni.z * vz;
      const float tv = (ti.x * vx + ti.y * vy) + ti.z * vz;
      const float bv = (bi.x * vx + bi.y * vy) + bi.z * vz;
      const float cj = (em.nx[b].v[l] * vx + em.ny[b].v[l] * vy) + em.nz[b].v[l] * vz;
      const bool faces_receiver = cj < 0.0f;
      const float cos_j = std::fabs(cj);
      const float f_all = cos_j / (r2 * (r2 + em.a[b].v[l]));
      const float f = ci > 0.0f ? f_all : 0.0f;
      for (int c = 0; c < 3; ++c) {
        const float radiance = faces_receiver ? light.front[c][b].v[l] : light.back[c][b].v[l];
        const float w = radiance * f;
        out.s0[c][l] += w * ci;
        out.st[c][l] += w * tv;
        out.sb[c][l] += w * bv;
      }
    }
}

// Two builds of the kernel: 4-wide for any x86-64 (SSE2) or other target, 8-wide compiled for
// AVX2 and picked at run time when the CPU has it. Both use only IEEE + - * / and bit
// operations (no FMA: -ffp-contract=off, and "avx2" does not enable FMA), so they produce the
// same bits; tests/gi/solver_test.cpp checks that.
void gather_lanes_4(const Sample& receiver, const Emitters& em, const Radiance& light, LaneSums& out) {
  gather_lanes<Width4>(receiver, em, light, out);
}
#if defined(__x86_64__) || defined(__i386__)
#define PBGI_GI_HAVE_AVX2_KERNEL 1
[[gnu::target("avx2")]] void gather_lanes_8(const Sample& receiver, const Emitters& em,
                                            const Radiance& light, LaneSums& out) {
  gather_lanes<Width8>(receiver, em, light, out);
}
bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#else
#define PBGI_GI_HAVE_AVX2_KERNEL 0
#endif

// Fixed-order reduction of one accumulator's lanes.
inline float reduce_lanes(const float (&x)[kLanes]) {
  static_assert(kLanes == 8, "reduce_lanes is written for 8 lanes");
  return ((x[0] + x[1]) + (x[2] + x[3])) + ((x[4] + x[5]) + (x[6] + x[7]));
}

using GatherKernel = void (*)(const Sample&, const Emitters&, const Radiance&, LaneSums&);

GatherKernel pick_kernel(int vector_width) {
#if PBGI_GI_HAVE_AVX2_KERNEL
  if (vector_width == 8 || ((vector_width == 0 || vector_width == 16) && cpu_has_avx2())) {
    PBGI_ASSERT(cpu_has_avx2());
    return gather_lanes_8;
  }
#endif
  if (vector_width == 1) return gather_lanes_scalar;
  PBGI_ASSERT(vector_width == 0 || vector_width == 4 || vector_width == 16);
  return gather_lanes_4;
}

// Gathers the three irradiance values of one receiver from all emitters (undamped), with the
// weights of its group.
SampleIrradiance gather(const Sample& receiver, const Emitters& em, const GroupedRadiance& light,
                        GatherKernel kernel) {
  LaneSums sums;
  kernel(receiver, em, light.for_receiver(receiver), sums);
  // Reduce the lanes in a fixed order and form ir_k = S0 + cos phi_k St + sin phi_k Sb
  SampleIrradiance out;
  for (int c = 0; c < 3; ++c) {
    const float e0 = reduce_lanes(sums.s0[c]), et = reduce_lanes(sums.st[c]),
                eb = reduce_lanes(sums.sb[c]);
    for (int k = 0; k < 3; ++k) out.ir[k][c] = e0 + (kBasisCos[k] * et + kBasisSin[k] * eb);
  }
  return out;
}

// Net form-factor sums and absolute row sums per receiver, and the direct light of the receivers
// whose bounce the bound scales (gi/gather_scaling.h). Leaves the emitters' radiance undefined.
GatherScaling measure_gather_scaling(std::span<const Sample> receivers, std::span<const Sample> emitter_samples,
                                     Emitters& emitters, GroupedRadiance& light, GatherKernel kernel,
                                     bool bound_row_sums, ThreadPool& pool) {
  const std::size_t n = receivers.size();
  GatherScaling scaling(n, bound_row_sums);
  emitters.set_row_sum_radiance(emitter_samples);
  light.update(emitters.light);
  pool.parallel_for((n + kReceiverBlock - 1) / kReceiverBlock, [&](std::size_t block, unsigned) {
    const std::size_t end = std::min(n, (block + 1) * kReceiverBlock);
    for (std::size_t i = block * kReceiverBlock; i < end; ++i)
      scaling.measure(i, gather(receivers[i], emitters, light, kernel));
  });
  // Direct light: the gather of B+ = E, B- = 0, which R = 0 gives
  const std::vector<std::size_t>& bounded = scaling.collect_bounded();
  if (bounded.empty()) return scaling;
  emitters.set_radiance(emitter_samples, std::vector<SampleIrradiance>(emitter_samples.size()));
  light.update(emitters.light);
  pool.parallel_for((bounded.size() + kReceiverBlock - 1) / kReceiverBlock, [&](std::size_t block, unsigned) {
    const std::size_t end = std::min(bounded.size(), (block + 1) * kReceiverBlock);
    for (std::size_t k = block * kReceiverBlock; k < end; ++k)
      scaling.set_direct(bounded[k], gather(receivers[bounded[k]], emitters, light, kernel));
  });
  return scaling;
}

}  // namespace

std::vector<SampleIrradiance> gather_at(std::span<const Sample> receivers, std::span<const Sample> samples,
                                        std::span<const SampleIrradiance> solved, ThreadPool& pool,
                                        const GroupDependencies& dependencies, int vector_width, bool bound_row_sums) {
  PBGI_ASSERT(solved.size() == samples.size());
  std::vector<SampleIrradiance> out(receivers.size());
  if (samples.empty()) return out;
  Emitters emitters(samples);
  GroupedRadiance light(receivers, samples, dependencies, emitters.blocks);
  const GatherKernel kernel = pick_kernel(vector_width);
  const GatherScaling scaling =
      measure_gather_scaling(receivers, samples, emitters, light, kernel, bound_row_sums, pool);
  emitters.set_radiance(samples, solved);
  light.update(emitters.light);
  const std::size_t n = receivers.size();
  pool.parallel_for((n + kReceiverBlock - 1) / kReceiverBlock, [&](std::size_t block, unsigned) {
    const std::size_t end = std::min(n, (block + 1) * kReceiverBlock);
    for (std::size_t i = block * kReceiverBlock; i < end; ++i) {
      out[i] = gather(receivers[i], emitters, light, kernel);
      scaling.apply(i, out[i]);
    }
  });
  return out;
}

bool diverging(std::span<const float> changes, float residual, const SolveOptions& options, int remaining) {
  constexpr std::size_t kFirst = 8, kWindow = 4;
  // Below this residual a change is float rounding (a few ulps of the largest value), which
  // stops shrinking without diverging: a tolerance under it cannot be met either way.
  constexpr float kRoundingResidual = 16.0f * 1.1920929e-7f;
  if (changes.size() < kFirst) return false;
  if (std::isnan(residual)) return true;
  if (!(residual > kRoundingResidual)) return false;
  const float now = changes.back(), before = changes[changes.size() - 1 - kWindow];
  if (!(now < before)) return true;
  if (options.fixed_iterations > 0 || !(residual >= options.tolerance)) return false;
  // Iterations to the tolerance at the rate of the last four: k = 4 ln(tolerance / residual) / ln(now / before)
  const double needed = static_cast<double>(kWindow) * detmath::log(static_cast<double>(options.tolerance) / residual) /
                        detmath::log(static_cast<double>(now) / before);
  return needed > remaining;
}

SolveResult solve(std::span<const Sample> samples, const SolveOptions& options, ThreadPool& pool,
                  const IterationCallback& on_iteration, std::span<const SampleIrradiance> initial) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = samples.size();
  if (n == 0)
    return jacobi_solve(0, 0, options, pool, on_iteration, initial, false, [](auto) {}, [](std::size_t, auto&&) {});

  // Copy the emitter geometry into vector-friendly blocks
  Emitters emitters(samples);
  GroupedRadiance light(samples, samples, options.dependencies, emitters.blocks);
  const GatherKernel kernel = pick_kernel(options.vector_width);

  // Net form-factor sums and absolute row sums: where the disk approximation lets a receiver see
  // more than its whole hemisphere (disks larger than their distance to it), scale its gather
  // down to a net sum of 1, and, with the bound, its bounce down to an absolute row sum of
  // kRowSumBound (gi/solver.h "Divergence": only when the iteration diverges without it, by default)
  auto attempt = [&](bool bound) {
    const GatherScaling scaling = measure_gather_scaling(samples, samples, emitters, light, kernel, bound, pool);
    SolveResult attempt_result = jacobi_solve(
        n, (n + kReceiverBlock - 1) / kReceiverBlock, options, pool, on_iteration, initial,
        !bound && options.row_sum_bound == RowSumBound::WhereDiverging,
        [&](std::span<const SampleIrradiance> current) {
          emitters.set_radiance(samples, current);
          light.update(emitters.light);
        },
        [&](std::size_t block, auto&& store) {
          const std::size_t end = std::min(n, (block + 1) * kReceiverBlock);
          for (std::size_t i = block * kReceiverBlock; i < end; ++i) {
            SampleIrradiance gathered = gather(samples[i], emitters, light, kernel);
            scaling.apply(i, gathered);
            store(i, gathered);
          }
        });
    attempt_result.stats.bounded_rows = scaling.bounded_count();
    attempt_result.stats.row_sums_bounded = bound;
    return attempt_result;
  };
  SolveResult result = attempt(options.row_sum_bound == RowSumBound::Always);
  if (const int discarded = result.stats.discarded_iterations; discarded > 0) {
    result = attempt(true);
    result.stats.discarded_iterations = discarded;
  }
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pbgi::gi
