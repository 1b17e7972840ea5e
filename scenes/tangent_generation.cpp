#include "scenes/tangent_generation.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <numeric>

#include "core/detmath.h"
#include "core/error.h"
#include "scenes/tangent_frame.h"

namespace pbgi::scenes {
namespace {

// mikktspace.c's small helpers, with its float semantics.
bool not_zero(float x) { return std::fabs(x) > FLT_MIN; }
bool not_zero(const vec3& v) { return not_zero(v.x) || not_zero(v.y) || not_zero(v.z); }
vec3 normalize_mikk(const vec3& v) {
  float len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return (1.0f / len) * v;
}
// v minus its component along n, normalised when not zero.
vec3 project_normalize(const vec3& v, const vec3& n) {
  vec3 p = v - glm::dot(n, v) * n;
  return not_zero(p) ? normalize_mikk(p) : p;
}

struct Triangle {
  std::array<std::uint32_t, 3> v{};  // welded vertex indices
  vec3 os{0.0f}, ot{0.0f};           // first-order tangent and bitangent directions, signed
  bool orient_preserving = false;
  bool group_with_any = true;        // bad uvs: joins any group, contributes nothing
  bool degenerate = false;
  std::array<int, 3> neighbour{-1, -1, -1};  // across edge i (corner i -> i + 1)
  std::array<int, 3> group{-1, -1, -1};      // per corner
};

struct Group {
  std::uint32_t vertex;
  bool orient_preserving;
  std::vector<int> faces;  // in the order they joined
};

// 1. Welded vertex of every vertex: the smallest index with equal position, normal and uv.
std::vector<std::uint32_t> weld(const std::vector<vec3>& p, const std::vector<vec3>& n, const std::vector<vec2>& t) {
  std::size_t count = p.size();
  // -0 and +0 compare equal in mikktspace (float ==); NaN never does, so NaN vertices stay alone.
  auto key = [&](std::uint32_t i) {
    std::array<float, 8> f{p[i].x, p[i].y, p[i].z, n[i].x, n[i].y, n[i].z, t[i].x, t[i].y};
    std::array<std::uint64_t, 8> k{};
    for (int c = 0; c < 8; ++c)
      k[c] = std::isnan(f[c]) ? (1ULL << 32) + i : std::bit_cast<std::uint32_t>(f[c] == 0.0f ? 0.0f : f[c]);
    return k;
  };
  std::vector<std::array<std::uint64_t, 8>> keys(count);
  for (std::uint32_t i = 0; i < count; ++i) keys[i] = key(i);
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  });
  std::vector<std::uint32_t> rep(count);
  for (std::size_t i = 0; i < count; ++i)
    rep[order[i]] = (i > 0 && keys[order[i]] == keys[order[i - 1]]) ? rep[order[i - 1]] : order[i];
  return rep;
}

// 3. mikktspace.c InitTriInfo: first-order derivatives and orientation.
void init_triangle(Triangle& tri, const std::vector<vec3>& p, const std::vector<vec2>& t) {
  const vec3 &v1 = p[tri.v[0]], &v2 = p[tri.v[1]], &v3 = p[tri.v[2]];
  const vec2 &t1 = t[tri.v[0]], &t2 = t[tri.v[1]], &t3 = t[tri.v[2]];
  float t21x = t2.x - t1.x, t21y = t2.y - t1.y, t31x = t3.x - t1.x, t31y = t3.y - t1.y;
  vec3 d1 = v2 - v1, d2 = v3 - v1;
  float signed_area = t21x * t31y - t21y * t31x;
  vec3 os = t31y * d1 - t21y * d2;   // eq. 18
  vec3 ot = -t31x * d1 + t21x * d2;  // eq. 19
  tri.orient_preserving = signed_area > 0.0f;
  if (!not_zero(signed_area)) return;
  float abs_area = std::fabs(signed_area);
  float len_os = std::sqrt(os.x * os.x + os.y * os.y + os.z * os.z);
  float len_ot = std::sqrt(ot.x * ot.x + ot.y * ot.y + ot.z * ot.z);
  float sign = tri.orient_preserving ? 1.0f : -1.0f;
  if (not_zero(len_os)) tri.os = (sign / len_os) * os;
  if (not_zero(len_ot)) tri.ot = (sign / len_ot) * ot;
  if (not_zero(len_os / abs_area) && not_zero(len_ot / abs_area)) tri.group_with_any = false;
}

