// Skinning and morph targets (scenes/skinning.h) on hand-made joints with known answers, then the
// whole animation chain (scenes/animation.h + scenes/skinning.h) on Khronos sample files read by a
// small test-only tinygltf reader: BoxAnimated (node TRS animation), RiggedSimple and CesiumMan
// (skins), MorphPrimitivesTest (morph targets with static weights).
#include "tests/scenes/scenes_test_util.h"
#include "scenes/skinning.h"

#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenes/animation.h"
#include "scenes/gltf_accessor.h"
#include "scenes/scene.h"

using namespace pbgi;
using namespace pbgi::scenes;

namespace {

const std::string kKhronos = PBGI_ASSETS_DIR "/khronos";

using test::error_of;

mat4 translation(vec3 t) {
  mat4 m(1.0f);
  m[3] = vec4(t, 1.0f);
  return m;
}

SkinWeights one_set(std::vector<std::array<std::uint32_t, 4>> joints, std::vector<vec4> weights) {
  return SkinWeights{std::move(joints), std::move(weights)};
}

float length(vec3 v) { return std::sqrt(glm::dot(v, v)); }

// ---- A test-only glTF reader: nodes, animations, skins and one primitive's vertex data. ----

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

struct Asset {
  std::string file;
  tinygltf::Model model;
  std::vector<NodePose> poses;
  std::vector<int> parents;
  std::vector<Animation> animations;
  std::vector<Skin> skins;
};

Asset read_asset(const std::string& path) {
  Asset a;
  a.file = path;
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(skip_image, nullptr);
  std::string err, warn;
  REQUIRE_MESSAGE(gltf.LoadBinaryFromFile(&a.model, &err, &warn, path), err);
  const auto& m = a.model;
  // Nodes: rest poses and parents.
  a.poses.resize(m.nodes.size());
  a.parents.assign(m.nodes.size(), -1);
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const tinygltf::Node& n = m.nodes[i];
    NodePose& p = a.poses[i];
    if (n.matrix.size() == 16) {
      p.has_matrix = true;
      for (int k = 0; k < 16; ++k) p.matrix[k / 4][k % 4] = static_cast<float>(n.matrix[k]);
    }
    if (n.translation.size() == 3)
      p.translation = vec3(static_cast<float>(n.translation[0]), static_cast<float>(n.translation[1]),
                           static_cast<float>(n.translation[2]));
    if (n.rotation.size() == 4)
      p.rotation = glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                             static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
    if (n.scale.size() == 3)
      p.scale = vec3(static_cast<float>(n.scale[0]), static_cast<float>(n.scale[1]), static_cast<float>(n.scale[2]));
    if (n.mesh >= 0) {
      const tinygltf::Mesh& mesh = m.meshes[n.mesh];
      const std::vector<double>& w = !n.weights.empty() ? n.weights : mesh.weights;
      for (double x : w) p.weights.push_back(static_cast<float>(x));
      if (p.weights.empty() && !mesh.primitives.empty())
        p.weights.assign(mesh.primitives[0].targets.size(), 0.0f);
    }
    for (int c : n.children) a.parents[c] = static_cast<int>(i);
  }
  // Animations.
  for (std::size_t ai = 0; ai < m.animations.size(); ++ai) {
    const tinygltf::Animation& in = m.animations[ai];
    Animation out;
    out.name = in.name;
    for (const tinygltf::AnimationSampler& s : in.samplers) {
      AnimationSampler sampler;
      sampler.times = read_float_accessor(m, s.input, 1, path);
      int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(m.accessors[s.output].type));
      sampler.values = read_float_accessor(m, s.output, components, path);
      sampler.interpolation = s.interpolation == "STEP"          ? Interpolation::Step
                              : s.interpolation == "CUBICSPLINE" ? Interpolation::CubicSpline
                                                                 : Interpolation::Linear;
      std::size_t per_key = sampler.times.size() * (sampler.interpolation == Interpolation::CubicSpline ? 3 : 1);
      sampler.components = components == 1 ? static_cast<int>(sampler.values.size() / per_key) : components;
      out.samplers.push_back(std::move(sampler));
    }
    for (const tinygltf::AnimationChannel& c : in.channels) {
      AnimatedPath path = c.target_path == "translation" ? AnimatedPath::Translation
                          : c.target_path == "rotation"  ? AnimatedPath::Rotation
                          : c.target_path == "scale"     ? AnimatedPath::Scale
                                                         : AnimatedPath::Weights;
      out.channels.push_back({c.target_node, path, c.sampler});
    }
    finalise_animation(out, a.poses, path + ": animations[" + std::to_string(ai) + "]");
    a.animations.push_back(std::move(out));
  }
  // Skins.
  for (std::size_t si = 0; si < m.skins.size(); ++si) {
    const tinygltf::Skin& in = m.skins[si];
    Skin skin;
    skin.joints = in.joints;
    skin.skeleton = in.skeleton;
    if (in.inverseBindMatrices >= 0) {
      std::vector<float> f = read_float_accessor(m, in.inverseBindMatrices, 16, path);
      for (std::size_t j = 0; j < f.size() / 16; ++j) {
        mat4 ibm;
        for (int k = 0; k < 16; ++k) ibm[k / 4][k % 4] = f[16 * j + k];
        skin.inverse_bind.push_back(ibm);
      }
    }
    validate_skin(skin, m.nodes.size(), path + ": skins[" + std::to_string(si) + "]");
    a.skins.push_back(std::move(skin));
  }
  return a;
}

