// The hierarchical solver (gi/hierarchical_solver.h) against brute force (gi/solver.h), in one
// process so that the ratios hold on a noisy machine.
//
// 1. Accuracy: scenes solved to convergence both ways on the same samples; the error of the
//    irradiance along each sample's normal, per colour channel, relative to the scene's mean
//    irradiance: e = |E_hierarchy - E_brute| / mean |E_brute|. Prints RMS and max of e, for
//    several values of HierarchyOptions::error.
// 2. Speed: one iteration of the Cornell box at 1 000 to 1 000 000 samples, 1 and 2 threads:
//    the iteration's work (the emitters' radiance, then every packet's gather: what
//    HierarchicalSolver does per iteration besides the n-sized Jacobi update), wall and CPU ms
//    (median of 5; one run at 1 000 000), node visits and evaluations per packet, memory per
//    sample, and the speed-up over one brute-force iteration on the same samples: measured up
//    to 20 000 samples, above that estimated from gi::gather_at on every 100th receiver (the
//    output says which; at 10 000 both are printed so the estimate can be checked).
//
// Usage: hierarchy_bench [--quick] [--max-samples N]
//                        [--threads T] [--profile | --profile-find | --profile-moving | --profile-block |
//                                       --profile-static N [SAMPLES]]
//   --quick: accuracy at the default setting only, and speed up to 10 000 samples;
//   --max-samples N: speed up to N samples (default 1 000 000);
//   --threads T: the profile modes on T threads (default 1).
#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "core/allocator.h"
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

// CPU time of the whole process (all threads): unlike wall time, it does not grow when other
// jobs take the cores, so it is the figure to compare on the shared machine.
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timing {
  double wall_ms = 0, cpu_ms = 0;
};

// Median wall and CPU time of `repeats` runs of fn.
template <class Fn>
Timing time_runs(int repeats, Fn&& fn) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    const double w0 = now_seconds(), c0 = cpu_seconds();
    fn();
    wall.push_back(1e3 * (now_seconds() - w0));
    cpu.push_back(1e3 * (cpu_seconds() - c0));
  }
  return {median(wall), median(cpu)};
}

// Brute force per iteration, estimated from gi::gather_at on every `stride`-th receiver: its
// cost per receiver does not depend on which receivers (every one loops over all emitters), and
// gather_at makes two passes (net form-factor sums, then the gather), so an iteration is
// n / subset times half of it.
Timing brute_from_subset(const std::vector<Sample>& samples, const std::vector<SampleIrradiance>& solved,
                         std::size_t stride, pbgi::ThreadPool& pool) {
  std::vector<Sample> subset;
  for (std::size_t i = 0; i < samples.size(); i += stride) subset.push_back(samples[i]);
  const Timing t = time_runs(1, [&] { pbgi::gi::gather_at(subset, samples, solved, pool); });
  const double scale = 0.5 * static_cast<double>(samples.size()) / static_cast<double>(subset.size());
  return {t.wall_ms * scale, t.cpu_ms * scale};
}

// The solver's packets: runs of 8 or 16 receivers (by the build) in tree order within each of
// the tree's parts (HierarchicalSolver)
std::vector<std::vector<Sample>> solver_packets(const pbgi::gi::ClusterTree& tree, const std::vector<Sample>& samples,
                                                std::size_t packet_size) {
  std::vector<std::vector<Sample>> packets;
  for (const pbgi::gi::ClusterTree::Part& part : tree.parts())
    for (std::uint32_t k = part.first; k < part.first + part.count; ++k) {
      if (k == part.first || packets.back().size() == packet_size) packets.emplace_back();
      packets.back().push_back(samples[tree.order()[k]]);
    }
  return packets;
}

