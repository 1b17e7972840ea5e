// MikkTSpace-compatible tangents (scenes/tangent_generation.h): closed-form cases (a flat quad,
// mirrored uvs, a uv sphere), degenerate input, and agreement with the tangents Khronos ships in
// NormalTangentMirrorTest.
#include "scenes/tangent_generation.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "core/detmath.h"
#include "scenes/gltf_accessor.h"
#include "scenes/tangent_frame.h"

using namespace pbgi;
using namespace pbgi::scenes;

namespace {

const std::string kAssets = PBGI_ASSETS_DIR;

// The unit square in z = 0, facing +z, counter-clockwise: (0,0) (1,0) (1,1) (0,1).
struct Quad {
  std::vector<vec3> positions{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<vec3> normals = std::vector<vec3>(4, vec3(0, 0, 1));
  std::vector<std::uint32_t> indices{0, 1, 2, 0, 2, 3};
};

bool near(const vec3& a, const vec3& b, float eps = 1e-6f) { return glm::length(a - b) < eps; }
bool finite(const vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

}  // namespace

TEST_CASE("Tangents: a flat quad with the image upright gets tangent +x and sign +1") {
  Quad q;
  // glTF uvs: v runs down the image, so the quad's top edge (y = 1) has v = 0.
  std::vector<vec2> uvs{{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  std::vector<vec4> t = generate_tangents(q.positions, q.normals, uvs, q.indices);
  REQUIRE(t.size() == 4);
  for (const vec4& v : t) {
    CHECK(near(vec3(v), vec3(1, 0, 0)));
    CHECK(v.w == 1.0f);
    // The bitangent points up the image (towards decreasing v): +y here.
    CHECK(near(glm::cross(vec3(0, 0, 1), vec3(v)) * v.w, vec3(0, 1, 0)));
  }
  // Corner tangents agree with the per-vertex ones here.
  std::vector<vec4> corners = generate_corner_tangents(q.positions, q.normals, uvs, q.indices);
  for (std::size_t c = 0; c < corners.size(); ++c) CHECK(corners[c] == t[q.indices[c]]);
}

TEST_CASE("Tangents: uvs mirrored in u give tangent -x and sign -1, mirrored in v give +x and -1") {
  Quad q;
  std::vector<vec2> mirrored_u{{1, 1}, {0, 1}, {0, 0}, {1, 0}};
  for (const vec4& v : generate_tangents(q.positions, q.normals, mirrored_u, q.indices)) {
    CHECK(near(vec3(v), vec3(-1, 0, 0)));
    CHECK(v.w == -1.0f);
  }
  std::vector<vec2> mirrored_v{{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // v up the quad: image upside down
  for (const vec4& v : generate_tangents(q.positions, q.normals, mirrored_v, q.indices)) {
    CHECK(near(vec3(v), vec3(1, 0, 0)));
    CHECK(v.w == -1.0f);
    CHECK(near(glm::cross(vec3(0, 0, 1), vec3(v)) * v.w, vec3(0, -1, 0)));  // towards decreasing v
  }
}

TEST_CASE("Tangents: a mirror seam splits the shared vertices, and split_vertices_by_tangent de-indexes them") {
  // Two quads side by side, x in [-1, 1]; u = |x| mirrors the image at x = 0.
  std::vector<vec3> p{{-1, 0, 0}, {0, 0, 0}, {1, 0, 0}, {-1, 1, 0}, {0, 1, 0}, {1, 1, 0}};
  std::vector<vec3> n(6, vec3(0, 0, 1));
  std::vector<vec2> uv;
  for (const vec3& v : p) uv.push_back(vec2(std::fabs(v.x), 1.0f - v.y));
  std::vector<std::uint32_t> idx{0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
  std::vector<vec4> corners = generate_corner_tangents(p, n, uv, idx);
  for (int c = 0; c < 6; ++c) {  // left quad: mirrored
    CHECK(near(vec3(corners[c]), vec3(-1, 0, 0)));
    CHECK(corners[c].w == -1.0f);
  }
  for (int c = 6; c < 12; ++c) {  // right quad: upright
    CHECK(near(vec3(corners[c]), vec3(1, 0, 0)));
    CHECK(corners[c].w == 1.0f);
  }
  std::vector<vec4> per_vertex = generate_tangents(p, n, uv, idx);
  CHECK(per_vertex[1] == corners[1]);  // first corner wins: the left quad's
  TangentSplit split = split_vertices_by_tangent(idx, corners, per_vertex);
  CHECK(split.tangents.size() == 8);  // vertices 1 and 4 duplicated
  CHECK(split.source == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 1, 4});
  for (std::size_t c = 0; c < idx.size(); ++c) {
    CHECK(split.source[split.indices[c]] == idx[c]);
    CHECK(split.tangents[split.indices[c]] == corners[c]);
  }
}

TEST_CASE("Tangents: a uv sphere's tangents follow the direction of increasing u") {
  // P(u, v) = (sin(theta) sin(phi), cos(theta), sin(theta) cos(phi)), phi = 2 pi u, theta = pi v:
  // v = 0 at the north pole (the top of the image), u increasing to the right seen from outside.
  const int columns = 32, rows = 16;
  std::vector<vec3> p, n;
  std::vector<vec2> uv;
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= columns; ++c) {
      double phi = 2.0 * detmath::kPi * c / columns, theta = detmath::kPi * r / rows;
      vec3 v(static_cast<float>(detmath::sin(theta) * detmath::sin(phi)), static_cast<float>(detmath::cos(theta)),
             static_cast<float>(detmath::sin(theta) * detmath::cos(phi)));
      p.push_back(v);
      n.push_back(glm::normalize(v));
      uv.push_back(vec2(static_cast<float>(c) / columns, static_cast<float>(r) / rows));
    }
  std::vector<std::uint32_t> idx;
  auto at = [&](int r, int c) { return static_cast<std::uint32_t>(r * (columns + 1) + c); };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {  // counter-clockwise seen from outside
      idx.insert(idx.end(), {at(r, c), at(r + 1, c), at(r + 1, c + 1)});
      idx.insert(idx.end(), {at(r, c), at(r + 1, c + 1), at(r, c + 1)});
    }
  std::vector<vec4> t = generate_tangents(p, n, uv, idx);
  float worst = 1.0f, seam_worst = 1.0f;
  for (int r = 1; r < rows; ++r)  // not the poles, where u has no direction
    for (int c = 0; c <= columns; ++c) {
      double phi = 2.0 * detmath::kPi * c / columns;
      vec3 expected(static_cast<float>(detmath::cos(phi)), 0.0f, static_cast<float>(-detmath::sin(phi)));
      const vec4& got = t[at(r, c)];
      CAPTURE(r);
      CAPTURE(c);
      CHECK(got.w == 1.0f);
      CHECK(std::fabs(glm::dot(vec3(got), n[at(r, c)])) < 1e-5f);
      CHECK(std::fabs(glm::length(vec3(got)) - 1.0f) < 1e-5f);
      float agreement = glm::dot(vec3(got), expected);
      if (c == 0 || c == columns)
        seam_worst = std::min(seam_worst, agreement);
      else
        worst = std::min(worst, agreement);
    }
  // Inside, the triangles on either side of a vertex balance; on the uv seam a vertex sees one
  // side only, whose chords turn by half a column step (MikkTSpace does not smooth across seams).
  CHECK(worst > 0.9999f);
  CHECK(seam_worst > static_cast<float>(detmath::cos(detmath::kPi / columns)));
  CHECK(seam_worst < 0.9999f);
}

TEST_CASE("Tangents: degenerate uvs and positions fall back to the normal's frame without NaN") {
  Quad q;
  std::vector<vec2> same_uv(4, vec2(0.5f));
  for (const vec4& v : generate_tangents(q.positions, q.normals, same_uv, q.indices)) {
    CHECK(finite(v));
    CHECK(vec3(v) == tangent_from_normal(vec3(0, 0, 1)));
    CHECK(v.w == 1.0f);
  }
  // A zero-uv-area triangle next to a good one takes the good one's tangent at shared vertices.
  std::vector<vec2> half{{0, 1}, {1, 1}, {1, 0}, {1, 0}};  // vertex 3 repeats vertex 2's uv
  std::vector<vec2> line{{0, 1}, {1, 1}, {1, 0}, {0.5f, 0.5f}};  // triangle 0 2 3: uvs collinear
  std::vector<vec4> corners = generate_corner_tangents(q.positions, q.normals, line, q.indices);
  for (const vec4& v : corners) CHECK(finite(v));
  for (int c = 3; c < 6; ++c) {
    CHECK(near(vec3(corners[c]), vec3(1, 0, 0)));
    CHECK(corners[c].w == 1.0f);
  }
  for (const vec4& v : generate_tangents(q.positions, q.normals, half, q.indices)) CHECK(finite(v));
  // A triangle with two equal positions copies the tangents of the good corners it shares.
  std::vector<vec3> p = q.positions;
  std::vector<vec3> n = q.normals;
  std::vector<vec2> uv{{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  std::vector<std::uint32_t> idx = q.indices;
  idx.insert(idx.end(), {0, 1, 1});
  std::vector<vec4> with_degenerate = generate_corner_tangents(p, n, uv, idx);
  CHECK(with_degenerate[6] == with_degenerate[0]);
  CHECK(with_degenerate[7] == with_degenerate[1]);
  // Unused vertices and empty input.
  p.push_back(vec3(5.0f));
  n.push_back(vec3(0, 1, 0));
  uv.push_back(vec2(0.0f));
  std::vector<vec4> t = generate_tangents(p, n, uv, q.indices);
  CHECK(vec3(t[4]) == tangent_from_normal(vec3(0, 1, 0)));
  CHECK(generate_tangents({}, {}, {}, {}).empty());
}

TEST_CASE("Tangents: vertices with equal attributes are welded, as MikkTSpace does") {
  // The quad as two triangles with separate, bit-identical copies of the shared vertices.
  Quad q;
  std::vector<vec2> uv4{{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  std::vector<vec3> p, n;
  std::vector<vec2> uv;
  std::vector<std::uint32_t> idx;
  for (std::uint32_t i : q.indices) {
    idx.push_back(static_cast<std::uint32_t>(p.size()));
    p.push_back(q.positions[i]);
    n.push_back(q.normals[i]);
    uv.push_back(uv4[i]);
  }
  // Bend the quad so the corner angles and projections matter: lift vertex 2.
  for (vec3& v : p)
    if (v == vec3(1, 1, 0)) v.z = 0.5f;
  std::vector<vec3> p4 = q.positions;
  p4[2].z = 0.5f;
  std::vector<vec4> welded = generate_corner_tangents(p4, q.normals, uv4, q.indices);
  std::vector<vec4> split = generate_corner_tangents(p, n, uv, idx);
  CHECK(welded == split);
}

TEST_CASE("Tangents: agreement with the tangents supplied in NormalTangentMirrorTest") {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  std::string err, warn;
  const std::string file = kAssets + "/khronos/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb";
  REQUIRE_MESSAGE(loader.LoadBinaryFromFile(&model, &err, &warn, file), err);

  std::vector<double> angles;
  std::size_t vertices = 0, sign_agree = 0, primitives = 0, mirrored = 0, split_extra = 0;
  for (const tinygltf::Mesh& mesh : model.meshes)
    for (const tinygltf::Primitive& prim : mesh.primitives) {
      auto attr = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      if (attr("TANGENT") < 0 || attr("TEXCOORD_0") < 0 || attr("NORMAL") < 0 || prim.indices < 0) continue;
      ++primitives;
      std::vector<vec3> p = to_vec3(read_float_accessor(model, attr("POSITION"), 3, file));
      std::vector<vec3> n = to_vec3(read_float_accessor(model, attr("NORMAL"), 3, file));
      std::vector<vec4> supplied = to_vec4(read_float_accessor(model, attr("TANGENT"), 4, file));
      std::vector<float> uv_flat = read_float_accessor(model, attr("TEXCOORD_0"), 2, file);
      std::vector<vec2> uv(uv_flat.size() / 2);
      for (std::size_t i = 0; i < uv.size(); ++i) uv[i] = vec2(uv_flat[2 * i], uv_flat[2 * i + 1]);
      std::vector<std::uint32_t> idx = read_index_accessor(model, prim.indices, file);
      std::vector<vec4> ours = generate_tangents(p, n, uv, idx);
      std::vector<vec4> corners = generate_corner_tangents(p, n, uv, idx);
      split_extra += split_vertices_by_tangent(idx, corners, ours).tangents.size() - ours.size();
      std::vector<bool> used(p.size(), false);
      for (std::uint32_t i : idx) used[i] = true;
      for (std::size_t v = 0; v < p.size(); ++v) {
        if (!used[v]) continue;
        ++vertices;
        vec3 a = glm::normalize(vec3(ours[v])), b = glm::normalize(vec3(supplied[v]));
        angles.push_back(detmath::acos(std::clamp(static_cast<double>(glm::dot(a, b)), -1.0, 1.0)) * 180.0 /
                         detmath::kPi);
        if ((ours[v].w > 0) == (supplied[v].w > 0)) ++sign_agree;
        if (supplied[v].w < 0) ++mirrored;
      }
    }
  REQUIRE(primitives > 0);
  REQUIRE(!angles.empty());
  std::vector<double> sorted = angles;
  std::sort(sorted.begin(), sorted.end());
  double mean = 0.0;
  for (double a : angles) mean += a;
  mean /= static_cast<double>(angles.size());
  auto percentile = [&](double q) { return sorted[static_cast<std::size_t>(q * (sorted.size() - 1))]; };
  std::size_t within_1 = static_cast<std::size_t>(std::upper_bound(sorted.begin(), sorted.end(), 1.0) - sorted.begin());
  double sign_fraction = static_cast<double>(sign_agree) / static_cast<double>(vertices);
  char line[512];
  std::snprintf(line, sizeof line,
                "NormalTangentMirrorTest: %zu primitives, %zu vertices (%zu with supplied w = -1); angle to the supplied tangent (degrees): "
                "mean %.4f, median %.4f, 99th percentile %.4f, max %.4f; within 1 degree %.2f%%; sign agreement "
                "%.2f%%; corner tangents that differ from their vertex's: %zu",
                primitives, vertices, mirrored, mean, percentile(0.5), percentile(0.99), sorted.back(),
                100.0 * static_cast<double>(within_1) / static_cast<double>(sorted.size()), 100.0 * sign_fraction, split_extra);
  MESSAGE(line);
  CHECK(mirrored >= 50);  // the model does exercise mirrored uvs
  CHECK(sign_agree == vertices);
  CHECK(percentile(0.99) < 0.1);
  CHECK(sorted.back() < 0.5);
}
