// A PBGI sample: an oriented disk in world space (Bunnell 2010, slides 10 and 21).
//
// Light leaves the front, the side `normal` points to; negative light (the shadow the sample
// casts) leaves the back. Units are those of gi/solver.h: `emission` is radiant exitance
// (W/m^2, or power per scene unit^2), `area` is in scene units^2.
#pragma once

#include <cstdint>

#include "core/math.h"

namespace pbgi::gi {

struct Sample {
  vec3 position{0};
  vec3 normal{0, 0, 1}, tangent{1, 0, 0}, bitangent{0, 1, 0};  // unit, right-handed: t x b = n
  float area = 0;                                             // disk area, scene units^2
  vec3 reflectance{0};                                        // rho, the "reflection colour"
  float shadow = 1;  // s >= 0, the talk's "shadow intensity" (Material::shadow_intensity)
  vec3 emission{0};  // E: radiant exitance of an area light, 0 for other surfaces
  std::uint32_t group = 0;  // index into gi/group_dependencies.h's table; 0 by default
  // 1: the sample may move from frame to frame (it lies on an animated or skinned node), 0: static.
  // A hint: the cluster tree gives each group's moving samples their own subtree (a part), so
  // that the cuts into the static part are kept while only the moving part changes
  // (gi/hierarchical_solver.h). It shapes the tree (so the far field, within its error); a
  // wrong hint costs time, never correctness.
  std::uint32_t moves = 0;
};

}  // namespace pbgi::gi
