// Animation sampling (scenes/animation.h) on hand-made samplers with known answers: STEP, LINEAR,
// CUBICSPLINE against the Appendix C formula and against cubic polynomials the Hermite spline must
// reproduce exactly, slerp against an independent double-precision reference, and which pose
// fields apply_animation touches. The real Khronos files are in skinning_test.cpp, which reads
// animations, skins and morph targets together.
#include "tests/scenes/scenes_test_util.h"
#include "scenes/animation.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/detmath.h"
#include "core/error.h"

using namespace pbgi;
using namespace pbgi::scenes;

namespace {

using test::error_of;

float sample1(const AnimationSampler& s, float t) {
  float v = 0;
  sample(s, t, std::span<float>(&v, 1));
  return v;
}

AnimationSampler scalar_sampler(Interpolation mode) {
  AnimationSampler s;
  s.times = {0.0f, 1.0f, 3.0f};
  s.values = {10.0f, 20.0f, 40.0f};
  s.components = 1;
  s.interpolation = mode;
  return s;
}

// Independent double-precision slerp: a * (conj(a) * b)^t through axis and angle, with libm.
struct DQuat {
  double w, x, y, z;
};
DQuat mul(const DQuat& p, const DQuat& q) {
  return {p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z, p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
          p.w * q.y - p.x * q.z + p.y * q.w + p.z * q.x, p.w * q.z + p.x * q.y - p.y * q.x + p.z * q.w};
}
DQuat reference_slerp(const glm::quat& a32, const glm::quat& b32, double t) {
  DQuat a{a32.w, a32.x, a32.y, a32.z}, b{b32.w, b32.x, b32.y, b32.z};
  auto normalise = [](DQuat& q) {
    double l = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    q = {q.w / l, q.x / l, q.y / l, q.z / l};
  };
  normalise(a);
  normalise(b);
  if (a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z < 0) b = {-b.w, -b.x, -b.y, -b.z};
  DQuat r = mul({a.w, -a.x, -a.y, -a.z}, b);  // rotation from a to b
  double s = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  if (s == 0) return a;
  double half = std::atan2(s, r.w);
  DQuat rt{std::cos(t * half), r.x / s * std::sin(t * half), r.y / s * std::sin(t * half), r.z / s * std::sin(t * half)};
  return mul(a, rt);
}

double max_difference(const glm::quat& q, const DQuat& r) {
  return std::max(std::max(std::abs(q.w - r.w), std::abs(q.x - r.x)), std::max(std::abs(q.y - r.y), std::abs(q.z - r.z)));
}

glm::quat axis_angle(vec3 axis, double angle) {
  double s = std::sin(angle / 2);
  return glm::quat(static_cast<float>(std::cos(angle / 2)), static_cast<float>(axis.x * s),
                   static_cast<float>(axis.y * s), static_cast<float>(axis.z * s));
}

float length(const glm::quat& q) { return std::sqrt(glm::dot(q, q)); }

// A deterministic generator for test inputs.
struct Lcg {
  std::uint64_t state = 12345;
  double next() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0 * 2.0 - 1.0;  // [-1, 1)
  }
};

}  // namespace

TEST_CASE("Animation sampler: STEP holds the previous key and clamps outside the key range") {
  AnimationSampler s = scalar_sampler(Interpolation::Step);
  CHECK(sample1(s, -1.0f) == 10.0f);
  CHECK(sample1(s, 0.0f) == 10.0f);
  CHECK(sample1(s, 0.999f) == 10.0f);
  CHECK(sample1(s, 1.0f) == 20.0f);
  CHECK(sample1(s, 2.999f) == 20.0f);
  CHECK(sample1(s, 3.0f) == 40.0f);
  CHECK(sample1(s, 100.0f) == 40.0f);
  CHECK(sample1(s, std::nanf("")) == 10.0f);
}

TEST_CASE("Animation sampler: LINEAR interpolates per component, exact at keys, clamped outside") {
  AnimationSampler s = scalar_sampler(Interpolation::Linear);
  CHECK(sample1(s, -5.0f) == 10.0f);
  CHECK(sample1(s, 0.25f) == 12.5f);
  CHECK(sample1(s, 1.0f) == 20.0f);
  CHECK(sample1(s, 2.0f) == 30.0f);
  CHECK(sample1(s, 2.5f) == 35.0f);
  CHECK(sample1(s, 3.0f) == 40.0f);
  CHECK(sample1(s, 7.0f) == 40.0f);

  AnimationSampler v;
  v.times = {2.0f, 4.0f};
  v.values = {0, 0, 0, 2, -4, 8};
  v.components = 3;
  vec3 mid = sample_vec3(v, 3.0f);
  CHECK(mid == vec3(1, -2, 4));
  CHECK(sample_vec3(v, 1.0f) == vec3(0));
  CHECK(sample_vec3(v, 4.5f) == vec3(2, -4, 8));
}

