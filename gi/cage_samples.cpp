#include "gi/cage_samples.h"

#include <algorithm>
#include <array>

#include "core/error.h"
#include "gi/subsurface.h"

namespace pbgi::gi {
namespace {

// K colours per entry, in double while they are carried.
template <std::size_t K>
using Values = std::vector<std::array<dvec3, K>>;

// One row of a sparse map applied to `in`, summed in the row's order.
template <std::size_t K>
Values<K> apply_rows(const scenes::SparseRows& rows, const Values<K>& in) {
  Values<K> out(rows.rows());
  for (std::size_t r = 0; r < rows.rows(); ++r) {
    std::array<dvec3, K> sum;
    sum.fill(dvec3(0.0));
    for (std::uint32_t i = rows.offsets[r]; i < rows.offsets[r + 1]; ++i)
      for (std::size_t k = 0; k < K; ++k) sum[k] += rows.weights[i] * in[rows.columns[i]][k];
    out[r] = sum;
  }
  return out;
}

template <std::size_t K>
Values<K> carry(const scenes::CageGi& cage, const Values<K>& faces) {
  PBGI_ASSERT(faces.size() == cage.samples.size());
  return apply_rows(cage.to_render_vertices, apply_rows(cage.to_cage_vertices, faces));
}

// Calls f(first_solve, first_sample) for the front of a cage primitive and, when double-sided,
// its back: where its face samples start in solve_samples and its vertices in samples.
template <class F>
void for_each_side(const SampledScene& sampled, const CageCarry& cage, F&& f) {
  f(cage.first_solve, sampled.first_sample[cage.primitive]);
  if (cage.back_first_solve != kNoBackSamples) f(cage.back_first_solve, sampled.back_first_sample[cage.primitive]);
}

}  // namespace

std::vector<SampleIrradiance> carry_to_vertices(const scenes::CageGi& cage, std::span<const SampleIrradiance> per_sample) {
  Values<3> faces(per_sample.size());
  for (std::size_t i = 0; i < per_sample.size(); ++i)
    for (int k = 0; k < 3; ++k) faces[i][k] = dvec3(per_sample[i].ir[k]);
  const Values<3> vertices = carry(cage, faces);
  std::vector<SampleIrradiance> out(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v)
    for (int k = 0; k < 3; ++k) out[v].ir[k] = vec3(vertices[v][k]);
  return out;
}

std::vector<vec3> carry_to_vertices(const scenes::CageGi& cage, std::span<const vec3> per_sample) {
  Values<1> faces(per_sample.size());
  for (std::size_t i = 0; i < per_sample.size(); ++i) faces[i][0] = dvec3(per_sample[i]);
  const Values<1> vertices = carry(cage, faces);
  std::vector<vec3> out(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) out[v] = vec3(vertices[v][0]);
  return out;
}

void carry_cage_irradiance(const SampledScene& sampled, std::span<const SampleIrradiance> solved,
                           std::span<SampleIrradiance> per_vertex) {
  for (const CageCarry& cage : sampled.cages) {
    const scenes::Primitive& prim = sampled.primitives[cage.primitive];
    for_each_side(sampled, cage, [&](std::uint32_t first_solve, std::uint32_t first_vertex) {
      const std::vector<SampleIrradiance> values = carry_to_vertices(*prim.cage_gi, solved.subspan(first_solve, prim.cage_gi->samples.size()));
      PBGI_ASSERT(values.size() == prim.positions.size());
      std::copy(values.begin(), values.end(), per_vertex.begin() + first_vertex);
    });
  }
}

std::vector<vec3> subsurface_with_cages(const scenes::Scene& scene, const SampledScene& sampled,
                                        std::span<const SampleIrradiance> per_vertex,
                                        std::span<const SampleIrradiance> solved, ThreadPool& pool) {
  std::vector<TranslucentSet> sets = translucent_sets(scene, sampled);
  std::vector<const CageCarry*> translucent_cages;
  for (const CageCarry& cage : sampled.cages)
    if (scene.materials[sampled.primitives[cage.primitive].material].subsurface) translucent_cages.push_back(&cage);
  if (translucent_cages.empty()) return subsurface_exitance(sampled.samples, per_vertex, sets, pool);
  PBGI_ASSERT(solved.size() == sampled.solve_samples.size());

  // One sample array for the gather: every sample, then the translucent cages' face samples
  // (front block, back block) with their solved irradiance; `cage_first[c]` is where cage c's
  // blocks start, in the order for_each_side visits them.
  std::vector<Sample> samples = sampled.samples;
  std::vector<SampleIrradiance> irradiance(per_vertex.begin(), per_vertex.end());
  std::vector<bool> cage_vertex(samples.size(), false);
  std::vector<std::uint32_t> cage_first(translucent_cages.size());
  for (std::size_t c = 0; c < translucent_cages.size(); ++c) {
    cage_first[c] = static_cast<std::uint32_t>(samples.size());
    const std::size_t count = sampled.primitives[translucent_cages[c]->primitive].cage_gi->samples.size();
    const std::size_t vertices = sampled.primitives[translucent_cages[c]->primitive].positions.size();
    for_each_side(sampled, *translucent_cages[c], [&](std::uint32_t first_solve, std::uint32_t first_vertex) {
      samples.insert(samples.end(), sampled.solve_samples.begin() + first_solve, sampled.solve_samples.begin() + first_solve + count);
      irradiance.insert(irradiance.end(), solved.begin() + first_solve, solved.begin() + first_solve + count);
      std::fill(cage_vertex.begin() + first_vertex, cage_vertex.begin() + first_vertex + vertices, true);
    });
  }
  // Each material's set: its vertices not on a cage, then its cages' face samples.
  for (TranslucentSet& set : sets) {
    std::erase_if(set.samples, [&](std::uint32_t i) { return cage_vertex[i]; });
    for (std::size_t c = 0; c < translucent_cages.size(); ++c) {
      const CageCarry& cage = *translucent_cages[c];
      if (sampled.primitives[cage.primitive].material != set.material) continue;
      const std::size_t count = sampled.primitives[cage.primitive].cage_gi->samples.size();
      const std::size_t sides = cage.back_first_solve != kNoBackSamples ? 2 : 1;
      for (std::size_t i = 0; i < sides * count; ++i) set.samples.push_back(cage_first[c] + static_cast<std::uint32_t>(i));
    }
  }
  std::vector<vec3> exitance = subsurface_exitance(samples, irradiance, sets, pool);

  // Carry the face samples' exitance to their primitives' vertices.
  for (std::size_t c = 0; c < translucent_cages.size(); ++c) {
    const scenes::Primitive& prim = sampled.primitives[translucent_cages[c]->primitive];
    const std::size_t count = prim.cage_gi->samples.size();
    std::uint32_t block = cage_first[c];
    for_each_side(sampled, *translucent_cages[c], [&](std::uint32_t, std::uint32_t first_vertex) {
      const std::vector<vec3> values = carry_to_vertices(*prim.cage_gi, std::span<const vec3>(exitance).subspan(block, count));
      std::copy(values.begin(), values.end(), exitance.begin() + first_vertex);
      block += static_cast<std::uint32_t>(count);
    });
  }
  exitance.resize(sampled.samples.size());
  return exitance;
}

bool only_cage_vertices(const SampledScene& sampled) {
  std::size_t cage_vertices = 0;
  for (const CageCarry& carry : sampled.cages) {
    const std::size_t count = sampled.primitives[carry.primitive].positions.size();
    cage_vertices += carry.back_first_solve != kNoBackSamples ? 2 * count : count;
  }
  return cage_vertices == sampled.light_sample_begin;
}

}  // namespace pbgi::gi
