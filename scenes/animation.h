// glTF 2.0 animations: keyframe samplers, channels, node poses (spec §3.11 "Animations",
// Appendix C "Interpolation"). Pure evaluation over plain data: the loader fills these structures
// from accessors; the renderer evaluates them each frame.
//
// Conventions:
//  - Time is in seconds, float. A sampler's keyframe times are finite and strictly increasing
//    (validate_sampler). Outside its key range a sampler holds its first or last value (the spec's
//    clamping); each sampler clamps to its own range, so apply_animation needs no [start, end].
//  - Values are flattened, `components` floats per element: 3 for translation and scale, 4 for
//    rotation in glTF's x, y, z, w order, the morph target count for weights. CUBICSPLINE stores
//    three elements per key: in-tangent a_k, value v_k, out-tangent b_k (Appendix C).
//  - Keyframe lookup: the segment [t_k, t_k+1) with t_k <= t (a binary search, so any t gives one
//    answer); at t >= the last key the last value is returned as stored. u = (t - t_k) / (t_k+1 - t_k).
//  - STEP holds v_k. LINEAR is (1 - u) v_k + u v_k+1 per component, except rotations, which use
//    slerp (below). CUBICSPLINE is the Hermite spline of Appendix C, evaluated in float in the
//    formula's term order; rotations are normalised afterwards.
//  - Rotation keys need not be exactly unit: slerp normalises its result, and NodePose::local()
//    normalises the rotation before building the matrix.
//  - Determinism: no libm transcendentals (slerp uses core/detmath.h), every sum in a fixed order,
//    channels applied in index order.
// Bad input (unsorted times, value counts that do not match, a channel naming a node that does not
// exist or a target used twice) throws InputError whose message begins with the caller's `where`.
#pragma once

#include <glm/gtc/quaternion.hpp>

#include <span>
#include <string>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

enum class Interpolation { Step, Linear, CubicSpline };
enum class AnimatedPath { Translation, Rotation, Scale, Weights };

struct AnimationSampler {
  std::vector<float> times;   // keyframe times (seconds), strictly increasing
  std::vector<float> values;  // flattened; CUBICSPLINE: per key in-tangent, value, out-tangent
  int components = 0;         // floats per element: 3 (T, S), 4 (R, xyzw), target count (weights)
  Interpolation interpolation = Interpolation::Linear;
};

// node == -1: the channel has no target node and is ignored (spec: "When node isn't defined,
// channel SHOULD be ignored").
struct AnimationChannel {
  int node = -1;
  AnimatedPath path = AnimatedPath::Translation;
  int sampler = -1;
};

struct Animation {
  std::string name;
  std::vector<AnimationSampler> samplers;
  std::vector<AnimationChannel> channels;
  float start = 0, end = 0;  // earliest first key and latest last key of its samplers (for looping)
};

// A node's local transform, TRS or matrix (a matrix node cannot be the target of a TRS channel).
struct NodePose {
  vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm order (w, x, y, z)
  vec3 scale{1.0f};
  bool has_matrix = false;
  mat4 matrix{1.0f};
  std::vector<float> weights;  // morph weights: the node's, else its mesh's defaults; empty: no targets
  // matrix if has_matrix, else T * R * S with R from the normalised rotation (identity if zero).
  mat4 local() const;
};

// Throws InputError (prefixed `where`) unless times are finite and strictly increasing, there is at
// least one key (two for CUBICSPLINE), components > 0 and values holds finite numbers, one element
// (three for CUBICSPLINE) per key.
void validate_sampler(const AnimationSampler& sampler, const std::string& where);

// Validates every sampler and channel against the poses it will animate and sets start and end.
// A channel must name an existing sampler; its node must be -1 or exist; each (node, path) pair
// at most once; T and S samplers have 3 components, R samplers 4 (and non-zero keys), weights
// samplers as many as the node has weights; TRS paths may not target a matrix node.
// Messages name `where` + ".samplers[i]" or ".channels[i]".
void finalise_animation(Animation& animation, const std::vector<NodePose>& poses, const std::string& where);

// The sampler's value at `time`, components floats written to out (out.size() == components).
// Rotations through sample_rotation get slerp instead of the per-component LINEAR.
void sample(const AnimationSampler& sampler, float time, std::span<float> out);
vec3 sample_vec3(const AnimationSampler& sampler, float time);
glm::quat sample_rotation(const AnimationSampler& sampler, float time);

// Spherical linear interpolation (Shoemake 1985) along the shorter arc: b is negated when
// dot(a, b) < 0. t <= 0 returns a and t >= 1 returns b exactly as given; otherwise the result is
// unit length. The angle between the (normalised) inputs is 2 atan2(|a - b|, |a + b|), accurate
// for nearly parallel quaternions where acos(dot) is not; below 1e-9 rad it falls back to
// normalised linear interpolation. Evaluated in double with detmath, rounded once.
glm::quat slerp(const glm::quat& a, const glm::quat& b, float t);

// Evaluates every channel at `time` (seconds) in channel order and writes only the animated path
// of each channel's node. Requires finalise_animation to have accepted `animation` for these poses
// (checked with PBGI_ASSERT).
void apply_animation(const Animation& animation, float time, std::vector<NodePose>& poses);

// World transforms: world(i) = world(parents[i]) * poses[i].local(), parents[i] == -1 for a root.
// Throws InputError (prefixed `where`) for a parent out of range or a cycle.
std::vector<mat4> node_world_matrices(const std::vector<NodePose>& poses, const std::vector<int>& parents,
                                      const std::string& where);

}  // namespace pbgi::scenes
