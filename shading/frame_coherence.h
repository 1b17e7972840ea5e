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
//  - The row-sum bound (gi/solver.h "Divergence"). A frame that converges decides for itself
//    whether it needs the bound. A warm frame of N iterations cannot see divergence within
//    itself, so it keeps the choice of the cold frame before it; and should its largest value
//    exceed 64 times the cold frame's (an unbounded iteration running away as the geometry
//    changes; the bound itself keeps values within 64 times the direct light), the next frame
//    starts cold, converging and choosing again.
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
  // The last cold frame's row-sum bound, kept by the warm N-iteration frames after it, and its
  // largest value (SolveStats::magnitude), which they are watched against (above).
  bool row_sums_bounded = false;
  float cold_magnitude = 0;
};

}  // namespace pbgi::shading
