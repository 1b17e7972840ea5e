// Proxy meshes (gi/proxy_mesh.h), up-sampling (gi/proxy_upsampling.h) and proxy placement
// (gi/proxy_placement.h): decimation, nearest-triangle barycentrics, re-orientation through the
// three values, validity under deformation, and GI quality against GI on the render vertices.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/hierarchical_solver.h"
#include "gi/light_samples.h"
#include "gi/proxy_placement.h"
#include "gi/sample_placement.h"
#include "gi_test_util.h"
#include "scenes/gltf_loader.h"

namespace pbgi::gi {
namespace {
using namespace test;

void ignore(const std::string&) {}

// A height field z = bump(x, y) on an n x n grid over [-1, 1]^2, with its vertices split in two
// along x = 0 (a uv seam: same positions, separate vertices), normals from the analytic gradient.
scenes::Primitive bumpy_grid(int n, float bump) {
  scenes::Primitive p;
  auto height = [&](float x, float y) { return bump * (1 - x * x) * (1 - y * y); };
  auto index = [&](int i, int j, int side) { return static_cast<std::uint32_t>((side * (n + 1) + j) * (n + 1) + i); };
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const float x = -1 + 2.0f * i / n, y = -1 + 2.0f * j / n;
        p.positions.push_back(vec3(x, y, height(x, y)));
        const vec3 normal = glm::normalize(vec3(2 * bump * x * (1 - y * y), 2 * bump * y * (1 - x * x), 1));
        p.normals.push_back(normal);
        p.tangents.push_back(vec4(glm::normalize(vec3(1, 0, 0) - normal * normal.x), 1));
      }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int side = 2 * i < n ? 0 : 1;  // left half uses the first copy, right half the second
      const std::uint32_t a = index(i, j, side), b = index(i + 1, j, side), c = index(i + 1, j + 1, side),
                          d = index(i, j + 1, side);
      p.indices.insert(p.indices.end(), {a, b, c, a, c, d});
    }
  return p;
}

TEST_CASE("Proxy mesh: the simplifier keeps about the ratio of triangles, on render vertices, across a seam") {
  const scenes::Primitive grid = bumpy_grid(24, 0.3f);
  const std::size_t triangles = grid.indices.size() / 3;
  const ProxyMesh quarter = simplify_proxy(grid, 0.25f);
  CHECK(quarter.indices.size() / 3 <= triangles / 4 + 2);
  CHECK(quarter.indices.size() / 3 >= triangles / 8);
  for (std::size_t j = 0; j < quarter.vertices.size(); ++j) {
    CHECK(quarter.vertices[j] < grid.positions.size());
    if (j > 0) CHECK(quarter.vertices[j] > quarter.vertices[j - 1]);
  }
  for (std::uint32_t i : quarter.indices) CHECK(i < quarter.vertices.size());
  // The seam's copies are welded: no two proxy vertices share a position.
  for (std::size_t a = 0; a < quarter.vertices.size(); ++a)
    for (std::size_t b = a + 1; b < quarter.vertices.size(); ++b)
      CHECK(grid.positions[quarter.vertices[a]] != grid.positions[quarter.vertices[b]]);
  // Ratio 1 keeps every triangle; the area is the render mesh's.
  const ProxyMesh all = simplify_proxy(grid, 1.0f);
  CHECK(all.indices.size() == grid.indices.size());
  double render_area = 0, proxy_area = 0;
  for (std::size_t t = 0; t < grid.indices.size(); t += 3)
    render_area += 0.5 * glm::length(glm::cross(grid.positions[grid.indices[t + 1]] - grid.positions[grid.indices[t]],
                                                grid.positions[grid.indices[t + 2]] - grid.positions[grid.indices[t]]));
  for (float a : proxy_vertex_areas(all, grid.positions)) proxy_area += a;
  CHECK(proxy_area == approx_rel(render_area, 1e-5));
  // The same input gives the same proxy.
  const ProxyMesh again = simplify_proxy(grid, 0.25f);
  CHECK(again.indices == quarter.indices);
  CHECK(again.vertices == quarter.vertices);
}

TEST_CASE("Up-sampling: barycentrics of the nearest proxy triangle reproduce the point on it") {
  ThreadPool pool(3);
  const scenes::Primitive grid = bumpy_grid(16, 0.0f);  // flat: every render vertex lies on the proxy
  const ProxyMesh proxy = simplify_proxy(grid, 0.1f);
  REQUIRE(proxy.indices.size() >= 3);
  const Upsampling up = find_upsampling(grid.positions, grid.normals, proxy, pool);
  REQUIRE(up.triangle.size() == grid.positions.size());
  for (std::size_t v = 0; v < grid.positions.size(); ++v) {
    const vec3 w = up.barycentric[v];
    CHECK(w.x >= 0);
    CHECK(w.y >= 0);
    CHECK(w.z >= 0);
    CHECK(w.x + w.y + w.z == doctest::Approx(1.0).epsilon(1e-5));
    vec3 q(0);
    for (int c = 0; c < 3; ++c) q += grid.positions[proxy.vertices[proxy.indices[3 * up.triangle[v] + c]]] * w[c];
    CHECK(glm::length(q - grid.positions[v]) < 1e-5f);
  }
  // The thread count does not change the result.
  ThreadPool one(1);
  const Upsampling serial = find_upsampling(grid.positions, grid.normals, proxy, one);
  CHECK(serial.triangle == up.triangle);
  CHECK(std::memcmp(serial.barycentric.data(), up.barycentric.data(), up.barycentric.size() * sizeof(vec3)) == 0);
}