void speed(const pbgi::scenes::Scene& scene, std::size_t max_samples) {
  std::printf("\nspeed: one iteration of the Cornell box (HierarchyOptions::error = %.3f); wall and CPU ms "
              "(CPU = all threads)\n", pbgi::gi::HierarchyOptions{}.error);
  std::printf("%7s %8s %10s %10s %10s %10s %11s %11s %9s %9s %8s %8s %8s %8s %8s %8s\n", "threads", "samples",
              "hier wall", "hier cpu", "cache wall", "cache cpu", "brute wall", "brute cpu", "up wall", "up cpu",
              "visits", "clusters", "members", "B/sample", "cut B/s", "build ms");
  std::size_t packet_size = 0;
  struct StaticFrame {
    unsigned threads;
    std::size_t samples;
    Timing timing, moving, block;
    pbgi::gi::HierarchicalSolver::CutCounts block_cuts;
  };
  // The same box with its tall block animated (nodes: floor, ceiling, 3 walls, 2 blocks, light):
  // the block is its own part of the tree, and its frames move it alone
  pbgi::scenes::Scene block_scene = scene;
  block_scene.primitives.at(6).animated = true;
  std::vector<StaticFrame> static_frames;
  for (std::size_t target : {std::size_t{1000}, std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
    if (target > max_samples) break;
    const pbgi::gi::SampledScene sampled = sample_scene(scene, target);
    const std::vector<Sample>& samples = sampled.samples;
    const std::size_t n = samples.size();
    pbgi::gi::SolveOptions options;
    options.fixed_iterations = 1;
    pbgi::gi::HierarchicalSolver solver;
    std::vector<SampleIrradiance> current;
    {
      pbgi::ThreadPool pool(2);
      current = solver.solve(samples, options, pool).irradiance;  // builds the tree
    }
    const pbgi::gi::ClusterTree& tree = solver.tree();
    const double build_ms = time_runs(1, [&] { pbgi::gi::ClusterTree().build(samples, 1); }).wall_ms;

    pbgi::gi::HierarchicalEmitters emitters(tree, samples, options.hierarchy, options.dependencies);
    const std::vector<std::vector<Sample>> packets = solver_packets(tree, samples, emitters.packet_size());

    // Interactions per packet, counted on one thread over up to 512 packets spread over the tree
    emitters.set_radiance(current);
    emitters.set_counting(true);
    const std::size_t probe = std::min<std::size_t>(packets.size(), 512);
    for (std::size_t k = 0; k < probe; ++k) {
      SampleIrradiance out[pbgi::gi::kPacketSize];
      emitters.gather_packet(packets[k * packets.size() / probe], out);
    }
    emitters.set_counting(false);
    const auto& c = emitters.counters();
    const double per_packet = 1.0 / static_cast<double>(probe);
    packet_size = emitters.packet_size();
    const std::size_t bytes = tree.memory_bytes() + emitters.memory_bytes() +
                              n * (2 * sizeof(SampleIrradiance) + sizeof(float));

    // Every packet's cut, found once as the solver does (the iterations of a solve, and the
    // solves of later frames while nothing moves, only evaluate them)
    std::vector<pbgi::gi::PacketCut> cuts(packets.size());
    const bool cache = n <= pbgi::gi::kCachedCutSamples;
    std::size_t cut_bytes = 0;
    if (cache) {
      pbgi::ThreadPool pool(2);
      // (found in a reused buffer and kept at their exact size, as the solver keeps them)
      pool.parallel_for(packets.size(), [&](std::size_t p, unsigned) {
        thread_local pbgi::gi::PacketCut scratch;
        emitters.find_cut(packets[p], scratch);
        cuts[p] = scratch;
      });
      for (const pbgi::gi::PacketCut& cut : cuts) cut_bytes += sizeof(cut) + cut.memory_bytes();
    }

    for (unsigned threads : {1u, 2u}) {
      pbgi::ThreadPool pool(threads);
      // One iteration of the hierarchical solver: the emitters' radiance and every packet's
      // gather, finding its cut (hier) or with the cut found before (cached)
      std::vector<SampleIrradiance> gathered(packets.size() * pbgi::gi::kPacketSize);  // each packet its own
      const int repeats = n <= 100000 ? 5 : 1;
      const Timing hier = time_runs(repeats, [&] {
        emitters.set_radiance(current);
        pool.parallel_for(packets.size(), [&](std::size_t p, unsigned) {
          emitters.gather_packet(packets[p], &gathered[p * pbgi::gi::kPacketSize]);
        });
      });
      Timing cached{0, 0};
      if (cache)
        cached = time_runs(repeats * 2 + 1, [&] {
          emitters.set_radiance(current);
          pool.parallel_for(packets.size(), [&](std::size_t p, unsigned) {
            emitters.gather_cut(packets[p], cuts[p], &gathered[p * pbgi::gi::kPacketSize]);
          });
        });
      // Brute force: measured (a two-iteration minus a one-iteration solve, medians) up to
      // 20 000 samples, estimated from a subset of receivers above and, for comparison, at 10 000
      Timing brute;
      const bool measured = n <= 20000;
      if (measured) {
        pbgi::gi::SolveOptions brute_options;
        brute_options.fixed_iterations = 1;
        const int brute_repeats = n <= 2000 ? 9 : 3;
        const Timing one = time_runs(brute_repeats, [&] { pbgi::gi::solve(samples, brute_options, pool); });
        brute_options.fixed_iterations = 2;
        const Timing two = time_runs(brute_repeats, [&] { pbgi::gi::solve(samples, brute_options, pool); });
        brute = {two.wall_ms - one.wall_ms, two.cpu_ms - one.cpu_ms};
        if (n > 5000) {
          const Timing estimate = brute_from_subset(samples, current, 10, pool);
          std::printf("  (brute force at %zu samples, %u threads: measured %.1f ms wall / %.1f ms CPU, "
                      "estimated from every 10th receiver %.1f / %.1f)\n",
                      n, threads, brute.wall_ms, brute.cpu_ms, estimate.wall_ms, estimate.cpu_ms);
        }
      } else {
        brute = brute_from_subset(samples, current, 100, pool);
      }
      // A whole frame with frame-to-frame coherence: HierarchicalSolver::solve, one iteration
      // from the last result, the samples unchanged (cuts and row scaling kept); the same with
      // every sample moved since the last frame (the box shifted by 1e-4 and back, frame after
      // frame: the tree refit, the cuts found and the row scaling measured again); and with the
      // tall block moved alone (the same, but every packet of the rest keeps its cut into the
      // rest and finds only its cut into the block again)
      Timing frame{0, 0}, moving{0, 0}, block{0, 0};
      pbgi::gi::HierarchicalSolver::CutCounts block_cuts;
      if (cache) {
        pbgi::gi::HierarchicalSolver frame_solver;
        pbgi::gi::SolveOptions one;
        one.fixed_iterations = 1;
        frame_solver.solve(samples, one, pool, {}, current);
        frame = time_runs(repeats * 2 + 1, [&] { frame_solver.solve(samples, one, pool, {}, current); });
        std::vector<Sample> shifted = samples;
        for (Sample& s : shifted) s.position.x += 1e-4f;
        bool flip = false;
        moving = time_runs(repeats * 2 + 1, [&] {
          flip = !flip;
          frame_solver.solve(flip ? shifted : samples, one, pool, {}, current);
        });
        const std::vector<Sample> still = sample_scene(block_scene, target).samples;
        std::vector<Sample> slid = still;
        for (Sample& s : slid) s.position.x += s.moves ? 1e-4f : 0.0f;
        pbgi::gi::HierarchicalSolver block_solver;
        block_solver.solve(still, one, pool, {}, current);
        block = time_runs(repeats * 2 + 1, [&] {
          flip = !flip;
          block_solver.solve(flip ? slid : still, one, pool, {}, current);
        });
        block_cuts = block_solver.last_cut_counts();
        static_frames.push_back({threads, n, frame, moving, block, block_cuts});
      }
      const Timing best = cache ? cached : hier;
      std::printf("%7u %8zu %10.2f %10.2f %10.2f %10.2f %10.1f%s %10.1f%s %8.1fx %8.1fx %8.0f %8.0f %8.0f %8.0f %8.0f %8.1f\n",
                  threads, n, hier.wall_ms, hier.cpu_ms, cached.wall_ms, cached.cpu_ms, brute.wall_ms,
                  measured ? " " : "*", brute.cpu_ms, measured ? " " : "*", brute.wall_ms / best.wall_ms,
                  brute.cpu_ms / best.cpu_ms,
                  static_cast<double>(c.node_visits) * per_packet,
                  static_cast<double>(c.cluster_evaluations) * per_packet,
                  static_cast<double>(c.member_evaluations) * per_packet,
                  static_cast<double>(bytes) / static_cast<double>(n),
                  static_cast<double>(cut_bytes) / static_cast<double>(n), build_ms);
      std::fflush(stdout);
    }
  }
  std::printf("a frame, 1 iteration from the last result (HierarchicalSolver::solve): static (cuts and row scaling "
              "kept) | every sample moved (both found again) | the tall block moved (packets: cut kept / found "
              "again in part / whole)\n");
  for (const StaticFrame& f : static_frames)
    std::printf("  %u threads, %zu samples: %.2f ms wall, %.2f ms CPU | %.2f ms wall, %.2f ms CPU | %.2f ms wall, "
                "%.2f ms CPU (%zu / %zu / %zu)\n",
                f.threads, f.samples, f.timing.wall_ms, f.timing.cpu_ms, f.moving.wall_ms, f.moving.cpu_ms,
                f.block.wall_ms, f.block.cpu_ms, f.block_cuts.kept, f.block_cuts.partly_found, f.block_cuts.found);
  std::printf("(hier: each packet finds its cut and evaluates it; cache: the cuts found once before (the solver keeps "
              "them up to %zu samples, gi/hierarchical_solver.h), only evaluated; up: brute force over cache, or over hier "
              "where there is no cache; * brute force estimated from gi::gather_at on every 100th receiver, see "
              "brute_from_subset; visits, clusters, members: per packet of %zu receivers; B/sample: tree, tables and "
              "solver state; cut B/s: the cached cuts)\n", pbgi::gi::kCachedCutSamples, packet_size);
}

}  // namespace

