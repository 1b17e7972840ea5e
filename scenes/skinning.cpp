#include "scenes/skinning.h"

#include <cmath>

#include "core/error.h"

namespace pbgi::scenes {
namespace {

// v / |v|, or `fallback` when v has zero (or non-finite) length.
vec3 normalised_or(const vec3& v, const vec3& fallback) {
  float len2 = glm::dot(v, v);
  if (!(len2 > 0) || !std::isfinite(len2)) return fallback;
  return v / std::sqrt(len2);
}

void check_length(std::size_t got, std::size_t expected, const std::string& what, const std::string& where) {
  if (got != expected)
    throw InputError(where + ": " + what + " has " + std::to_string(got) + " elements, expected " +
                     std::to_string(expected));
}

}  // namespace

void validate_skin(const Skin& skin, std::size_t node_count, const std::string& where) {
  if (skin.joints.empty()) throw InputError(where + ": the skin has no joints");
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    if (skin.joints[j] < 0 || static_cast<std::size_t>(skin.joints[j]) >= node_count)
      throw InputError(where + ": joint " + std::to_string(j) + " names node " + std::to_string(skin.joints[j]) +
                       ", which does not exist");
  if (!skin.inverse_bind.empty()) check_length(skin.inverse_bind.size(), skin.joints.size(), "inverseBindMatrices", where);
}

std::vector<mat4> joint_matrices(const Skin& skin, const std::vector<mat4>& node_world) {
  PBGI_ASSERT(skin.inverse_bind.empty() || skin.inverse_bind.size() == skin.joints.size());
  std::vector<mat4> out(skin.joints.size());
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    PBGI_ASSERT(skin.joints[j] >= 0 && static_cast<std::size_t>(skin.joints[j]) < node_world.size());
    const mat4& world = node_world[skin.joints[j]];
    out[j] = skin.inverse_bind.empty() ? world : world * skin.inverse_bind[j];
  }
  return out;
}

std::vector<mat4> joint_matrices_relative_to(const Skin& skin, const std::vector<mat4>& node_world,
                                             const mat4& mesh_node_world) {
  mat4 to_mesh = glm::inverse(mesh_node_world);
  std::vector<mat4> out = joint_matrices(skin, node_world);
  for (mat4& m : out) m = to_mesh * m;
  return out;
}

void skin_vertices(const std::vector<mat4>& joint_matrices, const std::vector<SkinWeights>& sets,
                   std::vector<vec3>& positions, std::vector<vec3>& normals, std::vector<vec4>& tangents,
                   const std::string& where) {
  const std::size_t n = positions.size();
  if (!normals.empty()) check_length(normals.size(), n, "NORMAL", where);
  if (!tangents.empty()) check_length(tangents.size(), n, "TANGENT", where);
  for (std::size_t s = 0; s < sets.size(); ++s) {
    check_length(sets[s].joints.size(), n, "JOINTS_" + std::to_string(s), where);
    check_length(sets[s].weights.size(), n, "WEIGHTS_" + std::to_string(s), where);
  }
  const std::size_t joint_count = joint_matrices.size();

  for (std::size_t v = 0; v < n; ++v) {
    // Sum of weights, sets then slots in order; check them and their joints.
    float sum = 0;
    for (std::size_t s = 0; s < sets.size(); ++s)
      for (int slot = 0; slot < 4; ++slot) {
        float w = sets[s].weights[v][slot];
        if (!(w >= 0) || !std::isfinite(w))
          throw InputError(where + ": WEIGHTS_" + std::to_string(s) + " of vertex " + std::to_string(v) +
                           " is negative or not finite");
        if (w != 0 && sets[s].joints[v][slot] >= joint_count)
          throw InputError(where + ": JOINTS_" + std::to_string(s) + " of vertex " + std::to_string(v) + " names joint " +
                           std::to_string(sets[s].joints[v][slot]) + " but the skin has " +
                           std::to_string(joint_count));
        sum += w;
      }
    if (!(sum > 0)) continue;  // not skinned: M = identity

    // Blended matrix M = sum of (w / sum) J, in the same order.
    mat4 m(0.0f);
    for (std::size_t s = 0; s < sets.size(); ++s)
      for (int slot = 0; slot < 4; ++slot) {
        float w = sets[s].weights[v][slot];
        if (w == 0) continue;
        const mat4& joint = joint_matrices[sets[s].joints[v][slot]];
        float wn = w / sum;
        for (int c = 0; c < 4; ++c) m[c] = m[c] + joint[c] * wn;
      }

    // Position by M; tangent by its 3x3; normal by its inverse-transpose (cofactors, sign of det).
    positions[v] = vec3(m * vec4(positions[v], 1.0f));
    const vec3 a0(m[0]), a1(m[1]), a2(m[2]);
    if (!normals.empty()) {
      const vec3 c0 = glm::cross(a1, a2), c1 = glm::cross(a2, a0), c2 = glm::cross(a0, a1);
      const float det = glm::dot(a0, c0);
      const vec3& nv = normals[v];
      vec3 t = c0 * nv.x + c1 * nv.y + c2 * nv.z;
      if (det < 0) t = -t;
      normals[v] = normalised_or(t, nv);
    }
    if (!tangents.empty()) {
      const vec4& tv = tangents[v];
      vec3 t = a0 * tv.x + a1 * tv.y + a2 * tv.z;
      tangents[v] = vec4(normalised_or(t, vec3(tv)), tv.w);
    }
  }
}

