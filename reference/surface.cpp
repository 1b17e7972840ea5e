#include "reference/surface.h"

#include <cmath>

#include "scenes/material_model.h"
#include "scenes/material_textures.h"

namespace pbgi::reference {
namespace {

constexpr std::size_t kMaxUvSets = 4;

template <class T>
T interpolate(const std::vector<T>& a, const std::uint32_t* v, const float b[3], const T& absent) {
  if (a.empty()) return absent;
  return a[v[0]] * b[0] + a[v[1]] * b[1] + a[v[2]] * b[2];
}

const std::uint32_t* triangle_vertices(const scenes::Primitive& prim, std::uint32_t triangle) {
  return &prim.indices[3 * static_cast<std::size_t>(triangle)];
}

// Every uv set the scene's shader reads, at b (zero for the sets this primitive lacks).
void uvs_at(const RayScene& scene, const scenes::Primitive& prim, const std::uint32_t* v, const float b[3],
            vec2 (&uvs)[kMaxUvSets]) {
  static const std::vector<vec2> kNone;
  for (std::size_t set = 0; set < scene.uv_sets(); ++set)
    uvs[set] = interpolate(set < prim.uvs.size() ? prim.uvs[set] : kNone, v, b, vec2(0.0f));
}

vec3 unit(const vec3& v) {
  const float len2 = glm::dot(v, v);
  return len2 > 0 ? v / std::sqrt(len2) : v;
}

}  // namespace

SurfacePoint surface_at(const RayScene& scene, const Hit& hit, const vec3& ray_direction) {
  const scenes::Primitive& prim = scene.scene().primitives[hit.primitive];
  const std::uint32_t* v = triangle_vertices(prim, hit.triangle);
  SurfacePoint s;
  s.material = &scene.scene().materials[prim.material];
  s.position = prim.positions[v[0]] * hit.b[0] + prim.positions[v[1]] * hit.b[1] + prim.positions[v[2]] * hit.b[2];
  const vec3 ng = unit(geometric_normal(prim, hit.triangle));
  s.front = glm::dot(ray_direction, ng) < 0.0f;
  s.geometric = s.front ? ng : -ng;
  vec3 ns = prim.normals.empty() ? ng : unit(interpolate(prim.normals, v, hit.b, ng));
  if (!s.front) ns = -ns;
  s.shading = glm::dot(ns, s.geometric) > 0.0f ? ns : s.geometric;
  return s;
}

SurfaceColours colours_at(const RayScene& scene, std::uint32_t primitive, std::uint32_t triangle, const float b[3]) {
  const scenes::Scene& sc = scene.scene();
  const scenes::Primitive& prim = sc.primitives[primitive];
  const scenes::Material& m = sc.materials[prim.material];
  const std::uint32_t* v = triangle_vertices(prim, triangle);
  vec2 uvs[kMaxUvSets];
  uvs_at(scene, prim, v, b, uvs);
  const vec4 colour = interpolate(prim.colours, v, b, vec4(1.0f));
  const vec2 mr = scenes::metallic_roughness_at(sc, m, uvs, scene.uv_sets());
  SurfaceColours out;
  out.albedo = scenes::lobe_model(scenes::base_colour_at(sc, m, uvs, scene.uv_sets(), colour), mr.x, mr.y).diffuse;
  out.emission = scenes::emission_at(sc, m, uvs, scene.uv_sets());
  return out;
}

vec3 emission_at(const RayScene& scene, std::uint32_t primitive, std::uint32_t triangle, const float b[3]) {
  const scenes::Scene& sc = scene.scene();
  const scenes::Primitive& prim = sc.primitives[primitive];
  const scenes::Material& m = sc.materials[prim.material];
  if (m.emission == vec3(0.0f)) return vec3(0.0f);
  vec2 uvs[kMaxUvSets];
  uvs_at(scene, prim, triangle_vertices(prim, triangle), b, uvs);
  return scenes::emission_at(sc, m, uvs, scene.uv_sets());
}

bool alpha_passes(const RayScene& scene, std::uint32_t primitive, std::uint32_t triangle, const float b[3]) {
  const scenes::Scene& sc = scene.scene();
  const scenes::Primitive& prim = sc.primitives[primitive];
  const scenes::Material& m = sc.materials[prim.material];
  if (m.alpha_mode == scenes::Material::AlphaMode::Opaque) return true;
  const float cutoff = m.alpha_mode == scenes::Material::AlphaMode::Blend ? 0.5f : m.alpha_cutoff;
  const std::uint32_t* v = triangle_vertices(prim, triangle);
  vec2 uvs[kMaxUvSets];
  uvs_at(scene, prim, v, b, uvs);
  const float vertex_alpha = interpolate(prim.colours, v, b, vec4(1.0f)).w;
  return m.base_alpha * scenes::sample_ref(sc, m.base_colour_texture, uvs, scene.uv_sets()).w * vertex_alpha >= cutoff;
}

}  // namespace pbgi::reference
