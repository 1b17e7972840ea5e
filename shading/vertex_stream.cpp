#include "shading/vertex_stream.h"

#include <algorithm>

#include "core/error.h"

namespace pbgi::shading {

VertexStream build_stream(const gi::SampledScene& sampled, std::span<const gi::SampleIrradiance> irradiance,
                          std::span<const vec3> subsurface, const mat4& world_to_clip) {
  VertexStream s;
  s.sampled = &sampled;
  s.irradiance = irradiance;
  s.subsurface = subsurface;
  s.first_triangle.reserve(sampled.primitives.size() + 1);
  std::size_t triangles = 0, vertices = 0;
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    const scenes::Primitive& prim = sampled.primitives[p];
    PBGI_ASSERT(prim.normals.size() == prim.positions.size() && prim.tangents.size() == prim.positions.size());
    PBGI_ASSERT(sampled.first_sample[p] == vertices);  // the front samples, primitive after primitive
    s.first_triangle.push_back(static_cast<std::uint32_t>(triangles));
    triangles += prim.indices.size() / 3;
    vertices += prim.positions.size();
    s.uv_sets = std::max(s.uv_sets, std::min(prim.uvs.size(), kMaxUvSets));
  }
  s.first_triangle.push_back(static_cast<std::uint32_t>(triangles));
  s.clip.resize(vertices);
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    const std::vector<vec3>& positions = sampled.primitives[p].positions;
    vec4* clip = s.clip.data() + sampled.first_sample[p];
    for (std::size_t v = 0; v < positions.size(); ++v) clip[v] = world_to_clip * vec4(positions[v], 1.0f);
  }
  return s;
}

StreamTriangle TriangleFinder::operator()(std::uint32_t triangle, bool front_facing) {
  const std::vector<std::uint32_t>& first = stream_.first_triangle;
  if (triangle < first[p_] || triangle >= first[p_ + 1])
    p_ = static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), triangle) - first.begin()) - 1;
  const gi::SampledScene& sampled = *stream_.sampled;
  StreamTriangle t;
  t.prim = &sampled.primitives[p_];
  t.v = &t.prim->indices[3 * static_cast<std::size_t>(triangle - first[p_])];
  const std::uint32_t back = sampled.back_first_sample[p_];
  const std::uint32_t base = front_facing || back == gi::kNoBackSamples ? sampled.first_sample[p_] : back;
  for (int k = 0; k < 3; ++k) t.sample[k] = base + t.v[k];
  return t;
}

void uvs_at(const StreamTriangle& t, const float b[3], std::size_t sets, vec2 (&uvs)[kMaxUvSets]) {
  static const std::vector<vec2> kNone;
  for (std::size_t set = 0; set < sets; ++set)
    uvs[set] = interpolate(set < t.prim->uvs.size() ? t.prim->uvs[set] : kNone, t.v, b, vec2(0.0f));
}

}  // namespace pbgi::shading
