// Brute-force PBGI solve time per iteration (gi/solver.h) for synthetic scenes of 1000 to 8000
// samples, on pools of 1 and 2 threads. Prints ms per iteration and ns per sample pair
// (receiver x emitter, n^2 pairs per iteration), for the 4-wide (SSE2) kernel and, on CPUs that
// have AVX2, the 8-wide one the solver picks by default (SolveOptions::vector_width).
//
// Then the default scene (the Cornell box) at several sample counts: the solve as the renderer
// runs it, to convergence at the default tolerance, with iterations and ms per iteration.
//
// Scene: the inside of a unit box, samples spread over its six faces (a face per index mod 6,
// positions from the R2 low-discrepancy sequence), facing inward; the ceiling emits. The inner
// loop is branch-free, so the cost depends on the sample count, not on the geometry.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/thread_pool.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "scenes/default_scene.h"

namespace {

using pbgi::vec3;
using pbgi::gi::Sample;

std::vector<Sample> box_scene(int n) {
  // Frames per face: normal (inward), tangent, bitangent, and the face's corner at (u,v) = 0
  struct Face {
    vec3 n, t, b, origin;
  };
  const Face faces[6] = {
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}},   // floor
      {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}},  // ceiling
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}},   // x = 0
      {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 0, 0}},  // x = 1
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, 0}},   // y = 0
      {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}},  // y = 1
  };
  std::vector<Sample> samples(n);
  const int per_face = (n + 5) / 6;
  for (int i = 0; i < n; ++i) {
    const Face& f = faces[i % 6];
    const int k = i / 6;
    // R2 sequence (Roberts 2018): fractional parts of k * (1/g, 1/g^2), g the plastic number
    const double u = 0.5 + k * 0.7548776662466927, v = 0.5 + k * 0.5698402909980532;
    const float fu = static_cast<float>(u - static_cast<long long>(u));
    const float fv = static_cast<float>(v - static_cast<long long>(v));
    Sample& s = samples[i];
    s.position = f.origin + fu * f.t + fv * f.b;
    s.normal = f.n;
    s.tangent = f.t;
    s.bitangent = f.b;
    s.area = 1.0f / per_face;
    s.reflectance = vec3(0.6f, 0.5f, 0.4f);
    s.shadow = 1.0f;
    if (i % 6 == 1) s.emission = vec3(5.0f);
  }
  return samples;
}

}  // namespace

// The Cornell box solved to convergence, as `pbgi --samples N` does.
void default_scene_solves() {
  const pbgi::scenes::Scene scene = pbgi::scenes::load_default_scene([](const std::string&) {});
  std::printf("\ndefault scene (Cornell box), converged to the default tolerance\n");
  std::printf("%8s %8s %10s %14s %12s\n", "threads", "samples", "iterations", "ms/iteration", "solve ms");
  for (unsigned threads : {1u, 2u}) {
    pbgi::ThreadPool pool(threads);
    for (std::size_t target : {1000u, 2000u, 4096u, 8000u}) {
      const pbgi::gi::SampledScene sampled = pbgi::gi::place_samples(scene, target, scene.lights);
      pbgi::gi::SolveOptions options;
      const auto t0 = std::chrono::steady_clock::now();
      const auto result = pbgi::gi::solve(sampled.samples, options, pool);
      const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%8u %8zu %10d %14.3f %12.2f\n", threads, sampled.samples.size(), result.stats.iterations,
                  ms / result.stats.iterations, ms);
    }
  }
}

// Group dependencies (slide 34: "a great way to improve performance"): 4 000 box samples, the
// first half group 0 and the second half group 1. Without a table, with a table of ones (the same
// work), and with group 1 blind to group 0 (weight 0: its receivers skip half the emitter
// blocks, so a quarter of all pairs is left out).
void group_solves() {
  std::vector<Sample> samples = box_scene(4000);
  for (std::size_t i = samples.size() / 2; i < samples.size(); ++i) samples[i].group = 1;
  pbgi::gi::GroupDependencies blind;
  blind.groups = 2;
  blind.weight = {1.0f, 1.0f, 0.0f, 1.0f};
  const std::pair<const char*, pbgi::gi::GroupDependencies> tables[] = {
      {"no table", {}}, {"all ones", pbgi::gi::GroupDependencies::uniform(2)}, {"1 blind to 0", blind}};
  std::printf("\ngroup dependencies, 4000 samples, 2 threads\n%14s %14s\n", "table", "ms/iteration");
  pbgi::ThreadPool pool(2);
  for (const auto& [name, table] : tables) {
    pbgi::gi::SolveOptions options;
    options.dependencies = table;
    options.fixed_iterations = 15;
    const auto result = pbgi::gi::solve(samples, options, pool);
    std::printf("%14s %14.3f\n", name, 1e3 * result.stats.seconds / result.stats.iterations);
  }
}

int main() {
  const int counts[] = {1000, 2000, 4000, 8000};
  std::vector<int> widths = {4};
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) widths.push_back(8);
#endif
  std::printf("%8s %8s %8s %14s %14s\n", "kernel", "threads", "samples", "ms/iteration", "ns/pair");
  for (int width : widths) {
    for (unsigned threads : {1u, 2u}) {
      pbgi::ThreadPool pool(threads);
      for (int n : counts) {
        const std::vector<Sample> samples = box_scene(n);
        pbgi::gi::SolveOptions options;
        options.vector_width = width;
        options.fixed_iterations = 1;
        pbgi::gi::solve(samples, options, pool);  // warm-up
        // Enough iterations for about a quarter of a second of work at ~1 ns per pair
        options.fixed_iterations = std::max(3, static_cast<int>(2.5e8 / (double(n) * n)));
        const auto t0 = std::chrono::steady_clock::now();
        const auto result = pbgi::gi::solve(samples, options, pool);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double ms = 1e3 * seconds / result.stats.iterations;
        std::printf("%7d%s %8u %8d %14.3f %14.3f\n", width, "w", threads, n, ms,
                    ms * 1e6 / (double(n) * n));
      }
    }
  }
  default_scene_solves();
  group_solves();
  return 0;
}
