#include "scenes/animation.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "core/detmath.h"
#include "core/error.h"

namespace pbgi::scenes {
namespace {

const char* path_name(AnimatedPath path) {
  switch (path) {
    case AnimatedPath::Translation: return "translation";
    case AnimatedPath::Rotation: return "rotation";
    case AnimatedPath::Scale: return "scale";
    case AnimatedPath::Weights: return "weights";
  }
  return "?";
}

// Where `time` falls among the keys: before the first (first), at or after the last (last), or in
// segment [key, key + 1) at fraction u.
struct KeyPosition {
  enum class Kind { First, Last, Between } kind = Kind::First;
  std::size_t key = 0;
  float u = 0;
  float dt = 0;  // t_key+1 - t_key
};

KeyPosition locate(const std::vector<float>& times, float time) {
  KeyPosition at;
  // Clamp outside the key range (spec §3.11); a NaN time gives the first key.
  if (!(time > times.front())) return at;
  if (time >= times.back()) {
    at.kind = KeyPosition::Kind::Last;
    at.key = times.size() - 1;
    return at;
  }
  // Binary search for the last key <= time.
  auto next = std::upper_bound(times.begin(), times.end(), time);
  at.kind = KeyPosition::Kind::Between;
  at.key = static_cast<std::size_t>(next - times.begin()) - 1;
  at.dt = times[at.key + 1] - times[at.key];
  at.u = (time - times[at.key]) / at.dt;
  return at;
}

// The value element of key k (skipping the tangents of a CUBICSPLINE sampler).
const float* key_value(const AnimationSampler& s, std::size_t k) {
  std::size_t n = static_cast<std::size_t>(s.components);
  if (s.interpolation == Interpolation::CubicSpline) return s.values.data() + (3 * k + 1) * n;
  return s.values.data() + k * n;
}

glm::quat quat_from(const float* xyzw) { return glm::quat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]); }

glm::quat normalised_or(const glm::quat& q, const glm::quat& fallback) {
  float len2 = glm::dot(q, q);
  if (!(len2 > 0) || !std::isfinite(len2)) return fallback;
  return q * (1.0f / std::sqrt(len2));
}

}  // namespace