TEST_CASE("Animation sampler: CUBICSPLINE follows the Appendix C Hermite formula at and between keys") {
  // Keys at 1, 2, 4 with two components; the first key's in-tangent and the last key's
  // out-tangent are never used (999 would show).
  AnimationSampler s;
  s.times = {1.0f, 2.0f, 4.0f};
  s.components = 2;
  s.interpolation = Interpolation::CubicSpline;
  // per key: a_k (2), v_k (2), b_k (2)
  s.values = {999, 999, 1, -1, 3, 0.5f,  //
              -2, 1, 4, 2, 0.25f, -3,    //
              5, 1.5f, -1, 0, 999, 999};
  validate_sampler(s, "test");
  auto value = [&](int k, int c) { return static_cast<double>(s.values[(3 * k + 1) * 2 + c]); };
  auto in_tangent = [&](int k, int c) { return static_cast<double>(s.values[(3 * k) * 2 + c]); };
  auto out_tangent = [&](int k, int c) { return static_cast<double>(s.values[(3 * k + 2) * 2 + c]); };
  auto reference = [&](double t, int c) {
    if (t <= 1) return value(0, c);
    if (t >= 4) return value(2, c);
    int k = t < 2 ? 0 : 1;
    double tk = s.times[k], td = s.times[k + 1] - tk, u = (t - tk) / td;
    return (2 * u * u * u - 3 * u * u + 1) * value(k, c) + td * (u * u * u - 2 * u * u + u) * out_tangent(k, c) +
           (-2 * u * u * u + 3 * u * u) * value(k + 1, c) + td * (u * u * u - u * u) * in_tangent(k + 1, c);
  };
  for (float t : {-3.0f, 1.0f, 1.1f, 1.5f, 1.9f, 2.0f, 2.3f, 3.0f, 3.99f, 4.0f, 9.0f}) {
    float out[2];
    sample(s, t, out);
    for (int c = 0; c < 2; ++c) {
      INFO("t = " << t << ", component " << c);
      CHECK(out[c] == doctest::Approx(reference(t, c)).epsilon(1e-6));
    }
  }
  // Keys come back exactly.
  float out[2];
  sample(s, 2.0f, out);
  CHECK(out[0] == 4.0f);
  CHECK(out[1] == 2.0f);
}

TEST_CASE("Animation sampler: CUBICSPLINE reproduces a cubic polynomial from its values and derivatives") {
  // f(t) = t^3 - 2t + 1, f'(t) = 3t^2 - 2: a Hermite segment with tangents f' is f itself.
  auto f = [](double t) { return t * t * t - 2 * t + 1; };
  auto df = [](double t) { return 3 * t * t - 2; };
  AnimationSampler s;
  s.times = {-1.0f, 0.5f, 1.0f, 2.5f};
  s.components = 1;
  s.interpolation = Interpolation::CubicSpline;
  for (float t : s.times) {
    s.values.push_back(static_cast<float>(df(t)));
    s.values.push_back(static_cast<float>(f(t)));
    s.values.push_back(static_cast<float>(df(t)));
  }
  for (double t = -1.0; t <= 2.5; t += 0.0625) {
    INFO("t = " << t);
    CHECK(sample1(s, static_cast<float>(t)) == doctest::Approx(f(t)).epsilon(1e-5).scale(1.0));
  }
}

