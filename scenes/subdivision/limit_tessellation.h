// Tessellating the limit surface of a subdivision cage with OpenSubdiv's Bfr: each face's
// Bfr::Surface is evaluated at the points of a Bfr::Tessellation whose edge rates are the cage
// edges' (scenes/subdivision/edge_rates.h), giving limit positions, normals and tangents.
//
// Conventions:
//  - Faces are processed in cage order; each contributes its own block of vertices (so a normal
//    can differ across an infinitely sharp crease), and triangles wound counter-clockwise seen
//    from outside, as scenes/scene.h wants.
//  - Watertight: a point on a cage vertex or edge is evaluated once, by the first face that
//    reaches it, and every later face copies that position; with per-edge rates this makes the
//    points of a shared edge bit-identical on both sides (tests/scenes/subdivision checks it).
//  - normal = normalize(dP/du x dP/dv) (Bfr's parameterization is right-handed on
//    counter-clockwise faces); tangent = normalize(dP/du) with w = +1, so
//    cross(normal, tangent) follows dP/dv. Where a derivative vanishes the face's own cage
//    normal stands in.
//  - stencils: per vertex, the weights of the cage vertices that give its limit position (Bfr's
//    EvaluateStencil), for carrying other per-cage-vertex values the same way (scenes/cage_gi.h);
//    a shared point copies its first face's stencil with its position.
//  - Holes, and faces without a limit surface (boundary interpolation none), produce nothing.
//  - Threads: with a pool, faces are evaluated in parallel (blocks of consecutive faces, each
//    face into its own buffers; one Bfr factory per thread), then merged in face order, where
//    the shared points are resolved: the mesh is bit-identical for any thread count (tested).
//    Without one, everything runs on the calling thread. Deterministic either way (see
//    scenes/subdivision/subdivision_surface.h).
#pragma once

#include <cstdint>

#include "core/thread_pool.h"
#include "scenes/cage_gi.h"
#include "scenes/subdivision/edge_rates.h"
#include "scenes/subdivision/subdivision_surface.h"

namespace pbgi::scenes::subdivision {

// The limit surface's triangles; scenes/subdivision/cage_scene.h makes a scenes::Primitive of it.
struct TessellatedMesh {
  std::vector<dvec3> positions;
  std::vector<vec3> normals;
  std::vector<vec4> tangents;
  std::vector<std::uint32_t> indices;       // three per triangle
  std::vector<int> triangle_faces;          // the cage face of each triangle
  scenes::SparseRows stencils;              // row per vertex, columns index cage vertices
  std::size_t triangle_count() const { return indices.size() / 3; }
};

// How many vertices and triangles tessellate_limit makes for `rates`, from each face's
// parameterisation and rates alone, without evaluating anything (faces without a limit surface
// counted too): what the memory budget checks first (core/memory_budget.h).
struct TessellationSize {
  std::uint64_t vertices = 0, triangles = 0;
};
TessellationSize tessellation_size(const SubdivisionSurface& surface, const EdgeRates& rates);

// `rates` must hold one rate per cage edge (PBGI_ASSERT). `pool` may be null (one thread).
TessellatedMesh tessellate_limit(const SubdivisionSurface& surface, const EdgeRates& rates, ThreadPool* pool = nullptr);

}  // namespace pbgi::scenes::subdivision
