// tests scenes/subdivision/limit_tessellation.h: every shape tessellates, the limit surface lies
// inside the cage's convex hull, infinitely sharp features stay on the cage, holes leave holes,
// faces of different rates meet without cracks, and any thread count gives the same mesh.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "core/thread_pool.h"
#include "scenes/subdivision/limit_tessellation.h"
#include "subdivision_test_util.h"

using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;
using pbgi::dvec3;
using pbgi::vec3;

namespace {

using PointKey = std::tuple<double, double, double>;
PointKey key(const dvec3& p) { return {p.x, p.y, p.z}; }

// Every triangle edge, by the exact bits of its end positions, counted per direction.
std::map<std::pair<PointKey, PointKey>, int> directed_edges(const TessellatedMesh& mesh) {
  std::map<std::pair<PointKey, PointKey>, int> edges;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j)
      ++edges[{key(mesh.positions[mesh.indices[3 * t + j]]), key(mesh.positions[mesh.indices[3 * t + (j + 1) % 3]])}];
  return edges;
}

// Edges without exactly one partner running the other way: cracks, T-junctions, boundaries.
int open_edges(const TessellatedMesh& mesh) {
  const auto edges = directed_edges(mesh);
  int open = 0;
  for (const auto& [edge, count] : edges) {
    auto back = edges.find({edge.second, edge.first});
    open += (count != 1 || back == edges.end() || back->second != 1) ? 1 : 0;
  }
  return open;
}

// Rates that differ from edge to edge (1..7), a pure function of the edge index.
EdgeRates mixed_rates(const SubdivisionSurface& surface) {
  EdgeRates rates = uniform_edge_rates(surface, 1);
  for (std::size_t e = 0; e < rates.size(); ++e) rates[e] = 1 + static_cast<int>((e * 2654435761u) % 7u);
  return rates;
}

double distance_to_segment(const dvec3& p, const dvec3& a, const dvec3& b) {
  const double t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
  return glm::length(p - (a + t * (b - a)));
}

}  // namespace

TEST_CASE("Limit tessellation: every OpenSubdiv shape in tests/assets tessellates into a consistent mesh") {
  for (const std::string& shape : kShapes) {
    CAPTURE(shape);
    const SubdivisionSurface surface(shape_cage(shape));
    const TessellatedMesh mesh = tessellate_limit(surface, uniform_edge_rates(surface, 4));
    REQUIRE(mesh.triangle_count() > 0);
    CHECK(mesh.normals.size() == mesh.positions.size());
    CHECK(mesh.tangents.size() == mesh.positions.size());
    CHECK(mesh.triangle_faces.size() == mesh.triangle_count());
    int facing = 0;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const std::uint32_t* v = &mesh.indices[3 * t];
      REQUIRE(std::max({v[0], v[1], v[2]}) < mesh.positions.size());
      const dvec3 geometric = glm::cross(mesh.positions[v[1]] - mesh.positions[v[0]], mesh.positions[v[2]] - mesh.positions[v[0]]);
      const vec3 shading = mesh.normals[v[0]] + mesh.normals[v[1]] + mesh.normals[v[2]];
      facing += glm::dot(geometric, dvec3(shading)) > 0.0 ? 1 : 0;
    }
    // Counter-clockwise triangles agree with the limit normals (a few slivers at extraordinary
    // vertices may not).
    CHECK(facing >= static_cast<int>(0.99 * static_cast<double>(mesh.triangle_count())));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      REQUIRE(std::isfinite(mesh.positions[i].x + mesh.positions[i].y + mesh.positions[i].z));
      REQUIRE(std::fabs(glm::length(mesh.normals[i]) - 1.0f) < 1e-5f);
      REQUIRE(std::fabs(glm::dot(mesh.normals[i], vec3(mesh.tangents[i]))) < 1e-3f);
    }
  }
}