TEST_CASE("Animation sampler: bad samplers are rejected with the caller's location") {
  AnimationSampler s = scalar_sampler(Interpolation::Linear);
  CHECK(error_of([&] { validate_sampler(s, "anim.gltf: animations[0].samplers[2]"); }).empty());

  AnimationSampler unsorted = s;
  unsorted.times = {0.0f, 2.0f, 1.0f};
  std::string e = error_of([&] { validate_sampler(unsorted, "anim.gltf: animations[0].samplers[2]"); });
  CHECK(e.find("anim.gltf: animations[0].samplers[2]") == 0);
  CHECK(e.find("strictly increasing") != std::string::npos);

  AnimationSampler repeated = s;
  repeated.times = {0.0f, 1.0f, 1.0f};
  CHECK(error_of([&] { validate_sampler(repeated, "w"); }).find("strictly increasing") != std::string::npos);

  AnimationSampler short_values = s;
  short_values.values.pop_back();
  CHECK(error_of([&] { validate_sampler(short_values, "w"); }).find("expected 3 output values") != std::string::npos);

  AnimationSampler cubic = s;
  cubic.interpolation = Interpolation::CubicSpline;  // needs 9 values
  CHECK(error_of([&] { validate_sampler(cubic, "w"); }).find("expected 9") != std::string::npos);
  cubic.times = {0.0f};
  cubic.values = {0, 1, 0};
  CHECK(error_of([&] { validate_sampler(cubic, "w"); }).find("at least 2") != std::string::npos);

  AnimationSampler nan_time = s;
  nan_time.times[1] = std::nanf("");
  CHECK(error_of([&] { validate_sampler(nan_time, "w"); }).find("not finite") != std::string::npos);
  AnimationSampler empty;
  empty.components = 1;
  CHECK(!error_of([&] { validate_sampler(empty, "w"); }).empty());
}

TEST_CASE("Slerp: endpoints are the inputs, the midpoint of a 90 degree turn is 45 degrees") {
  glm::quat a(1, 0, 0, 0);
  glm::quat b = axis_angle(vec3(0, 0, 1), detmath::kPi / 2);
  glm::quat r0 = slerp(a, b, 0.0f), r1 = slerp(a, b, 1.0f);
  CHECK(r0 == a);
  CHECK(r1 == b);
  glm::quat mid = slerp(a, b, 0.5f);
  glm::quat expected = axis_angle(vec3(0, 0, 1), detmath::kPi / 4);
  CHECK(mid.w == doctest::Approx(expected.w).epsilon(1e-7));
  CHECK(mid.z == doctest::Approx(expected.z).epsilon(1e-7));
  CHECK(mid.x == 0.0f);
  CHECK(mid.y == 0.0f);
  CHECK(length(mid) == doctest::Approx(1.0).epsilon(1e-7));
  // A quarter of the way: 22.5 degrees.
  glm::quat quarter = slerp(a, b, 0.25f);
  CHECK(quarter.z == doctest::Approx(std::sin(detmath::kPi / 16)).epsilon(1e-6));
}

TEST_CASE("Slerp: takes the shorter arc, so q and -q give the same rotation") {
  glm::quat a(1, 0, 0, 0);
  glm::quat b = axis_angle(vec3(0, 1, 0), detmath::kPi / 2);
  for (float t : {0.1f, 0.5f, 0.9f}) {
    glm::quat p = slerp(a, b, t), n = slerp(a, -b, t);
    CHECK(p == n);  // -b is negated back exactly before interpolating
  }
  // Halfway to -b is 45 degrees, not 135: w stays cos(22.5 degrees).
  CHECK(slerp(a, -b, 0.5f).w == doctest::Approx(std::cos(detmath::kPi / 8)).epsilon(1e-6));
}

