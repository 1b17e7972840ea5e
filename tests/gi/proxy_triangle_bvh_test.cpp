// The BVH nearest-triangle search of the up-sampling (gi/proxy_triangle_bvh.h) against the
// brute-force search it replaces (find_upsampling_brute): the same triangle and the same
// barycentric bits for every render vertex, on decimated meshes, random soups, degenerate
// triangles and points exactly equidistant from two triangles.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/proxy_closest_point.h"
#include "gi/proxy_mesh.h"
#include "gi/proxy_triangle_bvh.h"
#include "gi/proxy_upsampling.h"
#include "scenes/gltf_loader.h"

namespace pbgi::gi {
namespace {

void ignore(const std::string&) {}

// A pure function of (seed, index) in [lo, hi) (no std distributions: the same on every library).
float hashed(std::uint32_t seed, std::uint32_t index, float lo, float hi) {
  std::uint32_t h = seed * 0x9e3779b9u ^ (index + 0x7f4a7c15u) * 0x85ebca6bu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return lo + (hi - lo) * float(h >> 8) / float(1u << 24);
}

// Points and normals for the search; the proxy's triangles index the same position array (as a
// proxy indexes its render mesh), so the query points follow the proxy's vertices.
struct Case {
  std::vector<vec3> positions, normals;
  ProxyMesh proxy;
  void add_triangle(const vec3& a, const vec3& b, const vec3& c) {
    for (const vec3& p : {a, b, c}) {
      proxy.vertices.push_back(static_cast<std::uint32_t>(positions.size()));
      proxy.indices.push_back(static_cast<std::uint32_t>(proxy.indices.size()));
      positions.push_back(p);
      normals.push_back(vec3(0, 0, 1));
    }
  }
  void add_query(const vec3& p, const vec3& n) {
    positions.push_back(p);
    normals.push_back(n);
  }
};

// Equal triangle indices and bit-identical barycentrics for every vertex.
void check_same_as_brute(const Case& c, ThreadPool& pool) {
  const Upsampling fast = find_upsampling(c.positions, c.normals, c.proxy, pool);
  const Upsampling brute = find_upsampling_brute(c.positions, c.normals, c.proxy, pool);
  REQUIRE(fast.triangle.size() == brute.triangle.size());
  std::size_t mismatches = 0;
  for (std::size_t v = 0; v < brute.triangle.size(); ++v) {
    const bool same = fast.triangle[v] == brute.triangle[v] &&
                      std::memcmp(&fast.barycentric[v], &brute.barycentric[v], sizeof(vec3)) == 0;
    if (!same && mismatches++ < 5)
      FAIL_CHECK("vertex " << v << " at (" << c.positions[v].x << ", " << c.positions[v].y << ", " << c.positions[v].z
                           << "): BVH triangle " << fast.triangle[v] << ", brute " << brute.triangle[v]);
  }
  CHECK(mismatches == 0);
}

// Three hashed coordinates in [lo, hi), for point number `index`.
vec3 hashed_point(std::uint32_t seed, std::uint32_t index, float lo, float hi) {
  return vec3(hashed(seed, 3 * index, lo, hi), hashed(seed, 3 * index + 1, lo, hi), hashed(seed, 3 * index + 2, lo, hi));
}

Case random_soup(std::uint32_t seed, int triangles, float size, int queries) {
  Case c;
  std::uint32_t n = 0;
  for (int t = 0; t < triangles; ++t) {
    const vec3 centre = hashed_point(seed, n++, -4, 4);
    const vec3 a = centre + hashed_point(seed, n++, -size, size);
    const vec3 b = centre + hashed_point(seed, n++, -size, size);
    const vec3 d = centre + hashed_point(seed, n++, -size, size);
    c.add_triangle(a, b, d);
  }
  for (int q = 0; q < queries; ++q) {
    const vec3 p = hashed_point(seed, n++, -6, 6);
    const vec3 normal = glm::normalize(hashed_point(seed, n++, -1, 1) + vec3(0, 0, 1e-3f));
    c.add_query(p, normal);
  }
  return c;
}

TEST_CASE("Proxy BVH: identical to the brute search on random triangle soups, small and large triangles") {
  ThreadPool pool(2);
  check_same_as_brute(random_soup(1, 300, 0.3f, 2000), pool);
  check_same_as_brute(random_soup(2, 200, 3.0f, 2000), pool);
  check_same_as_brute(random_soup(3, 3, 0.5f, 200), pool);  // fewer triangles than a leaf holds
}

TEST_CASE("Proxy BVH: identical to the brute search for the Duck and its decimated proxies") {
  ThreadPool pool(2);
  const scenes::Scene duck =
      scenes::load_gltf_file(PBGI_ASSETS_DIR "/khronos/Duck/glTF-Binary/Duck.glb", ignore, {});
  for (const scenes::Primitive& p : duck.primitives)
    for (float ratio : {0.5f, 0.1f, 0.02f}) {
      Case c;
      c.positions = p.positions;
      c.normals = p.normals;
      c.proxy = simplify_proxy(p, ratio);
      check_same_as_brute(c, pool);
    }
}

TEST_CASE("Proxy BVH: degenerate triangles (repeated, collinear corners, zero area) give the brute search's result") {
  ThreadPool pool(2);
  Case c = random_soup(4, 60, 0.4f, 0);
  for (int i = 0; i < 20; ++i) {
    const vec3 a = hashed_point(5, i, -2, 2);
    const vec3 d(0.3f, -0.2f, 0.1f);
    c.add_triangle(a, a, a);                    // a point
    c.add_triangle(a, a + d, a + d);            // a segment with a repeated corner
    c.add_triangle(a, a + d, a + 2.0f * d);     // collinear
    c.add_triangle(a, a + d, a + 0.5f * d + vec3(0, 0, 1e-4f));  // a sliver, not quite collinear
    c.add_query(a + vec3(0.01f, 0.02f, 0), vec3(0, 0, 1));
    c.add_query(a + 0.5f * d + vec3(0, 0, 0.05f), glm::normalize(vec3(1, 1, 0)));
  }
  for (int q = 0; q < 1000; ++q)
    c.add_query(hashed_point(6, q, -3, 3), vec3(0, 0, -1));
  std::vector<vec3> corners;
  for (std::uint32_t i : c.proxy.indices) corners.push_back(c.positions[c.proxy.vertices[i]]);
  std::vector<vec3> face_normals;
  for (std::size_t t = 0; t < corners.size(); t += 3)
    face_normals.push_back(glm::cross(corners[t + 1] - corners[t], corners[t + 2] - corners[t]));
  CHECK(ProxyTriangleBvh(corners, face_normals).sliver_count() >= 80);  // the degenerate ones bypass the tree
  check_same_as_brute(c, pool);
  // Only degenerate triangles: every query still gets the brute search's answer.
  Case only;
  only.add_triangle(vec3(0), vec3(0), vec3(0));
  only.add_triangle(vec3(0), vec3(1, 0, 0), vec3(2, 0, 0));
  only.add_query(vec3(0.5f, 1, 0), vec3(0, 1, 0));
  only.add_query(vec3(-3, 0, 0), vec3(0, 0, 1));
  check_same_as_brute(only, pool);
}

TEST_CASE("Proxy BVH: a point exactly equidistant from two triangles takes the lower index, as brute force does") {
  ThreadPool pool(2);
  // Two copies of a triangle at z = +1 and z = -1 (both facing +z), far apart in the triangle
  // order and in the tree (many other triangles between them); queries on z = 0 above both.
  Case c;
  const vec3 a(0, 0, 0), b(1, 0, 0), d(0, 1, 0);
  const vec3 up(0, 0, 1);
  Case soup = random_soup(7, 200, 0.3f, 0);
  for (std::size_t t = 0; t < 3; ++t) c.add_triangle(a - up, b - up, d - up);  // index 0..2: below, three times
  for (std::size_t t = 0; t < soup.proxy.indices.size(); t += 3)
    c.add_triangle(soup.positions[t] + vec3(20, 0, 0), soup.positions[t + 1] + vec3(20, 0, 0),
                   soup.positions[t + 2] + vec3(20, 0, 0));
  c.add_triangle(a + up, b + up, d + up);  // above, last
  std::vector<vec3> queries;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; i + j <= 8; ++j) queries.push_back(vec3(i / 8.0f, j / 8.0f, 0));
  queries.push_back(vec3(-0.5f, -0.5f, 0));  // nearest to both corners a
  for (const vec3& q : queries) {
    c.add_query(q, vec3(0, 0, 1));   // both facing
    c.add_query(q, vec3(1, 0, 0));   // facing neither (some of the soup faces +x)
    c.add_query(q, vec3(0, 0, -1));  // facing neither (some of the soup faces -z)
  }
  // The ties are real: the two candidates' distances are the same float.
  const std::uint32_t last = static_cast<std::uint32_t>(c.proxy.indices.size() / 3 - 1);
  for (const vec3& q : queries) {
    NearestTriangle below, above;
    below.consider(q, 0, &c.positions[0]);
    above.consider(q, last, &c.positions[3 * last]);
    REQUIRE(below.d2 == above.d2);
  }
  check_same_as_brute(c, pool);
  const std::size_t first_query = c.proxy.indices.size();
  const Upsampling nearest = find_upsampling(c.positions, c.normals, c.proxy, pool);
  for (std::size_t v = first_query; v < c.positions.size(); v += 3) CHECK(nearest.triangle[v] == 0);
  // Without the soup nothing faces +x: the fallback search over all triangles ties the same way.
  Case pair;
  for (int t = 0; t < 3; ++t) pair.add_triangle(a - up, b - up, d - up);
  pair.add_triangle(a + up, b + up, d + up);
  for (const vec3& q : queries) pair.add_query(q, vec3(1, 0, 0));
  check_same_as_brute(pair, pool);
  const Upsampling fallback = find_upsampling(pair.positions, pair.normals, pair.proxy, pool);
  for (std::size_t v = pair.proxy.indices.size(); v < pair.positions.size(); ++v) CHECK(fallback.triangle[v] == 0);
}

}  // namespace
}  // namespace pbgi::gi
