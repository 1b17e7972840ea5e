// Shared helpers of tests/scenes/subdivision: the OpenSubdiv assets and small cages.
#pragma once

#include <string>
#include <vector>

#include "scenes/subdivision/obj_cage.h"
#include "scenes/subdivision/subdivision_surface.h"

namespace pbgi::scenes::subdivision::test {

inline const std::string kOsdAssets = PBGI_ASSETS_DIR "/opensubdiv";

inline const std::vector<std::string> kShapes = {
    "bilinear_cube", "catmark_cube", "catmark_cube_corner0", "catmark_cube_creases0", "catmark_cube_creases1",
    "catmark_fan", "catmark_hole_test1", "catmark_pawn", "catmark_tent", "catmark_torus",
    "catmark_torus_creases0", "loop_cube", "loop_cube_creases0"};

inline void ignore_warning(const std::string&) {}

inline Cage shape_cage(const std::string& shape) {
  return read_obj_cage_file(kOsdAssets + "/shapes/" + shape + ".obj", ignore_warning);
}

// The axis-aligned cube [-1, 1]^3 as an OBJ cage (faces wound outwards), plus `tags`.
inline std::string cube_obj(const std::string& tags = "") {
  return "v -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 -1\nv 1 -1 -1\n"
         "f 1 2 4 3\nf 3 4 6 5\nf 5 6 8 7\nf 7 8 2 1\nf 2 8 6 4\nf 7 1 3 5\n" +
         tags;
}

inline Cage cube_cage(const std::string& tags = "") { return parse_obj_cage(cube_obj(tags), "cube.obj", ignore_warning); }

}  // namespace pbgi::scenes::subdivision::test