std::vector<std::array<std::uint32_t, 4>> read_joints(const tinygltf::Model& m, int accessor_index) {
  const tinygltf::Accessor& acc = m.accessors[accessor_index];
  const tinygltf::BufferView& view = m.bufferViews[acc.bufferView];
  const unsigned char* base = m.buffers[view.buffer].data.data() + view.byteOffset + acc.byteOffset;
  std::size_t size = acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : 2;
  REQUIRE(acc.type == TINYGLTF_TYPE_VEC4);
  std::size_t stride = view.byteStride ? view.byteStride : 4 * size;
  std::vector<std::array<std::uint32_t, 4>> out(acc.count);
  for (std::size_t i = 0; i < acc.count; ++i)
    for (int c = 0; c < 4; ++c) {
      const unsigned char* p = base + i * stride + c * size;
      if (size == 1) {
        out[i][c] = *p;
      } else {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        out[i][c] = v;
      }
    }
  return out;
}

struct MeshData {
  std::vector<vec3> positions, normals;
  std::vector<vec4> tangents;
  std::vector<SkinWeights> sets;
  std::vector<MorphTarget> targets;
};

MeshData read_primitive(const Asset& a, int mesh, int primitive) {
  const tinygltf::Primitive& p = a.model.meshes[mesh].primitives[primitive];
  auto attribute = [&](const std::map<std::string, int>& attributes, const char* name) {
    auto it = attributes.find(name);
    return it == attributes.end() ? -1 : it->second;
  };
  MeshData d;
  d.positions = to_vec3(read_float_accessor(a.model, attribute(p.attributes, "POSITION"), 3, a.file));
  if (int n = attribute(p.attributes, "NORMAL"); n >= 0) d.normals = to_vec3(read_float_accessor(a.model, n, 3, a.file));
  for (int set = 0;; ++set) {
    int j = attribute(p.attributes, ("JOINTS_" + std::to_string(set)).c_str());
    int w = attribute(p.attributes, ("WEIGHTS_" + std::to_string(set)).c_str());
    if (j < 0 || w < 0) break;
    d.sets.push_back({read_joints(a.model, j), to_vec4(read_float_accessor(a.model, w, 4, a.file))});
  }
  for (const auto& t : p.targets) {
    MorphTarget target;
    if (int i = attribute(t, "POSITION"); i >= 0) target.positions = to_vec3(read_float_accessor(a.model, i, 3, a.file));
    if (int i = attribute(t, "NORMAL"); i >= 0) target.normals = to_vec3(read_float_accessor(a.model, i, 3, a.file));
    d.targets.push_back(std::move(target));
  }
  return d;
}