// 4. mikktspace.c BuildNeighborsFast: edges sorted by (min vertex, max vertex, triangle), each
// paired with the first later unpaired edge of opposite direction.
void build_neighbours(std::vector<Triangle>& tris, const std::vector<int>& good) {
  struct Edge {
    std::uint32_t lo, hi;
    int face, edge;
  };
  std::vector<Edge> edges;
  edges.reserve(good.size() * 3);
  for (int f : good)
    for (int i = 0; i < 3; ++i) {
      std::uint32_t a = tris[f].v[i], b = tris[f].v[(i + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), f, i});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    if (x.face != y.face) return x.face < y.face;
    return x.edge < y.edge;
  });
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Edge& a = edges[i];
    Triangle& ta = tris[a.face];
    if (ta.neighbour[a.edge] != -1) continue;
    std::uint32_t a_from = ta.v[a.edge], a_to = ta.v[(a.edge + 1) % 3];
    for (std::size_t j = i + 1; j < edges.size() && edges[j].lo == a.lo && edges[j].hi == a.hi; ++j) {
      const Edge& b = edges[j];
      Triangle& tb = tris[b.face];
      bool opposite = tb.v[b.edge] == a_to && tb.v[(b.edge + 1) % 3] == a_from;
      if (opposite && tb.neighbour[b.edge] == -1) {
        ta.neighbour[a.edge] = b.face;
        tb.neighbour[b.edge] = a.face;
        break;
      }
    }
  }
}

int corner_of(const Triangle& tri, std::uint32_t vertex) {
  for (int i = 0; i < 3; ++i)
    if (tri.v[i] == vertex) return i;
  PBGI_ASSERT(false && "vertex not in triangle");
  return -1;
}

// 5. mikktspace.c AssignRecur, with an explicit stack in the same depth-first order (the left
// neighbour's walk completes before the right one starts).
void assign_fan(std::vector<Triangle>& tris, std::vector<Group>& groups, int group_index, int first) {
  std::vector<int> stack{first};
  while (!stack.empty()) {
    int f = stack.back();
    stack.pop_back();
    Group& g = groups[group_index];
    Triangle& tri = tris[f];
    int i = corner_of(tri, g.vertex);
    if (tri.group[i] != -1) continue;  // already in this group or another one
    // The first group to reach a group-with-any triangle decides its orientation (the one
    // order dependency mikktspace.c has).
    if (tri.group_with_any && tri.group[0] == -1 && tri.group[1] == -1 && tri.group[2] == -1)
      tri.orient_preserving = g.orient_preserving;
    if (tri.orient_preserving != g.orient_preserving) continue;
    g.faces.push_back(f);
    tri.group[i] = group_index;
    int left = tri.neighbour[i], right = tri.neighbour[i > 0 ? i - 1 : 2];
    if (right >= 0) stack.push_back(right);
    if (left >= 0) stack.push_back(left);
  }
}

// mikktspace.c Build4RuleGroups: a group starts at every not yet grouped corner of a good triangle.
std::vector<Group> build_groups(std::vector<Triangle>& tris, const std::vector<int>& good) {
  std::vector<Group> groups;
  for (int f : good) {
    if (tris[f].group_with_any) continue;
    for (int i = 0; i < 3; ++i) {
      if (tris[f].group[i] != -1) continue;
      int g = static_cast<int>(groups.size());
      groups.push_back({tris[f].v[i], tris[f].orient_preserving, {f}});
      tris[f].group[i] = g;
      int left = tris[f].neighbour[i], right = tris[f].neighbour[i > 0 ? i - 1 : 2];
      if (left >= 0) assign_fan(tris, groups, g, left);
      if (right >= 0) assign_fan(tris, groups, g, right);
    }
  }
  return groups;
}

