// The sample view (teaching output): the sample cloud as the solver sees it, every surface
// sample drawn as its oriented disk in a flat colour showing the light it received.
//
// Conventions:
//  - Disk i: centred on samples[i].position, in the plane of its normal, area samples[i].area
//    (radius sqrt(area / pi)), drawn as a fan of kDiskSegments triangles whose rim vertices lie
//    slightly outside that radius so the polygon has exactly the disk's area.
//  - Colour: received_along_normal(irradiance[i]) / pi * exposure, the radiance a white
//    Lambertian surface would show there (the shaded image's convention, shading/renderer.h),
//    so a disk's colour is light only: no material colour, texture or emission. Background black.
//  - Which samples: the surface samples, 0 .. light_sample_begin; punctual-light samples have no
//    surface and are not drawn. When the solve ran on a subset (gi/sample_placement.h), these
//    are the render vertices with the values they gathered.
//  - Sides: a sample of a double-sided surface has a coincident back twin facing the other way;
//    both are drawn with back faces culled, so each side shows its own sample. Every other disk
//    is drawn on both sides (its back shows the same colour).
//  - Depth-tested through raster/rasterizer.h; neighbouring disks overlap a little (their areas
//    tile the surface, circles do not) and the nearer one wins, exactly as the rasterizer breaks
//    ties.
//  - Determinism: the disks are a pure function of the samples (the rim directions come from
//    core/detmath.h) and each pixel of a flat colour, so the image is the same for any thread count.
#pragma once

#include <span>

#include "core/image.h"
#include "core/thread_pool.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "scenes/scene.h"
#include "shading/renderer.h"

namespace pbgi::shading {

inline constexpr int kDiskSegments = 16;

// The image of `sampled`'s disks seen from `camera` (settings: width, height, tile_size,
// exposure), `irradiance` one entry per sample of sampled.samples.
Image render_sample_view(const gi::SampledScene& sampled, std::span<const gi::SampleIrradiance> irradiance,
                         const scenes::Camera& camera, const RenderSettings& settings, ThreadPool& pool);

}  // namespace pbgi::shading