int node_with_skin(const Asset& a) {
  for (std::size_t i = 0; i < a.model.nodes.size(); ++i)
    if (a.model.nodes[i].skin >= 0) return static_cast<int>(i);
  return -1;
}

// The skinned mesh of the first skinned node, in world space, with the poses as they are.
MeshData skinned_mesh(const Asset& a, const std::vector<NodePose>& poses) {
  int node = node_with_skin(a);
  REQUIRE(node >= 0);
  MeshData d = read_primitive(a, a.model.nodes[node].mesh, 0);
  std::vector<mat4> world = node_world_matrices(poses, a.parents, a.file);
  std::vector<mat4> joints = joint_matrices(a.skins[a.model.nodes[node].skin], world);
  skin_vertices(joints, d.sets, d.positions, d.normals, d.tangents, a.file);
  return d;
}

Bounds bounds_of(const std::vector<vec3>& points) {
  Bounds b;
  for (const vec3& p : points) b.extend(p);
  return b;
}

}  // namespace

// ---- Skinning on hand-made joints ----

TEST_CASE("Skinning: identity joints leave vertices unchanged") {
  std::vector<vec3> p = {{1, 2, 3}, {-4, 5, 0.5f}}, n = {{0, 0, 1}, {0.6f, 0.8f, 0}};
  std::vector<vec4> t = {{1, 0, 0, 1}, {0, 0, 1, -1}};
  const auto p0 = p, n0 = n;
  const auto t0 = t;
  std::vector<SkinWeights> sets = {one_set({{0, 1, 0, 0}, {1, 0, 0, 0}}, {{0.25f, 0.75f, 0, 0}, {1, 0, 0, 0}})};
  skin_vertices({mat4(1.0f), mat4(1.0f)}, sets, p, n, t, "w");
  CHECK(p == p0);
  CHECK(n == n0);
  CHECK(t == t0);
}

TEST_CASE("Skinning: a single translated joint moves vertices by its translation, not normals") {
  std::vector<vec3> p = {{1, 2, 3}, {0, 0, 0}}, n = {{0, 1, 0}, {1, 0, 0}};
  std::vector<vec4> t;
  std::vector<SkinWeights> sets = {one_set({{1, 0, 0, 0}, {1, 0, 0, 0}}, {{1, 0, 0, 0}, {1, 0, 0, 0}})};
  skin_vertices({mat4(1.0f), translation(vec3(10, -20, 0.5f))}, sets, p, n, t, "w");
  CHECK(p[0] == vec3(11, -18, 3.5f));
  CHECK(p[1] == vec3(10, -20, 0.5f));
  CHECK(n[0] == vec3(0, 1, 0));
  CHECK(n[1] == vec3(1, 0, 0));
}

TEST_CASE("Skinning: two joints weighted 0.5 and 0.5 give the average, unnormalised weights are divided by their sum") {
  std::vector<mat4> joints = {translation(vec3(2, 0, 0)), translation(vec3(0, 4, 0))};
  std::vector<vec3> p = {{1, 1, 1}, {1, 1, 1}}, n;
  std::vector<vec4> t;
  std::vector<SkinWeights> sets = {one_set({{0, 1, 0, 0}, {0, 1, 0, 0}}, {{0.5f, 0.5f, 0, 0}, {3, 3, 0, 0}})};
  skin_vertices(joints, sets, p, n, t, "w");
  CHECK(p[0] == vec3(2, 3, 1));
  CHECK(p[1] == vec3(2, 3, 1));
}

TEST_CASE("Skinning: a second JOINTS/WEIGHTS set adds influences, all-zero weights leave the vertex alone") {
  std::vector<mat4> joints = {translation(vec3(4, 0, 0)), translation(vec3(0, 0, 8))};
  std::vector<vec3> p = {{0, 0, 0}, {1, 1, 1}}, n;
  std::vector<vec4> t;
  std::vector<SkinWeights> sets = {one_set({{0, 0, 0, 0}, {0, 0, 0, 0}}, {{0.25f, 0, 0, 0}, {0, 0, 0, 0}}),
                                   one_set({{0, 0, 0, 1}, {1, 0, 0, 0}}, {{0, 0, 0, 0.75f}, {0, 0, 0, 0}})};
  skin_vertices(joints, sets, p, n, t, "w");
  CHECK(p[0] == vec3(1, 0, 6));
  CHECK(p[1] == vec3(1, 1, 1));
}