// --profile N [SAMPLES]: only the hierarchy's iterations at SAMPLES (10 000) samples, N of them on
// one thread, for a profiler (perf record build/bench/hierarchy_bench --profile 200)
// --profile-find N [SAMPLES]: N times, on one thread, every packet's gather finding its cut (as
// in a frame whose samples moved), every cut found alone, and every cut summed
// --profile-moving N [SAMPLES]: N frames in which every sample moved; --profile-block N
// [SAMPLES]: N frames in which the tall block moved alone; --profile-static N [SAMPLES]: N frames
// in which nothing moved
enum class Profile { iterations, find, moving, block, still };
int profile(pbgi::scenes::Scene scene, Profile mode, int iterations, std::size_t target, unsigned threads) {
  const bool frames = mode == Profile::moving || mode == Profile::block || mode == Profile::still;
  if (mode == Profile::block) scene.primitives.at(6).animated = true;
  const pbgi::gi::SampledScene sampled = sample_scene(scene, target);
  pbgi::gi::SolveOptions options;
  options.fixed_iterations = mode == Profile::find || frames ? 1 : iterations;
  pbgi::ThreadPool pool(threads);
  pbgi::gi::HierarchicalSolver solver;
  const auto result = solver.solve(sampled.samples, options, pool);
  if (frames) {
    // As the speed table's frames: the box (or the block) shifted by 1e-4 and back, or still
    std::vector<Sample> shifted = sampled.samples;
    for (Sample& s : shifted)
      s.position.x += mode == Profile::moving || (mode == Profile::block && s.moves) ? 1e-4f : 0.0f;
    pbgi::gi::SolveOptions one;
    one.fixed_iterations = 1;
    const double start = now_seconds();
    for (int i = 0; i < iterations; ++i)
      solver.solve(i % 2 ? sampled.samples : shifted, one, pool, {}, result.irradiance);
    const char* what = mode == Profile::moving ? "every sample moved" : mode == Profile::block ? "the tall block moved"
                                                                                                : "nothing moved";
    std::printf("%zu samples, %d frames in which %s: %.2f ms each on %u thread%s (cuts then %.0f B per sample)\n",
                sampled.samples.size(), iterations, what, 1e3 * (now_seconds() - start) / iterations, threads,
                threads == 1 ? "" : "s",
                static_cast<double>(solver.cut_memory_bytes()) / static_cast<double>(sampled.samples.size()));
    return 0;
  }
  if (mode == Profile::find) {
    pbgi::gi::HierarchicalEmitters emitters(solver.tree(), sampled.samples, options.hierarchy, options.dependencies);
    const auto packets = solver_packets(solver.tree(), sampled.samples, emitters.packet_size());
    emitters.set_radiance(result.irradiance);
    std::vector<SampleIrradiance> gathered(packets.size() * pbgi::gi::kPacketSize);
    std::vector<pbgi::gi::PacketCut> cuts(packets.size());
    double fused = 0, found = 0, summed = 0;
    for (int i = 0; i < iterations; ++i) {
      double start = now_seconds();
      for (std::size_t p = 0; p < packets.size(); ++p)
        emitters.gather_packet(packets[p], &gathered[p * pbgi::gi::kPacketSize]);
      fused += now_seconds() - start;
      start = now_seconds();
      for (std::size_t p = 0; p < packets.size(); ++p) emitters.find_cut(packets[p], cuts[p]);
      found += now_seconds() - start;
      start = now_seconds();
      for (std::size_t p = 0; p < packets.size(); ++p)
        emitters.gather_cut(packets[p], cuts[p], &gathered[p * pbgi::gi::kPacketSize]);
      summed += now_seconds() - start;
    }
    std::printf("%zu samples, %d gathers on one thread, ms each: find and sum %.2f, find %.2f, sum %.2f\n",
                sampled.samples.size(), iterations, 1e3 * fused / iterations, 1e3 * found / iterations,
                1e3 * summed / iterations);
    return 0;
  }
  std::printf("%zu samples, %d iterations: %.2f ms per iteration on one thread\n", sampled.samples.size(),
              result.stats.iterations, 1e3 * result.stats.seconds / result.stats.iterations);
  return 0;
}

