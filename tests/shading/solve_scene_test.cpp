// shading/renderer.h split into solve_scene (placement + solve) and shade_scene (image from any
// irradiance): together they are render(), and the per-iteration values end at the solution.
#include <doctest/doctest.h>

#include <cstring>
#include <string>

#include "core/thread_pool.h"
#include "scenes/default_scene.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

shading::RenderSettings small_settings(std::size_t samples) {
  shading::RenderSettings settings;
  settings.width = 48;
  settings.height = 40;
  settings.target_samples = samples;
  return settings;
}

// Every iteration's image, and the final one.
struct Recorded {
  std::vector<int> iterations;
  std::vector<Image> images;
  shading::SolvedScene solved;
};

Recorded record(const scenes::Scene& scene, const shading::RenderSettings& settings, ThreadPool& pool) {
  Recorded r;
  auto on_iteration = [&](int n, const gi::SampledScene& sampled, std::span<const gi::SampleIrradiance> irradiance,
                          std::span<const gi::SampleIrradiance> solved) {
    r.iterations.push_back(n);
    r.images.push_back(shading::shade_scene(scene, *scene.camera, sampled, irradiance, settings, pool, solved));
  };
  r.solved = shading::solve_scene(scene, settings, pool, on_iteration);
  return r;
}

}  // namespace

TEST_CASE("solve_scene: one callback per iteration 1..N, the last one's image is render()'s") {
  const scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  ThreadPool pool(2);
  // 600 samples: every vertex is solved; 16: a subset is solved and the vertices gather from it.
  for (std::size_t samples : {std::size_t{600}, std::size_t{16}})
    for (int fixed : {0, 3}) {
      CAPTURE(samples);
      CAPTURE(fixed);
      shading::RenderSettings settings = small_settings(samples);
      settings.solve.fixed_iterations = fixed;
      Recorded r = record(scene, settings, pool);
      CHECK(r.solved.sampled.solve_samples.empty() == (samples == 600));
      const int n = r.solved.stats.iterations;
      if (fixed > 0) CHECK(n == fixed);
      REQUIRE(n >= 2);
      REQUIRE(r.iterations.size() == static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) CHECK(r.iterations[i] == i + 1);
      const Image final_image = shading::render(scene, *scene.camera, settings, pool).image;
      CHECK(r.images.back().pixels == final_image.pixels);
      CHECK(r.images.front().pixels != final_image.pixels);
    }
}

TEST_CASE("solve_scene: the automatic solver is brute force below kHierarchyFromSamples samples") {
  const scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  ThreadPool pool(2);
  auto solved_with = [&](shading::RenderSettings::Solver solver) {
    shading::RenderSettings settings = small_settings(600);
    settings.solver = solver;
    return shading::solve_scene(scene, settings, pool).irradiance;
  };
  using Solver = shading::RenderSettings::Solver;
  const auto automatic = solved_with(Solver::automatic);
  REQUIRE(automatic.size() < shading::kHierarchyFromSamples);
  const auto brute = solved_with(Solver::brute_force);
  const auto tree = solved_with(Solver::hierarchy);
  auto same = [](const std::vector<gi::SampleIrradiance>& a, const std::vector<gi::SampleIrradiance>& b) {
    return std::memcmp(a.data(), b.data(), a.size() * sizeof(gi::SampleIrradiance)) == 0;
  };
  CHECK(same(automatic, brute));
  CHECK_FALSE(same(automatic, tree));  // the hierarchy's far field differs in the last bits
}

TEST_CASE("solve_scene: the automatic solver is the hierarchy from kHierarchyFromSamples samples on") {
  const scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  ThreadPool pool(2);
  auto solved_with = [&](shading::RenderSettings::Solver solver) {
    shading::RenderSettings settings = small_settings(shading::kHierarchyFromSamples + 500);
    settings.solve.fixed_iterations = 2;
    settings.solver = solver;
    return shading::solve_scene(scene, settings, pool).irradiance;
  };
  using Solver = shading::RenderSettings::Solver;
  const auto automatic = solved_with(Solver::automatic);
  REQUIRE(automatic.size() >= shading::kHierarchyFromSamples);
  const auto tree = solved_with(Solver::hierarchy);
  CHECK(std::memcmp(automatic.data(), tree.data(), automatic.size() * sizeof(gi::SampleIrradiance)) == 0);
}
