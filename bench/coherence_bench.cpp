// Frame-to-frame coherence (shading/frame_coherence.h, Bunnell 2010 slide 22) on animated scenes,
// in one process so that the ratios hold on a noisy machine. Per scene, every frame of a sequence
// is solved three ways, interleaved frame by frame:
//   cold  every frame from scratch (no state: the default);
//   warm  from the last frame's result, iterated to convergence, placement reused;
//   1-it  one iteration per frame from the last frame's result (the first frame converges).
// Prints the mean iterations and solve time of cold and warm, the placement time with and
// without reuse (and how many primitives were reused), and the error of the 1-iteration mode
// against the converged cold solution of the same frame (gi/irradiance_error.h: RMS and max
// relative to the scene's mean irradiance), mean and worst over the frames; also the error of
// warm (converged) against cold, the floor that a refit tree leaves.
//
// Usage: coherence_bench [--frames N] [--samples N] [--threads N] [--per-frame]
//   (1-it rms/max: mean over frames 1..N-1; w.rms/w.max: the worst frame; warm err: worst frame)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/allocator.h"
#include "core/thread_pool.h"
#include "gi/irradiance_error.h"
#include "scenes/gltf_asset.h"
#include "shading/frame_coherence.h"
#include "shading/renderer.h"

namespace {

struct Shot {
  const char* name;
  std::string path;
  float fps;
  float start;  // seconds: frame f is at start + f / fps
};

struct Totals {
  double cold_iterations = 0, warm_iterations = 0;
  double cold_solve = 0, warm_solve = 0, one_solve = 0;
  double cold_placement = 0, warm_placement = 0;
  double reused = 0, primitives = 0;
  double one_rms = 0, one_max = 0, worst_rms = 0, worst_max = 0;
  double warm_rms = 0, warm_max = 0;
  double cuts_kept = 0, cuts_partly_found = 0, cuts_found = 0;  // the 1-iteration mode's packets
  int cold_unconverged = 0, warm_unconverged = 0;
};

void run(const Shot& shot, int frames, std::size_t samples, bool per_frame, pbgi::ThreadPool& pool) {
  const pbgi::scenes::GltfAsset asset = pbgi::scenes::load_gltf_asset_file(shot.path, [](const std::string&) {});
  pbgi::shading::RenderSettings settings;
  settings.target_samples = samples;
  // The game-engine solver, whose state coherence keeps (refit tree, cuts), at any sample count
  // (the automatic choice would take brute force below 8 192 samples)
  settings.solver = pbgi::shading::RenderSettings::Solver::hierarchy;
  pbgi::shading::FrameCoherence warm, one;
  one.iterations_per_frame = 1;
  Totals t;
  if (per_frame)
    std::printf("  %5s %6s %6s %6s %10s %10s %10s %10s\n", "frame", "cold", "warm", "reused", "1-it rms%", "1-it max%",
                "warm rms%", "samples");
  for (int f = 0; f < frames; ++f) {
    pbgi::scenes::SceneSelection selection;
    selection.time = shot.start + static_cast<float>(f) / shot.fps;
    const pbgi::scenes::Scene scene = pbgi::scenes::instantiate(asset, selection);
    const pbgi::shading::SolvedScene cold = pbgi::shading::solve_scene(scene, settings, pool);
    const pbgi::shading::SolvedScene w = pbgi::shading::solve_scene(scene, settings, pool, {}, &warm);
    const pbgi::shading::SolvedScene o = pbgi::shading::solve_scene(scene, settings, pool, {}, &one);
    const std::size_t surface = cold.sampled.light_sample_begin;
    const pbgi::gi::IrradianceError e1 = pbgi::gi::irradiance_error(cold.irradiance, o.irradiance, surface);
    const pbgi::gi::IrradianceError ew = pbgi::gi::irradiance_error(cold.irradiance, w.irradiance, surface);
    const bool cold_converged = cold.stats.residual < settings.solve.tolerance;
    const bool warm_converged = w.stats.residual < settings.solve.tolerance;
    t.cold_unconverged += cold_converged ? 0 : 1;
    t.warm_unconverged += warm_converged ? 0 : 1;
    t.cold_iterations += cold.stats.iterations;
    t.warm_iterations += w.stats.iterations;
    t.cold_solve += cold.stats.solve_seconds;
    t.warm_solve += w.stats.solve_seconds;
    t.one_solve += o.stats.solve_seconds;
    t.cold_placement += cold.stats.placement_seconds;
    t.warm_placement += w.stats.placement_seconds;
    t.reused += static_cast<double>(w.stats.reused_primitives);
    t.primitives += static_cast<double>(scene.primitives.size());
    if (f > 0) {  // the first frame of the 1-iteration mode is a converged cold solve
      const pbgi::gi::HierarchicalSolver::CutCounts& cuts = one.solver.last_cut_counts();
      t.cuts_kept += static_cast<double>(cuts.kept);
      t.cuts_partly_found += static_cast<double>(cuts.partly_found);
      t.cuts_found += static_cast<double>(cuts.found);
      t.one_rms += e1.rms;
      t.one_max += e1.max;
      t.worst_rms = std::max(t.worst_rms, e1.rms);
      t.worst_max = std::max(t.worst_max, e1.max);
    }
    t.warm_rms = std::max(t.warm_rms, ew.rms);
    t.warm_max = std::max(t.warm_max, ew.max);
    if (per_frame)
      std::printf("  %5d %6d %6d %6zu %10.3f %10.3f %10.3f %10zu\n", f, cold.stats.iterations, w.stats.iterations,
                  w.stats.reused_primitives, 100 * e1.rms, 100 * e1.max, 100 * ew.rms, cold.stats.samples);
  }
  const double n = frames, later = std::max(1, frames - 1);
  std::printf("%-12s %5d %7zu | %6.1f %6.1f | %8.2f %8.2f %8.2f %6.2fx | %7.2f %7.2f %5.0f/%-4.0f | %6.3f %6.3f %6.3f %6.3f | %6.3f %6.3f\n",
              shot.name, frames, samples, t.cold_iterations / n, t.warm_iterations / n, 1e3 * t.cold_solve / n,
              1e3 * t.warm_solve / n, 1e3 * t.one_solve / n, t.cold_solve / t.warm_solve, 1e3 * t.cold_placement / n,
              1e3 * t.warm_placement / n, t.reused / n, t.primitives / n, 100 * t.one_rms / later,
              100 * t.one_max / later, 100 * t.worst_rms, 100 * t.worst_max, 100 * t.warm_rms, 100 * t.warm_max);
  std::printf("%-12s 1-iteration frames 1..N-1, packets per frame: cut kept %.0f, found again in part %.0f, "
              "whole %.0f\n", shot.name, t.cuts_kept / later, t.cuts_partly_found / later, t.cuts_found / later);
  if (t.cold_unconverged + t.warm_unconverged > 0)
    std::printf("%-12s frames that hit --max-iterations (%d) unconverged: cold %d, warm %d\n", shot.name,
                settings.solve.max_iterations, t.cold_unconverged, t.warm_unconverged);
}

}  // namespace

