// The hierarchical solver (gi/hierarchical_solver.h) against brute force (gi/solver.h), in one
// process so that the ratios hold on a noisy machine.
//
// 1. Accuracy: scenes solved to convergence both ways on the same samples; the error of the
//    irradiance along each sample's normal, per colour channel, relative to the scene's mean
//    irradiance: e = |E_hierarchy - E_brute| / mean |E_brute|. Prints RMS and max of e, for
//    several values of HierarchyOptions::error.
// 2. Speed: one iteration of the Cornell box at 1 000 to 1 000 000 samples, 1 and 2 threads:
//    ms per iteration (median of a few), interactions per receiver, memory per sample, and the
//    speed-up over one brute-force iteration measured on the same samples (up to 100 000
//    samples; above that brute force is estimated from its measured cost per pair).
//
// Usage: hierarchy_bench [--quick] [--max-samples N]
//   --quick: accuracy at the default setting only, and speed up to 10 000 samples;
//   --max-samples N: speed up to N samples (default 1 000 000).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/hierarchical_solver.h"
#include "gi/hierarchy.h"
#include "gi/light_samples.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "scenes/default_scene.h"
#include "scenes/gltf_loader.h"

namespace {

using pbgi::gi::Sample;
using pbgi::gi::SampleIrradiance;

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct ErrorStats {
  double rms = 0, max = 0;
};

ErrorStats compare(const std::vector<SampleIrradiance>& reference, const std::vector<SampleIrradiance>& approx,
                   std::size_t count) {
  double mean = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const pbgi::vec3 e = pbgi::gi::received_along_normal(reference[i]);
    mean += (std::fabs(e.x) + std::fabs(e.y) + std::fabs(e.z)) / 3.0;
  }
  mean = std::max(mean / static_cast<double>(count), 1e-30);
  ErrorStats s;
  for (std::size_t i = 0; i < count; ++i) {
    const pbgi::vec3 d = pbgi::gi::received_along_normal(approx[i]) - pbgi::gi::received_along_normal(reference[i]);
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(d[c]) / mean;
      s.rms += e * e;
      s.max = std::max(s.max, e);
    }
  }
  s.rms = std::sqrt(s.rms / (3.0 * static_cast<double>(count)));
  return s;
}

pbgi::gi::SampledScene sample_scene(const pbgi::scenes::Scene& scene, std::size_t target) {
  std::vector<pbgi::scenes::Light> lights = scene.lights;
  if (!pbgi::gi::scene_has_light(scene)) lights.push_back(pbgi::gi::default_light());
  return pbgi::gi::place_samples(scene, target, lights);
}

