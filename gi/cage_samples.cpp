#include "gi/cage_samples.h"

#include <algorithm>
#include <array>

#include "core/error.h"

namespace pbgi::gi {
namespace {

using Values = std::vector<std::array<dvec3, 3>>;

// One row of a sparse map applied to `in`, summed in the row's order.
Values apply_rows(const scenes::SparseRows& rows, const Values& in) {
  Values out(rows.rows());
  for (std::size_t r = 0; r < rows.rows(); ++r) {
    std::array<dvec3, 3> sum{dvec3(0.0), dvec3(0.0), dvec3(0.0)};
    for (std::uint32_t i = rows.offsets[r]; i < rows.offsets[r + 1]; ++i)
      for (int k = 0; k < 3; ++k) sum[k] += rows.weights[i] * in[rows.columns[i]][k];
    out[r] = sum;
  }
  return out;
}

}  // namespace

std::vector<SampleIrradiance> carry_to_vertices(const scenes::CageGi& cage, std::span<const SampleIrradiance> per_sample) {
  PBGI_ASSERT(per_sample.size() == cage.samples.size());
  Values faces(per_sample.size());
  for (std::size_t i = 0; i < per_sample.size(); ++i)
    for (int k = 0; k < 3; ++k) faces[i][k] = dvec3(per_sample[i].ir[k]);
  const Values vertices = apply_rows(cage.to_render_vertices, apply_rows(cage.to_cage_vertices, faces));
  std::vector<SampleIrradiance> out(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v)
    for (int k = 0; k < 3; ++k) out[v].ir[k] = vec3(vertices[v][k]);
  return out;
}

void carry_cage_irradiance(const SampledScene& sampled, std::span<const SampleIrradiance> solved,
                           std::span<SampleIrradiance> per_vertex) {
  for (const CageCarry& carry : sampled.cages) {
    const scenes::Primitive& prim = sampled.primitives[carry.primitive];
    const std::size_t count = prim.cage_gi->samples.size();
    auto side = [&](std::uint32_t first_solve, std::uint32_t first_vertex) {
      const std::vector<SampleIrradiance> values = carry_to_vertices(*prim.cage_gi, solved.subspan(first_solve, count));
      PBGI_ASSERT(values.size() == prim.positions.size());
      std::copy(values.begin(), values.end(), per_vertex.begin() + first_vertex);
    };
    side(carry.first_solve, sampled.first_sample[carry.primitive]);
    if (carry.back_first_solve != kNoBackSamples) side(carry.back_first_solve, sampled.back_first_sample[carry.primitive]);
  }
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