TEST_CASE("Skinning: normals follow the inverse-transpose and stay unit, tangents stay unit and keep w") {
  // Non-uniform scale then a rotation about z: normals must stay perpendicular to skinned tangents.
  mat4 m(1.0f);
  m[0] = vec4(0, 3, 0, 0);   // x -> 3y
  m[1] = vec4(-1, 0, 0, 0);  // y -> -x
  m[2] = vec4(0, 0, 0.5f, 0);
  m[3] = vec4(1, 2, 3, 1);
  vec3 normal = glm::normalize(vec3(1, 1, 1));
  vec3 tangent = glm::normalize(vec3(1, -1, 0));  // perpendicular to normal
  std::vector<vec3> p = {{0, 0, 0}}, n = {normal};
  std::vector<vec4> t = {vec4(tangent, -1.0f)};
  std::vector<SkinWeights> sets = {one_set({{0, 0, 0, 0}}, {{1, 0, 0, 0}})};
  skin_vertices({m}, sets, p, n, t, "w");
  CHECK(length(n[0]) == doctest::Approx(1.0f).epsilon(1e-6));
  CHECK(length(vec3(t[0])) == doctest::Approx(1.0f).epsilon(1e-6));
  CHECK(t[0].w == -1.0f);
  CHECK(glm::dot(n[0], vec3(t[0])) == doctest::Approx(0.0f).epsilon(1e-6).scale(1.0));
  // Transforming the normal by M's 3x3 instead would not be perpendicular:
  vec3 wrong = glm::normalize(mat3(m) * normal);
  CHECK(std::abs(glm::dot(wrong, vec3(t[0]))) > 0.1f);
  // The expected normal: inverse-transpose of the 3x3, normalised.
  vec3 expected = glm::normalize(glm::transpose(glm::inverse(mat3(m))) * normal);
  CHECK(n[0].x == doctest::Approx(expected.x).epsilon(1e-6));
  CHECK(n[0].y == doctest::Approx(expected.y).epsilon(1e-6));
  CHECK(n[0].z == doctest::Approx(expected.z).epsilon(1e-6));
}

TEST_CASE("Skinning: a mirroring joint flips normals as the inverse-transpose does") {
  mat4 mirror(1.0f);
  mirror[0][0] = -2.0f;
  std::vector<vec3> p = {{1, 0, 0}}, n = {{1, 0, 0}};
  std::vector<vec4> t;
  skin_vertices({mirror}, {one_set({{0, 0, 0, 0}}, {{1, 0, 0, 0}})}, p, n, t, "w");
  CHECK(p[0] == vec3(-2, 0, 0));
  CHECK(n[0] == vec3(-1, 0, 0));
}

TEST_CASE("Skinning: a joint index out of range or a bad weight throws with the location") {
  std::vector<vec3> p = {{0, 0, 0}}, n;
  std::vector<vec4> t;
  std::string e = error_of([&] {
    skin_vertices({mat4(1.0f)}, {one_set({{0, 3, 0, 0}}, {{0.5f, 0.5f, 0, 0}})}, p, n, t, "s.gltf: meshes[0].primitives[0]");
  });
  CHECK(e.find("s.gltf: meshes[0].primitives[0]") == 0);
  CHECK(e.find("names joint 3") != std::string::npos);
  // With weight 0 the index is never used and not checked.
  CHECK(error_of([&] { skin_vertices({mat4(1.0f)}, {one_set({{0, 3, 0, 0}}, {{1, 0, 0, 0}})}, p, n, t, "w"); }).empty());
  CHECK(error_of([&] { skin_vertices({mat4(1.0f)}, {one_set({{0, 0, 0, 0}}, {{1, -1, 0, 0}})}, p, n, t, "w"); })
            .find("negative") != std::string::npos);
  CHECK(error_of([&] { skin_vertices({mat4(1.0f)}, {one_set({}, {})}, p, n, t, "w"); }).find("JOINTS_0") !=
        std::string::npos);
}