void accuracy(const char* name, const pbgi::scenes::Scene& scene, std::size_t target, const std::vector<float>& errors,
              pbgi::ThreadPool& pool) {
  const pbgi::gi::SampledScene sampled = sample_scene(scene, target);
  const std::vector<Sample>& samples = sampled.solve_samples.empty() ? sampled.samples : sampled.solve_samples;
  pbgi::gi::SolveOptions options;
  const auto brute = pbgi::gi::solve(samples, options, pool);
  for (float error : errors) {
    options.hierarchy.error = error;
    pbgi::gi::HierarchicalSolver solver;
    const auto fast = solver.solve(samples, options, pool);
    const ErrorStats e = compare(brute.irradiance, fast.irradiance, samples.size());
    std::printf("%-22s %8zu %7.3f %10.3f%% %9.3f%% %6d %6d %9.2f %9.2f\n", name, samples.size(), error, 100 * e.rms,
                100 * e.max, brute.stats.iterations, fast.stats.iterations,
                1e3 * brute.stats.seconds / brute.stats.iterations, 1e3 * fast.stats.seconds / fast.stats.iterations);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void speed(const pbgi::scenes::Scene& scene, std::size_t max_samples) {
  std::printf("\nspeed: one iteration of the Cornell box (HierarchyOptions::error = %.3f)\n",
              pbgi::gi::HierarchyOptions{}.error);
  std::printf("%8s %8s %12s %12s %12s %10s %14s %12s %10s\n", "threads", "samples", "hier ms/it", "build ms",
              "refit ms", "brute ms/it", "interactions", "bytes/sample", "speed-up");
  double brute_ns_per_pair = 0;
  for (std::size_t target : {std::size_t{1000}, std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
    if (target > max_samples) break;
    const pbgi::gi::SampledScene sampled = sample_scene(scene, target);
    const std::vector<Sample>& samples = sampled.samples;
    const std::size_t n = samples.size();
    for (unsigned threads : {1u, 2u}) {
      pbgi::ThreadPool pool(threads);
      pbgi::gi::SolveOptions options;
      options.fixed_iterations = 1;
      pbgi::gi::HierarchicalSolver solver;
      solver.solve(samples, options, pool);  // builds the tree (and warms up)
      double t0 = 0;
      std::vector<double> iteration_ms, refit_ms;
      const int repeats = n <= 100000 ? 5 : 2;
      // Each later solve refits the tree; a two-iteration solve minus a one-iteration solve
      // isolates one iteration from the per-solve work (refit, net form-factor sums).
      for (int r = 0; r < repeats; ++r) {
        options.fixed_iterations = 1;
        t0 = now_seconds();
        solver.solve(samples, options, pool);
        const double one = now_seconds() - t0;
        options.fixed_iterations = 2;
        t0 = now_seconds();
        solver.solve(samples, options, pool);
        const double two = now_seconds() - t0;
        iteration_ms.push_back(1e3 * (two - one));
        t0 = now_seconds();
        pbgi::gi::ClusterTree copy = solver.tree();
        copy.refit(samples);
        refit_ms.push_back(1e3 * (now_seconds() - t0));
      }
      const double hier_ms = median(iteration_ms);
      // Build time alone
      t0 = now_seconds();
      pbgi::gi::ClusterTree fresh;
      fresh.build(samples, 1);
      const double build_ms = 1e3 * (now_seconds() - t0);

      // Interactions per receiver, counted on one thread
      pbgi::gi::HierarchicalEmitters emitters(solver.tree(), samples, options.hierarchy, options.dependencies);
      emitters.set_unit_radiance();
      emitters.set_counting(true);
      const std::size_t probe = std::min<std::size_t>(n, 4096);
      const std::size_t step = n / probe;
      for (std::size_t k = 0; k < probe / 8; ++k) {
        std::vector<Sample> packet;
        for (std::size_t l = 0; l < 8; ++l) packet.push_back(samples[solver.tree().order()[(k * 8 * step + l) % n]]);
        SampleIrradiance out[8];
        emitters.gather_packet(packet, out);
      }
      const auto& c = emitters.counters();
      const double packets = static_cast<double>(probe / 8);
      const double per_receiver = (c.cluster_evaluations + c.member_evaluations) / std::max(packets, 1.0);

      // Brute force, measured up to 100 000 samples, else estimated from the cost per pair
      double brute_ms = 0;
      bool estimated = false;
      if (n <= 100000) {
        pbgi::gi::SolveOptions brute_options;
        brute_options.fixed_iterations = 1;
        t0 = now_seconds();
        pbgi::gi::solve(samples, brute_options, pool);
        const double one = now_seconds() - t0;
        brute_options.fixed_iterations = 2;
        t0 = now_seconds();
        pbgi::gi::solve(samples, brute_options, pool);
        brute_ms = 1e3 * (now_seconds() - t0 - one);
        if (threads == 2) brute_ns_per_pair = 1e6 * brute_ms / (static_cast<double>(n) * n);
      } else {
        brute_ms = brute_ns_per_pair * 1e-6 * static_cast<double>(n) * n * (threads == 1 ? 2.0 : 1.0);
        estimated = true;
      }
      const std::size_t bytes = solver.tree().memory_bytes() + emitters.memory_bytes() +
                                n * (2 * sizeof(SampleIrradiance) + sizeof(float));
      std::printf("%8u %8zu %12.3f %12.3f %12.3f %10.1f%s %14.0f %12.0f %9.1fx\n", threads, n, hier_ms, build_ms,
                  median(refit_ms), brute_ms, estimated ? "*" : " ", per_receiver,
                  static_cast<double>(bytes) / static_cast<double>(n), brute_ms / hier_ms);
    }
  }
  std::printf("(* brute force estimated from its cost per pair at 100 000 samples, 2 threads)\n");
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::size_t max_samples = 1000000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true, max_samples = 10000;
    else if (std::strcmp(argv[i], "--max-samples") == 0 && i + 1 < argc) max_samples = std::strtoul(argv[++i], nullptr, 10);
  }
  const pbgi::scenes::Scene cornell = pbgi::scenes::load_default_scene([](const std::string&) {});
  pbgi::ThreadPool pool(2);
  std::printf("accuracy: converged solves, error of the irradiance relative to the scene's mean\n");
  std::printf("%-22s %8s %7s %11s %10s %6s %6s %9s %9s\n", "scene", "samples", "error", "RMS", "max", "it bf",
              "it h", "bf ms/it", "h ms/it");
  const std::vector<float> errors = quick ? std::vector<float>{pbgi::gi::HierarchyOptions{}.error}
                                          : std::vector<float>{0.0f, 0.1f, 0.2f, 0.25f, 0.3f, 0.4f, 0.5f};
  accuracy("cornell (default)", cornell, 4096, errors, pool);
  if (!quick) {
    accuracy("cornell", cornell, 16000, {pbgi::gi::HierarchyOptions{}.error}, pool);
    for (const char* asset : {"Duck/glTF-Binary/Duck.glb", "CesiumMan/glTF-Binary/CesiumMan.glb"}) {
      const std::string path = std::string(PBGI_ASSETS_DIR) + "/khronos/" + asset;
      try {
        const auto scene = pbgi::scenes::load_gltf_file(path, [](const std::string&) {});
        accuracy(asset, scene, 4096, errors, pool);
      } catch (const std::exception& e) {
        std::printf("%s: %s\n", asset, e.what());
      }
    }
  }
  std::fflush(stdout);
  speed(cornell, max_samples);
  return 0;
}
