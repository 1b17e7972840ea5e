// Public API (docs/library.md): subdivision surfaces of a posed glTF scene.
//
// glTF meshes marked as subdivision surfaces (scenes/subdivision_extras.h), tessellated per
// posed frame with their topology built once.
//
// GltfSubdivision::apply() replaces every primitive of a posed scene that carries a
// SubdivisionMark by its limit surface, cut 2^level segments per cage edge, with GI on the cage
// (scenes/cage_gi.h). The cage is the posed triangle mesh: world-space positions after morph
// targets and skinning, so a skinned or morphed cage deforms and the limit surface follows.
// Its vertices are welded by the exact bits of their positions the first time the primitive is
// met (triangles whose corners weld together are dropped, a documented repair); that welding and
// the Far::TopologyRefiner are cached per primitive (by its name, "meshes[i].primitives[j]") and
// reused for every later frame and every node that instances the mesh, which only sets new
// cage positions (SubdivisionSurface::set_positions) and re-evaluates the limit surface. A
// re-evaluation is bit-identical to a fresh build at the same positions (tested). Before any
// surface is tessellated, the whole tessellated scene is checked against the memory budget
// (core/memory_budget.h; over it is memory::OverBudget naming the file). Topology
// problems (a non-manifold edge, neighbours wound against each other) are InputErrors naming
// the file, the primitive and the triangle.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "scenes/scene.h"
#include "scenes/subdivision/limit_tessellation.h"
#include "scenes/subdivision/subdivision_surface.h"

namespace pbgi::scenes::subdivision {

class GltfSubdivision {
 public:
  // `pool` (may be null) tessellates each surface's faces in parallel; the result is the same.
  void apply(Scene& scene, ThreadPool* pool = nullptr);
  // How many topologies were built so far (one per distinct marked primitive, when caching works).
  int topology_builds() const { return builds_; }

 private:
  struct Entry {
    std::vector<std::uint32_t> indices;          // the glTF triangles it was built from
    std::vector<std::uint32_t> representative;   // per cage vertex, the first glTF vertex welded to it
    std::unique_ptr<SubdivisionSurface> surface;
    int sized_level = -1;  // the level `size` is for (every instance of a mesh has the same)
    TessellationSize size;
  };
  Entry& entry(const Scene& scene, const Primitive& primitive);

  std::map<std::string, Entry> cache_;
  int builds_ = 0;
};

}  // namespace pbgi::scenes::subdivision
