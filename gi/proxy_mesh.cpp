#include "gi/proxy_mesh.h"

#include <algorithm>
#include <cmath>
#include <meshoptimizer.h>

#include "core/error.h"

namespace pbgi::gi {

ProxyMesh simplify_proxy(const scenes::Primitive& render, float ratio) {
  PBGI_ASSERT(ratio > 0.0f && ratio <= 1.0f);
  const std::size_t index_count = render.indices.size() - render.indices.size() % 3;
  const std::size_t vertex_count = render.positions.size();
  ProxyMesh proxy;
  if (index_count == 0) return proxy;
  // Weld by position so attribute seams are not borders to the simplifier, and compact the welded
  // vertices: an unreferenced duplicate of a referenced position would lock it (meshoptimizer
  // treats vertices at one position as wedges of one vertex).
  std::vector<unsigned int> welded(index_count);
  meshopt_generateShadowIndexBuffer(welded.data(), render.indices.data(), index_count, render.positions.data(),
                                    vertex_count, sizeof(vec3), sizeof(vec3));
  std::vector<std::uint32_t> used(welded.begin(), welded.end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::vector<vec3> positions(used.size());
  for (std::size_t j = 0; j < used.size(); ++j) positions[j] = render.positions[used[j]];
  std::vector<unsigned int> compact(index_count);
  for (std::size_t i = 0; i < index_count; ++i)
    compact[i] = static_cast<unsigned int>(std::lower_bound(used.begin(), used.end(), welded[i]) - used.begin());
  // Decimate to the target triangle count.
  const std::size_t target_triangles =
      std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(index_count / 3) * ratio));
  std::vector<unsigned int> simplified(index_count);
  std::size_t kept = ratio >= 1.0f ? 0
                                   : meshopt_simplify(simplified.data(), compact.data(), index_count, &positions[0].x,
                                                      positions.size(), sizeof(vec3), target_triangles * 3, 1.0f,
                                                      meshopt_SimplifyLockBorder, nullptr);
  if (kept == 0) {  // ratio 1, or nothing left: the welded mesh itself
    simplified = compact;
    kept = index_count;
  }
  simplified.resize(kept);
  // Keep only the compact vertices the proxy uses, in increasing render-vertex order.
  std::vector<std::uint32_t> keep(simplified.begin(), simplified.end());
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  for (std::uint32_t j : keep) proxy.vertices.push_back(used[j]);
  proxy.indices.reserve(kept);
  for (unsigned int v : simplified)
    proxy.indices.push_back(static_cast<std::uint32_t>(std::lower_bound(keep.begin(), keep.end(), v) - keep.begin()));
  return proxy;
}

std::vector<float> proxy_vertex_areas(const ProxyMesh& proxy, const std::vector<vec3>& render_positions) {
  std::vector<float> area(proxy.vertices.size(), 0.0f);
  for (std::size_t t = 0; t + 2 < proxy.indices.size(); t += 3) {
    const vec3 a = render_positions[proxy.vertices[proxy.indices[t]]];
    const vec3 b = render_positions[proxy.vertices[proxy.indices[t + 1]]];
    const vec3 c = render_positions[proxy.vertices[proxy.indices[t + 2]]];
    const vec3 n = glm::cross(b - a, c - a);
    const float third = std::sqrt(glm::dot(n, n)) * (0.5f / 3.0f);
    for (int k = 0; k < 3; ++k) area[proxy.indices[t + k]] += third;
  }
  return area;
}

}  // namespace pbgi::gi
