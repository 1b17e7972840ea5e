#include "gi/sample_placement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include "core/memory_budget.h"
#include "gi/light_samples.h"
#include "scenes/material_model.h"
#include "scenes/material_textures.h"
#include "scenes/tangent_frame.h"

namespace pbgi::gi {
namespace {

constexpr float kPi = 3.14159265358979323846f;

float longest_edge(const scenes::Primitive& p) {
  float longest = 0;
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      vec3 d = p.positions[p.indices[t + (e + 1) % 3]] - p.positions[p.indices[t + e]];
      longest = std::max(longest, std::sqrt(glm::dot(d, d)));
    }
  return longest;
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

std::size_t unique_edge_count(const scenes::Primitive& p) {
  std::unordered_set<std::uint64_t> edges;
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) edges.insert(edge_key(p.indices[t + e], p.indices[t + (e + 1) % 3]));
  return edges.size();
}

// Vertices after splitting into n x n: originals + (n-1) per edge + (n-1)(n-2)/2 per triangle.
std::size_t refined_vertex_count(std::size_t vertices, std::size_t edges, std::size_t triangles, int n) {
  std::size_t m = static_cast<std::size_t>(n);
  return vertices + edges * (m - 1) + triangles * ((m - 1) * (m > 1 ? m - 2 : 0) / 2);
}

int split_count(float longest, float spacing) {
  if (!(spacing > 0) || !(longest > spacing)) return 1;
  double n = std::ceil(static_cast<double>(longest) / spacing);
  return static_cast<int>(std::min(n, 4096.0));
}

inline constexpr std::size_t kEdgesNotCounted = ~std::size_t{0};

struct PrimitiveStats {
  float longest;
  std::size_t vertices, edges, triangles;
  std::size_t sides;  // 2 for double-sided materials (a back sample per vertex)
};

std::size_t total_vertices(const std::vector<PrimitiveStats>& stats, float spacing) {
  std::size_t total = 0;
  for (const auto& s : stats) {
    const int n = split_count(s.longest, spacing);
    PBGI_ASSERT(n == 1 || s.edges != kEdgesNotCounted);  // (at n = 1 the count multiplies them by 0)
    total += s.sides * refined_vertex_count(s.vertices, s.edges, s.triangles, n);
  }
  return total;
}

// Reflectance, emission, shadow and group of a surface sample of `source` whose colours are read
// at `uvs` with vertex colour `colour`.
void set_surface(Sample& s, const scenes::Scene& scene, const scenes::Primitive& source, const vec2* uvs,
                 std::size_t uv_count, const vec4& colour) {
  const scenes::Material& material = scene.materials[source.material];
  const vec2 mr = scenes::metallic_roughness_at(scene, material, uvs, uv_count);
  s.reflectance = material.reflection_colour ? *material.reflection_colour
                                             : scenes::lobe_model(scenes::base_colour_at(scene, material, uvs, uv_count, colour),
                                                                  mr.x, mr.y, material.phong)
                                                   .diffuse;
  s.emission = scenes::emission_at(scene, material, uvs, uv_count) * kPi;
  s.shadow = material.shadow_intensity.value_or(1.0f);
  s.group = source.group;
  s.moves = source.animated;
}

// A cage primitive's face samples (scenes/cage_gi.h), with its material's factors.
std::vector<Sample> cage_samples(const scenes::Scene& scene, const scenes::Primitive& source) {
  std::vector<Sample> out;
  for (const scenes::CageGi::Sample& c : source.cage_gi->samples) {
    Sample s;
    s.position = c.position;
    s.normal = c.normal;
    s.tangent = vec3(c.tangent);
    s.bitangent = glm::cross(s.normal, s.tangent) * c.tangent.w;
    s.area = c.area;
    set_surface(s, scene, source, nullptr, 0, vec4(1.0f));
    out.push_back(s);
  }
  return out;
}

Sample turned_around(Sample s) {
  s.normal = -s.normal;
  s.bitangent = -s.bitangent;
  return s;
}

}  // namespace

