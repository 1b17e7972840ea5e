#include "shading/renderer.h"

#include <chrono>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "gi/cage_samples.h"
#include "gi/hierarchical_solver.h"
#include "gi/irradiance_basis.h"
#include "gi/light_samples.h"
#include "gi/sample_placement.h"
#include "raster/rasterizer.h"
#include "scenes/material_textures.h"
#include "shading/frame_coherence.h"
#include "shading/material_model.h"
#include "shading/per_pixel_gi.h"
#include "shading/projection.h"
#include "shading/shader.h"
#include "shading/shader_lanes.h"
#include "shading/vertex_stream.h"

namespace pbgi::shading {
namespace {

constexpr float kInvPi = 0.318309886183790671538f;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

vec3 normalized(const vec3& v) {
  float len2 = glm::dot(v, v);
  return len2 > 0 ? v / std::sqrt(len2) : v;
}

std::size_t pixel_index(const raster::TileView& tile, int x, int y, int width) {
  return static_cast<std::size_t>(tile.y0 + y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(tile.x0 + x);
}

// A fragment's surface point and shading frame, interpolated from its primitive's vertices.
SurfaceFrame surface_at(const StreamTriangle& t, const raster::Fragment& f, vec3& position) {
  const scenes::Primitive& prim = *t.prim;
  const std::uint32_t* v = t.v;
  auto lerp3 = [&](const std::vector<vec3>& a) { return a[v[0]] * f.b[0] + a[v[1]] * f.b[1] + a[v[2]] * f.b[2]; };
  position = lerp3(prim.positions);
  vec3 normal = normalized(lerp3(prim.normals));
  vec4 t4 = prim.tangents[v[0]] * f.b[0] + prim.tangents[v[1]] * f.b[1] + prim.tangents[v[2]] * f.b[2];
  float handedness = prim.tangents[v[0]].w < 0 ? -1.0f : 1.0f;
  if (!f.front_facing) normal = -normal;  // the back of a double-sided surface
  SurfaceFrame frame;
  frame.normal = normal;
  frame.tangent = normalized(vec3(t4) - normal * glm::dot(normal, vec3(t4)));
  frame.bitangent = glm::cross(normal, frame.tangent) * handedness;
  return frame;
}

// Per-pixel GI (shading/per_pixel_gi.h): a visibility pass records a receiver at every visible
// pixel of a flagged material, then they gather from every sample. Empty when nothing is flagged.
PixelGather per_pixel_pass(const scenes::Scene& scene, const gi::SampledScene& sampled,
                           std::span<const gi::SampleIrradiance> irradiance, const VertexStream& stream,
                           std::span<const raster::DrawCall> draws, const RenderSettings& settings, ThreadPool& pool) {
  bool any = false;
  for (const auto& prim : sampled.primitives) any = any || scene.materials[prim.material].per_pixel_gi;
  if (!settings.per_pixel || !any) return {};
  const std::size_t count = static_cast<std::size_t>(settings.width) * static_cast<std::size_t>(settings.height);
  std::vector<gi::Sample> receivers(count);
  std::vector<std::uint8_t> wanted(count, 0);
  rasterize(draws, settings, pool, [&](const raster::TileView& tile, unsigned) {
    TriangleFinder find(stream);
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x) {
        const raster::Fragment& f = tile.fragments[y * tile.stride + x];
        if (f.triangle == raster::kNoTriangle) continue;
        const StreamTriangle t = find(f.triangle, f.front_facing);
        if (!scene.materials[t.prim->material].per_pixel_gi) continue;
        const std::size_t p = pixel_index(tile, x, y, settings.width);
        gi::Sample& r = receivers[p];
        const SurfaceFrame frame = surface_at(t, f, r.position);
        r.normal = frame.normal;
        r.tangent = frame.tangent;
        r.bitangent = frame.bitangent;  // with the tangent's handedness, as the vertex samples
        r.group = t.prim->group;
        wanted[p] = 1;
      }
  });
  const gi::GroupDependencies dependencies = settings.use_groups ? gi::group_dependencies(scene) : gi::GroupDependencies{};
  const PixelSources sources = per_pixel_sources(scene, sampled, irradiance);
  // The solve's rule for its solver, applied to the sources
  std::size_t pixels = 0;
  for (std::uint8_t w : wanted) pixels += w != 0;
  const bool hierarchy = uses_hierarchy(settings.solver, pixels, sources.samples.size());
  gi::SolveOptions tree_options = settings.solve;
  tree_options.dependencies = dependencies;
  return gather_per_pixel(receivers, wanted, sources.samples, sources.solved, dependencies, pool,
                          hierarchy ? &tree_options : nullptr, settings.transfer.get());
}

}  // namespace

SolvedScene solve_scene(const scenes::Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                        const SceneIterationCallback& on_iteration, FrameCoherence* coherence) {
  SolvedScene solved;
  RenderStats& stats = solved.stats;
  gi::SampledScene& sampled = solved.sampled;

  // Place samples.
  auto start = std::chrono::steady_clock::now();
  // A scene that emits nothing gets the documented default light (gi/light_samples.h).
  std::vector<scenes::Light> lights = scene.lights;
  if (!gi::scene_has_light(scene)) {
    lights.push_back(gi::default_light());
    stats.used_default_light = true;
  }
  gi::PlacementCache* cache = coherence && coherence->reuse_placement ? &coherence->placement : nullptr;
  sampled = settings.proxy_ratio > 0
                ? gi::place_proxy_samples(scene, settings.proxy_ratio, lights, pool, settings.proxy_cache.get())
                : gi::place_samples(scene, settings.target_samples, lights, cache);
  if (cache && settings.proxy_ratio <= 0) stats.reused_primitives = cache->reused();
  stats.placement_seconds = seconds_since(start);

  // Solve.
  start = std::chrono::steady_clock::now();
  const bool subset = !sampled.solve_samples.empty();
  gi::SolveOptions solve_options = settings.solve;
  if (settings.use_groups) solve_options.dependencies = gi::group_dependencies(scene);
  gi::HierarchicalSolver local_solver;
  gi::HierarchicalSolver& hierarchical = coherence ? coherence->solver : local_solver;
  // More vertices than samples: solve the subset, then every render vertex gathers from it.
  const std::span<const gi::Sample> solve_samples = subset ? sampled.solve_samples : sampled.samples;
  const bool brute_force = !uses_hierarchy(settings.solver, solve_samples.size(), solve_samples.size());
  // A subset solve's values gathered at every render vertex; the light samples' entries stay zero
  // (they are not drawn).
  // Cage primitives' vertices take the values carried from their face samples (gi/cage_samples.h).
  const std::span<const gi::Sample> receivers(sampled.samples.data(), sampled.light_sample_begin);
  const bool gather_brute_force = !uses_hierarchy(settings.solver, receivers.size(), solve_samples.size());
  // The tree the gather uses: the solve's, or, after a brute-force solve, one fit to its samples
  if (subset && brute_force && !gather_brute_force && !settings.transfer) hierarchical.fit(sampled.solve_samples, solve_options);
  // The vertices gather with the row-sum bound exactly when the solve (its current attempt) has
  // it: gi/solver.h "Divergence". A solve that starts again with the bound calls on_iteration
  // again from iteration 1, which is how the per-iteration gathers see the change.
  bool bounded = solve_options.row_sum_bound == gi::RowSumBound::Always;
  auto gather_at_vertices = [&](std::span<const gi::SampleIrradiance> subset_irradiance) {
    if (sampled.proxy) return gi::upsample_to_vertices(sampled, subset_irradiance);  // proxy meshes
    std::vector<gi::SampleIrradiance> irradiance;
    gi::SolveOptions gather_options = solve_options;
    gather_options.row_sum_bound = bounded ? gi::RowSumBound::Always : gi::RowSumBound::Never;
    if (settings.transfer && !gi::only_cage_vertices(sampled))
      irradiance = settings.transfer->gather_at(receivers, sampled.solve_samples, subset_irradiance, gather_options, pool);
    else if (!gi::only_cage_vertices(sampled))
      irradiance = gather_brute_force ? gi::gather_at(receivers, sampled.solve_samples, subset_irradiance, pool,
                                                      solve_options.dependencies, 0, bounded)
                                      : hierarchical.gather_at(receivers, sampled.solve_samples, subset_irradiance,
                                                               gather_options, pool);
    irradiance.resize(sampled.samples.size());
    gi::carry_cage_irradiance(sampled, subset_irradiance, irradiance);
    return irradiance;
  };
  gi::IterationCallback per_iteration;
  if (on_iteration)
    per_iteration = [&, last_iteration = 0](int iteration, std::span<const gi::SampleIrradiance> current) mutable {
      if (iteration <= last_iteration) bounded = true;  // the solve started again, with the bound
      last_iteration = iteration;
      if (subset) on_iteration(iteration, sampled, gather_at_vertices(current), current);
      else on_iteration(iteration, sampled, current, {});
    };
  // Coherence: start from the last frame's result when it has one value per sample.
  std::span<const gi::SampleIrradiance> initial;
  if (coherence && coherence->last.size() == solve_samples.size() && !solve_samples.empty()) {
    initial = coherence->last;
    stats.warm_start = true;
    if (coherence->iterations_per_frame > 0) {
      solve_options.fixed_iterations = coherence->iterations_per_frame;
      if (solve_options.row_sum_bound == gi::RowSumBound::WhereDiverging)
        solve_options.row_sum_bound = coherence->row_sums_bounded ? gi::RowSumBound::Always : gi::RowSumBound::Never;
    }
  }
  const bool watch_frames = coherence && settings.solve.row_sum_bound == gi::RowSumBound::WhereDiverging &&
                            stats.warm_start && coherence->iterations_per_frame > 0;
  bounded = solve_options.row_sum_bound == gi::RowSumBound::Always;
  gi::SolveResult solution =
      settings.transfer ? settings.transfer->solve(solve_samples, solve_options, pool, per_iteration, initial)
      : brute_force     ? gi::solve(solve_samples, solve_options, pool, per_iteration, initial)
                        : hierarchical.solve(solve_samples, solve_options, pool, per_iteration, initial);
  bounded = solution.stats.row_sums_bounded;
  if (coherence) {
    coherence->last = solution.irradiance;
    if (!watch_frames) {
      coherence->row_sums_bounded = solution.stats.row_sums_bounded;
      coherence->cold_magnitude = solution.stats.magnitude;
    } else if (!(solution.stats.magnitude <= 64.0f * coherence->cold_magnitude)) {
      coherence->last.clear();  // running away: the next frame starts cold
    }
    ++coherence->frames;
  }
  if (!subset) {
    solved.irradiance = std::move(solution.irradiance);
    stats.samples = sampled.samples.size();
  } else {
    const auto gather_start = std::chrono::steady_clock::now();
    solved.irradiance = gather_at_vertices(solution.irradiance);
    stats.gather_seconds = seconds_since(gather_start);
    solved.solve_irradiance = std::move(solution.irradiance);
    stats.samples = sampled.solve_samples.size();
  }
  stats.solve_seconds = seconds_since(start);
  stats.iterations = solution.stats.iterations;
  stats.residual = solution.stats.residual;
  stats.bounded_rows = solution.stats.bounded_rows;
  stats.discarded_iterations = solution.stats.discarded_iterations;
  return solved;
}

bool uses_hierarchy(RenderSettings::Solver solver, std::size_t receivers, std::size_t sources) {
  if (solver != RenderSettings::Solver::automatic) return solver == RenderSettings::Solver::hierarchy;
  return std::uint64_t{receivers} * std::uint64_t{sources} >= kHierarchyFromPairs;
}

std::size_t rendered_triangles(const gi::SampledScene& sampled) {
  std::size_t triangles = 0;
  for (const auto& prim : sampled.primitives) triangles += prim.indices.size() / 3;
  return triangles;
}

Image shade_scene(const scenes::Scene& scene, const scenes::Camera& camera, const gi::SampledScene& sampled,
                  std::span<const gi::SampleIrradiance> irradiance, const RenderSettings& settings, ThreadPool& pool,
                  std::span<const gi::SampleIrradiance> solved, RenderStats* stats) {
  PBGI_ASSERT(irradiance.size() == sampled.samples.size());
  // Build the vertex stream and the draws.
  float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  Projection projection = make_projection(camera, aspect);
  // The fourth colour: light diffused through translucent materials (gi/subsurface.h), from the
  // irradiance being shown (so iteration images show it at their iteration); on a cage's face
  // samples, carried to its vertices (gi/cage_samples.h).
  // Only translucent materials read it.
  bool translucent = false;
  for (const auto& m : scene.materials) translucent = translucent || m.subsurface;
  const std::vector<vec3> subsurface =
      translucent ? gi::subsurface_with_cages(scene, sampled, irradiance, solved, pool) : std::vector<vec3>{};
  const VertexStream stream = build_stream(sampled, irradiance, subsurface, projection.world_to_clip);
  std::vector<raster::DrawCall> draws;
  // glTF alphaMode MASK: the rasterizer's alpha test keeps a fragment iff base colour factor alpha
  // x texture alpha x vertex colour alpha >= alphaCutoff, from the same interpolated uvs the
  // shader uses. BLEND is treated as MASK with cutoff 0.5 (PBGI samples are opaque).
  struct AlphaMask {  // per draw
    const VertexStream* stream;
    const scenes::Scene* scene;
    const scenes::Primitive* prim;
    std::uint32_t first_triangle;
    float cutoff;
    static bool keep(const void* context, std::uint32_t triangle, const float b[3]) {
      const AlphaMask& a = *static_cast<const AlphaMask*>(context);
      const StreamTriangle t{a.prim, &a.prim->indices[3 * static_cast<std::size_t>(triangle - a.first_triangle)], {}};
      vec2 uvs[kMaxUvSets];
      uvs_at(t, b, a.stream->uv_sets, uvs);
      const float vertex_alpha = interpolate(a.prim->colours, t.v, b, vec4(1.0f)).w;
      const scenes::Material& m = a.scene->materials[a.prim->material];
      return m.base_alpha * scenes::sample_ref(*a.scene, m.base_colour_texture, uvs, a.stream->uv_sets).w * vertex_alpha >=
             a.cutoff;
    }
  };
  std::vector<AlphaMask> masks(sampled.primitives.size());  // draws point into it
  draws.reserve(sampled.primitives.size());
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    const scenes::Primitive& prim = sampled.primitives[p];
    const scenes::Material& m = scene.materials[prim.material];
    raster::DrawCall draw;
    draw.clip_positions = std::span<const vec4>(stream.clip).subspan(sampled.first_sample[p], prim.positions.size());
    draw.indices = prim.indices;
    draw.double_sided = m.double_sided;
    if (m.alpha_mode != scenes::Material::AlphaMode::Opaque) {
      masks[p] = {&stream, &scene, &prim, stream.first_triangle[p],
                  m.alpha_mode == scenes::Material::AlphaMode::Blend ? 0.5f : m.alpha_cutoff};
      draw.keep = AlphaMask::keep;
      draw.keep_context = &masks[p];
    }
    draws.push_back(draw);
  }
  std::vector<ShadingMaterial> materials;
  for (const auto& m : scene.materials)
    materials.push_back(settings.light_only ? shading_material(vec3(1.0f), 0.0f, 1.0f) : shading_material(m));

