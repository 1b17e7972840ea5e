// Posing a GltfAsset: animation -> node world matrices -> morph targets -> skinning or the node
// transform -> one world-space Scene (glTF 2.0 spec 3.7.2.2, 3.7.3, 3.11).
#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"
#include "core/memory_budget.h"
#include "scenes/gltf_asset.h"
#include "scenes/tangent_frame.h"

namespace pbgi::scenes {
namespace {

// Index of the entry a selector names: "" -> fallback, digits -> that index, else the name.
int select(const std::string& selector, const std::vector<std::string>& names, int fallback, const std::string& what,
           const std::string& file) {
  if (selector.empty()) return fallback;
  bool digits = std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); });
  if (digits && selector.size() < 9) {
    int index = std::stoi(selector);
    if (index < static_cast<int>(names.size())) return index;
    throw InputError(file + ": " + what + " " + selector + " does not exist (the file has " + std::to_string(names.size()) + ")");
  }
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == selector) return static_cast<int>(i);
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + (n.empty() ? std::string("(unnamed)") : n);
  throw InputError(file + ": no " + what + " named '" + selector + "' (the file has: " + (known.empty() ? "none" : known) + ")");
}

// -1: no animation (none in the file, or "none" asked for).
int selected_animation(const GltfAsset& a, const SceneSelection& selection) {
  if (selection.animation == "none" || (a.animations.empty() && selection.animation.empty())) return -1;
  std::vector<std::string> names;
  for (const auto& anim : a.animations) names.push_back(anim.name);
  return select(selection.animation, names, 0, "animation", a.source);
}

vec3 normalized_or(const vec3& v, const vec3& fallback) {
  float len = std::sqrt(glm::dot(v, v));
  return len > 0 ? v / len : fallback;
}

void transform_to_world(Primitive& p, const mat4& world) {
  mat3 linear(world);
  mat3 normal_matrix = glm::transpose(glm::inverse(linear));
  for (auto& v : p.positions) v = vec3(world * vec4(v, 1.0f));
  for (std::size_t i = 0; i < p.normals.size(); ++i) {
    p.normals[i] = normalized_or(normal_matrix * p.normals[i], vec3(0, 0, 1));
    p.tangents[i] = vec4(orthonormal_tangent(p.normals[i], linear * vec3(p.tangents[i])), p.tangents[i].w < 0 ? -1.0f : 1.0f);
  }
  // A mirroring transform turns counter-clockwise triangles clockwise (glTF spec 3.5.3).
  if (glm::determinant(linear) < 0)
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) std::swap(p.indices[t + 1], p.indices[t + 2]);
}

// Flat normals of the (posed) triangles, for primitives that came without NORMAL.
void recompute_flat_normals(Primitive& p) {
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    const std::uint32_t* v = &p.indices[t];
    vec3 n = normalized_or(glm::cross(p.positions[v[1]] - p.positions[v[0]], p.positions[v[2]] - p.positions[v[0]]), vec3(0, 0, 1));
    for (int k = 0; k < 3; ++k) {
      p.normals[v[k]] = n;
      p.tangents[v[k]] = vec4(orthonormal_tangent(n, vec3(p.tangents[v[k]])), p.tangents[v[k]].w < 0 ? -1.0f : 1.0f);
    }
  }
}

class Instancer {
 public:
  Instancer(const GltfAsset& asset, const SceneSelection& selection, std::optional<Bounds> bounds_at_zero)
      : a_(asset), selection_(selection), bounds_at_zero_(bounds_at_zero) {}