TEST_CASE("Limit tessellation: no cracks, also where neighbouring faces have different rates") {
  // Open triangle edges are exactly the cage's boundary edges, each cut into its rate's segments.
  for (const std::string& shape : kShapes) {
    if (shape == "catmark_fan" || shape == "catmark_hole_test1") continue;  // non-manifold; holed (below)
    CAPTURE(shape);
    const SubdivisionSurface surface(shape_cage(shape));
    const auto& base = surface.refiner().GetLevel(0);
    for (const EdgeRates& rates : {uniform_edge_rates(surface, 3), mixed_rates(surface)}) {
      int boundary_segments = 0;
      for (int e = 0; e < base.GetNumEdges(); ++e) boundary_segments += base.GetEdgeFaces(e).size() == 1 ? rates[e] : 0;
      CHECK(open_edges(tessellate_limit(surface, rates)) == boundary_segments);
    }
  }
}

TEST_CASE("Limit tessellation: each face stores the points of shared cage edges and vertices with identical bits") {
  // The torus: 32 quads, 64 edges, 32 vertices of valence 4. At rate 5 each edge has 4 interior
  // points, each stored by its 2 faces; each cage vertex's limit point is stored by its 4 faces.
  const SubdivisionSurface surface(shape_cage("catmark_torus"));
  const TessellatedMesh mesh = tessellate_limit(surface, uniform_edge_rates(surface, 5));
  std::map<PointKey, int> copies;
  for (const dvec3& p : mesh.positions) ++copies[key(p)];
  std::map<int, int> points_by_copies;
  for (const auto& [p, n] : copies) ++points_by_copies[n];
  CHECK(points_by_copies[2] == 64 * 4);
  CHECK(points_by_copies[4] == 32);
  CHECK(points_by_copies[1] == 32 * 4 * 4);  // the interior points of each face
  CHECK(points_by_copies.size() == 3);
}

TEST_CASE("Limit tessellation: the limit surface lies inside the cage's convex hull") {
  // Support functions: in every direction d, no limit point goes further than the cage's points.
  std::vector<dvec3> directions;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -2; k <= 2; ++k)
        if (i || j || k) directions.push_back(glm::normalize(dvec3(i, j, k)));
  for (const std::string& shape : kShapes) {
    CAPTURE(shape);
    const SubdivisionSurface surface(shape_cage(shape));
    const TessellatedMesh mesh = tessellate_limit(surface, uniform_edge_rates(surface, 6));
    for (const dvec3& d : directions) {
      double cage_extent = -1e300, limit_extent = -1e300;
      for (const dvec3& p : surface.cage().positions) cage_extent = std::max(cage_extent, glm::dot(p, d));
      for (const dvec3& p : mesh.positions) limit_extent = std::max(limit_extent, glm::dot(p, d));
      CHECK(limit_extent <= cage_extent + 1e-9);
    }
  }
}

TEST_CASE("Limit tessellation: infinitely sharp creases and corners stay on the cage") {
  const int rate = 4;
  auto count_on_cage_edges = [&](const Cage& cage) {
    const SubdivisionSurface surface(cage);
    const TessellatedMesh mesh = tessellate_limit(surface, uniform_edge_rates(surface, rate));
    std::map<PointKey, int> on_edges;  // distinct limit points on a cage edge, away from its ends
    const auto& base = surface.refiner().GetLevel(0);
    for (const dvec3& p : mesh.positions)
      for (int e = 0; e < base.GetNumEdges(); ++e) {
        const dvec3 a = cage.positions[base.GetEdgeVertices(e)[0]], b = cage.positions[base.GetEdgeVertices(e)[1]];
        if (distance_to_segment(p, a, b) < 1e-9 && glm::length(p - a) > 1e-6 && glm::length(p - b) > 1e-6) on_edges[key(p)] = e;
      }
    return on_edges.size();
  };
  std::string all_edges;
  for (auto [a, b] : {std::pair{0, 1}, {1, 3}, {3, 2}, {2, 0}, {2, 4}, {3, 5}, {4, 5}, {4, 6}, {5, 7}, {6, 7}, {6, 0}, {7, 1}})
    all_edges += "t crease 2/1/0 " + std::to_string(a) + " " + std::to_string(b) + " 10\n";
  CHECK(count_on_cage_edges(cube_cage(all_edges)) == 12u * (rate - 1));
  CHECK(count_on_cage_edges(cube_cage()) == 0u);  // smooth: the limit pulls away from every edge

  // An infinitely sharp corner: the limit surface passes through the cage vertex itself.
  auto limit_reaches_vertex_0 = [](const Cage& cage) {
    const SubdivisionSurface surface(cage);
    const TessellatedMesh mesh = tessellate_limit(surface, uniform_edge_rates(surface, 2));
    for (const dvec3& p : mesh.positions)
      if (glm::length(p - cage.positions[0]) < 1e-12) return true;
    return false;
  };
  CHECK(limit_reaches_vertex_0(cube_cage("t corner 1/1/0 0 10\n")));
  CHECK_FALSE(limit_reaches_vertex_0(cube_cage("t corner 1/1/0 0 0.7\n")));
}

