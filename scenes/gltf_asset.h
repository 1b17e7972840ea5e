// Public API (docs/library.md): loading a glTF file and posing it.
//
// A glTF 2.0 file read once, ready to be posed at any time: the parsed, validated contents in
// plain structures (no tinygltf types), with meshes in their own space. `instantiate` (below)
// evaluates an animation at a time, morphs, skins and flattens the chosen scene into a Scene.
//
// What is read: the scenes and the node hierarchy (TRS or matrix); every mesh primitive in
// triangle, strip or fan mode (points and lines are skipped with a warning); POSITION, NORMAL
// (flat normals when absent, as the spec asks), TANGENT (when absent: MikkTSpace tangents from
// TEXCOORD_0, splitting vertices where mirrored uvs need it; without uvs a frame from the normal),
// JOINTS_n/WEIGHTS_n, morph targets (POSITION, NORMAL, TANGENT); skins; animations (node TRS and
// morph weights, STEP/LINEAR/CUBICSPLINE); materials' base colour, metallic, roughness, emissive
// factor with KHR_materials_emissive_strength, base colour, emissive, metallic-roughness, normal
// and occlusion textures (decoded with
// stb_image, samplers, KHR_texture_transform), TEXCOORD_n and COLOR_0, doubleSided; cameras;
// KHR_lights_punctual; alphaMode and alphaCutoff. An image that fails to decode is a warning: materials using it fall back
// to their factors.
// Every problem throws InputError naming the file and the element ("meshes[3].primitives[0]").
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scenes/animation.h"
#include "scenes/group_extras.h"
#include "scenes/scene.h"
#include "scenes/skinning.h"

namespace pbgi::scenes {

using WarningFn = std::function<void(const std::string&)>;

struct PrimitiveAsset {
  Primitive mesh;  // in the mesh's own space; name is "meshes[i].primitives[j]"
  std::vector<MorphTarget> targets;
  std::vector<SkinWeights> skin;
  bool flat_normals = false;  // NORMAL was absent: normals are recomputed after deformation
  int proxy_mesh = -1;        // extras.pbgi_proxy_mesh: the mesh carrying its GI (scenes/pbgi_extras.h)
};

struct NodeAsset {
  std::string name;
  int mesh = -1, skin = -1, camera = -1, light = -1;
  std::vector<int> children;
};

struct SceneRoots {
  std::string name;
  std::vector<int> nodes;
};

struct GltfAsset {
  std::string source;
  std::vector<Material> materials;  // the file's, then the glTF default material
  std::vector<Texture> textures;    // glTF textures; a texture whose image failed to decode has no image
  std::vector<std::vector<PrimitiveAsset>> meshes;
  std::vector<bool> proxy_only;     // per mesh: named as a proxy by a primitive, so never drawn
  std::vector<NodeAsset> nodes;
  std::vector<NodePose> rest_poses;  // per node
  std::vector<int> parents;          // per node, -1 for roots
  std::vector<Skin> skins;
  std::vector<Animation> animations;
  std::vector<Camera> cameras;       // camera_to_world is identity here; nodes place them
  std::vector<Light> lights;         // position and direction are set by nodes
  std::vector<SceneRoots> scenes;    // empty: every root node
  int default_scene = 0;
  GroupAsset groups;                 // pbgi_group / pbgi_dependencies extras (scenes/group_extras.h)
};

GltfAsset load_gltf_asset_file(const std::string& path, const WarningFn& warn);
// `name` is used in messages in place of a file name; `base_dir` resolves relative URIs.
GltfAsset load_gltf_asset_text(const std::string& text, const std::string& name, const std::string& base_dir,
                               const WarningFn& warn);

// The bytes the asset keeps (its arrays and decoded textures): what the program holds for the
// whole run (core/memory_budget.h's held()).
std::uint64_t asset_bytes(const GltfAsset& asset);

// The chosen scene posed at selection.time with the chosen animation (by default the first, if
// the file has any), flattened to world space; the camera and lights placed by their nodes.
// A scene its animation moves gets Scene::reference_bounds, the bounds of the same selection at
// time 0: `bounds_at_zero` if given (instantiate(asset, the selection at time 0).bounds(), which
// a sequence measures once), else the scene is posed at time 0 a second time to measure them.
// Before posing, the scene's instanced vertices and triangles are checked against the memory
// budget (memory::scene_bytes); over it is memory::OverBudget naming the file and the count.
Scene instantiate(const GltfAsset& asset, const SceneSelection& selection,
                  const std::optional<Bounds>& bounds_at_zero = std::nullopt);

// The time range [start, end] of the animation `selection` picks, or {0, 0} without animations.
std::pair<float, float> animation_range(const GltfAsset& asset, const SceneSelection& selection);

}  // namespace pbgi::scenes