// 6. mikktspace.c EvalTspace: the angle-weighted mean of the members' projected tangents.
vec3 eval_tangent(const std::vector<int>& members, const std::vector<Triangle>& tris, std::uint32_t vertex,
                  const std::vector<vec3>& p, const vec3& n) {
  vec3 sum(0.0f);
  for (int f : members) {
    const Triangle& tri = tris[f];
    if (tri.group_with_any) continue;
    int i = corner_of(tri, vertex);
    vec3 os = project_normalize(tri.os, n);
    // Corner angle between the two edges, projected into the tangent plane.
    const vec3& p0 = p[tri.v[i > 0 ? i - 1 : 2]];
    const vec3& p1 = p[tri.v[i]];
    const vec3& p2 = p[tri.v[i < 2 ? i + 1 : 0]];
    vec3 e1 = project_normalize(p0 - p1, n);
    vec3 e2 = project_normalize(p2 - p1, n);
    float cos_angle = std::clamp(glm::dot(e1, e2), -1.0f, 1.0f);
    float angle = static_cast<float>(detmath::acos(cos_angle));
    sum = sum + angle * os;
  }
  return not_zero(sum) ? normalize_mikk(sum) : sum;
}

vec4 fallback_tangent(const vec3& n) {
  vec3 t = tangent_from_normal(n);
  bool finite = std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z);
  return vec4(finite ? t : vec3(1.0f, 0.0f, 0.0f), 1.0f);
}

}  // namespace

std::vector<vec4> generate_corner_tangents(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                           const std::vector<vec2>& uvs, const std::vector<std::uint32_t>& indices) {
  PBGI_ASSERT(normals.size() == positions.size() && uvs.size() == positions.size());
  PBGI_ASSERT(indices.size() % 3 == 0);
  for (std::uint32_t i : indices) PBGI_ASSERT(i < positions.size());
  std::size_t triangle_count = indices.size() / 3;

  // 1-2. Weld, and set degenerate triangles aside.
  std::vector<std::uint32_t> rep = weld(positions, normals, uvs);
  std::vector<Triangle> tris(triangle_count);
  std::vector<int> good, degenerate;
  for (std::size_t f = 0; f < triangle_count; ++f) {
    Triangle& tri = tris[f];
    for (int i = 0; i < 3; ++i) tri.v[i] = rep[indices[3 * f + i]];
    const vec3 &p0 = positions[tri.v[0]], &p1 = positions[tri.v[1]], &p2 = positions[tri.v[2]];
    tri.degenerate = p0 == p1 || p0 == p2 || p1 == p2;
    (tri.degenerate ? degenerate : good).push_back(static_cast<int>(f));
  }

  // 3-5. Per-triangle derivatives, neighbours, groups.
  for (int f : good) init_triangle(tris[f], positions, uvs);
  build_neighbours(tris, good);
  std::vector<Group> groups = build_groups(tris, good);

  // 6. Sub-groups and their tangents, written to the corners.
  std::vector<vec4> out(indices.size());
  std::vector<bool> done(indices.size(), false);
  const float threshold_cos = -1.0f;  // cos(180 degrees) in float, genTangSpaceDefault's threshold
  for (const Group& g : groups) {
    const vec3& n = normals[g.vertex];
    std::vector<vec3> os(g.faces.size()), ot(g.faces.size());
    for (std::size_t k = 0; k < g.faces.size(); ++k) {
      os[k] = project_normalize(tris[g.faces[k]].os, n);
      ot[k] = project_normalize(tris[g.faces[k]].ot, n);
    }
    std::vector<std::vector<int>> sub_members;
    std::vector<vec3> sub_tangents;
    for (std::size_t a = 0; a < g.faces.size(); ++a) {
      int f = g.faces[a];
      std::vector<int> members;
      for (std::size_t b = 0; b < g.faces.size(); ++b) {
        int t = g.faces[b];
        bool any = tris[f].group_with_any || tris[t].group_with_any;
        if (any || f == t || (glm::dot(os[a], os[b]) > threshold_cos && glm::dot(ot[a], ot[b]) > threshold_cos))
          members.push_back(t);
      }
      std::sort(members.begin(), members.end());
      std::size_t s = 0;
      while (s < sub_members.size() && sub_members[s] != members) ++s;
      if (s == sub_members.size()) {
        sub_tangents.push_back(eval_tangent(members, tris, g.vertex, positions, n));
        sub_members.push_back(std::move(members));
      }
      // Output: MikkTSpace's sign negated, for glTF's v-down uvs (see the header).
      std::size_t corner = 3 * static_cast<std::size_t>(f) + corner_of(tris[f], g.vertex);
      const vec3& tangent = sub_tangents[s];
      out[corner] = not_zero(tangent) ? vec4(tangent, g.orient_preserving ? -1.0f : 1.0f) : fallback_tangent(n);
      done[corner] = true;
    }
  }

  // Degenerate triangles copy the first good corner with the same welded vertex.
  std::vector<std::int64_t> first_corner(positions.size(), -1);
  for (int f : good)
    for (int i = 0; i < 3; ++i) {
      std::int64_t& c = first_corner[tris[f].v[i]];
      if (c < 0) c = 3 * static_cast<std::int64_t>(f) + i;
    }
  for (int f : degenerate)
    for (int i = 0; i < 3; ++i) {
      std::int64_t src = first_corner[tris[f].v[i]];
      std::size_t corner = 3 * static_cast<std::size_t>(f) + i;
      if (src >= 0 && done[src]) {
        out[corner] = out[src];
        done[corner] = true;
      }
    }

  // Corners no group reached: the deterministic frame from the normal.
  for (std::size_t c = 0; c < out.size(); ++c)
    if (!done[c]) out[c] = fallback_tangent(normals[indices[c]]);
  return out;
}

