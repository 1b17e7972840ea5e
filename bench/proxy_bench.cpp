// proxy_bench: quality against density for proxy meshes (slide 36), and the cost of per-pixel GI
// (slide 19). Prints figures; not a test.
//   build/bench/proxy_bench [--threads N]
// Part 1, for the Duck (Khronos sample) and the OpenSubdiv pawn tessellated at rate 4 (a dense
// mesh), lit by the default light: GI solved on every render vertex (the reference, hierarchical
// solver) against GI solved on proxies at several ratios and up-sampled; the error is the
// area-weighted relative RMS (and the largest relative error) of the three values over the
// render vertices; times are the proxy build (simplification and up-sampling data, cached across
// frames in the program), the solve, and the up-sampling.
// Part 2, the up-sampling search for the pawn at rates 4 and 8 (proxy ratio 0.1): the brute
// force (every proxy triangle for every render vertex) and the BVH (gi/proxy_triangle_bvh.h),
// timed in the same run; their results are compared bit for bit.
// Part 3: scenes/per_pixel_floor rendered with and without per-pixel GI on its floor; the
// difference in shading time per gathered pixel, and per pixel-source pair; gathering from all
// samples, then from the light's and the block's only (extras.pbgi_per_pixel_source).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/thread_pool.h"
#include "gi/hierarchical_solver.h"
#include "gi/light_samples.h"
#include "gi/proxy_placement.h"
#include "gi/proxy_upsampling.h"
#include "scenes/gltf_loader.h"
#include "scenes/subdivision/cage_scene.h"
#include "shading/per_pixel_gi.h"
#include "shading/renderer.h"

namespace {

using namespace pbgi;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

void ignore(const std::string&) {}

void quality_vs_density(const std::string& name, const scenes::Scene& scene, ThreadPool& pool) {
  const std::vector<scenes::Light> lights = {gi::default_light()};
  gi::SolveOptions options;
  // Reference: every render vertex is a sample.
  const gi::SampledScene direct = gi::place_samples(scene, 0, lights);
  auto start = Clock::now();
  gi::HierarchicalSolver reference_solver;
  const std::vector<gi::SampleIrradiance> reference = reference_solver.solve(direct.samples, options, pool).irradiance;
  const double reference_ms = ms_since(start);
  std::printf("%s: %zu render vertices, %zu triangles; GI on every vertex: solve %.1f ms\n", name.c_str(),
              direct.light_sample_begin, scene.triangle_count(), reference_ms);
  std::printf("  %-6s %8s %10s %10s %10s %10s %10s\n", "ratio", "samples", "build ms", "solve ms", "upsample", "rel RMS",
              "max rel");
  for (float ratio : {1.0f, 0.5f, 0.25f, 0.1f, 0.05f, 0.02f}) {
    start = Clock::now();
    const gi::SampledScene proxied = gi::place_proxy_samples(scene, ratio, lights, pool);
    const double build_ms = ms_since(start);
    start = Clock::now();
    gi::HierarchicalSolver solver;
    const gi::SolveResult solved = solver.solve(proxied.solve_samples, options, pool);
    const double solve_ms = ms_since(start);
    start = Clock::now();
    const std::vector<gi::SampleIrradiance> up = gi::upsample_to_vertices(proxied, solved.irradiance);
    const double up_ms = ms_since(start);
    double err = 0, norm = 0, worst = 0, peak = 0;
    for (std::size_t i = 0; i < direct.light_sample_begin; ++i)
      for (int k = 0; k < 3; ++k) peak = std::max(peak, double(glm::length(reference[i].ir[k])));
    for (std::size_t i = 0; i < direct.light_sample_begin; ++i)
      for (int k = 0; k < 3; ++k) {
        const vec3 d = up[i].ir[k] - reference[i].ir[k];
        err += glm::dot(d, d) * direct.samples[i].area;
        norm += glm::dot(reference[i].ir[k], reference[i].ir[k]) * direct.samples[i].area;
        worst = std::max(worst, double(glm::length(d)) / peak);
      }
    const std::size_t samples = proxied.solve_samples.size() - (proxied.samples.size() - proxied.light_sample_begin);
    std::printf("  %-6.2f %8zu %10.1f %10.1f %10.2f %10.4f %10.4f\n", ratio, samples, build_ms, solve_ms, up_ms,
                std::sqrt(err / norm), worst);
  }
}

void upsampling_search(const std::string& name, const scenes::Scene& scene, float ratio, ThreadPool& pool) {
  double brute_ms = 0, bvh_ms = 0;
  std::size_t vertices = 0, triangles = 0, differing = 0;
  for (const scenes::Primitive& p : scene.primitives) {
    const gi::ProxyMesh proxy = gi::simplify_proxy(p, ratio);
    vertices += p.positions.size();
    triangles += proxy.indices.size() / 3;
    auto start = Clock::now();
    const gi::Upsampling brute = gi::find_upsampling_brute(p.positions, p.normals, proxy, pool);
    brute_ms += ms_since(start);
    start = Clock::now();
    const gi::Upsampling bvh = gi::find_upsampling(p.positions, p.normals, proxy, pool);
    bvh_ms += ms_since(start);
    for (std::size_t v = 0; v < p.positions.size(); ++v)
      differing += brute.triangle[v] != bvh.triangle[v] ||
                   std::memcmp(&brute.barycentric[v], &bvh.barycentric[v], sizeof(vec3)) != 0;
  }
  std::printf("up-sampling search, %s at ratio %.2f: %zu render vertices, %zu proxy triangles: brute %.1f ms, BVH %.1f ms "
              "(%.0fx); %zu vertices differ\n",
              name.c_str(), ratio, vertices, triangles, brute_ms, bvh_ms, brute_ms / bvh_ms, differing);
}

// Shading time with and without per-pixel GI, and the cost per gathered pixel, for `scene`.
void per_pixel_cost(const char* what, const scenes::Scene& scene, const shading::SolvedScene& solved,
                    const shading::RenderSettings& settings, ThreadPool& pool) {
  auto best_of = [&](bool per_pixel) {
    shading::RenderSettings s = settings;
    s.per_pixel = per_pixel;
    double best = 1e30;
    for (int run = 0; run < 3; ++run) {
      const auto start = Clock::now();
      shading::shade_scene(scene, *scene.camera, solved.sampled, solved.irradiance, s, pool);
      best = std::min(best, ms_since(start));
    }
    return best;
  };
  const double with = best_of(true), without = best_of(false);
  // The gathered pixels, counted as those that differ between the two images: a lower bound (a
  // floor pixel could come out equal), so the cost per pixel printed is an upper bound.
  shading::RenderSettings on = settings, off = settings;
  off.per_pixel = false;
  const Image a = shading::shade_scene(scene, *scene.camera, solved.sampled, solved.irradiance, on, pool);
  const Image b = shading::shade_scene(scene, *scene.camera, solved.sampled, solved.irradiance, off, pool);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) changed += a.pixels[i] != b.pixels[i];
  const std::size_t sources = shading::per_pixel_sources(scene, solved.sampled, solved.irradiance).samples.size();
  const double per_pixel_us = (with - without) * 1e3 / double(changed);
  std::printf("per-pixel GI, %s, %dx%d, %zu samples, %zu of them sources: shading %.1f ms with, %.1f ms without;\n"
              "  %zu floor pixels gathered: %.2f us per pixel, %.2f ns per pixel-source pair (%u threads)\n",
              what, settings.width, settings.height, solved.sampled.samples.size(), sources, with, without, changed,
              per_pixel_us, per_pixel_us * 1e3 / double(sources), pool.size());
}