TEST_CASE("Slerp: nearly identical quaternions give a finite unit result between them") {
  glm::quat a = axis_angle(glm::normalize(vec3(1, 2, 3)), 0.7);
  for (double eps : {0.0, 1e-12, 1e-8, 1e-7, 1e-5}) {
    glm::quat b = axis_angle(glm::normalize(vec3(1, 2, 3)), 0.7 + eps);
    glm::quat r = slerp(a, b, 0.5f);
    INFO("eps = " << eps);
    CHECK(std::isfinite(r.w));
    CHECK(std::isfinite(r.x));
    CHECK(length(r) == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(max_difference(r, reference_slerp(a, b, 0.5)) < 1e-6);
  }
  glm::quat r = slerp(a, a, 0.3f);
  CHECK(max_difference(r, reference_slerp(a, a, 0.3)) < 1e-6);
}

TEST_CASE("Slerp: matches an independent double-precision reference on random pairs, unit length") {
  Lcg rng;
  double worst = 0, worst_length = 0;
  for (int i = 0; i < 2000; ++i) {
    glm::quat a(static_cast<float>(rng.next()), static_cast<float>(rng.next()), static_cast<float>(rng.next()),
                static_cast<float>(rng.next()));
    glm::quat b(static_cast<float>(rng.next()), static_cast<float>(rng.next()), static_cast<float>(rng.next()),
                static_cast<float>(rng.next()));
    if (length(a) < 0.1f || length(b) < 0.1f) continue;
    float t = static_cast<float>(rng.next() * 0.5 + 0.5);
    glm::quat r = slerp(a, b, t);
    worst = std::max(worst, max_difference(r, reference_slerp(a, b, t)));
    worst_length = std::max(worst_length, std::abs(static_cast<double>(length(r)) - 1.0));
  }
  CHECK(worst < 1e-6);
  CHECK(worst_length < 2e-7);
}

TEST_CASE("Animation sampler: LINEAR rotations slerp, CUBICSPLINE rotations are normalised") {
  glm::quat b = axis_angle(vec3(1, 0, 0), detmath::kPi / 2);
  AnimationSampler s;
  s.times = {0.0f, 2.0f};
  s.values = {0, 0, 0, 1, b.x, b.y, b.z, b.w};
  s.components = 4;
  glm::quat mid = sample_rotation(s, 1.0f);
  // Component-wise lerp would give w = 0.854 (not unit); slerp gives the 45 degree rotation.
  CHECK(mid.w == doctest::Approx(std::cos(detmath::kPi / 8)).epsilon(1e-6));
  CHECK(mid.x == doctest::Approx(std::sin(detmath::kPi / 8)).epsilon(1e-6));
  CHECK(sample_rotation(s, -1.0f) == glm::quat(1, 0, 0, 0));
  CHECK(sample_rotation(s, 3.0f) == b);

  AnimationSampler c;
  c.times = {0.0f, 2.0f};
  c.components = 4;
  c.interpolation = Interpolation::CubicSpline;
  c.values = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,  //
              0, 0, 0, 0, b.x, b.y, b.z, b.w, 0, 0, 0, 0};
  glm::quat cm = sample_rotation(c, 1.0f);
  CHECK(length(cm) == doctest::Approx(1.0).epsilon(1e-6));
  // With zero tangents the spline at u = 1/2 is the average of the keys: the same direction as
  // nlerp, which for this symmetric case is the 45 degree rotation.
  CHECK(cm.x == doctest::Approx(std::sin(detmath::kPi / 8)).epsilon(1e-6));
}

TEST_CASE("NodePose: local() is T * R * S, or the matrix") {
  NodePose p;
  p.translation = vec3(1, 2, 3);
  p.rotation = axis_angle(vec3(0, 0, 1), detmath::kPi / 2);
  p.scale = vec3(2, 3, 4);
  vec3 x = vec3(p.local() * vec4(1, 1, 1, 1));
  // S: (2, 3, 4); R (90 degrees about z): (-3, 2, 4); T: (-2, 4, 7).
  CHECK(x.x == doctest::Approx(-2.0f));
  CHECK(x.y == doctest::Approx(4.0f));
  CHECK(x.z == doctest::Approx(7.0f));
  p.rotation = p.rotation * 3.0f;  // not unit: normalised first
  vec3 y = vec3(p.local() * vec4(1, 1, 1, 1));
  CHECK(y.x == doctest::Approx(-2.0f));
  p.has_matrix = true;
  p.matrix = mat4(5.0f);
  CHECK(p.local() == mat4(5.0f));
}

TEST_CASE("apply_animation: writes only the animated path of each channel's node") {
  std::vector<NodePose> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].translation = vec3(static_cast<float>(i));
    poses[i].rotation = axis_angle(vec3(0, 1, 0), 0.1 * (i + 1));
    poses[i].scale = vec3(static_cast<float>(i + 2));
    poses[i].weights = {0.25f, 0.75f};
  }
  const std::vector<NodePose> before = poses;
  Animation anim;
  AnimationSampler move;
  move.times = {1.0f, 3.0f};
  move.values = {0, 0, 0, 10, 20, 30};
  move.components = 3;
  AnimationSampler weights;
  weights.times = {0.0f, 1.0f};
  weights.values = {0, 0, 1, 0.5f};
  weights.components = 2;
  anim.samplers = {move, weights};
  anim.channels = {{1, AnimatedPath::Translation, 0}, {2, AnimatedPath::Weights, 1}, {-1, AnimatedPath::Scale, 0}};
  finalise_animation(anim, poses, "anim");
  CHECK(anim.start == 0.0f);
  CHECK(anim.end == 3.0f);

  apply_animation(anim, 2.0f, poses);
  // Node 0: untouched.
  CHECK(poses[0].translation == before[0].translation);
  CHECK(poses[0].rotation == before[0].rotation);
  CHECK(poses[0].scale == before[0].scale);
  CHECK(poses[0].weights == before[0].weights);
  // Node 1: translation only.
  CHECK(poses[1].translation == vec3(5, 10, 15));
  CHECK(poses[1].rotation == before[1].rotation);
  CHECK(poses[1].scale == before[1].scale);
  CHECK(poses[1].weights == before[1].weights);
  // Node 2: weights only (time 2 is past the sampler's last key: held).
  CHECK(poses[2].weights == std::vector<float>{1.0f, 0.5f});
  CHECK(poses[2].translation == before[2].translation);
  CHECK(poses[2].rotation == before[2].rotation);
  CHECK(poses[2].scale == before[2].scale);

  // Before the translation sampler's first key: its first value.
  apply_animation(anim, 0.5f, poses);
  CHECK(poses[1].translation == vec3(0));
  CHECK(poses[2].weights == std::vector<float>{0.5f, 0.25f});
}

