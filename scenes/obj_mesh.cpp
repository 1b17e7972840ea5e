#include "scenes/obj_mesh.h"

#include <algorithm>
#include <map>
#include <unordered_map>

#include "scenes/polygon_triangulation.h"
#include "scenes/tangent_frame.h"

namespace pbgi::scenes {
namespace {

dvec3 newell_normal(const ObjValues& values, const ObjFaces& faces, const ObjFace& face) {
  dvec3 n(0.0);
  for (std::uint32_t i = 0; i < face.count; ++i) {
    const dvec3 a(values.positions[faces.corners[face.first + i].v]);
    const dvec3 b(values.positions[faces.corners[face.first + (i + 1) % face.count].v]);
    n += dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  return n;
}

vec3 unit_or_zero(const dvec3& n) {
  const double length = std::sqrt(glm::dot(n, n));
  return length > 0 && std::isfinite(length) ? vec3(n / length) : vec3(0.0f);
}

// Where a vertex's normal comes from: a given vn, a smoothing group (turned or not), or one face.
struct VertexKey {
  int v, vt;
  int kind;            // 0 given vn, 1 smoothing group, 2 smoothing group turned around, 3 face
  long long normal;    // the vn, the smoothing group or the face's serial number
  bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::size_t h = static_cast<std::size_t>(k.v) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::size_t>(k.vt + 1) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::size_t>(k.kind) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    h ^= static_cast<std::size_t>(k.normal) * 0x27D4EB2F165667C5ull + (h << 6) + (h >> 2);
    return h;
  }
};

// A smoothing group and two vertex indices: an edge, or a vertex (b = 0).
struct VertexPair {
  unsigned group;
  int a, b;
  bool operator==(const VertexPair&) const = default;
};
struct VertexPairHash {
  std::size_t operator()(const VertexPair& k) const {
    std::size_t h = static_cast<std::size_t>(k.group) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::size_t>(static_cast<unsigned>(k.a)) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::size_t>(static_cast<unsigned>(k.b)) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return h;
  }
};

// A Primitive being built, its vertices shared by key.
struct Builder {
  Primitive primitive;
  std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> index;
  bool has_uv = false;
};

// +1 or -1 per face of a smoothing group (0 for faces with none): faces that share an edge and
// run along it the same way are wound against each other, so they get opposite signs. Each
// connected patch takes its first face's winding; a patch that cannot be made consistent (a
// Moebius strip) keeps the first sign each face is given.
std::vector<int> orientations(const ObjFaces& faces, const std::vector<const ObjFace*>& all) {
  // An edge's first side, met in file order; each later side is linked to it as it is met, so
  // the links (and the signs) follow the file's order, not the hash table's.
  struct Side {
    std::uint32_t face;
    bool forward;  // runs from the lower vertex index to the higher
  };
  std::unordered_map<VertexPair, Side, VertexPairHash> first_side;
  std::vector<std::vector<std::pair<std::uint32_t, bool>>> next(all.size());  // (neighbour, same winding)
  for (std::uint32_t f = 0; f < all.size(); ++f) {
    const ObjFace& face = *all[f];
    if (face.smoothing == 0) continue;
    for (std::uint32_t i = 0; i < face.count; ++i) {
      const int a = faces.corners[face.first + i].v, b = faces.corners[face.first + (i + 1) % face.count].v;
      if (a == b) continue;
      const Side side{f, a < b};
      auto [it, first] = first_side.try_emplace({face.smoothing, std::min(a, b), std::max(a, b)}, side);
      if (first) continue;
      const bool same = it->second.forward != side.forward;
      next[it->second.face].push_back({f, same});
      next[f].push_back({it->second.face, same});
    }
  }
  std::vector<int> sign(all.size(), 0);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t root = 0; root < all.size(); ++root) {
    if (all[root]->smoothing == 0 || sign[root] != 0) continue;
    sign[root] = 1;
    queue.assign(1, root);
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (const auto& [n, same] : next[queue[q]])
        if (sign[n] == 0) {
          sign[n] = same ? sign[queue[q]] : -sign[queue[q]];
          queue.push_back(n);
        }
  }
  return sign;
}

}  // namespace