void per_pixel_costs(ThreadPool& pool) {
  scenes::Scene scene =
      scenes::load_gltf_file(PBGI_SOURCE_DIR "/scenes/per_pixel_floor/per_pixel_floor.gltf", ignore, {});
  shading::RenderSettings settings;
  settings.width = 512;
  settings.height = 384;
  settings.target_samples = 600;
  const shading::SolvedScene solved = shading::solve_scene(scene, settings, pool);
  per_pixel_cost("scenes/per_pixel_floor, all samples", scene, solved, settings, pool);
  // A denser cloud, every sample a source: brute force against the cluster tree over the sources
  shading::RenderSettings dense = settings;
  dense.target_samples = 10000;
  const shading::SolvedScene dense_solved = shading::solve_scene(scene, dense, pool);
  dense.solver = shading::RenderSettings::Solver::brute_force;
  per_pixel_cost("scenes/per_pixel_floor, all samples, brute force", scene, dense_solved, dense, pool);
  dense.solver = shading::RenderSettings::Solver::hierarchy;
  per_pixel_cost("scenes/per_pixel_floor, all samples, through the hierarchy", scene, dense_solved, dense, pool);
  // The artist marks the light and the block (extras.pbgi_per_pixel_source): not the floor.
  for (scenes::Material& m : scene.materials) m.per_pixel_source = m.name != "floor";
  per_pixel_cost("scenes/per_pixel_floor, light and block marked", scene, solved, settings, pool);
}

}  // namespace

int main(int argc, char** argv) {
  unsigned threads = 2;
  if (argc == 3 && std::strcmp(argv[1], "--threads") == 0) threads = static_cast<unsigned>(std::atoi(argv[2]));
  try {
    ThreadPool pool(threads);
    quality_vs_density("Duck", scenes::load_gltf_file(PBGI_ASSETS_DIR "/khronos/Duck/glTF-Binary/Duck.glb", ignore, {}), pool);
    auto pawn_at = [](int rate) {
      scenes::subdivision::CageSceneOptions pawn;
      pawn.uniform_rate = rate;
      return scenes::subdivision::cage_shot(PBGI_ASSETS_DIR "/opensubdiv/shapes/catmark_pawn.obj", 1.0f,
                                            512, pawn, ignore)
          .scene;
    };
    quality_vs_density("pawn (rate 4)", pawn_at(4), pool);
    for (int rate : {4, 8}) upsampling_search("pawn (rate " + std::to_string(rate) + ")", pawn_at(rate), 0.1f, pool);
    per_pixel_costs(pool);
  } catch (const InputError& e) {
    std::fprintf(stderr, "proxy_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
