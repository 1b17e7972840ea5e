// Normal maps through the three values (slides 20 and 23, gi/irradiance_basis.h): in a real
// scene, where emitters fill the hemisphere and the clamped cosine matters, the closed-form
// coefficients of a tilted normal against a direct gather along that normal.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <numbers>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/irradiance_basis.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "gi_test_util.h"
#include "scenes/default_scene.h"
#include "scenes/tangent_generation.h"

namespace pbgi::gi {
namespace {
using namespace test;

void ignore(const std::string&) {}

// irradiance_along(ir, tilted) against the brute-force gather of a receiver whose normal is tilted
// by `tilt_deg` (six azimuths), at every 20th surface sample of the Cornell box (green channel):
// the RMS of the error relative to the RMS of the gathered values, and the 90th percentile of
// the error relative to each receiver's own irradiance.
struct TiltError {
  double relative_rms = 0, p90 = 0;
};

TiltError tilt_error(double tilt_deg) {
  ThreadPool pool(2);
  const scenes::Scene scene = scenes::load_default_scene(ignore, {});
  const SampledScene sampled = place_samples(scene, 1500, scene.lights);
  const SolveResult solved = solve(sampled.samples, SolveOptions{}, pool);
  std::vector<Sample> receivers;
  std::vector<vec3> tilted_ts;
  std::vector<std::size_t> origin;
  const double theta = tilt_deg * std::numbers::pi / 180;
  for (std::size_t i = 0; i < sampled.light_sample_begin; i += 20) {
    const Sample& s = sampled.samples[i];
    if (glm::dot(s.emission, s.emission) > 0) continue;
    for (int a = 0; a < 6; ++a) {
      const double phi = a * std::numbers::pi / 3 + 0.2;
      const vec3 d_ts(vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
      Sample r = s;
      set_frame(r, s.tangent * d_ts.x + s.bitangent * d_ts.y + s.normal * d_ts.z);
      receivers.push_back(r);
      tilted_ts.push_back(d_ts);
      origin.push_back(i);
    }
  }
  const std::vector<SampleIrradiance> direct = gather_at(receivers, sampled.samples, solved.irradiance, pool);
  double err2 = 0, ref2 = 0;
  std::vector<double> relative;
  for (std::size_t r = 0; r < receivers.size(); ++r) {
    const SampleIrradiance& own = solved.irradiance[origin[r]];
    const double predicted = irradiance_along(own.ir, tilted_ts[r]).y;
    const double gathered = received_along_normal(direct[r]).y;
    err2 += (predicted - gathered) * (predicted - gathered);
    ref2 += gathered * gathered;
    const double reference = received_along_normal(own).y;
    if (reference > 1e-3) relative.push_back(std::fabs(predicted - gathered) / reference);
  }
  std::sort(relative.begin(), relative.end());
  return {std::sqrt(err2 / ref2), relative[relative.size() * 9 / 10]};
}

TEST_CASE("Normal maps: a flat normal gives exactly the average of the three values") {
  const vec3 ir[3] = {vec3(1, 2, 3), vec3(0.5f, -0.25f, 4), vec3(7, 0, 1)};
  const vec3 e = irradiance_along(ir, vec3(0, 0, 1));
  const vec3 average = (ir[0] + ir[1] + ir[2]) / 3.0f;
  for (int c = 0; c < 3; ++c) CHECK(e[c] == doctest::Approx(average[c]).epsilon(1e-6));
}

// Measured (1500 samples): relative RMS 0.020 at 10 degrees, 0.064 at 20, 0.19 at 40; 90th
// percentile of the per-receiver error 0.086, 0.24, 0.73. The error grows with the tilt: the
// linear model cannot clamp emitters that fall below the tilted horizon, and receivers next to
// the area light or in corners see near-field emitters whose disk transfer changes fast with the
// normal. The bounds leave about 40 % margin.
TEST_CASE("Normal maps: tilted normals are within a stated error of a direct gather along them") {
  const TiltError e10 = tilt_error(10), e20 = tilt_error(20), e40 = tilt_error(40);
  MESSAGE("relative RMS: 10 deg " << e10.relative_rms << ", 20 deg " << e20.relative_rms << ", 40 deg " << e40.relative_rms);
  MESSAGE("90th percentile: 10 deg " << e10.p90 << ", 20 deg " << e20.p90 << ", 40 deg " << e40.p90);
  CHECK(e10.relative_rms < 0.03);
  CHECK(e20.relative_rms < 0.09);
  CHECK(e40.relative_rms < 0.27);
  CHECK(e10.p90 < 0.12);
  CHECK(e10.relative_rms < e20.relative_rms);
  CHECK(e20.relative_rms < e40.relative_rms);
}

// A mirror seam (uvs mirrored in u at x = 0, as NormalTangentMirrorTest's spheres are): MikkTSpace
// splits the seam's vertices, and the two samples at one point have opposite tangents. They
// gather the same light, each in its own frame; what the shader reads, the irradiance along a
// world direction, must then agree: the three values are matched across the seam.
TEST_CASE("Normal maps: samples split at a mirrored uv seam give the same irradiance along any direction") {
  ThreadPool pool(2);
  scenes::Scene scene;
  scenes::Primitive plane;
  const int n = 8;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = -1 + 2.0f * i / n, z = -1 + 2.0f * j / n;
      plane.positions.push_back(vec3(x, 0, z));
      plane.normals.push_back(vec3(0, 1, 0));
    }
  plane.uvs.resize(1);
  for (const vec3& p : plane.positions) plane.uvs[0].push_back(vec2(std::fabs(p.x), p.z));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      plane.indices.insert(plane.indices.end(), {a, d, c, a, c, b});  // counter-clockwise seen from +y
    }
  const auto corners = scenes::generate_corner_tangents(plane.positions, plane.normals, plane.uvs[0], plane.indices);
  const auto split = scenes::split_vertices_by_tangent(
      plane.indices, corners, scenes::generate_tangents(plane.positions, plane.normals, plane.uvs[0], plane.indices));
  scenes::Primitive seamed;
  for (std::uint32_t v : split.source) {
    seamed.positions.push_back(plane.positions[v]);
    seamed.normals.push_back(plane.normals[v]);
  }
  seamed.tangents = split.tangents;
  seamed.indices = split.indices;
  scene.primitives.push_back(seamed);
  scene.materials.push_back(scenes::plain_material("grey", vec3(0.5f), 0, 1));
  // An area light above and to one side, so the light is not symmetric about the seam.
  scenes::Primitive light;
  light.positions = {vec3(0.3f, 1, -0.5f), vec3(0.9f, 1, -0.5f), vec3(0.9f, 1, 0.2f), vec3(0.3f, 1, 0.2f)};
  light.normals.assign(4, vec3(0, -1, 0));
  light.tangents.assign(4, vec4(1, 0, 0, 1));
  light.indices = {0, 1, 2, 0, 2, 3};
  light.material = 1;
  scene.primitives.push_back(light);
  scene.materials.push_back(scenes::plain_material("light", vec3(0), 0, 1, vec3(3)));
  const SampledScene sampled = place_samples(scene, 0, {});
  const SolveResult solved = solve(sampled.samples, SolveOptions{}, pool);
  // Pairs of samples at the same position and normal with different tangent frames.
  std::map<std::tuple<float, float, float>, std::vector<std::size_t>> at;
  for (std::size_t i = 0; i < sampled.light_sample_begin; ++i) {
    const vec3 p = sampled.samples[i].position;
    at[{p.x, p.y, p.z}].push_back(i);
  }
  int pairs = 0;
  double worst = 0;
  for (const auto& [key, ids] : at)
    for (std::size_t a = 0; a < ids.size(); ++a)
      for (std::size_t b = a + 1; b < ids.size(); ++b) {
        const Sample& sa = sampled.samples[ids[a]];
        const Sample& sb = sampled.samples[ids[b]];
        if (glm::dot(sa.normal, sb.normal) < 0.9999f) continue;
        if (glm::dot(sa.tangent, sb.tangent) > 0.999f && glm::dot(sa.bitangent, sb.bitangent) > 0.999f) continue;
        ++pairs;
        const double scale = std::max(1e-6, double(received_along_normal(solved.irradiance[ids[a]]).y));
        // World directions around the normal: the normal itself and 30 degrees off it.
        for (int k = 0; k < 7; ++k) {
          const double phi = k * 2 * std::numbers::pi / 6, theta = k == 0 ? 0.0 : std::numbers::pi / 6;
          const vec3 t = sa.tangent, bt = sa.bitangent, n = sa.normal;
          const vec3 d = t * float(std::sin(theta) * std::cos(phi)) + bt * float(std::sin(theta) * std::sin(phi)) +
                         n * float(std::cos(theta));
          auto along = [&](const Sample& s, const SampleIrradiance& ir) {
            return irradiance_along(ir.ir, vec3(glm::dot(d, s.tangent), glm::dot(d, s.bitangent), glm::dot(d, s.normal))).y;
          };
          const double ea = along(sa, solved.irradiance[ids[a]]), eb = along(sb, solved.irradiance[ids[b]]);
          worst = std::max(worst, std::fabs(ea - eb) / scale);
        }
      }
  MESSAGE(pairs << " split seam vertex pairs, worst relative difference " << worst);
  CHECK(pairs == n + 1);  // every seam vertex was split once
  CHECK(worst < 1e-3);
}

}  // namespace
}  // namespace pbgi::gi
