// Up-sampling from a proxy mesh to its render mesh (Bunnell 2010, slides 20 and 36).
//
// Conventions:
//  - The up-sampling data of a render vertex is the proxy triangle nearest to it and the
//    barycentric coordinates of the closest point on that triangle (Ericson, Real-Time Collision
//    Detection 5.1.5). Only proxy triangles whose geometric normal faces the same side as the
//    vertex normal (dot > 0) are candidates, so the two sides of a thin part do not swap; when no
//    triangle qualifies, all are. Ties go to the lowest triangle index. Brute force over the
//    proxy's triangles, parallel over render vertices (one writer each): O(V x T), computed once
//    per mesh and cached (gi/proxy_placement.h).
//  - The data is topological (triangle index and weights), so it stays valid while the mesh
//    deforms: each frame interpolates the posed proxy's values with the stored weights.
//  - Re-orientation (slide 20: the three values extrapolate irradiance for another normal): a
//    proxy sample's three values give the irradiance along any direction through the closed form
//    of gi/irradiance_basis.h, E(d) ~= sum_k c_k(d) ir_k. The render vertex's own three values are
//    ir'_k = sqrt(2) E(d'_k), d'_k its basis directions expressed in the proxy sample's frame
//    (sqrt(2): ir_k holds sqrt(2) E(d_k)). When the two frames coincide this returns the values
//    unchanged (up to rounding). The three corners are re-oriented, then weighted.
#pragma once

#include <cstdint>
#include <vector>

#include "core/thread_pool.h"
#include "gi/proxy_mesh.h"
#include "gi/sample.h"
#include "gi/solver.h"

namespace pbgi::gi {

struct Upsampling {
  std::vector<std::uint32_t> triangle;  // per render vertex: index of its proxy triangle
  std::vector<vec3> barycentric;        // weights of the triangle's three corners, >= 0, sum 1
};

// The nearest proxy triangle of every render vertex (positions and normals of the render mesh).
Upsampling find_upsampling(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                           const ProxyMesh& proxy, ThreadPool& pool);

// A sample's three values carried to the frame of `to` (position is not used).
SampleIrradiance reoriented(const SampleIrradiance& ir, const Sample& from, const Sample& to);

// Render vertex v's three values from the proxy samples' (proxy vertex j is corners[j]).
SampleIrradiance upsampled(const Upsampling& up, const ProxyMesh& proxy, std::size_t v, const Sample& render_vertex,
                           const Sample* corners, const SampleIrradiance* corner_irradiance);

}  // namespace pbgi::gi
