// A path-traced reference image of the posed scene the PBGI renderer draws: the same camera,
// image size, triangles, materials, emitters, sides and alpha masks, with exact visibility,
// so that the PBGI image's error can be measured against it (docs/reference.md).
//
// Conventions
//  - Light transport: Lambertian surfaces of the PBGI albedo (reference/surface.h) and emitted
//    radiance, exact visibility through reference/ray_scene.h's rules (the camera sees what the
//    rasterizer sees; every other ray stops at any surface, and the back of a single-sided one is
//    black). No environment: a ray that leaves the scene carries nothing, like the PBGI
//    background.
//  - Estimator (unbiased): unidirectional path tracing with any number of bounces and Russian
//    roulette from bounce kRouletteFromBounce on (continuation probability the largest channel of
//    the throughput times the albedo, at most 0.95); at every vertex next-event estimation on one
//    emissive triangle (reference/emitters.h) combined with the cosine-weighted direction sampling
//    of the Lambertian lobe by the power heuristic (Veach 1997, 9.2), and on every punctual light
//    (reference/punctual_lights.h; a delta light has only that one strategy). Cosine-weighted
//    directions come from Malley's method on a disk point drawn by rejection, so no
//    transcendental function is needed (none from the system libm reaches a pixel).
//  - Output: per pixel the mean of samples_per_pixel path estimates through its centre
//    (reference/camera_rays.h), summed in double in sample order, times `exposure`: linear
//    radiance, the quantity the PBGI EXR holds (shading/renderer.cpp multiplies by the exposure
//    the same way).
//  - light_only (--view irradiance): the first surface a camera ray meets is white Lambertian
//    and emits nothing, as the PBGI shader's light-only view: a pixel shows the irradiance there / pi.
//  - Determinism: sample s of pixel p draws its random numbers from PathRandom(p, s)
//    (reference/random.h) and one thread writes each pixel, so the image is the same bits for any
//    thread count; across CPUs only Embree's choice of triangle at ties can differ
//    (reference/ray_scene.h).
//  - Ray offsets: a ray leaving a surface starts RayScene::offset off it along the geometric
//    normal; a shadow ray stops a fraction kShadowEnd of the way to its light, so the emitter
//    itself does not block it. A point exactly on an edge where two surfaces meet at an angle (a
//    set of zero area, met by a pixel centre's ray only in contrived symmetric set-ups) stays in
//    the other surface's plane after the offset, and rays leaving through that plane can miss
//    it: such a point is darker.
#pragma once

#include <cstdint>
#include <functional>

#include "core/image.h"
#include "core/thread_pool.h"
#include "scenes/scene.h"

namespace pbgi::reference {

inline constexpr int kRouletteFromBounce = 3;
inline constexpr float kShadowEnd = 1.0f - 1.0e-4f;

struct PathTraceSettings {
  int width = 512;
  int height = 512;
  int samples_per_pixel = 64;
  float exposure = 1.0f;
  bool light_only = false;
};

struct PathTraceStats {
  std::uint64_t rays = 0;          // every ray traced: camera, bounce and shadow rays
  std::size_t emissive_triangles = 0;
  bool used_default_light = false;  // the scene emits nothing: lit by gi::default_light()
  double build_seconds = 0;        // Embree's BVH
  double trace_seconds = 0;        // the paths
};

// Called after each finished image row, never concurrently, from whichever thread finished it
// (rows_done of rows; rays traced so far; seconds since tracing started).
using PathTraceProgress = std::function<void(std::size_t rows_done, std::size_t rows, std::uint64_t rays, double seconds)>;

Image path_trace(const scenes::Scene& scene, const scenes::Camera& camera, const PathTraceSettings& settings,
                 ThreadPool& pool, PathTraceStats* stats = nullptr, const PathTraceProgress& progress = {});

}  // namespace pbgi::reference
