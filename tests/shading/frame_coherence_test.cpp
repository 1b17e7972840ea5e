// shading/frame_coherence.h and gi/placement_cache.h: warm starts, the fixed-iteration mode, and
// placement reuse, on scenes/two_rooms (its door swings shut over 0..2 s; 14 of its 16
// primitives never move).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/irradiance_error.h"
#include "scenes/gltf_asset.h"
#include "shading/frame_coherence.h"
#include "shading/renderer.h"

using namespace pbgi;

namespace {

const scenes::GltfAsset& two_rooms() {
  static const scenes::GltfAsset asset =
      scenes::load_gltf_asset_file(PBGI_SOURCE_DIR "/scenes/two_rooms/two_rooms.gltf", [](const std::string&) {});
  return asset;
}

scenes::Scene two_rooms_at(float time) {
  scenes::SceneSelection selection;
  selection.time = time;
  return scenes::instantiate(two_rooms(), selection);
}

shading::RenderSettings small_settings(std::size_t samples, bool brute_force) {
  shading::RenderSettings settings;
  settings.width = 40;
  settings.height = 40;
  settings.target_samples = samples;
  settings.solver = brute_force ? shading::RenderSettings::Solver::brute_force
                                : shading::RenderSettings::Solver::hierarchy;
  return settings;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Error of `approx` against the converged solution of the same frame, over the surface samples.
double max_error(const shading::SolvedScene& reference, const shading::SolvedScene& approx) {
  REQUIRE(reference.irradiance.size() == approx.irradiance.size());
  return gi::irradiance_error(reference.irradiance, approx.irradiance, reference.sampled.light_sample_begin).max;
}

}  // namespace

TEST_CASE("Frame coherence: a warm start converges in fewer iterations than a cold one, the tree is refit") {
  const shading::RenderSettings settings = small_settings(800, false);
  ThreadPool pool(2);
  shading::FrameCoherence coherence;
  int cold_iterations = 0, warm_iterations = 0;
  const int frames = 6;
  for (int f = 0; f < frames; ++f) {
    CAPTURE(f);
    const scenes::Scene scene = two_rooms_at(static_cast<float>(f) / 12.0f);
    const shading::SolvedScene cold = shading::solve_scene(scene, settings, pool);
    const shading::SolvedScene warm = shading::solve_scene(scene, settings, pool, {}, &coherence);
    CHECK(warm.stats.warm_start == (f > 0));
    CHECK(cold.stats.residual < settings.solve.tolerance);
    CHECK(warm.stats.residual < settings.solve.tolerance);
    if (f == 0) {
      // The first frame of a state is the cold frame, bit for bit.
      CHECK(warm.stats.iterations == cold.stats.iterations);
      CHECK(same_bits(warm.irradiance, cold.irradiance));
      continue;
    }
    MESSAGE("frame " << f << ": cold " << cold.stats.iterations << " iterations, warm " << warm.stats.iterations);
    CHECK(warm.stats.iterations < cold.stats.iterations);
    cold_iterations += cold.stats.iterations;
    warm_iterations += warm.stats.iterations;
  }
  CHECK(4 * warm_iterations <= 3 * cold_iterations);  // measured: 50 against 81
  CHECK(coherence.solver.builds() == 1);
  CHECK(coherence.solver.refits() == frames - 1);
  CHECK(coherence.frames == frames);
}

TEST_CASE("Frame coherence: unchanged primitives are reused, with the bits of placing them again") {
  const shading::RenderSettings settings = small_settings(800, false);
  ThreadPool pool(2);
  shading::FrameCoherence reuse, no_reuse;
  no_reuse.reuse_placement = false;
  for (int f = 0; f < 3; ++f) {
    CAPTURE(f);
    const scenes::Scene scene = two_rooms_at(0.4f * static_cast<float>(f));
    const shading::SolvedScene a = shading::solve_scene(scene, settings, pool, {}, &reuse);
    const shading::SolvedScene b = shading::solve_scene(scene, settings, pool, {}, &no_reuse);
    // Frame 0 has nothing to reuse; then every primitive but the door's two sides.
    REQUIRE(scene.primitives.size() == 16);
    CHECK(a.stats.reused_primitives == (f == 0 ? 0u : 14u));
    CHECK(reuse.placement.reused() + reuse.placement.placed() == 16);
    CHECK(b.stats.reused_primitives == 0);
    REQUIRE(a.sampled.samples.size() == b.sampled.samples.size());
    CHECK(same_bits(a.sampled.samples, b.sampled.samples));
    for (std::size_t p = 0; p < a.sampled.primitives.size(); ++p) {
      CHECK(same_bits(a.sampled.primitives[p].positions, b.sampled.primitives[p].positions));
      CHECK(a.sampled.primitives[p].indices == b.sampled.primitives[p].indices);
    }
    CHECK(same_bits(a.irradiance, b.irradiance));
    const Image image_a = shading::shade_scene(scene, *scene.camera, a.sampled, a.irradiance, settings, pool);
    const Image image_b = shading::shade_scene(scene, *scene.camera, b.sampled, b.irradiance, settings, pool);
    CHECK(same_bits(image_a.pixels, image_b.pixels));
  }
  // The same frame again: everything is reused.
  const scenes::Scene scene = two_rooms_at(0.8f);
  CHECK(shading::solve_scene(scene, settings, pool, {}, &reuse).stats.reused_primitives == 16);
}

TEST_CASE("Frame coherence: N iterations per warm frame, a cold frame converges") {
  shading::RenderSettings settings = small_settings(400, true);
  ThreadPool pool(2);
  shading::FrameCoherence coherence;
  coherence.iterations_per_frame = 2;
  const shading::SolvedScene first = shading::solve_scene(two_rooms_at(0.0f), settings, pool, {}, &coherence);
  CHECK(first.stats.residual < settings.solve.tolerance);
  const shading::SolvedScene second = shading::solve_scene(two_rooms_at(0.1f), settings, pool, {}, &coherence);
  CHECK(second.stats.iterations == 2);
  // More samples: no warm start possible, so the frame is solved cold to convergence.
  settings.target_samples = 500;
  const shading::SolvedScene third = shading::solve_scene(two_rooms_at(0.2f), settings, pool, {}, &coherence);
  CHECK_FALSE(third.stats.warm_start);
  CHECK(third.stats.residual < settings.solve.tolerance);
}

// One iteration per frame (Bunnell's "think cloth simulator"). With x*_f frame f's converged
// solution, T its Jacobi operator and D_f = x*_f - x*_(f-1) how far the solution moved, one
// iteration from last frame's x_(f-1) leaves the error e_f = x_f - x*_f = T (e_(f-1) - D_f), so
//     |e_f| <= q (|e_(f-1)| + |D_f|),   and from a converged first frame  |e_f| <= q / (1 - q) max |D|,
// where q < 1 is how much one iteration shrinks an error. q is measured here by holding the
// scene still: then D = 0 and the error must shrink every frame, by at most q each time.
TEST_CASE("Frame coherence: the 1-iteration mode's error is bounded while the door moves and vanishes when it stops") {
  const shading::RenderSettings settings = small_settings(400, true);  // brute force: no tree to refit
  // The references converged far below the tolerance, so they stand for x*_f in the ratios.
  shading::RenderSettings tight = settings;
  tight.solve.tolerance = 1e-7f;
  tight.solve.max_iterations = 1000;
  ThreadPool pool(2);
  shading::FrameCoherence coherence;
  coherence.iterations_per_frame = 1;
  const int frames = 13;  // 0 .. 1 s at 12 fps: the door swings half-way
  std::vector<double> error(frames, 0.0), moved(frames, 0.0);
  shading::SolvedScene previous_reference;
  for (int f = 0; f < frames; ++f) {
    const scenes::Scene scene = two_rooms_at(static_cast<float>(f) / 12.0f);
    shading::SolvedScene reference = shading::solve_scene(scene, tight, pool);
    const shading::SolvedScene one = shading::solve_scene(scene, settings, pool, {}, &coherence);
    CHECK(one.stats.warm_start == (f > 0));
    if (f > 0) CHECK(one.stats.iterations == 1);
    error[f] = max_error(reference, one);
    if (f > 0) moved[f] = max_error(reference, previous_reference);
    MESSAGE("frame " << f << ": error " << error[f] << ", solution moved " << moved[f]);
    previous_reference = std::move(reference);
  }
  CHECK(error[0] < 1e-3);  // converged to the tolerance
  // Hold the last pose: the error shrinks every frame; the worst ratio measures q.
  const scenes::Scene still = two_rooms_at(static_cast<float>(frames - 1) / 12.0f);
  double last = error[frames - 1], q = 0;
  for (int k = 0; k < 10; ++k) {
    const double e = max_error(previous_reference, shading::solve_scene(still, settings, pool, {}, &coherence));
    MESSAGE("still frame " << k << ": error " << e);
    CHECK(e < last);
    q = std::max(q, e / last);
    last = e;
  }
  CHECK(last < 0.05 * error[frames - 1]);
  REQUIRE(q < 1.0);
  const double max_moved = *std::max_element(moved.begin(), moved.end());
  const double bound = q / (1.0 - q) * max_moved;
  MESSAGE("q " << q << ", largest move " << max_moved << ", bound " << bound);
  for (int f = 1; f < frames; ++f) {
    CAPTURE(f);
    CHECK(error[f] <= bound);
    CHECK(error[f] <= q * (error[f - 1] + moved[f]));
  }
}