scenes::Primitive refine_primitive(const scenes::Primitive& in, int n) {
  scenes::Primitive out;
  out.name = in.name;
  out.material = in.material;
  if (n <= 1) {
    out = in;
    return out;
  }
  auto add_vertex = [&](vec3 p, vec3 normal, vec4 tangent) {
    float len = std::sqrt(glm::dot(normal, normal));
    normal = len > 0 ? normal / len : vec3(0, 0, 1);
    out.positions.push_back(p);
    out.normals.push_back(normal);
    out.tangents.push_back(vec4(scenes::orthonormal_tangent(normal, vec3(tangent)), tangent.w < 0 ? -1.0f : 1.0f));
    return static_cast<std::uint32_t>(out.positions.size() - 1);
  };
  // Texture coordinates and colours follow the same interpolation as the positions.
  out.uvs.resize(in.uvs.size());
  auto add_extras = [&](const auto& interpolate) {
    for (std::size_t set = 0; set < in.uvs.size(); ++set) out.uvs[set].push_back(interpolate(in.uvs[set]));
    if (!in.colours.empty()) out.colours.push_back(interpolate(in.colours));
  };
  // Original vertices keep their attributes; they are added when first used.
  std::unordered_map<std::uint32_t, std::uint32_t> corner;
  // Edge points by (edge, step from the edge's lower vertex index).
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edge_points;
  const float inv_n = 1.0f / static_cast<float>(n);

  auto corner_vertex = [&](std::uint32_t v) {
    auto it = corner.find(v);
    if (it != corner.end()) return it->second;
    std::uint32_t id = add_vertex(in.positions[v], in.normals[v], in.tangents[v]);
    add_extras([&](const auto& a) { return a[v]; });
    corner.emplace(v, id);
    return id;
  };
  // Point `step` (0..n) along the edge from `from` to `to`, computed from the lower index so
  // both triangles sharing the edge produce the same bits and the same vertex.
  auto edge_vertex = [&](std::uint32_t from, std::uint32_t to, int step) {
    if (step == 0) return corner_vertex(from);
    if (step == n) return corner_vertex(to);
    std::uint32_t lo = std::min(from, to), hi = std::max(from, to);
    int k = from == lo ? step : n - step;
    auto& points = edge_points[edge_key(lo, hi)];
    if (points.empty()) {
      points.resize(n + 1);
      for (int s = 1; s < n; ++s) {
        float t = static_cast<float>(s) * inv_n;
        points[s] = add_vertex(in.positions[lo] + (in.positions[hi] - in.positions[lo]) * t,
                               in.normals[lo] + (in.normals[hi] - in.normals[lo]) * t,
                               in.tangents[lo] + (in.tangents[hi] - in.tangents[lo]) * t);
        add_extras([&](const auto& a) { return a[lo] + (a[hi] - a[lo]) * t; });
      }
    }
    return points[k];
  };

  std::vector<std::uint32_t> grid;  // grid[(a, b)] for a + b <= n, row-major by b
  for (std::size_t t = 0; t + 2 < in.indices.size(); t += 3) {
    std::uint32_t i0 = in.indices[t], i1 = in.indices[t + 1], i2 = in.indices[t + 2];
    // Build the triangle's grid of vertices: (a, b) has barycentrics ((n-a-b), a, b) / n.
    grid.assign(static_cast<std::size_t>(n + 1) * (n + 1), 0);
    auto at = [&](int a, int b) -> std::uint32_t& { return grid[static_cast<std::size_t>(b) * (n + 1) + a]; };
    for (int b = 0; b <= n; ++b)
      for (int a = 0; a + b <= n; ++a) {
        if (b == 0) at(a, b) = edge_vertex(i0, i1, a);
        else if (a == 0) at(a, b) = edge_vertex(i0, i2, b);
        else if (a + b == n) at(a, b) = edge_vertex(i1, i2, b);
        else {
          float w1 = a * inv_n, w2 = b * inv_n, w0 = 1.0f - w1 - w2;
          at(a, b) = add_vertex(in.positions[i0] * w0 + in.positions[i1] * w1 + in.positions[i2] * w2,
                                in.normals[i0] * w0 + in.normals[i1] * w1 + in.normals[i2] * w2,
                                in.tangents[i0] * w0 + in.tangents[i1] * w1 + in.tangents[i2] * w2);
          add_extras([&](const auto& x) { return x[i0] * w0 + x[i1] * w1 + x[i2] * w2; });
        }
      }
    // Emit the n^2 small triangles with the original winding.
    for (int b = 0; b < n; ++b)
      for (int a = 0; a + b < n; ++a) {
        out.indices.insert(out.indices.end(), {at(a, b), at(a + 1, b), at(a, b + 1)});
        if (a + b + 1 < n) out.indices.insert(out.indices.end(), {at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)});
      }
  }
  return out;
}