  Scene run() {
    Scene scene;
    scene.source = a_.source;
    scene.materials = a_.materials;
    scene.textures = a_.textures;
    // Pose the nodes.
    poses_ = a_.rest_poses;
    int animation = selected_animation(a_, selection_);
    if (animation >= 0) apply_animation(a_.animations[animation], selection_.time, poses_);
    world_ = node_world_matrices(poses_, a_.parents, a_.source);
    mark_animated_nodes(animation);

    // The chosen scene's nodes, depth first in file order.
    std::vector<int> roots;
    if (!a_.scenes.empty()) {
      std::vector<std::string> names;
      for (const auto& s : a_.scenes) names.push_back(s.name);
      const int chosen = select(selection_.scene, names, a_.default_scene, "scene", a_.source);
      roots = a_.scenes[chosen].nodes;
      scene.group_weights = dependency_weights(a_.groups.scene_weights[chosen], a_.groups.names.size(), selection_.time);
    } else {
      if (!selection_.scene.empty()) throw InputError(a_.source + ": the file has no scenes to choose from");
      for (std::size_t i = 0; i < a_.nodes.size(); ++i)
        if (a_.parents[i] < 0) roots.push_back(static_cast<int>(i));
    }
    scene.group_names = a_.groups.names;
    check_memory(roots);
    for (int root : roots) visit(root, scene);

    std::vector<std::string> camera_names;
    for (const auto& c : cameras_) camera_names.push_back(c.name);
    if (!cameras_.empty()) scene.camera = cameras_[select(selection_.camera, camera_names, 0, "camera", a_.source)];
    else if (!selection_.camera.empty()) throw InputError(a_.source + ": the scene has no camera to choose from");
    // The lights sized by the scene's extent measure it at time 0 while the animation moves
    // anything (Scene::reference_bounds)
    const bool moves = std::any_of(scene.primitives.begin(), scene.primitives.end(), [](const Primitive& p) { return p.animated; }) ||
                       std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.animated; });
    if (moves) {
      SceneSelection at_zero = selection_;
      at_zero.time = 0.0f;
      scene.reference_bounds = selection_.time == 0.0f ? scene.bounds()
                               : bounds_at_zero_       ? *bounds_at_zero_
                                                       : Instancer(a_, at_zero, std::nullopt).run().bounds();
    }
    return scene;
  }

 private:
  // animated_[i]: a channel of the chosen animation targets node i or one of its ancestors, so
  // its world transform (or its morph weights) may change with time
  void mark_animated_nodes(int animation) {
    const std::size_t n = a_.nodes.size();
    std::vector<char> targeted(n, 0);
    if (animation >= 0)
      for (const AnimationChannel& c : a_.animations[animation].channels)
        if (c.node >= 0 && static_cast<std::size_t>(c.node) < n) targeted[c.node] = 1;
    animated_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      // (node_world_matrices has checked that the parents form a forest)
      for (int k = static_cast<int>(i); k >= 0 && !animated_[i]; k = a_.parents[k]) animated_[i] = targeted[k];
    }
  }
  bool animated(const NodeAsset& node, int index) const {
    if (animated_[index]) return true;
    if (node.skin < 0) return false;
    const std::vector<int>& joints = a_.skins[node.skin].joints;
    return std::any_of(joints.begin(), joints.end(), [&](int j) { return animated_[j] != 0; });
  }

  // The posed scene's size against the memory budget, before it is posed: the meshes times the
  // nodes that draw them, artist proxies included.
  void check_memory(const std::vector<int>& roots) const {
    std::uint64_t vertices = 0, triangles = 0, instances = 0;
    auto add = [&](int mesh) {
      for (const PrimitiveAsset& prim : a_.meshes[mesh]) {
        vertices += prim.mesh.positions.size();
        triangles += prim.mesh.indices.size() / 3;
      }
    };
    std::vector<int> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
      const NodeAsset& node = a_.nodes[stack.back()];
      stack.pop_back();
      if (drawn(node)) {
        add(node.mesh);
        for (const PrimitiveAsset& prim : a_.meshes[node.mesh])
          if (prim.proxy_mesh >= 0) add(prim.proxy_mesh);
        ++instances;
      }
      stack.insert(stack.end(), node.children.begin(), node.children.end());
    }
    memory::require(memory::scene_bytes(vertices, triangles),
                    a_.source + ": " + std::to_string(triangles) + " triangles in " + std::to_string(instances) + " mesh instances");
  }
  bool drawn(const NodeAsset& node) const {
    return node.mesh >= 0 && !(static_cast<std::size_t>(node.mesh) < a_.proxy_only.size() && a_.proxy_only[node.mesh]);
  }

  void visit(int index, Scene& scene) {
    const NodeAsset& node = a_.nodes[index];
    const mat4& world = world_[index];
    if (drawn(node))
      for (const PrimitiveAsset& prim : a_.meshes[node.mesh]) {
        scene.primitives.push_back(pose(prim, node, index));
        scene.primitives.back().group = a_.groups.node_group[index];
        scene.primitives.back().animated = animated(node, index);
      }
    if (node.camera >= 0) {
      Camera camera = a_.cameras[node.camera];
      if (camera.name.empty()) camera.name = node.name;
      // Keep the rigid part of the node transform: the axes normalised, the translation.
      mat4 m = world;
      for (int axis = 0; axis < 3; ++axis) {
        vec3 v(m[axis]);
        float len = std::sqrt(glm::dot(v, v));
        if (!(len > 0)) throw InputError(a_.source + ": nodes[" + std::to_string(index) + "]: the camera's node transform is degenerate");
        m[axis] = vec4(v / len, 0.0f);
      }
      camera.camera_to_world = m;
      cameras_.push_back(camera);
    }
    if (node.light >= 0) {
      Light light = a_.lights[node.light];
      light.position = vec3(world[3]);
      light.direction = normalized_or(-vec3(world[2]), vec3(0, 0, -1));
      light.group = a_.groups.node_group[index];
      light.animated = animated_[index] != 0;
      scene.lights.push_back(light);
    }
    for (int child : node.children) visit(child, scene);
  }

  Primitive pose(const PrimitiveAsset& prim, const NodeAsset& node, int node_index) const {
    Primitive p = prim.mesh;
    const std::string where = a_.source + ": " + p.name;
    if (!prim.targets.empty()) apply_morph_targets(prim.targets, poses_[node_index].weights, p.positions, p.normals, p.tangents, where);
    if (node.skin >= 0 && !prim.skin.empty()) {
      // Skinned vertices land in world space; the mesh node's own transform is ignored (spec 3.7.3).
      skin_vertices(joint_matrices(a_.skins[node.skin], world_), prim.skin, p.positions, p.normals, p.tangents, where);
    } else {
      transform_to_world(p, world_[node_index]);
    }
    if (prim.flat_normals) recompute_flat_normals(p);
    if (prim.proxy_mesh >= 0) p.artist_proxy = std::make_shared<const Primitive>(posed_proxy(prim.proxy_mesh, node, node_index));
    return p;
  }

  // An artist proxy: its mesh's primitives posed by the render primitive's node, in one primitive.
  Primitive posed_proxy(int mesh, const NodeAsset& node, int node_index) const {
    Primitive out;
    out.name = "meshes[" + std::to_string(mesh) + "]";
    for (const PrimitiveAsset& part : a_.meshes[mesh]) {
      const Primitive posed = pose(part, node, node_index);
      const std::uint32_t offset = static_cast<std::uint32_t>(out.positions.size());
      out.positions.insert(out.positions.end(), posed.positions.begin(), posed.positions.end());
      out.normals.insert(out.normals.end(), posed.normals.begin(), posed.normals.end());
      out.tangents.insert(out.tangents.end(), posed.tangents.begin(), posed.tangents.end());
      for (std::uint32_t i : posed.indices) out.indices.push_back(offset + i);
    }
    return out;
  }

  const GltfAsset& a_;
  const SceneSelection& selection_;
  const std::optional<Bounds> bounds_at_zero_;
  std::vector<NodePose> poses_;
  std::vector<mat4> world_;
  std::vector<char> animated_;
  std::vector<Camera> cameras_;
};

}  // namespace

Scene instantiate(const GltfAsset& asset, const SceneSelection& selection, const std::optional<Bounds>& bounds_at_zero) {
  return Instancer(asset, selection, bounds_at_zero).run();
}

std::pair<float, float> animation_range(const GltfAsset& asset, const SceneSelection& selection) {
  int animation = selected_animation(asset, selection);
  if (animation < 0) return {0.0f, 0.0f};
  return {asset.animations[animation].start, asset.animations[animation].end};
}

}  // namespace pbgi::scenes
