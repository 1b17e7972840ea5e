// The final gather at render vertices (shading/renderer.h solve_scene): when a scene has more
// vertices than solve samples, every vertex gathers from the solved subset, by brute force or
// through the cluster tree, chosen on the pairs it would evaluate (uses_hierarchy). Oracle: the
// brute-force gather (--solver brute); the tree's gather must be within the hierarchy's stated
// error of it (tests/gi/hierarchy_test.cpp: at most 1 % RMS, 8 % max of the mean), on a flat
// scene (the Cornell box) and a curved one (a dense sphere inside it).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "core/thread_pool.h"
#include "gi/irradiance_error.h"
#include "scenes/default_scene.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

using Solver = shading::RenderSettings::Solver;

// The Cornell box with one more primitive in it, of a 0.7 grey diffuse material, given its
// bounds' centre and diagonal length: a receiver with many more vertices than the solve has samples.
template <class Make>
scenes::Scene cornell_with(const Make& make) {
  scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  const scenes::Bounds bounds = scene.bounds();
  scenes::Primitive added = make(0.5f * (bounds.lo + bounds.hi), glm::length(bounds.hi - bounds.lo));
  added.material = static_cast<std::uint32_t>(scene.materials.size());
  scene.materials.push_back(scenes::plain_material(added.name, vec3(0.7f), 0.0f, 0.8f));
  scene.primitives.push_back(std::move(added));
  return scene;
}

// A UV sphere of (rings x 2 rings) quads around `centre`, radius a tenth of the box's diagonal
scenes::Primitive sphere(vec3 centre, float diagonal, int rings) {
  scenes::Primitive p;
  p.name = "sphere";
  const float radius = 0.1f * diagonal;
  const int segments = 2 * rings;
  const float pi = 3.14159265358979f;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      const float theta = pi * static_cast<float>(r) / static_cast<float>(rings);
      const float phi = 2.0f * pi * static_cast<float>(s) / static_cast<float>(segments);
      const vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      p.positions.push_back(centre + radius * n);
      p.normals.push_back(n);
      p.tangents.push_back(vec4(-std::sin(phi), 0.0f, std::cos(phi), 1.0f));
    }
  const auto vertex = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      // Counter-clockwise seen from outside
      const std::uint32_t a = vertex(r, s), b = vertex(r + 1, s), c = vertex(r + 1, s + 1), d = vertex(r, s + 1);
      p.indices.insert(p.indices.end(), {a, d, c, a, c, b});
    }
  return p;
}

// A square table top facing up (+y) at `centre`, side a quarter of the diagonal, n x n quads
scenes::Primitive plate(vec3 centre, float diagonal, int n) {
  scenes::Primitive p;
  p.name = "plate";
  const float half = 0.125f * diagonal;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const float u = -half + 2.0f * half * static_cast<float>(i) / static_cast<float>(n);
      const float v = -half + 2.0f * half * static_cast<float>(j) / static_cast<float>(n);
      p.positions.push_back(centre + vec3(u, 0.0f, v));
      p.normals.push_back(vec3(0.0f, 1.0f, 0.0f));
      p.tangents.push_back(vec4(1.0f, 0.0f, 0.0f, 1.0f));
    }
  const auto vertex = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      // Counter-clockwise seen from above
      const std::uint32_t a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      p.indices.insert(p.indices.end(), {a, d, c, a, c, b});
    }
  return p;
}

shading::SolvedScene solved_with(const scenes::Scene& scene, std::size_t samples, Solver solver, ThreadPool& pool) {
  shading::RenderSettings settings;
  settings.width = 64;
  settings.height = 64;
  settings.target_samples = samples;
  settings.solver = solver;
  return shading::solve_scene(scene, settings, pool);
}

bool same_bits(std::span<const gi::SampleIrradiance> a, std::span<const gi::SampleIrradiance> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(gi::SampleIrradiance)) == 0;
}

