#include "scenes/subdivision/gltf_subdivision.h"

#include <tuple>

#include "core/error.h"
#include "core/memory_budget.h"
#include "scenes/subdivision/cage_gi_builder.h"
#include "scenes/subdivision/cage_scene.h"

namespace pbgi::scenes::subdivision {
namespace {

// The cage of a triangle primitive: vertices welded by exact position, triangles as faces.
Cage triangle_cage(const std::string& source, const Primitive& primitive, Scheme scheme,
                   std::vector<std::uint32_t>& representative) {
  Cage cage;
  cage.source = source + ": " + primitive.name + " triangle";
  cage.scheme = scheme;
  std::map<std::tuple<float, float, float>, int> welded;
  std::vector<int> cage_vertex(primitive.positions.size());
  for (std::size_t v = 0; v < primitive.positions.size(); ++v) {
    const vec3& p = primitive.positions[v];
    const auto [it, added] = welded.emplace(std::make_tuple(p.x, p.y, p.z), static_cast<int>(representative.size()));
    if (added) representative.push_back(static_cast<std::uint32_t>(v));
    cage_vertex[v] = it->second;
  }
  for (std::uint32_t r : representative) cage.positions.push_back(dvec3(primitive.positions[r]));
  for (std::size_t t = 0; t + 2 < primitive.indices.size(); t += 3) {
    const int a = cage_vertex[primitive.indices[t]], b = cage_vertex[primitive.indices[t + 1]],
              c = cage_vertex[primitive.indices[t + 2]];
    if (a == b || b == c || c == a) continue;  // collapsed by the welding
    cage.face_sizes.push_back(3);
    cage.face_vertices.insert(cage.face_vertices.end(), {a, b, c});
    cage.face_lines.push_back(static_cast<int>(t / 3));
  }
  return cage;
}

}  // namespace

GltfSubdivision::Entry& GltfSubdivision::entry(const Scene& scene, const Primitive& primitive) {
  Entry& e = cache_[primitive.name];
  if (e.surface && e.indices == primitive.indices) return e;
  // First met (or, defensively, its triangles changed): weld and build the topology.
  Scheme scheme = Scheme::Loop;
  if (!parse_scheme(primitive.subdivision->scheme, scheme))
    throw InputError(scene.source + ": " + primitive.name + ": unknown subdivision scheme '" + primitive.subdivision->scheme + "'");
  e.indices = primitive.indices;
  e.representative.clear();
  e.sized_level = -1;
  e.surface = std::make_unique<SubdivisionSurface>(triangle_cage(scene.source, primitive, scheme, e.representative));
  ++builds_;
  return e;
}

void GltfSubdivision::apply(Scene& scene, ThreadPool* pool) {
  // Every surface's size from its topology and rates, and the rest of the scene, against the
  // memory budget before anything is tessellated.
  std::uint64_t vertices = 0, triangles = 0;
  TessellationSize limit_size;
  for (const Primitive& primitive : scene.primitives) {
    if (!primitive.subdivision) {
      vertices += primitive.positions.size();
      triangles += primitive.indices.size() / 3;
      continue;
    }
    Entry& e = entry(scene, primitive);
    if (e.sized_level != primitive.subdivision->level) {
      e.size = tessellation_size(*e.surface, uniform_edge_rates(*e.surface, 1 << primitive.subdivision->level));
      e.sized_level = primitive.subdivision->level;
    }
    limit_size.vertices += e.size.vertices;
    limit_size.triangles += e.size.triangles;
  }
  memory::require(memory::scene_bytes(vertices, triangles) + memory::tessellation_bytes(limit_size.vertices, limit_size.triangles),
                  scene.source + ": " + std::to_string(limit_size.triangles) + " subdivision surface triangles");
  for (Primitive& primitive : scene.primitives) {
    if (!primitive.subdivision) continue;
    Entry& e = entry(scene, primitive);
    // This frame's cage: the posed positions of the welded vertices.
    std::vector<dvec3> positions;
    for (std::uint32_t r : e.representative) positions.push_back(dvec3(primitive.positions[r]));
    e.surface->set_positions(std::move(positions));
    const TessellatedMesh mesh = tessellate_limit(*e.surface, uniform_edge_rates(*e.surface, 1 << primitive.subdivision->level), pool);
    Primitive limit = to_primitive(mesh, primitive.name, primitive.material);
    limit.group = primitive.group;
    limit.animated = primitive.animated;
    limit.cage_gi = std::make_shared<const CageGi>(build_cage_gi(*e.surface, mesh));
    primitive = std::move(limit);
  }
}

}  // namespace pbgi::scenes::subdivision
