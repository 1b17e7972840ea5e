#include "reference/visibility_transfer.h"

#include <algorithm>
#include <chrono>

#include "core/error.h"
#include "core/memory_budget.h"
#include "gi/form_factor.h"
#include "gi/gather_scaling.h"
#include "gi/irradiance_basis.h"
#include "gi/jacobi.h"

namespace pbgi::reference {
namespace {

// Receivers per parallel_for index: each index owns (writes) exactly these.
constexpr std::size_t kReceiverBlock = 32;

// Whether j shows receiver i its front inside i's front hemisphere: the pairs that exchange light.
bool facing(const gi::Sample& i, const gi::Sample& j) {
  const vec3 v = j.position - i.position;
  return glm::dot(i.normal, v) > 0.0f && glm::dot(j.normal, v) < 0.0f;
}

// One ray between two samples, each end moved off its surface.
bool segment_free(const RayScene& scene, const gi::Sample& a, const gi::Sample& b) {
  const vec3 from = scene.offset(a.position, a.normal), to = scene.offset(b.position, b.normal);
  return !scene.occluded(Ray{from, to - from, 0.0f, 1.0f});
}

// One bit per (receiver, emitter) pair.
class Bits {
 public:
  Bits(std::size_t rows, std::size_t columns) : words_((columns + 63) / 64), bits_(rows * words_, 0) {}
  static std::uint64_t bytes(std::size_t rows, std::size_t columns) { return rows * ((columns + 63) / 64) * 8; }
  bool operator()(std::size_t row, std::size_t column) const { return (bits_[row * words_ + column / 64] >> (column % 64)) & 1u; }
  void set(std::size_t row, std::size_t column) { bits_[row * words_ + column / 64] |= std::uint64_t{1} << (column % 64); }

 private:
  std::size_t words_;
  std::vector<std::uint64_t> bits_;
};

// What emitter j sends a receiver of each group: a_j B+_j per colour channel (gi/solver.cpp's
// a_j = A_j / pi), times the group weight, formed as in the PBGI solve.
struct EmitterLight {
  std::vector<vec3> light;  // a_j B+_j
  const gi::GroupDependencies* dependencies;
  vec3 towards(const gi::Sample& receiver, std::size_t j, const gi::Sample& emitter) const {
    if (dependencies->all_ones()) return light[j];
    return (*dependencies)(receiver.group, emitter.group) * light[j];
  }
};

// Receiver i's three values from the emitters it sees (visible(j)), gi/solver.h's transfer
// without negative light; the common factor in float as gi/solver.cpp forms it, the sums in
// double in emitter order.
template <class Visible>
gi::SampleIrradiance gather(const gi::Sample& receiver, std::span<const gi::Sample> emitters, const EmitterLight& light,
                            Visible&& visible) {
  double s0[3] = {0, 0, 0}, st[3] = {0, 0, 0}, sb[3] = {0, 0, 0};
  for (std::size_t j = 0; j < emitters.size(); ++j) {
    const gi::Sample& e = emitters[j];
    const vec3 v = e.position - receiver.position;
    const float ci = (receiver.normal.x * v.x + receiver.normal.y * v.y) + receiver.normal.z * v.z;
    const float cj = (e.normal.x * v.x + e.normal.y * v.y) + e.normal.z * v.z;
    if (!(ci > 0.0f) || !(cj < 0.0f) || !visible(j)) continue;
    const float r2 = (v.x * v.x + v.y * v.y) + v.z * v.z;
    const float tv = (receiver.tangent.x * v.x + receiver.tangent.y * v.y) + receiver.tangent.z * v.z;
    const float bv = (receiver.bitangent.x * v.x + receiver.bitangent.y * v.y) + receiver.bitangent.z * v.z;
    const float f = -cj / (r2 * (r2 + e.area / gi::kPiF));
    const vec3 sent = light.towards(receiver, j, e);
    for (int c = 0; c < 3; ++c) {
      const float w = sent[c] * f;
      s0[c] += static_cast<double>(w * ci);
      st[c] += static_cast<double>(w * tv);
      sb[c] += static_cast<double>(w * bv);
    }
  }
  gi::SampleIrradiance out;
  for (int c = 0; c < 3; ++c) {
    const float e0 = static_cast<float>(s0[c]), et = static_cast<float>(st[c]), eb = static_cast<float>(sb[c]);
    for (int k = 0; k < 3; ++k) out.ir[k][c] = e0 + (gi::kBasisCos[k] * et + gi::kBasisSin[k] * eb);
  }
  return out;
}

// a_j times: the row-sum radiance's fronts (gi/gather_scaling.h: 1 and max rho), the emission
// alone (the direct light), or E + rho R for the current irradiance R.
EmitterLight row_sum_light(std::span<const gi::Sample> samples, const gi::GroupDependencies& dependencies) {
  EmitterLight out{{}, &dependencies};
  for (const gi::Sample& s : samples) out.light.push_back(gi::row_sum_radiance(s).front * (s.area / gi::kPiF));
  return out;
}
EmitterLight sent_light(std::span<const gi::Sample> samples, std::span<const gi::SampleIrradiance> current,
                        const gi::GroupDependencies& dependencies) {
  EmitterLight out{{}, &dependencies};
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const gi::Sample& s = samples[j];
    const vec3 bp = current.empty() ? s.emission : s.emission + s.reflectance * gi::received_along_normal(current[j]);
    out.light.push_back((s.area / gi::kPiF) * bp);
  }
  return out;
}

// Receiver i's row sums and, when the bound applies to it, its direct light.
template <class Visible>
void measure(gi::GatherScaling& scaling, std::size_t i, const gi::Sample& receiver, std::span<const gi::Sample> emitters,
             const EmitterLight& row_sums, const EmitterLight& direct, Visible&& visible) {
  scaling.measure(i, gather(receiver, emitters, row_sums, visible));
  if (scaling.bounded(i)) scaling.set_direct(i, gather(receiver, emitters, direct, visible));
}

}  // namespace