TEST_CASE("finalise_animation: rejects channels that do not fit their nodes or samplers") {
  std::vector<NodePose> poses(2);
  poses[1].has_matrix = true;
  AnimationSampler t3;
  t3.times = {0.0f, 1.0f};
  t3.values = {0, 0, 0, 1, 1, 1};
  t3.components = 3;
  auto error_for = [&](std::vector<AnimationChannel> channels) {
    Animation a;
    a.samplers = {t3};
    a.channels = std::move(channels);
    return error_of([&] { finalise_animation(a, poses, "f.gltf: animations[0]"); });
  };
  CHECK(error_for({{0, AnimatedPath::Translation, 0}}).empty());
  CHECK(error_for({{5, AnimatedPath::Translation, 0}}).find("f.gltf: animations[0].channels[0]") == 0);
  CHECK(error_for({{0, AnimatedPath::Translation, 3}}).find("sampler 3 does not exist") != std::string::npos);
  CHECK(error_for({{0, AnimatedPath::Rotation, 0}}).find("needs 4 components") != std::string::npos);
  CHECK(error_for({{0, AnimatedPath::Weights, 0}}).find("no morph targets") != std::string::npos);
  CHECK(error_for({{1, AnimatedPath::Scale, 0}}).find("has a matrix") != std::string::npos);
  std::string twice = error_for({{0, AnimatedPath::Scale, 0}, {0, AnimatedPath::Scale, 0}});
  CHECK(twice.find("channels[1]") != std::string::npos);
  CHECK(twice.find("already animated") != std::string::npos);
  CHECK(error_for({{0, AnimatedPath::Scale, 0}, {0, AnimatedPath::Translation, 0}}).empty());

  Animation zero_rotation;
  AnimationSampler r;
  r.times = {0.0f};
  r.values = {0, 0, 0, 0};
  r.components = 4;
  zero_rotation.samplers = {r};
  zero_rotation.channels = {{0, AnimatedPath::Rotation, 0}};
  CHECK(error_of([&] { finalise_animation(zero_rotation, poses, "z"); }).find("zero quaternion") != std::string::npos);
}

TEST_CASE("Node world matrices: parents compose before children, cycles are rejected") {
  std::vector<NodePose> poses(3);
  poses[0].translation = vec3(1, 0, 0);
  poses[1].scale = vec3(2);
  poses[2].translation = vec3(0, 1, 0);
  // Node 2's parent is 1, whose parent is 0; listed child-first on purpose.
  std::vector<int> parents = {-1, 0, 1};
  std::vector<mat4> world = node_world_matrices(poses, parents, "w");
  vec3 origin2 = vec3(world[2] * vec4(0, 0, 0, 1));
  CHECK(origin2 == vec3(1, 2, 0));
  std::vector<int> reversed_parents = {1, 2, -1};  // 0 under 1 under 2
  world = node_world_matrices(poses, reversed_parents, "w");
  CHECK(vec3(world[0] * vec4(0, 0, 0, 1)) == vec3(2, 1, 0));

  std::vector<int> cycle = {1, 0, -1};
  CHECK(error_of([&] { node_world_matrices(poses, cycle, "c.gltf"); }).find("cycle") != std::string::npos);
  std::vector<int> missing = {-1, 7, -1};
  CHECK(error_of([&] { node_world_matrices(poses, missing, "c.gltf"); }).find("parent 7") != std::string::npos);
}