namespace {

// One primitive's front samples, areas included, from its refined mesh.
std::vector<Sample> vertex_samples(const scenes::Scene& scene, const scenes::Primitive& source,
                                   const scenes::Primitive& refined) {
  std::vector<Sample> samples(refined.positions.size());
  for (std::size_t v = 0; v < refined.positions.size(); ++v) {
    Sample& s = samples[v];
    s.position = refined.positions[v];
    s.normal = refined.normals[v];
    s.tangent = vec3(refined.tangents[v]);
    s.bitangent = glm::cross(s.normal, s.tangent) * refined.tangents[v].w;
    // Colours at the vertex: factor x texture (bilinear at the vertex's uv) x vertex colour.
    vec2 uvs[4];
    std::size_t uv_count = std::min<std::size_t>(refined.uvs.size(), 4);
    for (std::size_t set = 0; set < uv_count; ++set) uvs[set] = refined.uvs[set][v];
    vec4 colour = refined.colours.empty() ? vec4(1.0f) : refined.colours[v];
    set_surface(s, scene, source, uvs, uv_count, colour);
  }
  for (std::size_t t = 0; t + 2 < refined.indices.size(); t += 3) {
    vec3 a = refined.positions[refined.indices[t]], b = refined.positions[refined.indices[t + 1]],
         c = refined.positions[refined.indices[t + 2]];
    vec3 n = glm::cross(b - a, c - a);
    float third_area = std::sqrt(glm::dot(n, n)) * (0.5f / 3.0f);
    for (int k = 0; k < 3; ++k) samples[refined.indices[t + k]].area += third_area;
  }
  return samples;
}

}  // namespace

