// Up-sampling from a proxy mesh to its render mesh (Bunnell 2010, slides 20 and 36).
//
// Conventions:
//  - The up-sampling data of a render vertex is the proxy triangle nearest to it and the
//    barycentric coordinates of the closest point on that triangle (Ericson, Real-Time Collision
//    Detection 5.1.5). Only proxy triangles whose geometric normal faces the same side as the
//    vertex normal (dot > 0) are candidates, so the two sides of a thin part do not swap; when no
//    triangle qualifies, all are. Ties go to the lowest triangle index. The search uses a BVH
//    over the proxy's triangles (gi/proxy_triangle_bvh.h), about O(V log T), and gives exactly
//    the brute-force search's bits (find_upsampling_brute, O(V x T), kept as the test oracle);
//    parallel over render vertices (one writer each); computed once per mesh and cached
//    (gi/proxy_placement.h).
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

// The nearest proxy triangle of every render vertex (positions and normals of the render mesh);
// proxy vertex j is at proxy_positions[proxy.vertices[j]] (the render positions for a decimated
// proxy, the artist proxy's own for gi/proxy_artist.h).
Upsampling find_upsampling(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                           const std::vector<vec3>& proxy_positions, const ProxyMesh& proxy, ThreadPool& pool);
inline Upsampling find_upsampling(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                  const ProxyMesh& proxy, ThreadPool& pool) {
  return find_upsampling(positions, normals, positions, proxy, pool);
}

// The same by testing every proxy triangle for every vertex: the oracle of find_upsampling.
Upsampling find_upsampling_brute(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                 const std::vector<vec3>& proxy_positions, const ProxyMesh& proxy, ThreadPool& pool);
inline Upsampling find_upsampling_brute(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                        const ProxyMesh& proxy, ThreadPool& pool) {
  return find_upsampling_brute(positions, normals, positions, proxy, pool);
}

// A sample's three values carried to the frame of `to` (position is not used).
SampleIrradiance reoriented(const SampleIrradiance& ir, const Sample& from, const Sample& to);

// Render vertex v's three values from the proxy samples' (proxy vertex j is corners[j]).
SampleIrradiance upsampled(const Upsampling& up, const ProxyMesh& proxy, std::size_t v, const Sample& render_vertex,
                           const Sample* corners, const SampleIrradiance* corner_irradiance);

}  // namespace pbgi::gi