// The vertices' irradiance against the oracle's: lit, and within the hierarchy's error
void check_within_hierarchy_error(const shading::SolvedScene& oracle, const shading::SolvedScene& tree) {
  REQUIRE(oracle.irradiance.size() == tree.irradiance.size());
  const std::size_t vertices = oracle.sampled.light_sample_begin;
  double mean = 0;
  for (std::size_t i = 0; i < vertices; ++i) mean += gi::received_along_normal(oracle.irradiance[i]).x;
  REQUIRE(mean / static_cast<double>(vertices) > 0.01);  // the vertices are lit
  const gi::IrradianceError e = gi::irradiance_error(oracle.irradiance, tree.irradiance, vertices);
  MESSAGE(vertices << " vertices from " << oracle.sampled.solve_samples.size() << " samples: RMS " << 100 * e.rms
                   << " %, max " << 100 * e.max << " % of the mean");
  CHECK(e.rms <= 0.01);
  CHECK(e.max <= 0.08);
  CHECK_FALSE(same_bits(oracle.irradiance, tree.irradiance));  // the tree's far field did the work
}

}  // namespace

TEST_CASE("Vertex gather: the automatic choice counts the gather's pairs, not only the solve's samples") {
  CHECK_FALSE(shading::uses_hierarchy(Solver::automatic, 4000, 4000));
  CHECK(shading::uses_hierarchy(Solver::automatic, 8192, 8192));  // the solve's threshold as before
  CHECK_FALSE(shading::uses_hierarchy(Solver::automatic, 16000, 4000));
  CHECK(shading::uses_hierarchy(Solver::automatic, 1'000'000, 4000));  // a million vertices from 4 000 samples
  CHECK(shading::uses_hierarchy(Solver::hierarchy, 10, 10));
  CHECK_FALSE(shading::uses_hierarchy(Solver::brute_force, 1'000'000, 100'000));
}

TEST_CASE("Vertex gather: a dense flat mesh gathers through the tree within the hierarchy's error of brute force") {
  const scenes::Scene scene = cornell_with([](vec3 centre, float diagonal) {
    return plate(centre - vec3(0.0f, 0.15f * diagonal, 0.0f), diagonal, 120);  // 14 641 plate vertices
  });
  ThreadPool pool(2);
  const shading::SolvedScene brute = solved_with(scene, 3000, Solver::brute_force, pool);
  REQUIRE_FALSE(brute.sampled.solve_samples.empty());  // a subset is solved, the vertices gather
  const shading::SolvedScene tree = solved_with(scene, 3000, Solver::hierarchy, pool);
  check_within_hierarchy_error(brute, tree);
}

TEST_CASE("Vertex gather: the automatic solver gathers a dense curved mesh through the tree, after a brute-force solve") {
  const scenes::Scene scene = cornell_with([](vec3 centre, float diagonal) { return sphere(centre, diagonal, 96); });
  // (18 721 sphere vertices)
  ThreadPool pool(2);
  const shading::SolvedScene automatic = solved_with(scene, 4000, Solver::automatic, pool);
  const shading::SolvedScene brute = solved_with(scene, 4000, Solver::brute_force, pool);
  const std::size_t receivers = automatic.sampled.light_sample_begin;
  const std::size_t sources = automatic.sampled.solve_samples.size();
  REQUIRE(sources > 0);
  REQUIRE(sources < shading::kHierarchyFromSamples);  // the solve is brute force ...
  REQUIRE(std::uint64_t{receivers} * sources >= shading::kHierarchyFromPairs);  // ... the gather is not
  CHECK(same_bits(automatic.solve_irradiance, brute.solve_irradiance));
  check_within_hierarchy_error(brute, automatic);
  // And the tree's gather is the same bits for any thread count
  ThreadPool one(1);
  CHECK(same_bits(solved_with(scene, 4000, Solver::automatic, one).irradiance, automatic.irradiance));
}
