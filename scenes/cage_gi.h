// GI on a subdivision cage (Bunnell 2010, slide 18: "compute irradiance on control mesh faces;
// the tessellator handles attribute interpolation"), as plain data a scenes::Primitive carries.
//
// A primitive with a CageGi is a tessellated limit surface whose GI is not solved at its
// vertices: the solver sees `samples` instead, one per cage face, and the values solved there
// reach the primitive's vertices through two fixed linear maps, applied in this order:
//   1. to_cage_vertices: each cage vertex takes the area-weighted mean of the samples of the
//      faces around it (weights A_f / sum A_f, in the faces' order around the vertex);
//   2. to_render_vertices: each primitive vertex takes the limit surface of those cage-vertex
//      values, with the same Bfr limit stencil that places the vertex (so the carried values are
//      a smooth function on the surface, like the positions).
// Both maps are sums in a fixed order in double; a constant per-face value is carried exactly
// (the weights of each row sum to 1), and vertices the tessellator shares between faces share
// their stencil, so their values are bit-identical. scenes/subdivision/cage_gi_builder.h builds
// it; gi/cage_samples.h turns `samples` into gi::Sample and carries the solved values.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

// A sparse matrix by rows: row r is columns[offsets[r] .. offsets[r + 1]) with their weights.
struct SparseRows {
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> columns;
  std::vector<double> weights;
  std::size_t rows() const { return offsets.size() - 1; }
};

struct CageGi {
  struct Sample {
    vec3 position{0.0f};  // the limit surface at the face's centre (Bfr's centre coordinate)
    vec3 normal{0, 0, 1};
    vec4 tangent{1, 0, 0, 1};  // as scenes::Primitive's: w is the bitangent sign
    float area = 0.0f;         // the face's limit-surface area (scenes/subdivision/cage_gi_builder.h)
    int face = 0;              // the cage face
  };
  std::vector<Sample> samples;     // one per cage face that has a limit surface (not holes)
  SparseRows to_cage_vertices;     // row per cage vertex, columns index `samples`
  SparseRows to_render_vertices;   // row per primitive vertex, columns index cage vertices
};

}  // namespace pbgi::scenes
