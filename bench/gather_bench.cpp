// gather_bench: the final gather at render vertices (shading/renderer.h solve_scene), for scenes
// with many more vertices than solve samples, by brute force (gi::gather_at, the oracle) and
// through the cluster tree (gi::HierarchicalSolver::gather_at), in one process so that the ratio
// holds on a noisy machine. Prints figures; not a test.
//
// Per scene: its samples placed as the renderer places them (--samples, default 4096, the CLI's),
// the subset solved to convergence, then the vertices' gather: the tree's on every vertex (median
// of 3 runs), brute force's on every `stride`-th vertex (all of them when that is under 2e9
// pairs) and scaled up to all, and the tree's error against brute force on those vertices
// (gi/irradiance_error.h: RMS and max relative to their mean), and the size of a packet's cut.
//
// Usage: gather_bench [--threads T] [--samples N] [--error A] [--emitter-scale S] [SCENE.gltf|.glb ...]
//   --error, --emitter-scale: HierarchyOptions::error and emitter_error_scale (defaults 0.45, 0.25)
//   With no scene: the built-in Cornell box (its vertices are few: the gather is small there).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/thread_pool.h"
#include "gi/hierarchical_solver.h"
#include "gi/cluster_tree.h"
#include "gi/hierarchy.h"
#include "gi/irradiance_error.h"
#include "gi/light_samples.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "scenes/default_scene.h"
#include "scenes/gltf_loader.h"

namespace {

using namespace pbgi;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

void bench_scene(const std::string& name, const scenes::Scene& scene, std::size_t target,
                 const gi::HierarchyOptions& hierarchy, ThreadPool& pool) {
  std::vector<scenes::Light> lights = scene.lights;
  if (!gi::scene_has_light(scene)) lights.push_back(gi::default_light());
  const gi::SampledScene sampled = gi::place_samples(scene, target, lights);
  if (sampled.solve_samples.empty()) {
    std::printf("%s: %zu samples, every vertex solved: no final gather\n", name.c_str(), sampled.samples.size());
    return;
  }
  gi::SolveOptions options;
  options.hierarchy = hierarchy;
  options.dependencies = gi::group_dependencies(scene);
  gi::HierarchicalSolver tree;
  const std::span<const gi::Sample> sources = sampled.solve_samples;
  const std::vector<gi::SampleIrradiance> solved =
      sources.size() < 8192 ? gi::solve(sources, options, pool).irradiance : tree.solve(sources, options, pool).irradiance;
  if (sources.size() < 8192) tree.fit(sources, options);
  const std::span<const gi::Sample> receivers(sampled.samples.data(), sampled.light_sample_begin);
  const double pairs = static_cast<double>(receivers.size()) * static_cast<double>(sources.size());
  std::printf("%s: %zu vertices gather from %zu samples (%.3g pairs)\n", name.c_str(), receivers.size(),
              sources.size(), pairs);

  // The size of the cut of every 97th packet of the gather (receivers in vertex order): how much
  // of the tree a packet opens (a leaf opened is its members summed exactly; a cut of every leaf
  // is brute force)
  {
    const gi::HierarchicalEmitters emitters(tree.tree(), sources, options.hierarchy, options.dependencies,
                                            options.vector_width);
    const std::size_t lanes = emitters.packet_size();
    double clusters = 0, leaves = 0, packets = 0;
    std::vector<gi::Sample> packet(lanes);
    gi::PacketCut cut;
    for (std::size_t k = 0; k + lanes <= receivers.size(); k += lanes * 97) {
      const auto first = receivers.begin() + static_cast<std::ptrdiff_t>(k);
      std::copy(first, first + static_cast<std::ptrdiff_t>(lanes), packet.begin());
      emitters.find_cut(packet, cut);
      clusters += static_cast<double>(cut.clusters.size());
      leaves += static_cast<double>(cut.leaves.size());
      packets += 1;
    }
    std::size_t tree_leaves = 0;
    for (const gi::ClusterNode& node : tree.tree().nodes()) tree_leaves += node.leaf();
    if (packets > 0)
      std::printf("  cut per packet: %.0f clusters used, %.0f of the tree's %zu leaves opened\n", clusters / packets,
                  leaves / packets, tree_leaves);
  }
  // The tree's gather on every vertex, median of 3
  std::vector<double> runs;
  std::vector<gi::SampleIrradiance> fast;
  for (int r = 0; r < 3; ++r) {
    const auto start = Clock::now();
    fast = tree.gather_at(receivers, sources, solved, options, pool);
    runs.push_back(ms_since(start));
  }
  std::sort(runs.begin(), runs.end());
  // Brute force on every stride-th vertex
  const std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(pairs / 2e9) + 1);
  std::vector<gi::Sample> some;
  std::vector<gi::SampleIrradiance> fast_some;
  for (std::size_t i = 0; i < receivers.size(); i += stride) {
    some.push_back(receivers[i]);
    fast_some.push_back(fast[i]);
  }
  const auto start = Clock::now();
  const std::vector<gi::SampleIrradiance> brute = gi::gather_at(some, sources, solved, pool, options.dependencies);
  const double brute_ms = ms_since(start) * static_cast<double>(receivers.size()) / static_cast<double>(some.size());
  const gi::IrradianceError e = gi::irradiance_error(brute, fast_some, some.size());
  std::printf("  tree %.1f ms (%.0f ns per vertex), brute force %.1f ms%s: %.1fx; error RMS %.3f %%, max %.2f %%\n",
              runs[1], 1e6 * runs[1] / static_cast<double>(receivers.size()), brute_ms,
              stride > 1 ? (" (every " + std::to_string(stride) + "th vertex, scaled)").c_str() : "",
              brute_ms / runs[1], 100 * e.rms, 100 * e.max);
}

}  // namespace

int main(int argc, char** argv) {
  unsigned threads = 0;
  std::size_t samples = 4096;
  gi::HierarchyOptions hierarchy;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--samples") && i + 1 < argc) samples = static_cast<std::size_t>(std::atol(argv[++i]));
    else if (!std::strcmp(argv[i], "--error") && i + 1 < argc) hierarchy.error = std::strtof(argv[++i], nullptr);
    else if (!std::strcmp(argv[i], "--emitter-scale") && i + 1 < argc)
      hierarchy.emitter_error_scale = std::strtof(argv[++i], nullptr);
    else files.push_back(argv[i]);
  }
  ThreadPool pool(threads);
  std::printf("gather_bench: %u threads, --samples %zu, --error %g, --emitter-scale %g\n", pool.size(), samples,
              hierarchy.error, hierarchy.emitter_error_scale);
  try {
    if (files.empty()) bench_scene("default scene", scenes::load_default_scene([](const std::string&) {}), samples, hierarchy,
                                    pool);
    for (const std::string& file : files)
      bench_scene(file, scenes::load_gltf_file(file, [](const std::string&) {}), samples, hierarchy, pool);
  } catch (const InputError& e) {
    std::fprintf(stderr, "gather_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