void apply_morph_targets(const std::vector<MorphTarget>& targets, const std::vector<float>& weights,
                         std::vector<vec3>& positions, std::vector<vec3>& normals, std::vector<vec4>& tangents,
                         const std::string& where) {
  if (weights.size() != targets.size())
    throw InputError(where + ": " + std::to_string(weights.size()) + " morph weights for " +
                     std::to_string(targets.size()) + " morph targets");
  for (std::size_t k = 0; k < targets.size(); ++k) {
    std::string target = "targets[" + std::to_string(k) + "]";
    if (!std::isfinite(weights[k])) throw InputError(where + ": morph weight " + std::to_string(k) + " is not finite");
    if (!targets[k].positions.empty()) check_length(targets[k].positions.size(), positions.size(), target + ".POSITION", where);
    if (!targets[k].normals.empty()) check_length(targets[k].normals.size(), normals.size(), target + ".NORMAL", where);
    if (!targets[k].tangents.empty()) check_length(targets[k].tangents.size(), tangents.size(), target + ".TANGENT", where);
  }

  // Weighted displacements, targets in index order (spec §3.7.2.2).
  bool normals_moved = false, tangents_moved = false;
  const std::vector<vec3> normals_before = normals;
  const std::vector<vec4> tangents_before = tangents;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const float w = weights[k];
    if (w == 0) continue;
    const MorphTarget& t = targets[k];
    for (std::size_t v = 0; v < t.positions.size(); ++v) positions[v] = positions[v] + w * t.positions[v];
    for (std::size_t v = 0; v < t.normals.size(); ++v) normals[v] = normals[v] + w * t.normals[v];
    for (std::size_t v = 0; v < t.tangents.size(); ++v)
      tangents[v] = vec4(vec3(tangents[v]) + w * t.tangents[v], tangents[v].w);
    normals_moved = normals_moved || !t.normals.empty();
    tangents_moved = tangents_moved || !t.tangents.empty();
  }

  // Renormalise what moved; a displacement to zero length keeps the vertex's input direction.
  if (normals_moved)
    for (std::size_t v = 0; v < normals.size(); ++v) normals[v] = normalised_or(normals[v], normals_before[v]);
  if (tangents_moved)
    for (std::size_t v = 0; v < tangents.size(); ++v)
      tangents[v] = vec4(normalised_or(vec3(tangents[v]), vec3(tangents_before[v])), tangents[v].w);
}

}  // namespace pbgi::scenes
