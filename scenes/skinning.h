// glTF 2.0 skins and morph targets (spec §3.7.2.2 "Morph Targets", §3.7.3 "Skins"), evaluated on
// plain arrays. Per frame: apply_morph_targets, then joint_matrices, then skin_vertices (the spec's
// order: morphing happens in the mesh's bind space, before skinning).
//
// Conventions:
//  - joint_matrices gives world-space joint matrices, world(joint_j) * inverse_bind_j, so skinned
//    vertices come out in world space, as the flattened Scene wants them. This is the spec's
//    result: "only the joint transforms are applied to the skinned mesh; the transform of the
//    skinned mesh node MUST be ignored". joint_matrices_relative_to gives the spec's formula
//    inverse(world(mesh node)) * world(joint_j) * inverse_bind_j for a caller that still applies
//    the mesh node's transform afterwards.
//  - Linear blend skinning: per vertex M = sum of w_i J[j_i] over the sets in order, slots 0..3 in
//    order, each weight divided by the sum of all the vertex's weights (spec: they should sum to 1;
//    dividing by an exact 1 changes nothing). Influences with weight 0 are skipped, so their joint
//    index is not checked. A vertex whose weights are all 0 is not skinned: it keeps its
//    position, normal and tangent (M = identity).
//  - Normals: the inverse-transpose of M's upper 3x3, applied as sign(det) * its cofactor matrix
//    (det × inverse-transpose, finite even when M is singular), then normalised. Tangents: M's 3x3
//    times tangent.xyz, normalised; tangent.w (bitangent sign) is kept. A normal or tangent that
//    maps to zero length keeps its input value.
//  - Morph targets: p = p + w_0 d_0 + w_1 d_1 + ..., targets in index order (the spec's sum);
//    targets with weight 0 are skipped. Tangent targets displace tangent.xyz only. Morphed normals
//    and tangents are renormalised (one displaced to zero length keeps its input direction).
//  - Arrays: normals and tangents may be empty (then nothing is done to them) or vertex-count long.
// Bad input throws InputError whose message begins with the caller's `where`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

struct Skin {
  std::vector<int> joints;         // node indices
  std::vector<mat4> inverse_bind;  // one per joint, or empty: identity (spec)
  int skeleton = -1;               // the skeleton root node, informative only
};

// Throws InputError unless the skin has joints, every joint is a node in [0, node_count) and
// inverse_bind is empty or has one matrix per joint.
void validate_skin(const Skin& skin, std::size_t node_count, const std::string& where);

// J_j = node_world[joints[j]] * inverse_bind[j]: skinning straight into world space.
std::vector<mat4> joint_matrices(const Skin& skin, const std::vector<mat4>& node_world);
// J_j = inverse(mesh_node_world) * node_world[joints[j]] * inverse_bind[j] (spec §3.7.3.1).
std::vector<mat4> joint_matrices_relative_to(const Skin& skin, const std::vector<mat4>& node_world,
                                             const mat4& mesh_node_world);

// One JOINTS_n / WEIGHTS_n pair, vertex-count long each.
struct SkinWeights {
  std::vector<std::array<std::uint32_t, 4>> joints;
  std::vector<vec4> weights;
};

// Linear blend skinning in place. Throws InputError (prefixed `where`) if a set's arrays are not
// vertex-count long, a weight is negative or not finite, or a joint with non-zero weight is not in
// [0, joint_matrices.size()).
void skin_vertices(const std::vector<mat4>& joint_matrices, const std::vector<SkinWeights>& sets,
                   std::vector<vec3>& positions, std::vector<vec3>& normals, std::vector<vec4>& tangents,
                   const std::string& where);

// Displacements of one morph target; each array empty or vertex-count long.
struct MorphTarget {
  std::vector<vec3> positions, normals, tangents;
};

// Adds the weighted targets in place. Throws InputError (prefixed `where`) unless there is one
// weight per target, the weights are finite, and each target's arrays are empty or as long as the
// corresponding vertex arrays.
void apply_morph_targets(const std::vector<MorphTarget>& targets, const std::vector<float>& weights,
                         std::vector<vec3>& positions, std::vector<vec3>& normals, std::vector<vec4>& tangents,
                         const std::string& where);

}  // namespace pbgi::scenes