  // Per-pixel GI: find the flagged materials' visible points, then gather at them.
  const PixelGather pixels = per_pixel_pass(scene, sampled, irradiance, stream, draws, settings, pool);

  // Rasterize and shade each tile.
  Image image(settings.width, settings.height);
  const vec3 ic = flat_irradiance_coefficients();
  // Each covered pixel's inputs to the talk's shader are gathered first (material, textures,
  // per-pixel GI: per pixel, with their branches), then the tile's covered pixels are shaded
  // kShadeLanes at a time (shading/shader_lanes.h: the bits of shade() per pixel), and each pixel
  // is its emission and subsurface light plus the shader's, times the exposure.
  auto shade_tile = [&](const raster::TileView& tile, unsigned) {
    ShadeLanes lanes{};  // (zeros: a last, partial batch's unused lanes are read, not used)
    vec3 before_shader[kShadeLanes];
    vec3* targets[kShadeLanes];
    int count = 0;
    TriangleFinder find(stream);
    auto flush = [&] {
      float shaded[3][kShadeLanes];
      shade_lanes(lanes, count, shaded);
      for (int l = 0; l < count; ++l) {
        vec3 radiance = before_shader[l];
        radiance += vec3(shaded[0][l], shaded[1][l], shaded[2][l]);
        *targets[l] = radiance * settings.exposure;
      }
      count = 0;
    };
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x) {
        const raster::Fragment& f = tile.fragments[y * tile.stride + x];
        vec3& pixel = image.at(tile.x0 + x, tile.y0 + y);
        if (f.triangle == raster::kNoTriangle) {
          pixel = vec3(0.0f);
          continue;
        }
        const StreamTriangle t = find(f.triangle, f.front_facing);
        vec3 position;
        const SurfaceFrame frame = surface_at(t, f, position);
        // The back of a double-sided surface shows its back samples' light; per-pixel GI its own.
        vec3 ir[3];
        const std::uint32_t slot = pixels.slot.empty() ? kNotGathered : pixels.slot[pixel_index(tile, x, y, settings.width)];
        for (int k = 0; k < 3; ++k) {
          if (slot != kNotGathered) {
            ir[k] = pixels.irradiance[slot].ir[k];
            continue;
          }
          // ir / pi: the radiance off a white Lambertian surface, at each vertex, then interpolated
          const vec3 i0 = stream.irradiance[t.sample[0]].ir[k] * kInvPi, i1 = stream.irradiance[t.sample[1]].ir[k] * kInvPi,
                     i2 = stream.irradiance[t.sample[2]].ir[k] * kInvPi;
          ir[k] = i0 * f.b[0] + i1 * f.b[1] + i2 * f.b[2];
        }
        vec3 view = projection.orthographic ? -projection.forward : normalized(projection.eye - position);
        const std::uint32_t material = t.prim->material;
        const scenes::Material& m = scene.materials[material];
        // Textured colours at the pixel: factor x texture x vertex colour.
        vec2 uvs[kMaxUvSets];
        uvs_at(t, f.b, stream.uv_sets, uvs);
        const vec4 colour = interpolate(t.prim->colours, t.v, f.b, vec4(1.0f));
        const std::size_t n_uv = stream.uv_sets;
        const bool varies = !settings.light_only && (m.base_colour_texture.texture >= 0 ||
                                                     m.metallic_roughness_texture.texture >= 0 || colour != vec4(1.0f));
        ShadingMaterial shading = materials[material];
        if (varies) {
          vec2 mr = scenes::metallic_roughness_at(scene, m, uvs, n_uv);
          shading = shading_material(scenes::base_colour_at(scene, m, uvs, n_uv, colour), mr.x, mr.y);
        }
        // Normal map: its tangent-space normal picks the irradiance coefficients (slide 23).
        const vec3 coefficients = m.normal_texture.texture >= 0
                                      ? gi::irradiance_coefficients(scenes::tangent_space_normal_at(scene, m, uvs, n_uv))
                                      : ic;
        // Baked occlusion scales the light the surface receives (slide 35).
        if (m.occlusion_texture.texture >= 0) {
          const float occlusion = scenes::occlusion_at(scene, m, uvs, n_uv);
          for (auto& value : ir) value *= occlusion;
        }
        vec3 radiance = settings.light_only ? vec3(0.0f) : scenes::emission_at(scene, m, uvs, n_uv);
        if (m.subsurface && !settings.light_only) {  // translucent: the dipole replaces the diffuse term (shading/shader.h)
          const std::span<const vec3> sss = stream.subsurface;
          const vec3 exitance = sss[t.sample[0]] * f.b[0] + sss[t.sample[1]] * f.b[1] + sss[t.sample[2]] * f.b[2];
          radiance += subsurface_radiance(exitance, frame, view, m.subsurface->eta);
          shading.diffuse = vec3(0.0f);
        }
        // (radiance += shade(frame, view, ir, coefficients, shading), in lanes)
        const int l = count++;
        lanes.tx[l] = frame.tangent.x, lanes.ty[l] = frame.tangent.y, lanes.tz[l] = frame.tangent.z;
        lanes.bx[l] = frame.bitangent.x, lanes.by[l] = frame.bitangent.y, lanes.bz[l] = frame.bitangent.z;
        lanes.nx[l] = frame.normal.x, lanes.ny[l] = frame.normal.y, lanes.nz[l] = frame.normal.z;
        lanes.vx[l] = view.x, lanes.vy[l] = view.y, lanes.vz[l] = view.z;
        for (int c = 0; c < 3; ++c) {
          for (int k = 0; k < 3; ++k) lanes.ir[k][c][l] = ir[k][c];
          lanes.ic[c][l] = coefficients[c];
          lanes.diffuse[c][l] = shading.diffuse[c];
          lanes.specular[c][l] = shading.specular[c];
        }
        lanes.smoothness[l] = shading.smoothness;
        before_shader[l] = radiance;
        targets[l] = &pixel;
        if (count == kShadeLanes) flush();
      }
    if (count > 0) flush();
  };
  raster::RasterStats raster_stats;
  rasterize(draws, settings, pool, shade_tile, &raster_stats);
  if (stats) stats->shade_seconds += raster_stats.shade_seconds;
  return image;
}

void rasterize(std::span<const raster::DrawCall> draws, const RenderSettings& settings, ThreadPool& pool,
               const raster::ShadeTileFn& shade_tile, raster::RasterStats* stats) {
  raster::RasterOptions options;
  options.width = settings.width;
  options.height = settings.height;
  options.tile_size = settings.tile_size;
  raster::TileRasterizer rasterizer;
  rasterizer.render(draws, options, pool, shade_tile);
  if (stats) *stats = rasterizer.last_stats();
}

RenderResult render(const scenes::Scene& scene, const scenes::Camera& camera, const RenderSettings& settings,
                    ThreadPool& pool) {
  SolvedScene solved = solve_scene(scene, settings, pool);
  RenderResult result;
  result.stats = solved.stats;
  const auto start = std::chrono::steady_clock::now();
  result.image =
      shade_scene(scene, camera, solved.sampled, solved.irradiance, settings, pool, solved.solve_irradiance, &result.stats);
  result.stats.raster_seconds = seconds_since(start);
  result.stats.triangles = rendered_triangles(solved.sampled);
  return result;
}

}  // namespace pbgi::shading