TEST_CASE("Limit tessellation: holes leave holes") {
  const SubdivisionSurface holed(shape_cage("catmark_hole_test1"));  // face 1 is a hole
  const TessellatedMesh mesh = tessellate_limit(holed, uniform_edge_rates(holed, 4));
  CHECK(std::count(mesh.triangle_faces.begin(), mesh.triangle_faces.end(), 1) == 0);
  for (int f : {0, 2, 3, 4, 5}) CHECK(std::count(mesh.triangle_faces.begin(), mesh.triangle_faces.end(), f) == 32);
  // The hole's rim is open: its 4 cage edges of 4 segments each have triangles on one side only.
  CHECK(open_edges(mesh) == 4 * 4);

  Cage closed = shape_cage("catmark_hole_test1");
  closed.holes.clear();
  const SubdivisionSurface whole(closed);
  CHECK(open_edges(tessellate_limit(whole, uniform_edge_rates(whole, 4))) == 0);
}

TEST_CASE("Limit tessellation: 1, 2, 3 and 4 threads give the same mesh, bit for bit") {
  pbgi::ThreadPool two(2), three(3), four(4);
  for (const std::string& shape : kShapes) {
    CAPTURE(shape);
    const SubdivisionSurface surface(shape_cage(shape));
    const EdgeRates rates = mixed_rates(surface);
    const TessellatedMesh one = tessellate_limit(surface, rates);
    for (pbgi::ThreadPool* pool : {&two, &three, &four}) {
      const TessellatedMesh many = tessellate_limit(surface, rates, pool);
      CHECK(many.positions == one.positions);
      CHECK(many.normals == one.normals);
      CHECK(many.tangents == one.tangents);
      CHECK(many.indices == one.indices);
      CHECK(many.triangle_faces == one.triangle_faces);
      CHECK(many.stencils.offsets == one.stencils.offsets);
      CHECK(many.stencils.columns == one.stencils.columns);
      CHECK(many.stencils.weights == one.stencils.weights);
    }
  }
}

TEST_CASE("Limit tessellation: tessellation_size counts exactly what tessellate_limit makes") {
  // Quads (catmark), the cube's faces as triangles of each scheme (a catmark triangle is three
  // quad sub-faces), and mixed rates.
  const std::string triangles = "v -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 -1\nv 1 -1 -1\n"
                                "f 1 2 4\nf 1 4 3\nf 3 4 6\nf 3 6 5\nf 5 6 8\nf 5 8 7\nf 7 8 2\nf 7 2 1\n"
                                "f 2 8 6\nf 2 6 4\nf 7 1 3\nf 7 3 5\n";
  std::vector<Cage> cages = {cube_cage()};
  for (Scheme scheme : {Scheme::CatmullClark, Scheme::Loop, Scheme::Bilinear})
    cages.push_back(parse_obj_cage(triangles, "triangles.obj", ignore_warning, scheme));
  for (const Cage& cage : cages) {
    const SubdivisionSurface surface(cage);
    for (const EdgeRates& rates : {uniform_edge_rates(surface, 1), uniform_edge_rates(surface, 7),
                                   uniform_edge_rates(surface, 16), mixed_rates(surface)}) {
      const TessellatedMesh mesh = tessellate_limit(surface, rates);
      const TessellationSize size = tessellation_size(surface, rates);
      CHECK(size.vertices == mesh.positions.size());
      CHECK(size.triangles == mesh.triangle_count());
    }
  }
}