TEST_CASE("Skin: joint matrices are world(joint) * inverse bind, the relative form removes the mesh node") {
  Skin skin;
  skin.joints = {2, 0};
  std::vector<mat4> world = {translation(vec3(1, 0, 0)), mat4(1.0f), translation(vec3(0, 5, 0))};
  std::vector<mat4> j = joint_matrices(skin, world);  // no inverse binds: identity
  CHECK(j[0] == world[2]);
  CHECK(j[1] == world[0]);
  skin.inverse_bind = {translation(vec3(0, -5, 0)), translation(vec3(-1, 0, 0))};
  j = joint_matrices(skin, world);
  CHECK(j[0] == mat4(1.0f));
  CHECK(j[1] == mat4(1.0f));
  std::vector<mat4> r = joint_matrices_relative_to(skin, world, translation(vec3(0, 0, 7)));
  CHECK(vec3(r[0][3]) == vec3(0, 0, -7));

  CHECK(error_of([&] { validate_skin(skin, 3, "s"); }).empty());
  CHECK(error_of([&] { validate_skin(skin, 2, "s.gltf: skins[0]"); }).find("names node 2") != std::string::npos);
  skin.inverse_bind.pop_back();
  CHECK(error_of([&] { validate_skin(skin, 3, "s"); }).find("inverseBindMatrices") != std::string::npos);
}

// ---- Morph targets ----

TEST_CASE("Morph targets: weight 0 leaves the mesh, 1 adds the target, 0.5 adds half") {
  std::vector<MorphTarget> targets(1);
  targets[0].positions = {{0, 2, 0}, {4, 0, 0}};
  const std::vector<vec3> base = {{1, 1, 1}, {-1, 0, 3}};
  std::vector<vec3> n;
  std::vector<vec4> t;
  std::vector<vec3> p = base;
  apply_morph_targets(targets, {0.0f}, p, n, t, "w");
  CHECK(p == base);
  p = base;
  apply_morph_targets(targets, {1.0f}, p, n, t, "w");
  CHECK(p[0] == vec3(1, 3, 1));
  CHECK(p[1] == vec3(3, 0, 3));
  p = base;
  apply_morph_targets(targets, {0.5f}, p, n, t, "w");
  CHECK(p[0] == vec3(1, 2, 1));
  CHECK(p[1] == vec3(1, 0, 3));
}

TEST_CASE("Morph targets: targets add in index order, normals and tangents are renormalised") {
  std::vector<MorphTarget> targets(2);
  targets[0].positions = {{1, 0, 0}};
  targets[0].normals = {{1, 0, 0}};
  targets[1].positions = {{0, 1, 0}};
  targets[1].tangents = {{0, 0, 2}};
  std::vector<vec3> p = {{0, 0, 0}}, n = {{0, 0, 1}};
  std::vector<vec4> t = {{1, 0, 0, -1}};
  apply_morph_targets(targets, {1.0f, 0.5f}, p, n, t, "w");
  CHECK(p[0] == vec3(1, 0.5f, 0));
  CHECK(n[0].x == doctest::Approx(std::sqrt(0.5f)));
  CHECK(n[0].z == doctest::Approx(std::sqrt(0.5f)));
  CHECK(vec3(t[0]).z == doctest::Approx(std::sqrt(0.5f)));
  CHECK(t[0].w == -1.0f);

  std::string e = error_of([&] { apply_morph_targets(targets, {1.0f}, p, n, t, "m.gltf: meshes[0]"); });
  CHECK(e.find("m.gltf: meshes[0]") == 0);
  CHECK(e.find("1 morph weights for 2") != std::string::npos);
  targets[0].positions.push_back(vec3(0));
  CHECK(error_of([&] { apply_morph_targets(targets, {1.0f, 0.0f}, p, n, t, "w"); }).find("targets[0].POSITION") !=
        std::string::npos);
}

// ---- Real files: the whole chain ----

