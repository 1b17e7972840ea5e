// Scene builders and a naive reference solver for the gi tests.
//
// reference_solve() is the oracle: the equations of gi/solver.h written literally (normalised
// directions, g_ij from gi/form_factor.h's formula, ir_k from the d_k directions built with
// trigonometry), evaluated in double, one emitter at a time. It shares no code with the solver.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

#include "core/math.h"
#include "gi/group_dependencies.h"
#include "gi/sample.h"
#include "gi/solver.h"

namespace pbgi::gi::test {

// doctest::Approx adds its scale (default 1) to the magnitude, which makes small values pass
// anything; this is a purely relative comparison (expected must be non-zero).
inline doctest::Approx approx_rel(double expected, double relative) {
  return doctest::Approx(expected).epsilon(relative).scale(0);
}

struct Ir3 {
  dvec3 ir[3];
  dvec3 along_normal() const { return (ir[0] + ir[1] + ir[2]) / 3.0; }
};

// A right-handed frame around a unit normal.
inline void set_frame(Sample& s, vec3 normal) {
  s.normal = glm::normalize(normal);
  const vec3 helper = std::fabs(s.normal.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0);
  s.tangent = glm::normalize(glm::cross(helper, s.normal));
  s.bitangent = glm::cross(s.normal, s.tangent);
}

// A rectangle centre +- half_u +- half_v split into nu x nv equal cells, one sample per cell
// centre. The normal is normalize(half_u x half_v); tangent along half_u.
inline void add_quad(std::vector<Sample>& out, vec3 centre, vec3 half_u, vec3 half_v, int nu, int nv,
                     const Sample& material) {
  const vec3 t = glm::normalize(half_u);
  const vec3 n = glm::normalize(glm::cross(half_u, half_v));
  const float cell_area = 4.0f * glm::length(glm::cross(half_u, half_v)) / float(nu * nv);
  for (int y = 0; y < nv; ++y)
    for (int x = 0; x < nu; ++x) {
      Sample s = material;
      const float fu = (2.0f * x + 1.0f) / nu - 1.0f, fv = (2.0f * y + 1.0f) / nv - 1.0f;
      s.position = centre + fu * half_u + fv * half_v;
      s.normal = n;
      s.tangent = t;
      s.bitangent = glm::cross(n, t);
      s.area = cell_area;
      out.push_back(s);
    }
}

// Uniform float in [0, 1) as a pure function of (seed, index): splitmix64.
inline float hash01(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);
}

// n samples at random positions in [-1,1]^3 with random frames, areas, colours and shadow
// intensities; about one in five emits. Exercises front and back transfer in every direction.
inline std::vector<Sample> random_scene(int n, std::uint64_t seed) {
  std::vector<Sample> out(n);
  for (int i = 0; i < n; ++i) {
    const auto u = [&](int k) { return hash01(seed, static_cast<std::uint64_t>(i) * 16 + k); };
    Sample& s = out[i];
    s.position = vec3(2 * u(0) - 1, 2 * u(1) - 1, 2 * u(2) - 1);
    vec3 normal(2 * u(3) - 1, 2 * u(4) - 1, 2 * u(5) - 1);
    if (glm::length(normal) < 0.1f) normal = vec3(0, 0, 1);
    set_frame(s, normal);
    s.area = 0.002f + 0.02f * u(6);
    s.reflectance = vec3(u(7), u(8), u(9)) * 0.9f;
    s.shadow = u(10);
    if (u(11) < 0.2f) s.emission = vec3(u(12), u(13), u(14)) * 5.0f;
  }
  return out;
}

// The inside of the unit cube [0,1]^3, n x n samples per face, all facing inward.
inline std::vector<Sample> inward_cube(int n, const Sample& material) {
  std::vector<Sample> out;
  const float h = 0.5f;
  add_quad(out, {h, h, 0}, {h, 0, 0}, {0, h, 0}, n, n, material);  // floor, +z
  add_quad(out, {h, h, 1}, {0, h, 0}, {h, 0, 0}, n, n, material);  // ceiling, -z
  add_quad(out, {0, h, h}, {0, h, 0}, {0, 0, h}, n, n, material);  // x = 0, +x
  add_quad(out, {1, h, h}, {0, 0, h}, {0, h, 0}, n, n, material);  // x = 1, -x
  add_quad(out, {h, 0, h}, {0, 0, h}, {h, 0, 0}, n, n, material);  // y = 0, +y
  add_quad(out, {h, 1, h}, {h, 0, 0}, {0, 0, h}, n, n, material);  // y = 1, -y
  return out;
}

