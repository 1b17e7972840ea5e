// The strict pass over a polygon OBJ file (scenes/obj_scene.h) before tinyobjloader reads its
// structure: every number and index of the lines that reach the image, checked and read by
// pbgi itself (scenes/obj_line.h), so that a malformed file is one "file:line: problem" error
// and the values are correctly rounded on every machine.
//
// Lines checked (others -- g, o, s, usemtl, mtllib, l, p, comments -- are tinyobjloader's):
//   v x y z [w] | v x y z r g b   a vertex (w and the vertex colour are ignored)
//   vt u [v [w]]                  a texture coordinate (OBJ's: origin bottom-left, v up)
//   vn x y z                      a normal
//   f a b c ...                   3 to 255 items v, v/vt, v//vn or v/vt/vn; 1-based indices,
//                                 negative ones counting back from the last so far
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

inline constexpr int kMaxObjFaceVertices = 255;  // tinyobjloader counts a face's vertices in a byte

struct ObjValues {
  std::vector<vec3> positions;
  std::vector<vec2> texcoords;  // as the file gives them (u, v)
  std::vector<vec3> normals;    // as the file gives them (not normalised)
  std::size_t faces = 0;
  std::size_t corners = 0;  // the faces' vertices, all together
  std::vector<std::string> used_materials;  // the names of usemtl lines, in order, repeats kept once
};

// `name` stands for the file in messages.
ObjValues scan_obj(const std::string& text, const std::string& name);

}  // namespace pbgi::scenes
