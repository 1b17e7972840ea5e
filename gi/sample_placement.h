// Where the samples go (issue 2's placement; subdivision cages, slide 18, in gi/cage_samples.h;
// proxy meshes come later).
//
// Uniform remeshing: every primitive's triangles are split into n x n smaller triangles
// (n per primitive, from the primitive's longest edge and a target spacing h), and every vertex
// of the refined mesh is one sample. The refined mesh is also what gets rendered, so sample i
// is exactly vertex i of the render mesh and "per-vertex results interpolated across triangles"
// needs no lookup. h is chosen so the sample count comes close to (and not above) a target.
//
// Refinement is watertight within a primitive: points on an edge shared by two triangles are
// computed once from the edge's end points in a canonical order and welded by topology, so the
// rasterizer sees shared vertices, not T-junctions. Primitives are refined independently.
//
// A double-sided material's surface receives and emits on both sides, so each of its vertices
// also gets a back sample (coincident, facing the other way); the sample-count target counts
// both.
//
// Per sample (pbgi.md section 1): position and frame from the interpolated vertex attributes;
// area = sum over adjacent refined triangles of area / 3; reflectance = the material's diffuse
// colour (scenes/material_model.h) from its base colour (factor x texture at the vertex's uv x
// vertex colour), metallic and roughness;
// emission = pi * emitted radiance (factor x emissive texture; the radiant exitance of a
// Lambertian emitter); shadow intensity 1; group = the primitive's (a light's samples: the
// light's). Textures are read at the vertex, not averaged over
// its area: a texture finer than the sample spacing is point-sampled.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "gi/group_dependencies.h"
#include "gi/placement_cache.h"
#include "gi/sample.h"
#include "scenes/scene.h"

namespace pbgi::gi {

inline constexpr std::uint32_t kNoBackSamples = 0xffffffffu;

// A primitive solved on its subdivision cage's face samples (gi/cage_samples.h).
struct CageCarry {
  std::size_t primitive = 0;                     // index into SampledScene::primitives
  std::uint32_t first_solve = 0;                 // its face samples in solve_samples, in CageGi order
  std::uint32_t back_first_solve = kNoBackSamples;  // their backs, for a double-sided material
};
struct ProxyScene;  // gi/proxy_placement.h

struct SampledScene {
  // Refined copies of the scene's primitives, in the scene's order. Vertex v of primitive p is
  // sample first_sample[p] + v. After the primitives' samples come the samples of the scene's
  // punctual lights (gi/light_samples.h), from light_sample_begin on; they are not drawn.
  std::vector<scenes::Primitive> primitives;
  std::vector<std::uint32_t> first_sample;
  // Double-sided materials get a second sample per vertex for their back (normal and bitangent
  // negated), after all the front samples: vertex v's back is back_first_sample[p] + v, or
  // back_first_sample[p] == kNoBackSamples for single-sided primitives.
  std::vector<std::uint32_t> back_first_sample;
  std::vector<Sample> samples;
  std::size_t light_sample_begin = 0;
  float spacing = 0;  // the target edge length h used
  // When the scene has more vertices than the target (no refinement can reduce them), the solve
  // runs on a subset instead: every k-th surface sample (area x k) plus every emissive one and
  // the lights; the render vertices then gather from the solved subset (gi::gather_at). Empty
  // when every sample takes part in the solve.
  // Primitives with a scenes::CageGi put their cage's face samples into solve_samples instead of
  // their vertices (gi/cage_samples.h); a scene with any has solve_samples set.
  std::vector<Sample> solve_samples;
  std::size_t subset_stride = 1;
  std::vector<CageCarry> cages;
  // Set by gi::place_proxy_samples: solve_samples are the proxy meshes' vertices, and render
  // vertices take their values by up-sampling (gi/proxy_placement.h) instead of gather_at.
  std::shared_ptr<const ProxyScene> proxy;
};

// `lights` are the punctual lights to add as samples (the scene's, or the default light). The
// scene and its refinement are checked against the memory budget first (core/memory_budget.h;
// memory::OverBudget naming scene.source and the sample count). With a
// `cache` (gi/placement_cache.h), primitives unchanged since the cache's last frame are copied
// from it instead of placed again, with the same bits, and the cache is updated.
SampledScene place_samples(const scenes::Scene& scene, std::size_t target_samples,
                           const std::vector<scenes::Light>& lights, PlacementCache* cache = nullptr);

// The scene's group table (scenes/scene.h) for the solver; every sample takes the group of its
// primitive or light.
GroupDependencies group_dependencies(const scenes::Scene& scene);

// The refinement alone: each triangle split into n x n (n >= 1).
scenes::Primitive refine_primitive(const scenes::Primitive& primitive, int n);

}  // namespace pbgi::gi
