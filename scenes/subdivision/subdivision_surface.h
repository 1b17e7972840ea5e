// A control cage turned into OpenSubdiv topology once: the Far::TopologyRefiner of its base level
// is built in the constructor and kept, unrefined, for every later use -- uniform refinement of
// the control points (a refined copy sharing the base level) and Bfr limit evaluation
// (scenes/subdivision/limit_tessellation.h) -- so a deforming cage needs no new topology.
//
// Determinism: OpenSubdiv's refinement and Bfr evaluation are plain double arithmetic, in a fixed
// order, on this thread. They call the system library's cosine and sine (Sdc's Loop vertex
// weights; the limit tangent masks and Gregory patches that Bfr builds around extraordinary
// vertices, cos and sin of multiples of 2 pi / valence), and nothing else transcendental. glibc's
// FMA and plain variants of those differ in the last bit for some valences, so every executable
// that links this library defines them itself on core/detmath.h and the dynamic linker binds
// OpenSubdiv's calls to those (scenes/subdivision/osd_trigonometry.h; docs/subdivision.md).
#pragma once

#include <memory>
#include <vector>

#include <opensubdiv/far/topologyRefiner.h>

#include "scenes/subdivision/cage.h"

namespace pbgi::scenes::subdivision {

inline constexpr int kMaxUniformLevel = 8;  // 4^8 = 65536 faces per cage quad

// A polygon mesh of control points: the cage refined uniformly.
struct ControlMesh {
  std::vector<dvec3> positions;
  std::vector<int> face_sizes;
  std::vector<int> face_vertices;
  int face_count() const { return static_cast<int>(face_sizes.size()); }
};

class SubdivisionSurface {
 public:
  // Validates the cage (scenes/subdivision/cage_validation.h) and builds its topology; throws
  // InputError naming the file and line for a cage OpenSubdiv cannot take.
  explicit SubdivisionSurface(Cage cage);

  const Cage& cage() const { return cage_; }
  const OpenSubdiv::Far::TopologyRefiner& refiner() const { return *refiner_; }

  // The control points after `level` uniform refinements (0: the cage itself), in OpenSubdiv's
  // vertex order for that level. Holes are refined like any face. Throws InputError for a level
  // outside 0..kMaxUniformLevel.
  ControlMesh refine_uniform(int level) const;

  // New control point positions for the same topology (a deforming cage): the refiner is kept.
  // PBGI_ASSERT: one per cage vertex.
  void set_positions(std::vector<dvec3> positions);

 private:
  Cage cage_;
  std::shared_ptr<const OpenSubdiv::Far::TopologyRefiner> refiner_;
};

}  // namespace pbgi::scenes::subdivision