int main(int argc, char** argv) {
  pbgi::keep_freed_memory();  // as the program does (core/allocator.h)
  bool quick = false;
  std::size_t max_samples = 1000000;
  unsigned threads = 1;
  const std::pair<const char*, Profile> modes[] = {{"--profile", Profile::iterations},
                                                   {"--profile-find", Profile::find},
                                                   {"--profile-moving", Profile::moving},
                                                   {"--profile-block", Profile::block},
                                                   {"--profile-static", Profile::still}};
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--threads") == 0) threads = static_cast<unsigned>(std::max(1, std::atoi(argv[i + 1])));
  for (int i = 1; i < argc; ++i) {
    for (const auto& [flag, mode] : modes)
      if (std::strcmp(argv[i], flag) == 0 && i + 1 < argc)
        return profile(pbgi::scenes::load_default_scene([](const std::string&) {}), mode, std::atoi(argv[i + 1]),
                       i + 2 < argc && std::isdigit(static_cast<unsigned char>(argv[i + 2][0]))
                           ? std::strtoul(argv[i + 2], nullptr, 10)
                           : 10000,
                       threads);
    if (std::strcmp(argv[i], "--quick") == 0) quick = true, max_samples = 10000;
    else if (std::strcmp(argv[i], "--max-samples") == 0 && i + 1 < argc) max_samples = std::strtoul(argv[++i], nullptr, 10);
  }
  const pbgi::scenes::Scene cornell = pbgi::scenes::load_default_scene([](const std::string&) {});
  pbgi::ThreadPool pool(2);
  std::printf("accuracy: converged solves, error of the irradiance relative to the scene's mean\n");
  std::printf("%-22s %8s %7s %11s %10s %6s %6s %9s %9s\n", "scene", "samples", "error", "RMS", "max", "it bf",
              "it h", "bf ms/it", "h ms/it");
  // (The default setting among the others, in order)
  std::vector<float> errors = {pbgi::gi::HierarchyOptions{}.error};
  if (!quick)
    for (const float e : {0.0f, 0.1f, 0.2f, 0.25f, 0.3f, 0.4f, 0.5f})
      if (e != errors[0]) errors.push_back(e);
  std::sort(errors.begin(), errors.end());
  accuracy("cornell (default)", cornell, 4096, errors, pool);
  if (!quick) {
    accuracy("cornell", cornell, 16000, {pbgi::gi::HierarchyOptions{}.error}, pool);
    for (const char* asset : {"Duck/glTF-Binary/Duck.glb", "CesiumMan/glTF-Binary/CesiumMan.glb"}) {
      const std::string path = std::string(PBGI_ASSETS_DIR) + "/khronos/" + asset;
      try {
        const auto scene = pbgi::scenes::load_gltf_file(path, [](const std::string&) {});
        accuracy(asset, scene, 4096, errors, pool);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "hierarchy_bench: %s: %s\n", asset, e.what());
        return 1;
      }
    }
  }
  std::fflush(stdout);
  speed(cornell, max_samples);
  return 0;
}