mat4 NodePose::local() const {
  if (has_matrix) return matrix;
  glm::quat q = normalised_or(rotation, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  mat4 m = glm::mat4_cast(q);
  // T * R * S, built directly: R's columns scaled, translation as the last column.
  for (int axis = 0; axis < 3; ++axis) m[axis] = m[axis] * scale[axis];
  m[3] = vec4(translation, 1.0f);
  return m;
}

void validate_sampler(const AnimationSampler& s, const std::string& where) {
  auto fail = [&](const std::string& why) { throw InputError(where + ": " + why); };
  bool cubic = s.interpolation == Interpolation::CubicSpline;
  if (s.times.empty()) fail("the sampler has no keyframes");
  if (cubic && s.times.size() < 2) fail("a CUBICSPLINE sampler needs at least 2 keyframes");
  if (s.components <= 0) fail("the sampler has " + std::to_string(s.components) + " components per element");
  for (std::size_t k = 0; k < s.times.size(); ++k) {
    if (!std::isfinite(s.times[k])) fail("keyframe time " + std::to_string(k) + " is not finite");
    if (k > 0 && !(s.times[k] > s.times[k - 1]))
      fail("keyframe times are not strictly increasing at key " + std::to_string(k) + " (" +
           std::to_string(s.times[k - 1]) + " then " + std::to_string(s.times[k]) + ")");
  }
  std::size_t expected = s.times.size() * static_cast<std::size_t>(s.components) * (cubic ? 3 : 1);
  if (s.values.size() != expected)
    fail("expected " + std::to_string(expected) + " output values for " + std::to_string(s.times.size()) +
         " keyframes, got " + std::to_string(s.values.size()));
  for (std::size_t i = 0; i < s.values.size(); ++i)
    if (!std::isfinite(s.values[i])) fail("output value " + std::to_string(i) + " is not finite");
}

void finalise_animation(Animation& animation, const std::vector<NodePose>& poses, const std::string& where) {
  // Samplers on their own.
  for (std::size_t i = 0; i < animation.samplers.size(); ++i)
    validate_sampler(animation.samplers[i], where + ".samplers[" + std::to_string(i) + "]");

  // Channels against their samplers and nodes.
  std::set<std::pair<int, int>> targets;
  for (std::size_t i = 0; i < animation.channels.size(); ++i) {
    const AnimationChannel& c = animation.channels[i];
    std::string at = where + ".channels[" + std::to_string(i) + "]";
    auto fail = [&](const std::string& why) { throw InputError(at + ": " + why); };
    if (c.sampler < 0 || c.sampler >= static_cast<int>(animation.samplers.size()))
      fail("sampler " + std::to_string(c.sampler) + " does not exist");
    if (c.node == -1) continue;
    if (c.node < 0 || c.node >= static_cast<int>(poses.size()))
      fail("target node " + std::to_string(c.node) + " does not exist");
    if (!targets.insert({c.node, static_cast<int>(c.path)}).second)
      fail("node " + std::to_string(c.node) + " " + path_name(c.path) + " is already animated by another channel");
    const AnimationSampler& s = animation.samplers[c.sampler];
    const NodePose& pose = poses[c.node];
    int expected = 0;
    switch (c.path) {
      case AnimatedPath::Translation:
      case AnimatedPath::Scale: expected = 3; break;
      case AnimatedPath::Rotation: expected = 4; break;
      case AnimatedPath::Weights: expected = static_cast<int>(pose.weights.size()); break;
    }
    if (c.path == AnimatedPath::Weights && expected == 0)
      fail("animates the weights of node " + std::to_string(c.node) + ", which has no morph targets");
    if (s.components != expected)
      fail(std::string(path_name(c.path)) + " needs " + std::to_string(expected) + " components per element, sampler " +
           std::to_string(c.sampler) + " has " + std::to_string(s.components));
    if (c.path != AnimatedPath::Weights && pose.has_matrix)
      fail("node " + std::to_string(c.node) + " has a matrix and cannot be animated (spec §3.11)");
    if (c.path == AnimatedPath::Rotation && s.interpolation != Interpolation::CubicSpline)
      for (std::size_t k = 0; k < s.times.size(); ++k) {
        const float* q = key_value(s, k);
        if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 0))
          fail("rotation key " + std::to_string(k) + " is a zero quaternion");
      }
  }

  // The animation's time range.
  animation.start = 0;
  animation.end = 0;
  for (std::size_t i = 0; i < animation.samplers.size(); ++i) {
    const AnimationSampler& s = animation.samplers[i];
    animation.start = i == 0 ? s.times.front() : std::min(animation.start, s.times.front());
    animation.end = i == 0 ? s.times.back() : std::max(animation.end, s.times.back());
  }
}

void sample(const AnimationSampler& s, float time, std::span<float> out) {
  PBGI_ASSERT(s.components > 0 && out.size() == static_cast<std::size_t>(s.components));
  PBGI_ASSERT(!s.times.empty());
  std::size_t n = out.size();
  KeyPosition at = locate(s.times, time);
  if (at.kind != KeyPosition::Kind::Between || s.interpolation == Interpolation::Step) {
    const float* v = key_value(s, at.key);
    std::copy(v, v + n, out.begin());
    return;
  }
  const float u = at.u;
  const float* v0 = key_value(s, at.key);
  const float* v1 = key_value(s, at.key + 1);
  if (s.interpolation == Interpolation::Linear) {
    // Appendix C: (1 - u) v_k + u v_k+1.
    for (std::size_t c = 0; c < n; ++c) out[c] = (1.0f - u) * v0[c] + u * v1[c];
    return;
  }
  // Appendix C, cubic Hermite spline: p(u) = (2u^3 - 3u^2 + 1) v_k + td (u^3 - 2u^2 + u) b_k
  //                                        + (-2u^3 + 3u^2) v_k+1 + td (u^3 - u^2) a_k+1
  const float* b0 = v0 + n;  // out-tangent of key k
  const float* a1 = v1 - n;  // in-tangent of key k + 1
  const float u2 = u * u, u3 = u2 * u;
  const float h00 = 2.0f * u3 - 3.0f * u2 + 1.0f;
  const float h10 = at.dt * (u3 - 2.0f * u2 + u);
  const float h01 = -2.0f * u3 + 3.0f * u2;
  const float h11 = at.dt * (u3 - u2);
  for (std::size_t c = 0; c < n; ++c) out[c] = h00 * v0[c] + h10 * b0[c] + h01 * v1[c] + h11 * a1[c];
}

vec3 sample_vec3(const AnimationSampler& s, float time) {
  vec3 v;
  sample(s, time, std::span<float>(&v.x, 3));
  return v;
}