TEST_CASE("glTF animation on real files: BoxAnimated's nodes hold their first and last keyframes") {
  Asset a = read_asset(kKhronos + "/BoxAnimated/glTF-Binary/BoxAnimated.glb");
  REQUIRE(a.animations.size() == 1);
  const Animation& anim = a.animations[0];
  CHECK(anim.start == 0.0f);
  CHECK(anim.end == doctest::Approx(3.70833f));
  // Channel 0 rotates node 2 (keys at 1.25 and 2.5), channel 1 translates node 0 (4 keys).
  const AnimationSampler& rot = anim.samplers[anim.channels[0].sampler];
  const AnimationSampler& move = anim.samplers[anim.channels[1].sampler];
  REQUIRE(anim.channels[0].node == 2);
  REQUIRE(anim.channels[1].node == 0);

  std::vector<NodePose> poses = a.poses;
  apply_animation(anim, anim.start, poses);
  CHECK(poses[0].translation == vec3(move.values[0], move.values[1], move.values[2]));
  CHECK(poses[2].rotation == glm::quat(rot.values[3], rot.values[0], rot.values[1], rot.values[2]));
  CHECK(poses[1].translation == a.poses[1].translation);  // not animated

  apply_animation(anim, anim.end, poses);
  std::size_t last = move.values.size() - 3;
  CHECK(poses[0].translation == vec3(move.values[last], move.values[last + 1], move.values[last + 2]));
  CHECK(poses[0].translation.y == doctest::Approx(0.0f));  // the box comes back down
  CHECK(poses[2].rotation == glm::quat(rot.values[7], rot.values[4], rot.values[5], rot.values[6]));

  // Halfway through the rotation (a 180 degree turn about x): 90 degrees, so |w| = cos 45.
  apply_animation(anim, (1.25f + 2.5f) / 2, poses);
  CHECK(std::abs(poses[2].rotation.w) == doctest::Approx(std::sqrt(0.5)).epsilon(1e-5));
  CHECK(std::abs(poses[2].rotation.x) == doctest::Approx(std::sqrt(0.5)).epsilon(1e-5));
  // The translation rises between its first keys and the world matrices carry it to the mesh.
  apply_animation(anim, 0.5f, poses);
  std::vector<mat4> world = node_world_matrices(poses, a.parents, a.file);
  CHECK(world[2][3].y == doctest::Approx(poses[0].translation.y));
  CHECK(poses[0].translation.y > 0.1f);
}

TEST_CASE("Skinning on real files: RiggedSimple's rest pose is its bind pose, and the animation bends it") {
  Asset a = read_asset(kKhronos + "/RiggedSimple/glTF-Binary/RiggedSimple.glb");
  REQUIRE(a.skins.size() == 1);
  REQUIRE(a.animations.size() == 1);
  int node = node_with_skin(a);
  MeshData bind = read_primitive(a, a.model.nodes[node].mesh, 0);
  // In the rest pose every joint matrix world(joint) * inverse_bind is the same rigid transform
  // (the file's rest pose is its bind pose), so the skinned mesh is a rigid copy of the bind mesh.
  // (It is Z_UP's transform, not the mesh node's: the inverse binds leave out the Armature node,
  // and the spec ignores a skinned mesh node's own transform.)
  std::vector<mat4> rest_joints = joint_matrices(a.skins[0], node_world_matrices(a.poses, a.parents, a.file));
  REQUIRE(rest_joints.size() == 2);
  float joint_difference = 0;
  for (int c = 0; c < 4; ++c) joint_difference = std::max(joint_difference, glm::length(rest_joints[0][c] - rest_joints[1][c]));
  CHECK(joint_difference < 1e-4f);
  const mat4 z_up = a.poses[0].local();
  float from_z_up = 0;
  for (int c = 0; c < 4; ++c) from_z_up = std::max(from_z_up, glm::length(rest_joints[0][c] - z_up[c]));
  CHECK(from_z_up < 1e-4f);
  MeshData rest = skinned_mesh(a, a.poses);
  float worst = 0;
  for (std::size_t v = 0; v < bind.positions.size(); ++v)
    worst = std::max(worst, length(rest.positions[v] - vec3(rest_joints[0] * vec4(bind.positions[v], 1.0f))));
  CHECK(worst < 1e-4f);
  vec3 bind_size = bounds_of(bind.positions).hi - bounds_of(bind.positions).lo;
  vec3 rest_size = bounds_of(rest.positions).hi - bounds_of(rest.positions).lo;
  CHECK(rest_size.y == doctest::Approx(bind_size.z).epsilon(1e-4));  // the cylinder's axis, z-up to y-up

  const Animation& anim = a.animations[0];
  std::vector<NodePose> early = a.poses, late = a.poses;
  apply_animation(anim, anim.start, early);
  apply_animation(anim, 1.0f, late);
  MeshData e = skinned_mesh(a, early), l = skinned_mesh(a, late);
  Bounds be = bounds_of(e.positions), bl = bounds_of(l.positions);
  float change = length(be.lo - bl.lo) + length(be.hi - bl.hi);
  MESSAGE("RiggedSimple bounds at start " << be.lo.x << " " << be.lo.y << " " << be.lo.z << " / " << be.hi.x << " "
                                           << be.hi.y << " " << be.hi.z << "; at 1 s " << bl.lo.x << " " << bl.lo.y
                                           << " " << bl.lo.z << " / " << bl.hi.x << " " << bl.hi.y << " " << bl.hi.z);
  CHECK(change > 0.5f);
  for (const vec3& n : l.normals) CHECK(length(n) == doctest::Approx(1.0f).epsilon(1e-5));
}