VisibilityTransfer::VisibilityTransfer(const scenes::Scene& scene)
    : scene_(std::make_unique<RayScene>(scene)), rays_(std::make_unique<std::atomic<std::uint64_t>>(0)) {}

gi::SolveResult VisibilityTransfer::solve(std::span<const gi::Sample> samples, const gi::SolveOptions& options,
                                          ThreadPool& pool, const gi::IterationCallback& on_iteration,
                                          std::span<const gi::SampleIrradiance> initial) const {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = samples.size();
  const std::size_t blocks = (n + kReceiverBlock - 1) / kReceiverBlock;
  // Cast one ray per facing pair: row i holds the pairs (i, j > i), and visibility is symmetric
  memory::require(Bits::bytes(n, n), "--transfer visibility: the visibility of " + std::to_string(n) + " samples");
  Bits visible(n, n);
  pool.parallel_for(n, [&](std::size_t i, unsigned) {
    std::uint64_t cast = 0;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!facing(samples[i], samples[j])) continue;
      ++cast;
      if (segment_free(*scene_, samples[i], samples[j])) visible.set(i, j);
    }
    rays_->fetch_add(cast, std::memory_order_relaxed);
  });
  auto visible_from = [&](std::size_t i) {
    return [&visible, i](std::size_t j) { return i < j ? visible(i, j) : visible(j, i); };
  };
  // Net form-factor sums and absolute row sums with this visibility (gi/gather_scaling.h).
  // Without negative light every scaled row sum is at most max rho, so the iteration converges
  // and no divergence is watched for: the bound applies only when asked for always.
  const bool bound = options.row_sum_bound == gi::RowSumBound::Always;
  gi::GatherScaling scaling(n, bound);
  const EmitterLight row_sums = row_sum_light(samples, options.dependencies);
  const EmitterLight direct = sent_light(samples, {}, options.dependencies);
  pool.parallel_for(blocks, [&](std::size_t block, unsigned) {
    for (std::size_t i = block * kReceiverBlock; i < std::min(n, (block + 1) * kReceiverBlock); ++i)
      measure(scaling, i, samples[i], samples, row_sums, direct, visible_from(i));
  });
  // Jacobi iterations over the visible pairs
  EmitterLight light{{}, &options.dependencies};
  gi::SolveResult result = gi::jacobi_solve(
      n, blocks, options, pool, on_iteration, initial, false,
      [&](std::span<const gi::SampleIrradiance> current) { light = sent_light(samples, current, options.dependencies); },
      [&](std::size_t block, auto&& store) {
        for (std::size_t i = block * kReceiverBlock; i < std::min(n, (block + 1) * kReceiverBlock); ++i) {
          gi::SampleIrradiance gathered = gather(samples[i], samples, light, visible_from(i));
          scaling.apply(i, gathered);
          store(i, gathered);
        }
      });
  result.stats.bounded_rows = scaling.bounded_count();
  result.stats.row_sums_bounded = bound;
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<gi::SampleIrradiance> VisibilityTransfer::gather_at(std::span<const gi::Sample> receivers,
                                                                std::span<const gi::Sample> samples,
                                                                std::span<const gi::SampleIrradiance> solved,
                                                                const gi::SolveOptions& options, ThreadPool& pool) const {
  PBGI_ASSERT(solved.size() == samples.size());
  const std::size_t n = receivers.size();
  std::vector<gi::SampleIrradiance> out(n);
  gi::GatherScaling scaling(n, options.row_sum_bound == gi::RowSumBound::Always);
  const EmitterLight row_sums = row_sum_light(samples, options.dependencies);
  const EmitterLight direct = sent_light(samples, {}, options.dependencies);
  const EmitterLight light = sent_light(samples, solved, options.dependencies);
  // Per receiver: its visibility row (one ray per facing pair), its row sums, its gather
  pool.parallel_for((n + kReceiverBlock - 1) / kReceiverBlock, [&](std::size_t block, unsigned) {
    Bits row(1, samples.size());
    std::uint64_t cast = 0;
    for (std::size_t i = block * kReceiverBlock; i < std::min(n, (block + 1) * kReceiverBlock); ++i) {
      row = Bits(1, samples.size());
      for (std::size_t j = 0; j < samples.size(); ++j) {
        if (!facing(receivers[i], samples[j])) continue;
        ++cast;
        if (segment_free(*scene_, receivers[i], samples[j])) row.set(0, j);
      }
      auto visible = [&row](std::size_t j) { return row(0, j); };
      measure(scaling, i, receivers[i], samples, row_sums, direct, visible);
      out[i] = gather(receivers[i], samples, light, visible);
      scaling.apply(i, out[i]);
    }
    rays_->fetch_add(cast, std::memory_order_relaxed);
  });
  return out;
}

}  // namespace pbgi::reference