int main(int argc, char** argv) {
  pbgi::keep_freed_memory();  // as the program does (core/allocator.h)
  int frames = 24;
  std::size_t samples = 4096;
  unsigned threads = 2;
  bool per_frame = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--samples") && i + 1 < argc) samples = std::max(16, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--per-frame")) per_frame = true;
    else {
      std::fprintf(stderr, "usage: coherence_bench [--frames N] [--samples N] [--threads N] [--per-frame]\n");
      return 1;
    }
  }
  const std::string assets = PBGI_ASSETS_DIR;
  const Shot shots[] = {
      {"CesiumMan", assets + "/khronos/CesiumMan/glTF-Binary/CesiumMan.glb", 24.0f, 0.0f},
      // From 1 s: the inner box rises out of the outer one and turns (1.25..2.5 s). Before, nested
      // in the outer box, the solves converge only through the row-sum bound (gi/solver.h); the
      // shot starts at 1 s so its figures compare with those measured before the bound existed.
      {"BoxAnimated", assets + "/khronos/BoxAnimated/glTF-Binary/BoxAnimated.glb", 24.0f, 1.0f},
      {"two_rooms", std::string(PBGI_SOURCE_DIR) + "/scenes/two_rooms/two_rooms.gltf", 12.0f, 0.0f},  // door 0..2 s
  };
  pbgi::ThreadPool pool(threads);
  std::printf("coherence: %d frames per scene, %u threads; iterations and ms are means per frame; errors in %% of\n"
              "the scene's mean irradiance (1-it: mean and worst over frames 1..N-1; warm: worst)\n\n",
              frames, pool.size());
  std::printf("%-12s %5s %7s | %6s %6s | %8s %8s %8s %7s | %7s %7s %10s | %6s %6s %6s %6s | %6s %6s\n", "",
              "", "", "iterations", "", "solve ms", "", "", "cold/", "placement ms", "", "reused/", "1-it error %",
              "", "", "", "warm err %", "");
  std::printf("%-12s %5s %7s | %6s %6s | %8s %8s %8s %7s | %7s %7s %10s | %6s %6s %6s %6s | %6s %6s\n", "scene",
              "frames", "target", "cold", "warm", "cold", "warm", "1-it", "warm", "cold", "reuse", "primitives",
              "rms", "max", "w.rms", "w.max", "rms", "max");
  for (const Shot& shot : shots) run(shot, frames, samples, per_frame, pool);
  return 0;
}