TEST_CASE("Skinning on real files: CesiumMan at t = 0 stays within a person-sized box") {
  Asset a = read_asset(kKhronos + "/CesiumMan/glTF-Binary/CesiumMan.glb");
  REQUIRE(a.animations.size() == 1);
  std::vector<NodePose> poses = a.poses;
  apply_animation(a.animations[0], 0.0f, poses);
  MeshData d = skinned_mesh(a, poses);
  Bounds b = bounds_of(d.positions);
  MESSAGE("CesiumMan bounds " << b.lo.x << " " << b.lo.y << " " << b.lo.z << " / " << b.hi.x << " " << b.hi.y << " "
                              << b.hi.z);
  for (const vec3& p : d.positions) REQUIRE(std::isfinite(p.x + p.y + p.z));
  // About 1.5 m tall along +y (the file's Z_UP node turns z-up into y-up), feet near 0.
  vec3 size = b.hi - b.lo;
  CHECK(size.y > 1.2f);
  CHECK(size.y < 1.8f);
  CHECK(size.x < 1.5f);
  CHECK(size.z < 1.5f);
  CHECK(std::abs(b.lo.y) < 0.2f);
  for (const vec3& n : d.normals) CHECK(length(n) == doctest::Approx(1.0f).epsilon(1e-5));
}

TEST_CASE("Morph targets on real files: MorphPrimitivesTest's static weight 0.5 raises its peak by half") {
  Asset a = read_asset(kKhronos + "/MorphPrimitivesTest/glTF-Binary/MorphPrimitivesTest.glb");
  int node = 1;
  REQUIRE(a.model.nodes[node].mesh == 0);
  REQUIRE(a.poses[node].weights == std::vector<float>{0.5f});
  for (int prim = 0; prim < 2; ++prim) {
    MeshData d = read_primitive(a, 0, prim);
    REQUIRE(d.targets.size() == 1);
    Bounds before = bounds_of(d.positions);
    CHECK(before.hi.y == 0.0f);  // flat in y = 0
    Bounds target = bounds_of(d.targets[0].positions);
    apply_morph_targets(d.targets, a.poses[node].weights, d.positions, d.normals, d.tangents, a.file);
    Bounds after = bounds_of(d.positions);
    CHECK(after.hi.y == doctest::Approx(0.5f * target.hi.y));
    CHECK(after.hi.y == doctest::Approx(0.1f));
    CHECK(after.lo.x == before.lo.x);
    CHECK(after.hi.x == before.hi.x);
  }
}