std::vector<Primitive> obj_primitives(const ObjValues& values, const ObjFaces& faces, const std::vector<Material>& materials) {
  std::vector<const ObjFace*> all;
  for (const ObjGroup& group : faces.groups)
    for (const ObjFace& face : group.faces) all.push_back(&face);
  // Each smoothing group's normal around each vertex: its faces' Newell normals (twice their
  // area times their unit normal), each turned to its patch's winding, summed in file order.
  const std::vector<int> sign = orientations(faces, all);
  std::unordered_map<VertexPair, dvec3, VertexPairHash> smooth;  // (group, vertex, 0) -> sum
  for (std::size_t f = 0; f < all.size(); ++f) {
    const ObjFace& face = *all[f];
    if (face.smoothing == 0) continue;
    const dvec3 n = newell_normal(values, faces, face) * static_cast<double>(sign[f]);
    for (std::uint32_t i = 0; i < face.count; ++i) smooth[{face.smoothing, faces.corners[face.first + i].v, 0}] += n;
  }

  std::vector<Primitive> out;
  long long face_serial = 0;
  std::vector<vec3> corner_positions;
  for (const ObjGroup& group : faces.groups) {
    std::map<std::uint32_t, Builder> by_material;  // this group's primitives
    std::vector<std::uint32_t> order;               // their materials in order of first use
    for (const ObjFace& face : group.faces) {
      ++face_serial;
      const vec3 face_normal = unit_or_zero(newell_normal(values, faces, face));
      corner_positions.clear();
      bool all_given = true;
      dvec3 given_sum(0.0);
      for (std::uint32_t i = 0; i < face.count; ++i) {
        const ObjCorner& c = faces.corners[face.first + i];
        corner_positions.push_back(values.positions[c.v]);
        all_given = all_given && c.vn >= 0;
        if (c.vn >= 0) given_sum += dvec3(unit_or_zero(dvec3(values.normals[c.vn])));
      }
      std::vector<std::uint32_t> triangles = triangulate_polygon(corner_positions);
      if (triangles.empty()) continue;
      // Turn the face to its given normals when they all point against its winding.
      const bool turn_face = all_given && glm::dot(given_sum, dvec3(face_normal)) < 0;
      if (turn_face)
        for (std::size_t t = 0; t < triangles.size(); t += 3) std::swap(triangles[t + 1], triangles[t + 2]);
      const vec3 front = turn_face ? -face_normal : face_normal;

      auto [it, inserted] = by_material.try_emplace(face.material);
      Builder& b = it->second;
      if (inserted) order.push_back(face.material);
      // The face's corners as the primitive's vertices.
      std::vector<std::uint32_t> vertex(face.count);
      for (std::uint32_t i = 0; i < face.count; ++i) {
        const ObjCorner& c = faces.corners[face.first + i];
        VertexKey key{c.v, c.vt, 3, face_serial};
        vec3 normal = front;
        const vec3 given = c.vn >= 0 ? unit_or_zero(dvec3(values.normals[c.vn])) : vec3(0.0f);
        if (given != vec3(0.0f)) {
          key.kind = 0, key.normal = c.vn, normal = given;
        } else if (face.smoothing != 0) {
          const vec3 mean = unit_or_zero(smooth.at({face.smoothing, c.v, 0}));
          if (mean != vec3(0.0f)) {
            const bool turned = glm::dot(mean, front) < 0;
            key.kind = turned ? 2 : 1, key.normal = face.smoothing, normal = turned ? -mean : mean;
          }
        }
        auto [at, added] = b.index.try_emplace(key, static_cast<std::uint32_t>(b.primitive.positions.size()));
        if (added) {
          b.primitive.positions.push_back(values.positions[c.v]);
          b.primitive.normals.push_back(normal);
          const vec2 uv = c.vt >= 0 ? vec2(values.texcoords[c.vt].x, 1.0f - values.texcoords[c.vt].y) : vec2(0.0f);
          if (b.primitive.uvs.empty()) b.primitive.uvs.emplace_back();
          b.primitive.uvs[0].push_back(uv);
          b.has_uv = b.has_uv || c.vt >= 0;
        }
        vertex[i] = at->second;
      }
      for (std::uint32_t corner : triangles) b.primitive.indices.push_back(vertex[corner]);
    }
    for (std::uint32_t material : order) {
      Builder& b = by_material.at(material);
      if (!b.has_uv) b.primitive.uvs.clear();
      b.primitive.tangents = tangents_from_normals(b.primitive.normals);  // (no normal maps: any frame)
      b.primitive.material = material;
      b.primitive.name = "group " + (group.name.empty() ? std::string("(none)") : group.name) + ", material " + materials[material].name;
      out.push_back(std::move(b.primitive));
    }
  }
  return out;
}

}  // namespace pbgi::scenes
