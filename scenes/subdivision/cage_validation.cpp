#include "scenes/subdivision/cage_validation.h"

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "core/error.h"

namespace pbgi::scenes::subdivision {
namespace {

[[noreturn]] void fail(const Cage& cage, int line, const std::string& problem) {
  throw InputError(cage.source + ":" + std::to_string(line) + ": " + problem);
}

void check_sharpness(const Cage& cage, int line, float sharpness) {
  if (!(sharpness >= 0.0f) || std::isinf(sharpness))
    fail(cage, line, "sharpness " + std::to_string(sharpness) + " is out of range (must be a finite number >= 0)");
}

}  // namespace

void validate_cage(const Cage& cage) {
  const int vertex_count = static_cast<int>(cage.positions.size());
  const std::vector<int> offsets = cage.face_offsets();
  if (cage.face_count() == 0) throw InputError(cage.source + ": the cage has no faces");

  // Faces, and the face lines using each edge in each direction.
  std::map<std::pair<int, int>, std::vector<int>> directed_edges;
  for (int f = 0; f < cage.face_count(); ++f) {
    const int line = cage.face_lines[f];
    const int n = cage.face_sizes[f];
    if (n < 3) fail(cage, line, "a face needs at least 3 vertices, this one has " + std::to_string(n));
    if (n > kMaxFaceSize) fail(cage, line, "a face has " + std::to_string(n) + " vertices, more than " + std::to_string(kMaxFaceSize));
    if (cage.scheme == Scheme::Loop && n != 3) fail(cage, line, "the Loop scheme needs triangles, this face has " + std::to_string(n) + " vertices");
    for (int i = 0; i < n; ++i) {
      const int v = cage.face_vertices[offsets[f] + i];
      if (v < 0 || v >= vertex_count)
        fail(cage, line, "vertex " + std::to_string(v + 1) + " is out of range (" + std::to_string(vertex_count) + " vertices)");
      for (int j = 0; j < i; ++j)
        if (cage.face_vertices[offsets[f] + j] == v) fail(cage, line, "vertex " + std::to_string(v + 1) + " appears twice in the face");
    }
    for (int i = 0; i < n; ++i) {
      const int a = cage.face_vertices[offsets[f] + i], b = cage.face_vertices[offsets[f] + (i + 1) % n];
      directed_edges[{a, b}].push_back(line);
    }
  }
  // Two faces on an edge running the same way are wound against each other. Three or more faces
  // on an edge are non-manifold: OpenSubdiv takes those and makes the edge infinitely sharp.
  for (const auto& [edge, lines] : directed_edges) {
    if (edge.first > edge.second && directed_edges.count({edge.second, edge.first})) continue;  // seen from the other end
    auto back = directed_edges.find({edge.second, edge.first});
    const std::size_t faces = lines.size() + (back == directed_edges.end() ? 0 : back->second.size());
    if (faces == 2 && lines.size() == 2)
      fail(cage, lines[1], "edge " + std::to_string(edge.first + 1) + "-" + std::to_string(edge.second + 1) +
                               " runs the same way in the face on line " + std::to_string(lines[0]) +
                               " (the two faces are wound against each other)");
  }

  for (const Crease& c : cage.creases) {
    check_sharpness(cage, c.line, c.sharpness);
    if (!directed_edges.count({c.v0, c.v1}) && !directed_edges.count({c.v1, c.v0}))
      fail(cage, c.line, "crease " + std::to_string(c.v0) + " " + std::to_string(c.v1) + ": the vertices share no edge");
  }
  for (const Corner& c : cage.corners) {
    check_sharpness(cage, c.line, c.sharpness);
    if (c.vertex < 0 || c.vertex >= vertex_count)
      fail(cage, c.line, "corner vertex " + std::to_string(c.vertex) + " is out of range (" + std::to_string(vertex_count) + " vertices)");
  }
  for (const Hole& h : cage.holes)
    if (h.face < 0 || h.face >= cage.face_count())
      fail(cage, h.line, "hole face " + std::to_string(h.face) + " is out of range (" + std::to_string(cage.face_count()) + " faces)");
}

}  // namespace pbgi::scenes::subdivision