glm::quat sample_rotation(const AnimationSampler& s, float time) {
  PBGI_ASSERT(s.components == 4 && !s.times.empty());
  KeyPosition at = locate(s.times, time);
  if (s.interpolation == Interpolation::Linear && at.kind == KeyPosition::Kind::Between)
    return slerp(quat_from(key_value(s, at.key)), quat_from(key_value(s, at.key + 1)), at.u);
  float xyzw[4];
  sample(s, time, xyzw);
  glm::quat q = quat_from(xyzw);
  if (s.interpolation != Interpolation::CubicSpline) return q;
  // The spline of unit keys is not unit: normalise (spec Appendix C); a zero result keeps key k.
  return normalised_or(q, quat_from(key_value(s, at.key)));
}

glm::quat slerp(const glm::quat& a, const glm::quat& b, float t) {
  if (!(t > 0.0f)) return a;
  if (t >= 1.0f) return b;
  // Normalise the inputs in double.
  double qa[4] = {a.x, a.y, a.z, a.w}, qb[4] = {b.x, b.y, b.z, b.w};
  auto normalise = [](double* q) {
    double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (len > 0)
      for (int i = 0; i < 4; ++i) q[i] /= len;
  };
  normalise(qa);
  normalise(qb);
  // Shortest path: q and -q are the same rotation.
  double dot = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
  if (dot < 0)
    for (double& c : qb) c = -c;
  // Angle between the unit 4-vectors, 2 atan2(|a - b|, |a + b|), well conditioned everywhere.
  double diff2 = 0, sum2 = 0;
  for (int i = 0; i < 4; ++i) {
    diff2 += (qa[i] - qb[i]) * (qa[i] - qb[i]);
    sum2 += (qa[i] + qb[i]) * (qa[i] + qb[i]);
  }
  double theta = 2.0 * detmath::atan2(std::sqrt(diff2), std::sqrt(sum2));
  // Weights: sin((1 - t) theta) / sin(theta) and sin(t theta) / sin(theta); linear when tiny.
  double wa = 1.0 - t, wb = t;
  if (theta > 1e-9) {
    double s = detmath::sin(theta);
    wa = detmath::sin((1.0 - t) * theta) / s;
    wb = detmath::sin(t * theta) / s;
  }
  double r[4];
  for (int i = 0; i < 4; ++i) r[i] = wa * qa[i] + wb * qb[i];
  normalise(r);
  return glm::quat(static_cast<float>(r[3]), static_cast<float>(r[0]), static_cast<float>(r[1]),
                   static_cast<float>(r[2]));
}

void apply_animation(const Animation& animation, float time, std::vector<NodePose>& poses) {
  for (const AnimationChannel& c : animation.channels) {
    if (c.node == -1) continue;
    PBGI_ASSERT(c.node >= 0 && c.node < static_cast<int>(poses.size()));
    PBGI_ASSERT(c.sampler >= 0 && c.sampler < static_cast<int>(animation.samplers.size()));
    const AnimationSampler& s = animation.samplers[c.sampler];
    NodePose& pose = poses[c.node];
    switch (c.path) {
      case AnimatedPath::Translation: pose.translation = sample_vec3(s, time); break;
      case AnimatedPath::Rotation: pose.rotation = sample_rotation(s, time); break;
      case AnimatedPath::Scale: pose.scale = sample_vec3(s, time); break;
      case AnimatedPath::Weights: sample(s, time, pose.weights); break;
    }
  }
}

std::vector<mat4> node_world_matrices(const std::vector<NodePose>& poses, const std::vector<int>& parents,
                                      const std::string& where) {
  PBGI_ASSERT(poses.size() == parents.size());
  const std::size_t n = poses.size();
  std::vector<mat4> world(n);
  std::vector<char> done(n, 0);
  std::vector<int> chain;
  for (std::size_t i = 0; i < n; ++i) {
    // Walk up to a root or a node already done, then compose downwards.
    chain.clear();
    int j = static_cast<int>(i);
    while (j != -1 && !done[j]) {
      if (chain.size() > n)
        throw InputError(where + ": nodes[" + std::to_string(i) + "]: the node hierarchy has a cycle");
      chain.push_back(j);
      int parent = parents[j];
      if (parent < -1 || parent >= static_cast<int>(n))
        throw InputError(where + ": nodes[" + std::to_string(j) + "]: parent " + std::to_string(parent) +
                         " does not exist");
      j = parent;
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      int parent = parents[*it];
      world[*it] = parent == -1 ? poses[*it].local() : world[parent] * poses[*it].local();
      done[*it] = 1;
    }
  }
  return world;
}

}  // namespace pbgi::scenes
