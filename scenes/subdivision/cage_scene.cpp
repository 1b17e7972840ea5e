#include "scenes/subdivision/cage_scene.h"

#include <algorithm>
#include <cmath>

#include "core/detmath.h"
#include "core/memory_budget.h"
#include "scenes/subdivision/cage_gi_builder.h"
#include "scenes/subdivision/obj_cage.h"

namespace pbgi::scenes::subdivision {

Material cage_material(bool single_sided) {
  Material m = plain_material("subdivision cage", vec3(0.8f), 0.0f, 0.5f);
  m.double_sided = !single_sided;
  return m;
}

Bounds cage_bounds(const Cage& cage) {
  Bounds bounds;
  for (const dvec3& p : cage.positions) bounds.extend(vec3(p));
  return bounds;
}

Camera cage_framing_camera(const Bounds& bounds, float aspect) {
  Camera camera;
  camera.name = "default cage camera";
  const vec3 centre = bounds.empty ? vec3(0) : (bounds.lo + bounds.hi) * 0.5f;
  const float radius = bounds.empty ? 1.0f : std::max(glm::length(bounds.hi - bounds.lo) * 0.5f, 1e-6f);
  // The narrower of the two fields of view decides; sin(fov / 2) from tan(fov / 2).
  const double tan_half = std::min(detmath::tan(0.5 * camera.yfov), detmath::tan(0.5 * camera.yfov) * aspect);
  const double sin_half = tan_half / std::sqrt(1.0 + tan_half * tan_half);
  const float distance = static_cast<float>(1.02 * radius / sin_half);
  const vec3 back = glm::normalize(vec3(0.45f, 1.0f, 0.55f));  // the camera's local +z
  const vec3 right = glm::normalize(glm::cross(vec3(0, 0, 1), back));
  const vec3 up = glm::cross(back, right);
  camera.znear = std::max(distance * 1e-3f, 1e-6f);
  camera.camera_to_world = mat4(vec4(right, 0), vec4(up, 0), vec4(back, 0), vec4(centre + distance * back, 1));
  return camera;
}

Primitive to_primitive(const TessellatedMesh& mesh, std::string name, std::uint32_t material) {
  Primitive primitive;
  primitive.name = std::move(name);
  primitive.positions.reserve(mesh.positions.size());
  for (const dvec3& p : mesh.positions) primitive.positions.push_back(vec3(p));
  primitive.normals = mesh.normals;
  primitive.tangents = mesh.tangents;
  primitive.indices = mesh.indices;
  primitive.material = material;
  return primitive;
}

Primitive cage_area_light(const Bounds& bounds, std::vector<Material>& materials) {
  const vec3 centre = bounds.empty ? vec3(0) : (bounds.lo + bounds.hi) * 0.5f;
  const float r = bounds.empty ? 1.0f : std::max(glm::length(bounds.hi - bounds.lo) * 0.5f, 1e-6f);
  const vec3 at = centre + r * vec3(-1.0f, 0.6f, 1.2f);
  const vec3 facing = glm::normalize(centre - at);
  const vec3 u = glm::normalize(glm::cross(vec3(0, 0, 1), facing));
  const vec3 v = glm::cross(facing, u);  // u x v = facing: counter-clockwise seen from the front
  Primitive light;
  light.name = "cage area light";
  for (const vec2& corner : {vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)}) {
    light.positions.push_back(at + 0.5f * r * (corner.x * u + corner.y * v));
    light.normals.push_back(facing);
    light.tangents.push_back(vec4(u, 1.0f));
  }
  light.indices = {0, 1, 2, 0, 2, 3};
  light.material = static_cast<std::uint32_t>(materials.size());
  materials.push_back(plain_material("cage area light", vec3(0.0f), 0.0f, 1.0f, vec3(6.0f)));
  return light;
}

CageShot cage_shot(const std::string& path, float aspect, int height, const CageSceneOptions& options,
                   const WarningFn& warn, ThreadPool* pool) {
  const SubdivisionSurface surface(read_obj_cage_file(path, warn, options.scheme));
  CageShot shot;
  shot.camera = cage_framing_camera(cage_bounds(surface.cage()), aspect);
  const EdgeRates rates = options.uniform_rate > 0 ? uniform_edge_rates(surface, options.uniform_rate)
                                                   : adaptive_edge_rates(surface, shot.camera, height, options.adaptive);
  const TessellationSize size = tessellation_size(surface, rates);
  memory::require(memory::tessellation_bytes(size.vertices, size.triangles),
                  path + ": the limit surface" +
                      (options.uniform_rate > 0 ? " at --subdiv-rate " + std::to_string(options.uniform_rate) : std::string()) +
                      ", " + std::to_string(size.triangles) + " triangles");
  shot.scene.source = path;
  shot.scene.materials.push_back(cage_material(options.single_sided));
  const TessellatedMesh mesh = tessellate_limit(surface, rates, pool);
  Primitive primitive = to_primitive(mesh, std::string(scheme_name(surface.cage().scheme)) + " limit surface", 0);
  if (options.gi_on_cage) primitive.cage_gi = std::make_shared<const CageGi>(build_cage_gi(surface, mesh));
  shot.scene.primitives.push_back(std::move(primitive));
  shot.scene.primitives.push_back(cage_area_light(cage_bounds(surface.cage()), shot.scene.materials));
  return shot;
}

}  // namespace pbgi::scenes::subdivision