SampledScene place_samples(const scenes::Scene& scene, std::size_t target_samples,
                           const std::vector<scenes::Light>& lights, PlacementCache* cache) {
  SampledScene out;
  // Last frame's entries of the primitives that did not change.
  std::vector<const PlacementCache::Entry*> previous(scene.primitives.size(), nullptr);
  if (cache) {
    cache->begin(scene);
    for (std::size_t p = 0; p < scene.primitives.size(); ++p) previous[p] = cache->unchanged(p, scene.primitives[p]);
  }
  // Choose the spacing: bisect on h for the largest sample count not above the target.
  std::vector<PrimitiveStats> stats;
  // A cage primitive is never refined and its vertices are not solved: it counts nothing.
  for (std::size_t p = 0; p < scene.primitives.size(); ++p) {
    const scenes::Primitive& prim = scene.primitives[p];
    if (prim.cage_gi) {
      stats.push_back(PrimitiveStats{0.0f, 0, 0, 0, 1u});
      continue;
    }
    const float longest = previous[p] ? previous[p]->longest : longest_edge(prim);
    stats.push_back({longest, prim.positions.size(), previous[p] ? previous[p]->edges : kEdgesNotCounted,
                     prim.indices.size() / 3, scene.materials[prim.material].double_sided ? 2u : 1u});
  }
  float hi = 0;
  for (const auto& s : stats) hi = std::max(hi, s.longest);
  float spacing = hi;  // n = 1 everywhere
  // (At n = 1 every primitive keeps its vertices: the edges are counted only when the scene has
  // fewer vertices than the target, the only case in which it is refined; a scene of a million
  // triangles spent a third of its placement in the count.)
  if (hi > 0 && total_vertices(stats, hi) < target_samples) {
    for (std::size_t p = 0; p < scene.primitives.size(); ++p)
      if (stats[p].edges == kEdgesNotCounted) stats[p].edges = unique_edge_count(scene.primitives[p]);
    float lo = hi / 4096.0f;
    for (int iteration = 0; iteration < 40; ++iteration) {
      float mid = 0.5f * (lo + hi);
      if (total_vertices(stats, mid) > target_samples) lo = mid;
      else hi = mid;
    }
    spacing = hi;
  }
  out.spacing = spacing;
  // The refined scene against the memory budget before it is made: the scene, and the samples
  // refinement adds (up to the target; beyond it, the scene's own vertices are the samples).
  std::uint64_t vertices = 0, triangles = 0;
  for (const scenes::Primitive& prim : scene.primitives) {
    vertices += prim.positions.size();
    triangles += prim.indices.size() / 3;
  }
  const std::size_t refined_vertices = total_vertices(stats, spacing);
  memory::require(memory::scene_bytes(vertices, triangles) +
                      memory::sample_bytes(std::min<std::uint64_t>(refined_vertices, target_samples)),
                  scene.source + ": " + std::to_string(target_samples) + " samples on " + std::to_string(triangles) +
                      " triangles");

  // Refine each primitive and make one sample per refined vertex (or copy last frame's); the
  // samples' array sized once (fronts, backs and the lights' few), not grown by copies.
  out.samples.reserve(refined_vertices + 64 * lights.size());
  for (std::size_t p = 0; p < scene.primitives.size(); ++p) {
    const scenes::Primitive& source = scene.primitives[p];
    const int splits = split_count(stats[p].longest, spacing);
    out.first_sample.push_back(static_cast<std::uint32_t>(out.samples.size()));
    if (previous[p] && previous[p]->splits == splits) {
      out.samples.insert(out.samples.end(), previous[p]->samples.begin(), previous[p]->samples.end());
      out.primitives.push_back(previous[p]->refined);
      cache->count_reused();
      continue;
    }
    scenes::Primitive refined = refine_primitive(source, splits);
    std::vector<Sample> samples = vertex_samples(scene, source, refined);
    out.samples.insert(out.samples.end(), samples.begin(), samples.end());
    if (cache)
      cache->keep(p, {source, stats[p].longest, stats[p].edges, splits, refined, std::move(samples)});
    out.primitives.push_back(std::move(refined));
  }

  // Back samples of double-sided primitives: the front samples turned around.
  for (std::size_t p = 0; p < scene.primitives.size(); ++p) {
    if (!scene.materials[scene.primitives[p].material].double_sided) {
      out.back_first_sample.push_back(kNoBackSamples);
      continue;
    }
    const std::uint32_t first = out.first_sample[p];
    const std::size_t count = out.primitives[p].positions.size();
    out.back_first_sample.push_back(static_cast<std::uint32_t>(out.samples.size()));
    for (std::size_t v = 0; v < count; ++v) out.samples.push_back(turned_around(out.samples[first + v]));
  }

  // Punctual lights become emissive samples after the surfaces' samples.
  out.light_sample_begin = out.samples.size();
  const scenes::Bounds bounds = scene.light_bounds();
  // (A light's samples are sized, and a directional one's placed, by the scene's bounds, which
  // any animated primitive may change, unless the scene gives bounds that stay:
  // Scene::reference_bounds)
  const bool bounds_move = !scene.reference_bounds &&
                           std::any_of(scene.primitives.begin(), scene.primitives.end(),
                                       [](const scenes::Primitive& p) { return p.animated; });
  for (const auto& light : lights) {
    std::vector<Sample> emitters = light_samples(light, bounds);
    for (Sample& s : emitters) s.group = light.group, s.moves = light.animated || bounds_move;
    out.samples.insert(out.samples.end(), emitters.begin(), emitters.end());
  }

  // Too many vertices for the target, or cages: solve on every k-th surface sample (standing for k
  // samples' area), every emitting one, and the lights.
  // Cage primitives' vertices never take part; their face samples follow.
  std::vector<bool> on_cage(out.light_sample_begin, false);
  std::size_t cage_vertices = 0;
  for (std::size_t p = 0; p < scene.primitives.size(); ++p) {
    if (!scene.primitives[p].cage_gi) continue;
    const std::size_t count = out.primitives[p].positions.size();
    for (std::uint32_t first : {out.first_sample[p], out.back_first_sample[p]})
      if (first != kNoBackSamples) {
        std::fill(on_cage.begin() + first, on_cage.begin() + first + count, true);
        cage_vertices += count;
      }
  }
  const std::size_t surface = out.light_sample_begin - cage_vertices;
  const bool too_many = target_samples > 0 && surface > target_samples + target_samples / 4;
  if (too_many || cage_vertices > 0) {
    const std::size_t k = too_many ? (surface + target_samples - 1) / target_samples : 1;
    out.subset_stride = k;
    for (std::size_t i = 0; i < out.samples.size(); ++i) {
      const Sample& s = out.samples[i];
      const bool emits = s.emission.x > 0 || s.emission.y > 0 || s.emission.z > 0;
      if (i < out.light_sample_begin && on_cage[i]) {
        continue;
      } else if (i >= out.light_sample_begin || emits) {
        out.solve_samples.push_back(s);
      } else if (i % k == 0) {
        out.solve_samples.push_back(s);
        out.solve_samples.back().area *= static_cast<float>(k);
      }
    }
    for (std::size_t p = 0; p < scene.primitives.size(); ++p) {
      if (!scene.primitives[p].cage_gi) continue;
      const std::vector<Sample> faces = cage_samples(scene, scene.primitives[p]);
      CageCarry carry;
      carry.primitive = p;
      carry.first_solve = static_cast<std::uint32_t>(out.solve_samples.size());
      out.solve_samples.insert(out.solve_samples.end(), faces.begin(), faces.end());
      if (out.back_first_sample[p] != kNoBackSamples) {
        carry.back_first_solve = static_cast<std::uint32_t>(out.solve_samples.size());
        for (const Sample& s : faces) out.solve_samples.push_back(turned_around(s));
      }
      out.cages.push_back(carry);
    }
  }
  return out;
}

GroupDependencies group_dependencies(const scenes::Scene& scene) {
  GroupDependencies d;
  d.groups = std::max<std::size_t>(1, scene.group_names.size());
  d.weight = scene.group_weights;
  PBGI_ASSERT(d.weight.empty() || d.weight.size() == d.groups * d.groups);
  return d;
}

}  // namespace pbgi::gi