// One emitter in front of receivers with different frames: the three values are exact there
// (no clamping), so re-orientation must reproduce a direct gather in the other frame.
TEST_CASE("Up-sampling: re-oriented values equal a gather in the new frame (slide 20)") {
  ThreadPool pool(1);
  Sample emitter;
  emitter.position = vec3(0.4f, 0.3f, 2.0f);
  set_frame(emitter, vec3(-0.1f, -0.2f, -1.0f));
  emitter.area = 0.05f;
  emitter.emission = vec3(1, 2, 3);
  Sample from, to;
  from.position = to.position = vec3(0);
  set_frame(from, vec3(0.1f, 0.0f, 1.0f));
  set_frame(to, vec3(-0.3f, 0.25f, 0.9f));
  // Rotate `to`'s tangent about its normal so the frames differ in azimuth too.
  const float a = 0.7f;
  const vec3 t = to.tangent * std::cos(a) + to.bitangent * std::sin(a);
  to.bitangent = glm::cross(to.normal, t);
  to.tangent = t;
  const std::vector<Sample> emitters = {emitter};
  const std::vector<SampleIrradiance> solved(1);  // an emitter's own irradiance does not matter here
  const std::vector<Sample> receivers = {from, to};
  const std::vector<SampleIrradiance> direct = gather_at(receivers, emitters, solved, pool);
  const SampleIrradiance same = reoriented(direct[0], from, from);
  const SampleIrradiance moved = reoriented(direct[0], from, to);
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) {
      CHECK(same.ir[k][c] == approx_rel(direct[0].ir[k][c], 1e-5));
      CHECK(moved.ir[k][c] == approx_rel(direct[1].ir[k][c], 1e-4));
    }
}

// The Duck lit by the default light: GI on every render vertex (the reference, solved once)
// against GI on proxies, up-sampled; area-weighted relative RMS of the three values.
struct DuckGi {
  double relative_rms = 0;
  std::size_t proxy_samples = 0, render_samples = 0;
};

std::vector<DuckGi> duck_proxy_errors(std::initializer_list<float> ratios) {
  ThreadPool pool(2);
  const scenes::Scene scene =
      scenes::load_gltf_file(PBGI_ASSETS_DIR "/khronos/Duck/glTF-Binary/Duck.glb", ignore, {});
  const std::vector<scenes::Light> lights = {default_light()};
  SolveOptions options;
  const SampledScene direct = place_samples(scene, 0, lights);
  HierarchicalSolver solver;
  const std::vector<SampleIrradiance> reference = solver.solve(direct.samples, options, pool).irradiance;
  std::vector<DuckGi> out;
  for (float ratio : ratios) {
    const SampledScene proxied = place_proxy_samples(scene, ratio, lights, pool);
    HierarchicalSolver proxy_solver;
    const std::vector<SampleIrradiance> up =
        upsample_to_vertices(proxied, proxy_solver.solve(proxied.solve_samples, options, pool).irradiance);
    REQUIRE(up.size() == reference.size());
    double err = 0, norm = 0;
    for (std::size_t i = 0; i < direct.light_sample_begin; ++i)
      for (int k = 0; k < 3; ++k) {
        const vec3 d = up[i].ir[k] - reference[i].ir[k];
        err += glm::dot(d, d) * direct.samples[i].area;
        norm += glm::dot(reference[i].ir[k], reference[i].ir[k]) * direct.samples[i].area;
      }
    out.push_back({std::sqrt(err / norm), proxied.solve_samples.size() - lights.size() * kSamplesPerLight,
                   direct.light_sample_begin});
  }
  return out;
}

// Measured (bench/proxy_bench): relative RMS 0.12 at ratio 0.25 and 0.29 at ratio 0.05.
TEST_CASE("Proxy placement: the Duck's GI error grows as the proxy gets coarser, 12% at a quarter of the triangles") {
  const std::vector<DuckGi> gi = duck_proxy_errors({0.25f, 0.05f});
  const DuckGi &quarter = gi[0], &coarse = gi[1];
  MESSAGE("Duck: ratio 0.25: " << quarter.proxy_samples << " proxy samples for " << quarter.render_samples
                               << " render vertices, relative RMS " << quarter.relative_rms << "; ratio 0.05: "
                               << coarse.proxy_samples << " samples, " << coarse.relative_rms);
  CHECK(quarter.proxy_samples < quarter.render_samples / 4);
  CHECK(quarter.relative_rms < 0.16);
  CHECK(coarse.relative_rms > quarter.relative_rms);
  CHECK(coarse.relative_rms < 0.35);
}

