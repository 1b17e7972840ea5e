#include "scenes/subdivision/cage_scene.h"

#include "scenes/subdivision/obj_cage.h"

namespace pbgi::scenes::subdivision {

Material cage_material() { return plain_material("subdivision cage", vec3(0.8f), 0.0f, 0.5f); }

Bounds cage_bounds(const Cage& cage) {
  Bounds bounds;
  for (const dvec3& p : cage.positions) bounds.extend(vec3(p));
  return bounds;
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

CageShot cage_shot(const std::string& path, float aspect, int height, const CageSceneOptions& options,
                   const WarningFn& warn) {
  const SubdivisionSurface surface(read_obj_cage_file(path, warn, options.scheme));
  CageShot shot;
  shot.camera = framing_camera(cage_bounds(surface.cage()), aspect);
  const EdgeRates rates = options.uniform_rate > 0 ? uniform_edge_rates(surface, options.uniform_rate)
                                                   : adaptive_edge_rates(surface, shot.camera, height, options.adaptive);
  shot.scene.source = path;
  shot.scene.materials.push_back(cage_material());
  shot.scene.primitives.push_back(
      to_primitive(tessellate_limit(surface, rates), std::string(scheme_name(surface.cage().scheme)) + " limit surface", 0));
  return shot;
}

}  // namespace pbgi::scenes::subdivision
