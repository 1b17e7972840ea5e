// The faces of a polygon OBJ file as Primitives: triangulated, their vertices shared where
// position, uv and normal agree, their normals from `vn`, smoothing groups or the face
// (scenes/obj_scene.h has the rules).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/obj_scan.h"
#include "scenes/scene.h"

namespace pbgi::scenes {

struct ObjCorner {
  int v = -1, vt = -1, vn = -1;  // 0-based, checked; -1: not given
};

struct ObjFace {
  std::uint32_t material = 0;  // index into the scene's materials
  unsigned smoothing = 0;      // the smoothing group; 0: off (faceted)
  std::uint32_t first = 0, count = 0;  // its corners in ObjFaces::corners
};

struct ObjGroup {
  std::string name;
  std::vector<ObjFace> faces;
};

struct ObjFaces {
  std::vector<ObjCorner> corners;
  std::vector<ObjGroup> groups;
};

// One Primitive per group and material, in order; `materials` names them.
std::vector<Primitive> obj_primitives(const ObjValues& values, const ObjFaces& faces, const std::vector<Material>& materials);

}  // namespace pbgi::scenes
