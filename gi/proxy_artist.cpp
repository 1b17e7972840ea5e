#include "gi/proxy_artist.h"

#include <numeric>

namespace pbgi::gi {

ProxyMesh artist_proxy_mesh(const scenes::Primitive& artist) {
  ProxyMesh mesh;
  mesh.vertices.resize(artist.positions.size());
  std::iota(mesh.vertices.begin(), mesh.vertices.end(), 0u);
  mesh.indices = artist.indices;
  return mesh;
}

Upsampling artist_attribute_map(const scenes::Primitive& render, const scenes::Primitive& artist, ThreadPool& pool) {
  ProxyMesh render_triangles;
  render_triangles.vertices.resize(render.positions.size());
  std::iota(render_triangles.vertices.begin(), render_triangles.vertices.end(), 0u);
  render_triangles.indices = render.indices;
  return find_upsampling(artist.positions, artist.normals, render.positions, render_triangles, pool);
}

std::vector<Sample> artist_proxy_samples(const scenes::Primitive& render, const scenes::Primitive& artist,
                                         const Upsampling& attributes, const Sample* render_samples) {
  const std::vector<float> area = proxy_vertex_areas(artist_proxy_mesh(artist), artist.positions);
  std::vector<Sample> out(artist.positions.size());
  for (std::size_t j = 0; j < out.size(); ++j) {
    Sample& s = out[j];
    // Where and which way: the artist mesh's vertex.
    s.position = artist.positions[j];
    s.normal = artist.normals[j];
    s.tangent = vec3(artist.tangents[j]);
    s.bitangent = glm::cross(s.normal, s.tangent) * artist.tangents[j].w;
    s.area = area[j];
    if (render.indices.empty()) continue;  // nothing to take the surface from: black
    // What the surface is: the render surface at the nearest point.
    const std::uint32_t t = attributes.triangle[j];
    const vec3 w = attributes.barycentric[j];
    s.reflectance = vec3(0);
    s.emission = vec3(0);
    s.shadow = 0;
    for (int c = 0; c < 3; ++c) {
      const Sample& r = render_samples[render.indices[3 * t + c]];
      s.reflectance += r.reflectance * w[c];
      s.emission += r.emission * w[c];
      s.shadow += r.shadow * w[c];
    }
    s.group = render_samples[render.indices[3 * t]].group;
    s.moves = render_samples[render.indices[3 * t]].moves;
  }
  return out;
}

}  // namespace pbgi::gi