// A rigid motion of everything (mesh, its frames and the light) must move the up-sampled GI
// along: the cached up-sampling data of the first pose is used for the second.
TEST_CASE("Proxy cache: data stored by topology stays valid when the mesh moves and deforms") {
  ThreadPool pool(2);
  ProxyCache cache;
  scenes::Scene scene;
  scenes::Primitive grid = bumpy_grid(20, 0.25f);
  scene.materials.push_back(scenes::plain_material("grey", vec3(0.5f), 0, 1));
  scene.primitives.push_back(grid);
  scenes::Primitive light;
  light.positions = {vec3(-0.3f, -0.3f, 1.2f), vec3(-0.3f, 0.3f, 1.2f), vec3(0.3f, 0.3f, 1.2f), vec3(0.3f, -0.3f, 1.2f)};
  light.normals.assign(4, vec3(0, 0, -1));
  light.tangents.assign(4, vec4(0, 1, 0, 1));
  light.indices = {0, 1, 2, 0, 2, 3};
  light.material = 1;
  scene.materials.push_back(scenes::plain_material("light", vec3(0), 0, 1, vec3(5)));
  scene.primitives.push_back(light);
  SolveOptions options;
  options.fixed_iterations = 3;
  auto solve_pose = [&](const scenes::Scene& posed) {
    const SampledScene s = place_proxy_samples(posed, 0.2f, {}, pool, &cache);
    HierarchicalSolver solver;
    return std::pair(s, upsample_to_vertices(s, solver.solve(s.solve_samples, options, pool).irradiance));
  };
  const auto [rest, rest_ir] = solve_pose(scene);
  CHECK(cache.builds() == 2);  // the grid and the light
  // Rotate everything 90 degrees about x (y -> z, z -> -y): the frames rotate, the GI must not change.
  scenes::Scene moved = scene;
  auto rotate = [](vec3 p) { return vec3(p.x, -p.z, p.y); };
  for (auto& prim : moved.primitives) {
    for (auto& p : prim.positions) p = rotate(p);
    for (auto& n : prim.normals) n = rotate(n);
    for (auto& t : prim.tangents) t = vec4(rotate(vec3(t)), t.w);
  }
  const auto [posed, posed_ir] = solve_pose(moved);
  CHECK(cache.builds() == 2);  // reused
  double max_diff = 0, max_value = 0;
  for (std::size_t i = 0; i < rest.light_sample_begin; ++i)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        max_diff = std::max(max_diff, double(std::fabs(rest_ir[i].ir[k][c] - posed_ir[i].ir[k][c])));
        max_value = std::max(max_value, double(std::fabs(rest_ir[i].ir[k][c])));
      }
  CHECK(max_value > 0.1);
  CHECK(max_diff < 1e-3 * max_value);
  // Deforming (a bend) keeps the cached data and still gives light on the lit side.
  scenes::Scene bent = scene;
  for (auto& p : bent.primitives[0].positions) p.z += 0.2f * p.x * p.x;
  const auto [bent_s, bent_ir] = solve_pose(bent);
  CHECK(cache.builds() == 2);
  CHECK(received_along_normal(bent_ir[bent_s.first_sample[0] + 10 * 21 + 10]).x > 0);
}

// Regression: a tessellated subdivision surface (scenes::Primitive::cage_gi) made place_samples
// put its cage faces into solve_samples, and the proxies were appended after them, so every
// proxy part pointed at the wrong samples (the pawn's proxy error was 0.95 at every ratio).
TEST_CASE("Proxy placement: a primitive with GI on its cage gets a proxy like any mesh") {
  ThreadPool pool(2);
  scenes::Scene plain;
  plain.materials.push_back(scenes::plain_material("grey", vec3(0.5f), 0, 1));
  plain.primitives.push_back(bumpy_grid(16, 0.3f));
  scenes::Scene caged = plain;
  auto cage = std::make_shared<scenes::CageGi>();
  cage->samples.resize(5);
  caged.primitives[0].cage_gi = cage;
  const std::vector<scenes::Light> lights = {default_light()};
  const SampledScene a = place_proxy_samples(plain, 0.25f, lights, pool);
  const SampledScene b = place_proxy_samples(caged, 0.25f, lights, pool);
  CHECK(b.cages.empty());
  REQUIRE(a.solve_samples.size() == b.solve_samples.size());
  CHECK(std::memcmp(a.solve_samples.data(), b.solve_samples.data(), a.solve_samples.size() * sizeof(Sample)) == 0);
}

}  // namespace
}  // namespace pbgi::gi
