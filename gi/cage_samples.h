// GI on subdivision cages in the pipeline (Bunnell 2010, slide 18; the data is scenes/cage_gi.h).
//
// How it enters: gi/sample_placement.h places a primitive that carries a scenes::CageGi like any
// other (its tessellated vertices stay samples of SampledScene::samples, so the vertex stream and
// the sample view index them as usual) but leaves it unrefined, and it puts the cage's face
// samples, not those vertices, into SampledScene::solve_samples: a scene with a cage always
// solves on solve_samples. After the solve, shading/renderer.cpp gathers the other primitives'
// vertices from the solved set as for any subset solve, and carry_cage_irradiance() overwrites
// the cage primitives' vertices with the values carried from their own face samples (no gather).
// Per cage sample: reflectance and emission from the material's factors (textures are not read:
// the tessellation carries no texture coordinates), shadow 1, the primitive's group; a
// double-sided material gets back samples as vertices do.
// The fourth colour (subsurface, gi/subsurface.h) of a translucent cage is also a cage-sample
// quantity: subsurface_with_cages() computes it on the face samples from their solved irradiance
// and carries it to the vertices through the same two maps, as slide 18 carries all four.
#pragma once

#include <span>
#include <vector>

#include "gi/sample_placement.h"
#include "core/thread_pool.h"
#include "gi/solver.h"
#include "scenes/cage_gi.h"

namespace pbgi::gi {

// Per-cage-sample irradiance carried to the primitive's vertices through the cage's two maps,
// in double, in the maps' fixed order.
std::vector<SampleIrradiance> carry_to_vertices(const scenes::CageGi& cage, std::span<const SampleIrradiance> per_sample);
// The same for one colour per cage sample (the subsurface exitance).
std::vector<vec3> carry_to_vertices(const scenes::CageGi& cage, std::span<const vec3> per_sample);

// For every cage primitive of `sampled`, replaces its vertices' entries of `per_vertex` (one
// per sampled.samples entry; fronts and, for double-sided ones, backs) with the values carried
// from `solved` (one per sampled.solve_samples entry).
void carry_cage_irradiance(const SampledScene& sampled, std::span<const SampleIrradiance> solved,
                           std::span<SampleIrradiance> per_vertex);

// The subsurface exitance M_o per sampled.samples entry (gi/subsurface.h), `per_vertex` being the
// irradiance per sampled.samples entry and `solved` per sampled.solve_samples entry. A translucent
// cage primitive takes part through its face samples (fronts and backs) with their solved
// irradiance, in its material's set alongside the other primitives' vertices, and its vertices
// get the exitance carried from those samples. Without translucent cages this is
// subsurface_exitance() on sampled.samples and `solved` is not read.
std::vector<vec3> subsurface_with_cages(const scenes::Scene& scene, const SampledScene& sampled,
                                        std::span<const SampleIrradiance> per_vertex,
                                        std::span<const SampleIrradiance> solved, ThreadPool& pool);

// True when every surface sample of `sampled` belongs to a cage primitive: nothing needs a gather.
bool only_cage_vertices(const SampledScene& sampled);

}  // namespace pbgi::gi
