// Proxy meshes (Bunnell 2010, slides 18 and 36): GI is solved at the vertices of a low-poly copy
// of a render mesh and carried back to the render mesh's vertices.
//
// Conventions:
//  - A proxy made here is a decimation of the render primitive by meshoptimizer's simplifier
//    (meshoptimizer 0.18, built from Debian's source in third_party/meshoptimizer;
//    meshopt_simplify: edge collapses ordered by quadric error, Garland & Heckbert 1997). It
//    runs on a position-only index buffer (meshopt_generateShadowIndexBuffer, then compacted to
//    the referenced positions), so uv and normal seams, where the render mesh has split
//    vertices, do not restrict the collapses; each proxy vertex is one render vertex (the first
//    of the vertices at its position), so the proxy moves with the render mesh when it deforms.
//  - ratio in (0, 1]: the proxy keeps about ratio x the render triangles (the simplifier may
//    stop above the target where topology forbids a collapse; target_error 1, i.e. any shape
//    change relative to the mesh's extent, is allowed), with meshopt_SimplifyLockBorder: the
//    vertices of open borders stay, so an open surface (a floor, a wall) keeps its outline and
//    area. ratio 1 keeps every triangle.
//  - Determinism: meshopt_simplify is single-threaded plain float arithmetic; its only libm
//    import is sqrtf (correctly rounded in IEEE 754). Its collapse order is a counting sort on
//    the top bits of each collapse's float error, stable in edge order, so the same input bits
//    give the same proxy -- provided every machine rounds the same operations: hence the copy
//    built with -ffp-contract=off (Debian's arm64 binary fused multiply-adds and chose other
//    collapses; docs/proxies-and-per-pixel-gi.md).
//  - Proxy vertex areas: sum over adjacent proxy triangles of area / 3 (pbgi.md section 1).
#pragma once

#include <cstdint>
#include <vector>

#include "scenes/scene.h"

namespace pbgi::gi {

struct ProxyMesh {
  std::vector<std::uint32_t> vertices;  // proxy vertex j is render vertex vertices[j], increasing
  std::vector<std::uint32_t> indices;   // proxy triangles, three indices into `vertices` each
};

// Decimates `render` to about ratio x its triangles. A primitive whose simplification leaves no
// triangle keeps its original triangles (on the welded positions).
ProxyMesh simplify_proxy(const scenes::Primitive& render, float ratio);

// Per proxy vertex: a third of the area of its proxy triangles, at the render mesh's positions.
std::vector<float> proxy_vertex_areas(const ProxyMesh& proxy, const std::vector<vec3>& render_positions);

}  // namespace pbgi::gi