// The d_k of gi/solver.h in world space, from trigonometry (independent of the basis constants).
inline dvec3 reference_direction(const Sample& s, int k) {
  const double phi = k * 2.0 * std::numbers::pi / 3.0;
  const dvec3 t(s.tangent), b(s.bitangent), n(s.normal);
  return std::sin(std::numbers::pi / 4) * (std::cos(phi) * t + std::sin(phi) * b) + std::cos(std::numbers::pi / 4) * n;
}

// One Jacobi step of the literal equations in double; a receiver of group g takes emitter j's B
// times dependencies(g, group_j) (gi/group_dependencies.h).
inline std::vector<Ir3> reference_step(const std::vector<Sample>& samples, const std::vector<Ir3>& current,
                                       const GroupDependencies& dependencies = {}) {
  const std::size_t n = samples.size();
  std::vector<Ir3> next(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& ri = samples[i];
    dvec3 d[3];
    for (int k = 0; k < 3; ++k) d[k] = reference_direction(ri, k);
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Sample& ej = samples[j];
      const dvec3 v = dvec3(ej.position) - dvec3(ri.position);
      const double r2 = glm::dot(v, v);
      if (r2 == 0) continue;
      const dvec3 vhat = v / std::sqrt(r2);
      const double ci = glm::dot(dvec3(ri.normal), vhat);
      if (ci <= 0) continue;
      const double cj = glm::dot(dvec3(ej.normal), vhat);
      const dvec3 rj = current[j].along_normal();
      const dvec3 B = double(dependencies(ri.group, ej.group)) *
                      (cj < 0 ? dvec3(ej.emission) + dvec3(ej.reflectance) * rj : -double(ej.shadow) * rj);
      const double cos_j = cj < 0 ? -cj : cj;
      const double g = ej.area * cos_j / (std::numbers::pi * r2 + ej.area);
      for (int k = 0; k < 3; ++k) next[i].ir[k] += B * g * std::sqrt(2.0) * glm::dot(d[k], vhat);
    }
  }
  return next;
}

inline std::vector<Ir3> reference_solve(const std::vector<Sample>& samples, int iterations,
                                        std::vector<Ir3> current = {}, const GroupDependencies& dependencies = {}) {
  if (current.empty()) current.resize(samples.size());
  for (int it = 0; it < iterations; ++it) current = reference_step(samples, current, dependencies);
  return current;
}

// Form-factor row sums F_i = sum_j g_ij c_i (the irradiance along n_i from unit B everywhere).
inline std::vector<double> form_factor_row_sums(const std::vector<Sample>& samples) {
  std::vector<Sample> unit = samples;
  for (Sample& s : unit) {
    s.emission = vec3(1);
    s.reflectance = vec3(0);
    s.shadow = 0;
  }
  const std::vector<Ir3> direct = reference_solve(unit, 1);
  std::vector<double> sums(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) sums[i] = direct[i].along_normal().x;
  return sums;
}

inline std::vector<Ir3> to_reference(const std::vector<SampleIrradiance>& values) {
  std::vector<Ir3> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    for (int k = 0; k < 3; ++k) out[i].ir[k] = dvec3(values[i].ir[k]);
  return out;
}

// max over samples, k and channels of |a - b|, and of |b|.
inline double max_abs_difference(const std::vector<SampleIrradiance>& a, const std::vector<Ir3>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(double(a[i].ir[k][c]) - b[i].ir[k][c]));
  return worst;
}
inline double max_abs(const std::vector<Ir3>& b) {
  double m = 0;
  for (const Ir3& x : b)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) m = std::max(m, std::fabs(x.ir[k][c]));
  return m;
}

inline bool bit_identical(const std::vector<SampleIrradiance>& a, const std::vector<SampleIrradiance>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(SampleIrradiance)) == 0;
}

// Some previous irradiance, so that iteration 1 already has reflected and negative light.
inline std::vector<SampleIrradiance> some_initial(std::size_t n) {
  std::vector<SampleIrradiance> initial(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) initial[i].ir[k] = vec3(hash01(7, i * 3 + k), 0.5f, 2 * hash01(8, i * 3 + k));
  return initial;
}

// The samples with groups 0, 1, ..., groups - 1 in runs of 20 (longer than an emitter block of 8,
// so that whole blocks of one group exist and can be skipped).
inline std::vector<Sample> with_groups(std::vector<Sample> samples, std::uint32_t groups) {
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i].group = static_cast<std::uint32_t>(i / 20) % groups;
  return samples;
}

// Three groups: 0 sees everything, 1 sees group 0 at 25 % and itself fully, 2 sees only itself
// at 60 %.
inline GroupDependencies mixed_dependencies() {
  GroupDependencies d;
  d.groups = 3;
  d.weight = {1.0f, 1.0f, 1.0f,  //
              0.25f, 1.0f, 0.0f,  //
              0.0f, 0.0f, 0.6f};
  return d;
}

}  // namespace pbgi::gi::test