std::vector<vec4> generate_tangents(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                    const std::vector<vec2>& uvs, const std::vector<std::uint32_t>& indices) {
  std::vector<vec4> corners = generate_corner_tangents(positions, normals, uvs, indices);
  std::vector<vec4> out(positions.size());
  std::vector<bool> set(positions.size(), false);
  for (std::size_t c = 0; c < indices.size(); ++c)
    if (!set[indices[c]]) {
      out[indices[c]] = corners[c];
      set[indices[c]] = true;
    }
  for (std::size_t v = 0; v < out.size(); ++v)
    if (!set[v]) out[v] = fallback_tangent(normals[v]);
  return out;
}

TangentSplit split_vertices_by_tangent(const std::vector<std::uint32_t>& indices,
                                       const std::vector<vec4>& corner_tangents,
                                       const std::vector<vec4>& vertex_tangents) {
  PBGI_ASSERT(corner_tangents.size() == indices.size());
  auto same = [](const vec4& a, const vec4& b) {
    for (int i = 0; i < 4; ++i)
      if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i])) return false;
    return true;
  };
  TangentSplit out;
  out.tangents = vertex_tangents;
  out.source.resize(vertex_tangents.size());
  std::iota(out.source.begin(), out.source.end(), 0u);
  out.indices = indices;
  // Extra copies of each vertex, searched linearly (a vertex rarely has more than two variants).
  std::vector<std::vector<std::uint32_t>> copies(vertex_tangents.size());
  for (std::size_t c = 0; c < indices.size(); ++c) {
    std::uint32_t v = indices[c];
    PBGI_ASSERT(v < vertex_tangents.size());
    if (same(corner_tangents[c], vertex_tangents[v])) continue;
    std::uint32_t target = 0;
    bool found = false;
    for (std::uint32_t copy : copies[v])
      if (same(out.tangents[copy], corner_tangents[c])) {
        target = copy;
        found = true;
        break;
      }
    if (!found) {
      target = static_cast<std::uint32_t>(out.tangents.size());
      out.tangents.push_back(corner_tangents[c]);
      out.source.push_back(v);
      copies[v].push_back(target);
    }
    out.indices[c] = target;
  }
  return out;
}

}  // namespace pbgi::scenes
