// Frame-to-frame coherence (Bunnell 2010, slide 22, "Cache Sample Data"): what one frame's
// solve_scene (shading/renderer.h) leaves for the next frame of the same sequence.
//
// Conventions:
//  - Kept between frames: the hierarchical solver (its cluster tree is built on the first frame
//    and refit on every later frame with the same sample count), the last solve's irradiance
//    (the next solve's starting point when the sample count is the same, else it starts cold),
//    and the last placement (gi/placement_cache.h: unchanged primitives are copied, not placed).
//  - iterations_per_frame = 0 (warm): each frame iterates to convergence from the last frame's
//    result. N > 0: each warm frame runs exactly N iterations (N = 1 is the talk's "think cloth
//    simulator"); a cold frame (the first, or after the sample count changed) converges.
//  - A frame then depends on every frame before it in the same state, so it differs from the
//    same frame rendered alone (or first in another shard); the images are still bit-identical
//    for any thread count, as every step is.
//  - One state per sequence and per scene; it is not thread-safe (frames are solved in order).
#pragma once

#include <cstddef>
#include <vector>

#include "gi/hierarchical_solver.h"
#include "gi/placement_cache.h"
#include "gi/solver.h"

namespace pbgi::shading {

struct FrameCoherence {
  int iterations_per_frame = 0;  // 0: converge every frame; N > 0: N per warm frame
  bool reuse_placement = true;   // false: place every primitive every frame (to measure reuse)

  gi::HierarchicalSolver solver;
  gi::PlacementCache placement;
  // The last solve's irradiance of the solved samples (the subset when the scene has one).
  std::vector<gi::SampleIrradiance> last;
  int frames = 0;  // frames solved with this state
};

}  // namespace pbgi::shading
