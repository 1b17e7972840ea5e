// The vertex stream (shading/vertex_stream.h): global triangle ids map back to their primitive,
// vertices and samples (the back's for back faces of double-sided primitives) whatever order they
// are asked in; clip positions sit at their samples; absent attributes interpolate as a padded
// array would, bit for bit.
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "shading/vertex_stream.h"

using namespace pbgi;

namespace {

// A primitive of `triangles` triangles over `vertices` vertices (indices wrap around).
scenes::Primitive primitive(std::size_t vertices, std::size_t triangles, std::size_t uv_sets, bool colours, float seed) {
  scenes::Primitive p;
  for (std::size_t v = 0; v < vertices; ++v) {
    const float f = seed + static_cast<float>(v);
    p.positions.push_back(vec3(f, 0.5f * f, -f));
    p.normals.push_back(vec3(0, 0, 1));
    p.tangents.push_back(vec4(1, 0, 0, 1));
    if (colours) p.colours.push_back(vec4(0.1f * f, 0.2f, 0.3f, 0.7f));
  }
  p.uvs.resize(uv_sets);
  for (std::size_t set = 0; set < uv_sets; ++set)
    for (std::size_t v = 0; v < vertices; ++v) p.uvs[set].push_back(vec2(0.37f * static_cast<float>(v + set), 0.11f * seed));
  for (std::size_t t = 0; t < 3 * triangles; ++t) p.indices.push_back(static_cast<std::uint32_t>((t * 7 + 1) % vertices));
  return p;
}

bool same(const vec4& a, const vec4& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("Vertex stream: triangle ids find their primitive, vertices and shown side's samples") {
  gi::SampledScene sampled;
  sampled.primitives.push_back(primitive(4, 2, 2, true, 1.0f));
  sampled.primitives.push_back(primitive(3, 1, 1, false, 9.0f));  // double-sided
  sampled.primitives.push_back(primitive(3, 0, 0, false, 20.0f));  // no triangles
  sampled.primitives.push_back(primitive(6, 5, 0, true, 30.0f));
  sampled.first_sample = {0, 4, 7, 10};
  sampled.back_first_sample = {gi::kNoBackSamples, 16, gi::kNoBackSamples, gi::kNoBackSamples};
  const mat4 world_to_clip(vec4(1, 2, 0, 0), vec4(0, 1, 3, 0), vec4(0, 0, 1, 1), vec4(0.5f, 0, 0, 2));
  const shading::VertexStream stream = shading::build_stream(sampled, {}, {}, world_to_clip);

  CHECK(stream.uv_sets == 2);
  CHECK(stream.first_triangle == std::vector<std::uint32_t>{0, 2, 3, 3, 8});
  REQUIRE(stream.clip.size() == 16);
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p)
    for (std::size_t v = 0; v < sampled.primitives[p].positions.size(); ++v)
      CHECK(same(stream.clip[sampled.first_sample[p] + v], world_to_clip * vec4(sampled.primitives[p].positions[v], 1.0f)));

  // Ids out of order, so that the finder both keeps and leaves its last primitive.
  const std::uint32_t prim_of[8] = {0, 0, 1, 3, 3, 3, 3, 3};
  const std::uint32_t local[8] = {0, 1, 0, 0, 1, 2, 3, 4};
  shading::TriangleFinder find(stream);
  for (std::uint32_t id : {7u, 0u, 3u, 2u, 2u, 1u, 5u, 4u, 0u, 6u, 7u})
    for (bool front : {true, false}) {
      INFO("triangle ", id, " front ", front);
      const shading::StreamTriangle t = find(id, front);
      const std::uint32_t p = prim_of[id];
      CHECK(t.prim == &sampled.primitives[p]);
      CHECK(t.v == &sampled.primitives[p].indices[3 * local[id]]);
      const std::uint32_t base = !front && p == 1 ? 16 : sampled.first_sample[p];
      for (int k = 0; k < 3; ++k) CHECK(t.sample[k] == base + t.v[k]);
    }
}

TEST_CASE("Vertex stream: an absent attribute interpolates as an array padded with its constant") {
  gi::SampledScene sampled;
  sampled.primitives.push_back(primitive(3, 1, 2, true, 1.0f));
  sampled.primitives.push_back(primitive(3, 1, 0, false, 5.0f));
  sampled.first_sample = {0, 3};
  sampled.back_first_sample = {gi::kNoBackSamples, gi::kNoBackSamples};
  const shading::VertexStream stream = shading::build_stream(sampled, {}, {}, mat4(1.0f));
  shading::TriangleFinder find(stream);
  const shading::StreamTriangle t = find(1, true);
  const std::vector<vec4> white(3, vec4(1.0f));
  const std::vector<vec2> zero(3, vec2(0.0f));
  const float cases[3][3] = {{0.1f, 0.3f, 0.6f}, {1.0f / 3, 1.0f / 3, 1.0f / 3}, {0.7f, 0.2f, 0.1f}};
  for (const float(&b)[3] : cases) {
    const vec4 colour = shading::interpolate(t.prim->colours, t.v, b, vec4(1.0f));
    CHECK(same(colour, shading::interpolate(white, t.v, b, vec4(0.0f))));
    vec2 uvs[shading::kMaxUvSets];
    shading::uvs_at(t, b, stream.uv_sets, uvs);
    for (std::size_t set = 0; set < stream.uv_sets; ++set) {
      const vec2 padded = shading::interpolate(zero, t.v, b, vec2(1.0f));
      CHECK(std::memcmp(&uvs[set], &padded, sizeof padded) == 0);
    }
  }
  // The primitive that has them reads its own.
  const shading::StreamTriangle own = find(0, true);
  vec2 uvs[shading::kMaxUvSets];
  const float b[3] = {0.25f, 0.25f, 0.5f};
  shading::uvs_at(own, b, stream.uv_sets, uvs);
  const std::vector<vec2>& set1 = sampled.primitives[0].uvs[1];
  const vec2 expected = set1[own.v[0]] * b[0] + set1[own.v[1]] * b[1] + set1[own.v[2]] * b[2];
  CHECK(std::memcmp(&uvs[1], &expected, sizeof expected) == 0);
}
